#include "knee/KneeModel.h"

#include <algorithm>

#include "engine/Error.h"
#include "knee/KneeCoordinates.h"
#include "knee/ReferencePose.h"
#include "forces/BundleSetForce.h"
#include "forces/MuscleLineOfAction.h"
#include "contact/HertzLaw.h"
#include "contact/PfMeshContact.h"

#include <stdexcept>

namespace trochlea {

using namespace SimTK;

// A function of time that forwards to a replaceable target (zero when none), so that one PrescribedMotion
// constraint built with the system can follow whatever flexion profile an activity sets later.
class ForwardingFunction : public SimTK::Function {
public:
    void setTarget(const Function* f) { target_.reset(f ? f->clone() : nullptr); }
    bool hasTarget() const { return target_ != nullptr; }
    Real calcValue(const Vector& x) const override { return target_ ? target_->calcValue(x) : 0; }
    Real calcDerivative(const Array_<int>& d, const Vector& x) const override {
        return target_ ? target_->calcDerivative(d, x) : 0;
    }
    int getArgumentSize() const override { return 1; }
    int getMaxDerivativeOrder() const override { return 2; }
    Function* clone() const override {
        auto* f = new ForwardingFunction;
        f->setTarget(target_.get());
        return f;
    }

private:
    std::unique_ptr<Function> target_;
};


namespace {

Body::Rigid rigidBody(const trochlea::MassProperties& mp) {
    const Inertia I_com(mp.inertia_Bcom_kgm2[0], mp.inertia_Bcom_kgm2[1], mp.inertia_Bcom_kgm2[2]);
    return Body::Rigid(SimTK::MassProperties(mp.mass_kg, mp.p_BCom, I_com.shiftFromMassCenter(mp.p_BCom, mp.mass_kg)));
}

// Length of a bundle's path in the reference pose: straight segments, each wrapping over the cylinder if it has one.
double referenceLength(const ReferencePose& ref, const BundleDescription& b) {
    if (!b.wrap_cylinder) return ref.pathLength(b.path);
    const BundleWrapCylinder& w = *b.wrap_cylinder;
    const Transform X_FB = w.body == BodyId::Tibia ? ref.X_FT : w.body == BodyId::Patella ? ref.X_FP : Transform();
    const WrapCylinder cylinder_F{X_FB * w.centre_B, X_FB.R() * w.axis_B, w.radius};
    double length = 0;
    for (std::size_t i = 1; i < b.path.size(); ++i) {
        const Vec3 p_a = ref.stationInFemur(b.path[i - 1]), p_b = ref.stationInFemur(b.path[i]);
        if ((p_b - p_a).norm() > 0) length += calcCylinderWrap(p_a, p_b, cylinder_F).length;
    }
    return length;
}

Transform permuted() { return Transform(bushingFramePermutation(), Vec3(0)); }

ElasticFoundationOptions tfOptions(const TfContactModel& tf, Side side) {
    ElasticFoundationOptions o;
    o.E = tf.youngs_modulus_pa;
    o.nu = tf.poisson_ratio;
    o.casting_thickness = tf.insert_thickness;  // the insert casts (fewer triangles on both built-in and DM)
    o.target_thickness = tf.femoral_thickness;
    o.min_proximity = tf.min_proximity;
    o.max_proximity = tf.max_proximity;
    o.linear = !tf.nonlinear;
    o.lateral_is_plus_z = side == Side::Right;
    o.hunt_crossley_damping = tf.hunt_crossley_damping;
    // Casting blocks farther than this from every femoral leaf box keep no candidate lists (reclassified after this
    // much motion of the whole insert). No effect on results. DM seated extension, instructions (callgrind):
    // 16.70 G at the library's 2 mm, 16.17 G at 1 mm, 16.03 G at 0.7 mm (-4.0 %); built-in knee 4.235 G, 4.206 G,
    // 4.214 G. Fewer near blocks in the insert's dish rebuild their lists; classifications come more often.
    o.far_margin = 0.7e-3;
    return o;
}

}  // namespace

KneeModel::KneeModel(ModelDescription description)
    : desc_(std::move(description)),
      implants_(buildImplantGeometry(desc_)),
      femoralScene_(std::make_shared<const MeshScene>(implants_.femoral_M)),
      matter_(system_),
      forces_(system_),
      tibia_(matter_.Ground(), permuted(), rigidBody(desc_.tibia), permuted()),
      patella_(matter_.Ground(), permuted(), rigidBody(desc_.patella), permuted()),
      gravity_(forces_, matter_, desc_.gravity_F),
      flexionFunction_(new ForwardingFunction),
      flexionConstraint_(matter_, flexionFunction_, tibia_.getMobilizedBodyIndex(), MobilizerQIndex(0)) {
    flexionConstraint_.setDisabledByDefault(true);
    flexionSign_ = tibiaPoseFromQ(Vec6(1, 0, 0, 0, 0, 0), desc_.side).flexion;

    // Slack lengths from the reference pose, computed from the same Bushing transforms Simbody uses.
    const ReferencePose ref = referencePoseOf(desc_);
    std::array<MobilizedBodyIndex, 3> indexById{};
    indexById[int(BodyId::Femur)] = matter_.Ground().getMobilizedBodyIndex();
    indexById[int(BodyId::Tibia)] = tibia_.getMobilizedBodyIndex();
    indexById[int(BodyId::Patella)] = patella_.getMobilizedBodyIndex();
    // All bundles in two force elements (BundleSetForce: body kinematics fetched once per evaluation), the
    // undamped then the damped ones, each in the description's order: Simbody sums position-only forces apart,
    // so this adds the same terms in the same order as one element per bundle did.
    std::vector<std::unique_ptr<BundleForce>> undamped, damped;
    for (const BundleDescription& b : desc_.bundles) {
        double l0 = 0;
        if (b.slack_length_m) {
            l0 = *b.slack_length_m;
        } else {
            const double l_ref = referenceLength(ref, b);
            l0 = l_ref / (1.0 + *b.reference_strain);
        }
        slackLengths_.push_back(l0);
        auto impl = std::make_unique<BundleForce>(matter_, b, l0, indexById);
        bundles_.push_back(impl.get());
        (impl->dependsOnlyOnPositions() ? undamped : damped).push_back(std::move(impl));
    }
    if (!undamped.empty()) Force::Custom(forces_, new BundleSetForce(matter_, std::move(undamped)));
    if (!damped.empty()) Force::Custom(forces_, new BundleSetForce(matter_, std::move(damped)));

    auto* quad = new QuadricepsForce(matter_, desc_.quadriceps, matter_.Ground().getMobilizedBodyIndex(),
                                     patella_.getMobilizedBodyIndex());
    Force::Custom(forces_, quad);
    quadriceps_ = quad;

    if (desc_.pf_contact.model == PfContactModel::Model::Mesh) buildPfMeshContact();
    else {
    SphereContactParams cp;
    cp.p_PS = implants_.button_sphere_P.centre;
    cp.radius = implants_.button_sphere_P.radius;
    cp.cap_axis_P = implants_.button_cap_axis_P;
    // A fitted button's rim is only as good as its outermost fitted vertices; on DM the contact passes it in deep
    // flexion (edge loading), where a hard cut at the fitted rim loses the contact. So a fitted sphere takes
    // contact over the hemisphere facing the femur; the recorder reports the contact's angle from the cap axis.
    cp.cap_half_angle = implants_.button_cap_fitted ? std::max(implants_.button_cap_half_angle, SimTK::Pi / 2)
                                                    : implants_.button_cap_half_angle;
    const Material& mf = desc_.femoral_component.material;
    const Material& mb = desc_.patellar_button.material;
    cp.Estar = effectiveModulus(mf.youngs_modulus_pa, mf.poisson_ratio, mb.youngs_modulus_pa, mb.poisson_ratio);
    cp.c_H = desc_.pf_contact.hunt_crossley_damping;
    cp.use_mesh_curvature = desc_.pf_contact.use_mesh_curvature;
    cp.distributed = desc_.pf_contact.distributed_pressure;
    cp.lateral_is_plus_z = desc_.side == Side::Right;
    auto* contact = new SphereMeshContactForce(matter_, matter_.Ground().getMobilizedBodyIndex(),
                                               implants_.X_FM_femoral, femoralScene_,
                                               patella_.getMobilizedBodyIndex(), cp);
    Force::Custom sphereContact(forces_, contact);
    pfContact_ = contact;
    if (desc_.pf_contact.model == PfContactModel::Model::Separator) {
        sphereContact.setDisabledByDefault(true);
        addSeparator();
    }
    }

    if (desc_.tf_contact) {
        MeshSceneOptions insertOptions;
        insertOptions.fit_curvature = false;  // the elastic foundation reads no curvature (1.5 % of a DM run's CPU)
        tibialScene_ = std::make_shared<const MeshScene>(implants_.tibial_M, insertOptions);
        const BodyMesh insert{tibia_.getMobilizedBodyIndex(), implants_.X_TM_tibial, tibialScene_};
        const BodyMesh femoral{matter_.Ground().getMobilizedBodyIndex(), implants_.X_FM_femoral, femoralScene_};
        auto* tf = new ElasticFoundationContactForce(matter_, insert, femoral, tfOptions(*desc_.tf_contact, desc_.side),
                                                     EfCasting::First, tibia_.getMobilizedBodyIndex());
        tfContactIndex_ = Force::Custom(forces_, tf).getForceIndex();
        tfContact_ = tf;
    }

    // The bundles' resultant line of action (anatomy, QTAx or toward a point) is set at the reference pose.
    desc_.muscles = aimMuscles(desc_.muscles, desc_.muscle_line_of_action, ref.X_FP, desc_.side);
    for (const MuscleDescription& m : desc_.muscles) {
        HillMuscleOptions o;
        o.activation = HillMuscleOptions::Activation::Given;
        o.curves = desc_.muscle_force_law == ModelDescription::MuscleForceLaw::Thelen2003
                       ? HillMuscleOptions::Curves::Thelen2003
                       : HillMuscleOptions::Curves::Unity;
        auto* impl = new HillMuscle(forces_, matter_, m, indexById, o);
        Force::Custom f(forces_, impl);
        f.setDisabledByDefault(true);
        muscleIndices_.push_back(f.getForceIndex());
        muscles_.push_back(impl);
    }
    ankleLoad_ = new AnkleLoad(forces_, matter_, tibia_.getMobilizedBodyIndex());
    Force::Custom(forces_, ankleLoad_);

    for (int i = 0; i < 6; ++i)
        patellaDampers_.emplace_back(forces_, patella_, MobilizerUIndex(i), 0.0);
    for (int i = 1; i < 6; ++i)
        tibiaDampers_.emplace_back(forces_, tibia_, MobilizerUIndex(i), 0.0);

    system_.realizeTopology();
    state_ = system_.getDefaultState();
    setQuadricepsForce(desc_.quadriceps.force_N);
    setTibiaPose(ref.tibia);
    setPatellaPose(desc_.patella_initial);
    zeroUdot_.resize(state_.getNU());
    zeroUdot_ = 0;
}

void KneeModel::addSeparator() {
    const CartilageSeparatorModel& m = desc_.pf_contact.separator;
    std::vector<SeparatorPoint> points = m.source == CartilageSeparatorModel::Points::FemoralComponent
                                             ? separatorPointsFromMesh(implants_.femoral_M, implants_.X_FM_femoral)
                                             : m.points;
    SeparatorLaw law;
    law.clearance = m.clearance;
    law.stiffness = m.stiffness;
    law.exponent = m.exponent;
    law.damping = m.damping;
    const Vec3 centre = m.sphere_centre_P.value_or(implants_.button_sphere_P.centre);
    const double radius = m.sphere_radius.value_or(implants_.button_sphere_P.radius);
    auto* sep = new CartilageSeparatorForce(matter_, matter_.Ground().getMobilizedBodyIndex(), std::move(points),
                                            patella_.getMobilizedBodyIndex(), centre, radius, law,
                                            desc_.side == Side::Right);
    Force::Custom(forces_, sep);
    separator_ = sep;
}

void KneeModel::setTibiaPose(const TibiaPose& pose) { setTibiaQ(tibiaPoseToQ(pose, desc_.side)); }

TibiaPose KneeModel::tibiaPose() const { return tibiaPoseFromQ(tibiaQ(), desc_.side); }

void KneeModel::setTibiaQ(const Vec6& q) {
    for (int i = 0; i < 6; ++i) tibia_.setOneQ(state_, i, q[i]);
    tibia_.setU(state_, Vec6(0));
}

Vec6 KneeModel::tibiaQ() const {
    Vec6 q;
    for (int i = 0; i < 6; ++i) q[i] = tibia_.getOneQ(state_, i);
    return q;
}

void KneeModel::setPatellaQ(const Vec6& q) {
    for (int i = 0; i < 6; ++i) patella_.setOneQ(state_, i, q[i]);
    patella_.setU(state_, Vec6(0));
}

Vec6 KneeModel::patellaQ() const {
    Vec6 q;
    for (int i = 0; i < 6; ++i) q[i] = patella_.getOneQ(state_, i);
    return q;
}

void KneeModel::setPatellaPose(const PatellaPose& pose) { setPatellaQ(patellaPoseToQ(pose, desc_.side)); }

PatellaPose KneeModel::patellaPose() const { return patellaPoseFromQ(patellaQ(), desc_.side); }

void KneeModel::setQuadricepsForce(double force_N) { quadriceps_->setMagnitude(state_, force_N); }

double KneeModel::quadricepsForce() const { return quadriceps_->getMagnitude(state_); }

void KneeModel::setQuadricepsLaw(std::shared_ptr<const QuadricepsMagnitudeLaw> law) {
    quadriceps_->setMagnitudeLaw(std::move(law));
    system_.realize(state_, Stage::Instance);
    state_.invalidateAllCacheAtOrAbove(Stage::Dynamics);
}

void KneeModel::setPatellaDamping(double rotational, double translational) {
    for (int i = 0; i < 6; ++i) patellaDampers_[i].setDamping(state_, i < 3 ? rotational : translational);
}

void KneeModel::enableTfContact(bool on) {
    if (!tfContact_) return;
    const Force& f = forces_.getForce(tfContactIndex_);
    if (on == !f.isDisabled(state_)) return;
    if (on) f.enable(state_);
    else f.disable(state_);
}

void KneeModel::enableMuscles(bool on) {
    for (const ForceIndex i : muscleIndices_) {
        const Force& f = forces_.getForce(i);
        if (on) f.enable(state_);
        else f.disable(state_);
    }
}

bool KneeModel::musclesEnabled() const {
    return !muscleIndices_.empty() && !forces_.getForce(muscleIndices_.front()).isDisabled(state_);
}

void KneeModel::setActivations(const std::vector<double>& a) {
    if (a.size() != muscles_.size())
        throw InputError("knee: " + std::to_string(a.size()) + " activations for " + std::to_string(muscles_.size()) +
                         " muscles");
    for (std::size_t i = 0; i < a.size(); ++i) {
        if (!(a[i] >= 0 && a[i] <= 1))
            throw InputError("knee: activation " + std::to_string(a[i]) + " of " + muscles_[i]->name() +
                             " outside [0, 1]");
        muscles_[i]->setActivation(state_, a[i]);
    }
}

std::vector<double> KneeModel::activations() const {
    std::vector<double> a;
    for (const HillMuscle* m : muscles_) a.push_back(m->getActivation(state_));
    return a;
}

void KneeModel::setMuscleActivationLaw(std::shared_ptr<const MuscleActivationLaw> law) {
    for (const HillMuscle* m : muscles_) const_cast<HillMuscle*>(m)->setActivationLaw(law);  // owned, made here
    state_.invalidateAllCacheAtOrAbove(Stage::Dynamics);
}

void KneeModel::setAnkleLoad(const Vec3& p_TA, const Vec3& p_FH, double magnitude_N) {
    ankleLoad_->setLine(p_TA, p_FH);
    ankleLoad_->setMagnitude(state_, magnitude_N);
}

void KneeModel::setTibiaDamping(double rotational, double translational) {
    for (int i = 0; i < 5; ++i) tibiaDampers_[i].setDamping(state_, i < 2 ? rotational : translational);
}

void KneeModel::lockTibia(bool locked) {
    if (locked) tibia_.lock(state_);
    else tibia_.unlock(state_);
}

void KneeModel::calcGeneralizedForces(Vec6& tibia, Vec6& patella) {
    system_.realize(state_, Stage::Dynamics);
    const Vector_<SpatialVec>& bodyForces = system_.getRigidBodyForces(state_, Stage::Dynamics);
    const Vector& mobilityForces = system_.getMobilityForces(state_, Stage::Dynamics);
    matter_.calcResidualForceIgnoringConstraints(state_, mobilityForces, bodyForces, zeroUdot_, scratchResidual_);
    // residual = M udot - f_applied - (velocity terms, zero here): the applied force is its negative.
    const int ut = tibia_.getFirstUIndex(state_), up = patella_.getFirstUIndex(state_);
    for (int i = 0; i < 6; ++i) {
        tibia[i] = -scratchResidual_[ut + i];
        patella[i] = -scratchResidual_[up + i];
    }
}

Vec6 KneeModel::calcPatellaGeneralizedForce() {
    Vec6 t, p;
    calcGeneralizedForces(t, p);
    return p;
}

Vec6 KneeModel::calcTibiaGeneralizedForce() {
    Vec6 t, p;
    calcGeneralizedForces(t, p);
    return t;
}

void KneeModel::setGravity(const Vec3& g_F) { gravity_.setGravityVector(state_, g_F); }

void KneeModel::prescribeTibiaFlexion(const Function* flexion_of_time) {
    flexionFunction_->setTarget(flexion_of_time);
    if (flexion_of_time) flexionConstraint_.enable(state_);
    else flexionConstraint_.disable(state_);
}

bool KneeModel::tibiaFlexionPrescribed() const { return !flexionConstraint_.isDisabled(state_); }

void KneeModel::buildPfMeshContact() {
    buttonScene_ = std::make_shared<const MeshScene>(implants_.button_M);
    PfMeshLayer layer;
    layer.E = desc_.patellar_button.material.youngs_modulus_pa;
    layer.nu = desc_.patellar_button.material.poisson_ratio;
    const Vec3 capAxis_M = ~implants_.X_PM_button.R() * implants_.button_cap_axis_P;
    layer.thickness = desc_.pf_contact.layer_thickness > 0 ? desc_.pf_contact.layer_thickness
                                                           : meshExtentAlong(implants_.button_M, capAxis_M);
    if (!(layer.thickness > 0)) throw InputError("pf_contact: the button mesh has no extent along its cap axis");
    layer.max_proximity = desc_.pf_contact.max_proximity;
    layer.nonlinear = desc_.pf_contact.nonlinear;
    layer.hunt_crossley_damping = desc_.pf_contact.hunt_crossley_damping;
    layer.lateral_is_plus_z = desc_.side == Side::Right;
    const BodyMesh button{patella_.getMobilizedBodyIndex(), implants_.X_PM_button, buttonScene_};
    const BodyMesh femoral{matter_.Ground().getMobilizedBodyIndex(), implants_.X_FM_femoral, femoralScene_};
    auto* pf = new ElasticFoundationContactForce(matter_, button, femoral, pfMeshContactOptions(layer),
                                                 EfCasting::First, patella_.getMobilizedBodyIndex());
    Force::Custom(forces_, pf);
    pfMeshContact_ = pf;
}

const SphereMeshContactForce& KneeModel::pfContact() const {
    if (!pfContact_) throw std::logic_error("KneeModel::pfContact: the model uses the mesh PF contact");
    return *pfContact_;
}

PfContactResult KneeModel::evaluatePfContact(const SimTK::State& state) const {
    if (separator_) return separator_->evaluate(state);
    if (pfContact_) return pfContact_->evaluate(state);
    return summarizePfMeshContact(pfMeshContact_->evaluate(state));
}

}  // namespace trochlea
