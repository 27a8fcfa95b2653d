// A Hill-type muscle with a rigid tendon as a Simbody force element, pulling along a BundlePath (origin, via points,
// insertion). SI: lengths m, speeds m/s, forces N, time s; activation and excitation dimensionless in [0, 1].
#pragma once

#include "engine/ModelDescription.h"
#include "forces/BundlePath.h"
#include "forces/MuscleCurves.h"

#include <Simbody.h>

#include <array>
#include <memory>
#include <string>

namespace trochlea {

// How a HillMuscle computes its force and its activation.
struct HillMuscleOptions {
    // Thelen2003: F = F_max (a f_L(l~) f_V(v~) + f_PE(l~)) cos(alpha), the curves of MuscleCurves.h.
    // Unity: Kebbach et al. 2020's simplification f_L f_V = 1 with no passive force: F = a F_max along the path
    //        (pennation is not applied either: F_max is read as the force along the tendon).
    enum class Curves { Thelen2003, Unity };
    // Dynamics: a is a continuous state (Simbody Z) driven by the excitation u through ActivationForm;
    // Given: no dynamics, a = u as set (static optimisation sets activations directly).
    enum class Activation { Dynamics, Given };

    Curves curves = Curves::Thelen2003;
    Activation activation = Activation::Dynamics;
    ActivationForm activation_form = ActivationForm::Thelen2003;
    ThelenCurveParams thelen;
    double max_contraction_velocity = 10;  // V_max in optimal fibre lengths per second
    double tau_activation_s = 0.010;
    double tau_deactivation_s = 0.040;
    double initial_activation = 0;         // the state's default activation (and excitation)
};

// The rigid tendon and the constant-thickness (parallelogram) pennation model: the fibre's height
// h = l_opt sin(alpha_opt) stays constant, so with d = l_MT - l_ts the fibre length is l_M = sqrt(d^2 + h^2) and
// cos(alpha) = d / l_M; the fibre velocity is v_M = v_MT cos(alpha). When d <= 0 the tendon is slack: the muscle
// transmits no force (Thelen's Gaussian f_L never reaches zero, so this is said explicitly).
struct HillMuscleKinematics {
    double path_length = 0;          // l_MT, m
    double lengthening_speed = 0;    // v_MT, m/s (0 when computed at Position stage)
    double fibre_length = 0;         // l_M, m
    double normalized_fibre_length = 0;
    double cos_pennation = 1;
    double fibre_velocity = 0;       // v_M, m/s, negative shortening
    double normalized_fibre_velocity = 0;  // v_M / (V_max(a) l_opt), Thelen's activation-scaled V_max
    bool tendon_slack = false;
};

class HillMuscle;

// An activation computed from the state (e.g. a tracking controller that is a continuous function of time, positions
// and velocities), replacing the stored one of a muscle with given activation. In [0, 1]; Velocity stage. It must
// not call the muscle's getActivation/calcTension/calcKinematics (use calcTensionAt, which takes the activation).
class MuscleActivationLaw {
public:
    virtual ~MuscleActivationLaw() = default;
    virtual double calcActivation(const SimTK::State& state, const HillMuscle& muscle) const = 0;
};

// The path is straight segments between its points or, with the description's wrap_cylinder (fixed in the femur),
// geodesics over that cylinder where a segment would pass through it (BundlePath.h); length, lengthening speed,
// moment arms and the applied forces (the femur takes the wrap's reaction) all follow the wrapped path. The
// description's imported wrap_surfaces are not used, and an imported Millard2012 muscle gets Thelen's curves here
// (its parameters keep their meaning).
class HillMuscle : public SimTK::Force::Custom::Implementation {
public:
    // `forces` is the GeneralForceSubsystem the Force::Custom holding this implementation is added to (its state
    // variables live there). bodyIndexById maps int(BodyId) to the mobilized body of that bone. Throws InputError
    // for fewer than two path points, F_max, l_opt or l_ts not positive and finite, pennation outside [0, 90) deg,
    // or bad options (V_max, time constants not positive; initial activation outside [0, 1]).
    HillMuscle(const SimTK::GeneralForceSubsystem& forces, const SimTK::SimbodyMatterSubsystem& matter,
               const MuscleDescription& muscle, const std::array<SimTK::MobilizedBodyIndex, 3>& bodyIndexById,
               const HillMuscleOptions& options = {});

