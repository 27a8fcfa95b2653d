// The knee as a Simbody system built from a ModelDescription: femur = ground, tibia and patella on 6-DOF
// Bushing mobilizers (KneeCoordinates.h), ligament/tendon bundles, the quadriceps load, the PF contact and, when
// the model has one, the tibiofemoral elastic-foundation contact.
// Keeps one long-lived working State (DESIGN.md section 11: never evaluate on unrealized copies). SI units.
#pragma once

#include "bodies/ImplantGeometry.h"
#include "contact/CartilageSeparator.h"
#include "contact/ElasticFoundationContactForce.h"
#include "contact/MeshScene.h"
#include "contact/SphereMeshContactForce.h"
#include "engine/ModelDescription.h"
#include "forces/BundleForce.h"
#include "forces/HillMuscle.h"
#include "knee/AnkleLoad.h"
#include "forces/QuadricepsForce.h"

#include <Simbody.h>

#include <memory>
#include <vector>

namespace trochlea {

class ForwardingFunction;

class KneeModel {
public:
    explicit KneeModel(ModelDescription description);
    KneeModel(const KneeModel&) = delete;
    KneeModel& operator=(const KneeModel&) = delete;

    const ModelDescription& description() const { return desc_; }
    const ImplantGeometry& implants() const { return implants_; }
    const SimTK::MultibodySystem& system() const { return system_; }
    const SimTK::SimbodyMatterSubsystem& matter() const { return matter_; }
    SimTK::State& state() { return state_; }
    const SimTK::State& state() const { return state_; }

    // Poses of the working state (velocities are kept zero by the quasi-static activities).
    void setTibiaPose(const TibiaPose& pose);
    TibiaPose tibiaPose() const;
    void setTibiaQ(const SimTK::Vec6& q);
    SimTK::Vec6 tibiaQ() const;
    void setPatellaQ(const SimTK::Vec6& q);
    SimTK::Vec6 patellaQ() const;
    void setPatellaPose(const PatellaPose& pose);
    PatellaPose patellaPose() const;
    void setQuadricepsForce(double force_N);
    double quadricepsForce() const;  // the force acting in the working state (a law's when one is set)
    // A law (e.g. a tracking controller) replacing the quadriceps' set force; nullptr restores it.
    void setQuadricepsLaw(std::shared_ptr<const QuadricepsMagnitudeLaw> law);

    // Viscous damping on the patella's six coordinates (N m s/rad, N s/m); zero except while the static solver
    // relaxes a poor first guess by damped motion (it acts only on velocities, so statics never see it).
    void setPatellaDamping(double rotational, double translational);
    // The same on the tibia's five coordinates other than flexion (for the full knee's relaxation).
    void setTibiaDamping(double rotational, double translational);
    // Holds the tibia where it is (a Simbody lock) while time is integrated with it prescribed.
    void lockTibia(bool locked);
    // Replaces the working state by one integrated from it (same system), e.g. after a relaxation.
    void setState(const SimTK::State& s) { state_ = s; }

    // Net applied generalized force on the patella's six coordinates (N m about the Bushing axes, then N) at
    // zero velocity: zero at static equilibrium. Realizes the working state to Dynamics.
    SimTK::Vec6 calcPatellaGeneralizedForce();
    // The same for the tibia's six coordinates (N m, then N).
    SimTK::Vec6 calcTibiaGeneralizedForce();
    // Both at once, from one realization: tibia's six, then the patella's six.
    void calcGeneralizedForces(SimTK::Vec6& tibia, SimTK::Vec6& patella);

    // Gravity in the femur frame (m/s^2), e.g. the seated posture of an activity.
    void setGravity(const SimTK::Vec3& g_F);
    // Prescribes the tibia's flexion coordinate as a function of time (a Simbody PrescribedMotion constraint on the
    // Bushing's first coordinate; flexion in rad, time in s); nullptr releases it. The function is copied.
    void prescribeTibiaFlexion(const SimTK::Function* flexion_of_time);
    bool tibiaFlexionPrescribed() const;
    // The sign s with flexion = s * q0 of the tibia's Bushing (right knee -1, left +1).
    double tibiaFlexionSign() const { return flexionSign_; }