    const std::string& name() const { return name_; }
    const BundlePath& path() const { return path_; }
    const HillMuscleOptions& options() const { return options_; }
    double maxIsometricForce() const { return max_isometric_force_; }
    double optimalFibreLength() const { return optimal_fibre_length_; }
    double tendonSlackLength() const { return tendon_slack_length_; }
    double pennationAtOptimum() const { return pennation_at_optimum_; }

    // Excitation u in [0, 1] (InputError otherwise), a Dynamics-stage discrete variable. With given activation
    // it is the activation itself.
    void setExcitation(SimTK::State& state, double excitation) const;
    double getExcitation(const SimTK::State& state) const;
    // Sets the activation state (Dynamics: the Z variable; Given: the same variable as the excitation).
    void setActivation(SimTK::State& state, double activation) const;
    double getActivation(const SimTK::State& state) const;  // clamped to [0, 1]
    double calcActivationRate(const SimTK::State& state) const;  // 1/s; 0 with given activation
    // With given activation: a law replacing the stored activation (nullptr: the stored one again).
    void setActivationLaw(std::shared_ptr<const MuscleActivationLaw> law) { activation_law_ = std::move(law); }

    // Velocity stage (Position stage with with_velocity = false: speeds are then 0).
    HillMuscleKinematics calcKinematics(const SimTK::State& state, bool with_velocity = true) const;
    double calcFibreLength(const SimTK::State& state) const { return calcKinematics(state, false).fibre_length; }
    double calcPennationAngle(const SimTK::State& state) const;             // rad, Position stage
    double calcFibreVelocity(const SimTK::State& state) const { return calcKinematics(state).fibre_velocity; }
    double calcTension(const SimTK::State& state) const;                    // N along the tendon, Velocity stage
    double calcTensionAt(const SimTK::State& state, double activation) const;  // the same at a given activation

    // Moment arm (m) for the mobility `u` of `body` by virtual work: the generalized force of a unit tension,
    // J^T f, which equals -dl_MT/dq for a coordinate with qdot = u (a Pin's angle, a Bushing's angles). Position.
    double calcMomentArm(const SimTK::State& state, SimTK::MobilizedBodyIndex body,
                         SimTK::MobilizerUIndex u = SimTK::MobilizerUIndex(0)) const;
    // Moment arm (m) about an axis (point p_G, direction axis_G in ground, normalised here): the moment of the
    // forces a unit tension applies to `body`, r x f, projected on the axis. Position stage.
    double calcMomentArmAboutAxis(const SimTK::State& state, SimTK::MobilizedBodyIndex body, const SimTK::Vec3& p_G,
                                  const SimTK::Vec3& axis_G) const;

    void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                   SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
    // The passive fibre's energy F_max l_opt * integral of f_PE (J), so that its force is conservative; the
    // active force does work and stores none. 0 with Unity curves.
    SimTK::Real calcPotentialEnergy(const SimTK::State& state) const override;
    bool dependsOnlyOnPositions() const override { return false; }
    void realizeTopology(SimTK::State& state) const override;
    void realizeAcceleration(const SimTK::State& state) const override;

private:
    double tensionFrom(const HillMuscleKinematics& k, double activation) const;
    HillMuscleKinematics kinematicsAt(const SimTK::State& state, bool with_velocity, double activation) const;

    const SimTK::GeneralForceSubsystem& forces_;
    const SimTK::SimbodyMatterSubsystem& matter_;
    std::string name_;
    BundlePath path_;
    double max_isometric_force_, optimal_fibre_length_, tendon_slack_length_, pennation_at_optimum_;
    double fibre_height_;  // l_opt sin(alpha_opt), m
    HillMuscleOptions options_;
    std::shared_ptr<const MuscleActivationLaw> activation_law_;
    // Allocated in realizeTopology (topology information, not state values; Simbody's own idiom).
    mutable SimTK::DiscreteVariableIndex control_index_;
    mutable SimTK::ZIndex activation_index_;
};

}  // namespace trochlea