    SimTK::MobilizedBodyIndex tibiaIndex() const { return tibia_.getMobilizedBodyIndex(); }
    SimTK::MobilizedBodyIndex patellaIndex() const { return patella_.getMobilizedBodyIndex(); }
    // The sphere PF contact (pf_contact model: sphere, the default); throws std::logic_error for model: mesh.
    const SphereMeshContactForce& pfContact() const;
    // The elastic-foundation PF contact (model: mesh: the button mesh casting on the femoral mesh), else nullptr.
    const ElasticFoundationContactForce* pfMeshContact() const { return pfMeshContact_; }
    // The cartilage separator when the model's pf_contact is `model: separator` (the sphere contact is then built
    // but disabled), else nullptr.
    const CartilageSeparatorForce* separator() const { return separator_; }
    // The PF contact of any model as a PfContactResult (state realized to Velocity; the mesh model's loads
    // are its elastic part, contact/PfMeshContact.h).
    PfContactResult evaluatePfContact(const SimTK::State& state) const;
    const std::vector<const BundleForce*>& bundles() const { return bundles_; }
    const std::vector<double>& slackLengths() const { return slackLengths_; }
    const QuadricepsForce& quadriceps() const { return *quadriceps_; }
    // Switches the tibiofemoral contact force on or off in the working state (no effect without one): solves with
    // the tibia prescribed leave it out, since it cannot move the patella.
    void enableTfContact(bool on);
    // The tibiofemoral contact, or nullptr when the model has none.
    const ElasticFoundationContactForce* tfContact() const { return tfContact_; }

    // The model's muscles (its `muscles:` section), one HillMuscle each (Thelen 2003 curves, rigid tendon,
    // activation given: set by a controller), in the description's order. Disabled by default, so activities that
    // drive the single-line quadriceps see no muscle forces (not even passive ones) until enableMuscles(true).
    const std::vector<const HillMuscle*>& muscles() const { return muscles_; }
    void enableMuscles(bool on);
    bool musclesEnabled() const;
    // Activations in [0, 1], one per muscle (InputError for a wrong count or a value outside [0, 1]).
    void setActivations(const std::vector<double>& activations);
    std::vector<double> activations() const;
    // A law computing every muscle's activation from the state (e.g. a continuous tracking controller) instead of
    // the stored activations; nullptr restores them. Shared by all muscles (HillMuscle::setActivationLaw).
    void setMuscleActivationLaw(std::shared_ptr<const MuscleActivationLaw> law);
    // The knee rig's ankle load on the tibia (AnkleLoad.h): zero until set. Points in m (ankle in the tibia frame,
    // hip in the femur frame), magnitude in N.
    void setAnkleLoad(const SimTK::Vec3& p_TA, const SimTK::Vec3& p_FH, double magnitude_N);
    const AnkleLoad& ankleLoad() const { return *ankleLoad_; }

private:
    void buildPfMeshContact();  // pf_contact model: mesh
    void addSeparator();  // the cartilage separator force from desc_.pf_contact.separator

    ModelDescription desc_;
    ImplantGeometry implants_;
    std::shared_ptr<const MeshScene> femoralScene_, tibialScene_;
    SimTK::MultibodySystem system_;
    SimTK::SimbodyMatterSubsystem matter_;
    SimTK::GeneralForceSubsystem forces_;
    SimTK::MobilizedBody::Bushing tibia_;
    SimTK::MobilizedBody::Bushing patella_;
    const SphereMeshContactForce* pfContact_ = nullptr;  // owned by the force subsystem; null for model: mesh
    std::shared_ptr<const MeshScene> buttonScene_;        // model: mesh only
    const ElasticFoundationContactForce* pfMeshContact_ = nullptr;  // model: mesh only
    const CartilageSeparatorForce* separator_ = nullptr;  // model: separator only (owned by the force subsystem)
    QuadricepsForce* quadriceps_ = nullptr;  // owned by the force subsystem
    const ElasticFoundationContactForce* tfContact_ = nullptr;
    SimTK::ForceIndex tfContactIndex_;
    SimTK::Force::Gravity gravity_;
    ForwardingFunction* flexionFunction_;  // owned by flexionConstraint_
    SimTK::Constraint::PrescribedMotion flexionConstraint_;
    double flexionSign_ = -1;
    std::vector<const BundleForce*> bundles_;
    std::vector<const HillMuscle*> muscles_;  // owned by the force subsystem
    std::vector<SimTK::ForceIndex> muscleIndices_;
    AnkleLoad* ankleLoad_ = nullptr;          // owned by the force subsystem
    std::vector<double> slackLengths_;
    std::vector<SimTK::Force::MobilityLinearDamper> patellaDampers_, tibiaDampers_;
    SimTK::State state_;
    SimTK::Vector_<SimTK::SpatialVec> scratchBodyForces_;
    SimTK::Vector scratchMobilityForces_, scratchResidual_, zeroUdot_;
};

}  // namespace trochlea
