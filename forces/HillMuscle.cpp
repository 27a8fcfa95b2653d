// A Hill-type muscle with a rigid tendon as a Simbody force element (see HillMuscle.h).
#include "forces/HillMuscle.h"

#include "engine/Error.h"

#include <algorithm>
#include <cmath>

namespace trochlea {

using SimTK::Vec3;

namespace {

void check(bool ok, const std::string& name, const std::string& what) {
    if (!ok) throw InputError("muscle '" + name + "': " + what);
}

bool positiveFinite(double v) { return std::isfinite(v) && v > 0; }

std::vector<BundlePath::Station> stationsOf(const MuscleDescription& muscle,
                                            const std::array<SimTK::MobilizedBodyIndex, 3>& bodyIndexById) {
    check(muscle.path.size() >= 2, muscle.name, "needs at least two path points");
    std::vector<BundlePath::Station> stations;
    for (const PathPoint& point : muscle.path) {
        const SimTK::MobilizedBodyIndex body = bodyIndexById.at(static_cast<int>(point.body));
        check(body.isValid(), muscle.name, std::string("no mobilized body for ") + bodyName(point.body));
        stations.emplace_back(body, point.station_B);
    }
    return stations;
}

std::optional<BundleWrap> wrapOf(const MuscleDescription& muscle,
                                 const std::array<SimTK::MobilizedBodyIndex, 3>& bodyIndexById) {
    if (!muscle.wrap_cylinder) return std::nullopt;
    const SimTK::MobilizedBodyIndex femur = bodyIndexById.at(static_cast<int>(BodyId::Femur));
    check(femur.isValid(), muscle.name, "a wrap cylinder needs the femur's mobilized body");
    const FemoralWrapCylinder& c = *muscle.wrap_cylinder;
    check(std::isfinite(c.radius) && c.radius > 0, muscle.name, "wrap cylinder radius must be positive");
    check(c.axis_F.norm() > 0, muscle.name, "wrap cylinder axis is zero");
    return BundleWrap{femur, WrapCylinder{c.centre_F, c.axis_F, c.radius, c.side_F}};
}

BundlePath pathOf(const MuscleDescription& muscle, const std::array<SimTK::MobilizedBodyIndex, 3>& bodyIndexById) {
    std::vector<BundlePath::Station> stations = stationsOf(muscle, bodyIndexById);
    const std::optional<BundleWrap> wrap = wrapOf(muscle, bodyIndexById);
    return wrap ? BundlePath(std::move(stations), *wrap) : BundlePath(std::move(stations));
}

}  // namespace

HillMuscle::HillMuscle(const SimTK::GeneralForceSubsystem& forces, const SimTK::SimbodyMatterSubsystem& matter,
                       const MuscleDescription& muscle,
                       const std::array<SimTK::MobilizedBodyIndex, 3>& bodyIndexById,
                       const HillMuscleOptions& options)
    : forces_(forces),
      matter_(matter),
      name_(muscle.name),
      path_(pathOf(muscle, bodyIndexById)),
      max_isometric_force_(muscle.max_isometric_force),
      optimal_fibre_length_(muscle.optimal_fiber_length),
      tendon_slack_length_(muscle.tendon_slack_length),
      pennation_at_optimum_(muscle.pennation_angle_at_optimal),
      fibre_height_(muscle.optimal_fiber_length * std::sin(muscle.pennation_angle_at_optimal)),
      options_(options) {
    check(positiveFinite(max_isometric_force_), name_, "maximum isometric force must be positive");
    check(positiveFinite(optimal_fibre_length_), name_, "optimal fibre length must be positive");
    check(positiveFinite(tendon_slack_length_), name_, "tendon slack length must be positive");
    check(pennation_at_optimum_ >= 0 && pennation_at_optimum_ < SimTK::Pi / 2, name_,
          "pennation at optimal fibre length must be in [0, 90) deg");
    check(positiveFinite(options_.max_contraction_velocity), name_, "maximum contraction velocity must be positive");
    check(positiveFinite(options_.tau_activation_s) && positiveFinite(options_.tau_deactivation_s), name_,
          "activation time constants must be positive");
    check(options_.initial_activation >= 0 && options_.initial_activation <= 1, name_,
          "initial activation must be in [0, 1]");
    const ThelenCurveParams& c = options_.thelen;
    check(positiveFinite(c.active_shape) && positiveFinite(c.passive_shape) &&
              positiveFinite(c.passive_strain_at_one) && positiveFinite(c.fv_shape) && c.fv_max_lengthening > 1,
          name_, "curve shape constants must be positive (f_len > 1)");
}

void HillMuscle::realizeTopology(SimTK::State& state) const {
    const SimTK::SubsystemIndex sub = forces_.getMySubsystemIndex();
    control_index_ = state.allocateDiscreteVariable(sub, SimTK::Stage::Dynamics,
                                                    new SimTK::Value<double>(options_.initial_activation));
    if (options_.activation == HillMuscleOptions::Activation::Dynamics)
        activation_index_ = state.allocateZ(sub, SimTK::Vector(1, options_.initial_activation));
}

void HillMuscle::setExcitation(SimTK::State& state, double excitation) const {
    check(std::isfinite(excitation) && excitation >= 0 && excitation <= 1, name_,
          "excitation " + std::to_string(excitation) + " must be in [0, 1]");
    SimTK::Value<double>::updDowncast(state.updDiscreteVariable(forces_.getMySubsystemIndex(), control_index_))
        .upd() = excitation;
}

double HillMuscle::getExcitation(const SimTK::State& state) const {
    return SimTK::Value<double>::downcast(state.getDiscreteVariable(forces_.getMySubsystemIndex(), control_index_))
        .get();
}

void HillMuscle::setActivation(SimTK::State& state, double activation) const {
    check(std::isfinite(activation) && activation >= 0 && activation <= 1, name_,
          "activation " + std::to_string(activation) + " must be in [0, 1]");
    if (options_.activation == HillMuscleOptions::Activation::Given)
        setExcitation(state, activation);
    else
        state.updZ(forces_.getMySubsystemIndex())[activation_index_] = activation;
}

double HillMuscle::getActivation(const SimTK::State& state) const {
    if (activation_law_ && options_.activation == HillMuscleOptions::Activation::Given)
        return std::clamp(activation_law_->calcActivation(state, *this), 0.0, 1.0);
    if (options_.activation == HillMuscleOptions::Activation::Given) return getExcitation(state);
    return std::clamp(state.getZ(forces_.getMySubsystemIndex())[activation_index_], 0.0, 1.0);
}

double HillMuscle::calcActivationRate(const SimTK::State& state) const {
    if (options_.activation == HillMuscleOptions::Activation::Given) return 0;
    const double a = state.getZ(forces_.getMySubsystemIndex())[activation_index_];
    return activationRate(options_.activation_form, getExcitation(state), a, options_.tau_activation_s,
                          options_.tau_deactivation_s);
}

void HillMuscle::realizeAcceleration(const SimTK::State& state) const {
    if (options_.activation == HillMuscleOptions::Activation::Given) return;
    state.updZDot(forces_.getMySubsystemIndex())[activation_index_] = calcActivationRate(state);
}

HillMuscleKinematics HillMuscle::calcKinematics(const SimTK::State& state, bool with_velocity) const {
    return kinematicsAt(state, with_velocity, getActivation(state));
}

HillMuscleKinematics HillMuscle::kinematicsAt(const SimTK::State& state, bool with_velocity, double activation) const {
    HillMuscleKinematics k;
    k.path_length = path_.calcLength(matter_, state);
    if (with_velocity) k.lengthening_speed = path_.calcLengtheningSpeed(matter_, state);
    const double d = k.path_length - tendon_slack_length_;  // fibre length along the tendon
    k.tendon_slack = !(d > 0);
    const double along = std::max(d, 0.0);
    k.fibre_length = std::hypot(along, fibre_height_);
    k.normalized_fibre_length = k.fibre_length / optimal_fibre_length_;
    k.cos_pennation = k.fibre_length > 0 ? along / k.fibre_length : 1.0;
    k.fibre_velocity = k.lengthening_speed * k.cos_pennation;
    const double v_max = options_.max_contraction_velocity * optimal_fibre_length_ *
                         maxVelocityScale(activation);
    k.normalized_fibre_velocity = k.fibre_velocity / v_max;
    return k;
}

double HillMuscle::calcPennationAngle(const SimTK::State& state) const {
    return std::acos(std::clamp(calcKinematics(state, false).cos_pennation, -1.0, 1.0));
}

double HillMuscle::tensionFrom(const HillMuscleKinematics& k, double a) const {
    if (options_.curves == HillMuscleOptions::Curves::Unity) return a * max_isometric_force_;
    if (k.tendon_slack) return 0;
    const ThelenCurveParams& c = options_.thelen;
    const double active = a * activeForceLength(c, k.normalized_fibre_length) *
                          forceVelocity(c, k.normalized_fibre_velocity);
    const double passive = passiveForceLength(c, k.normalized_fibre_length);
    return max_isometric_force_ * (active + passive) * k.cos_pennation;
}

double HillMuscle::calcTension(const SimTK::State& state) const {
    return tensionFrom(calcKinematics(state), getActivation(state));
}

double HillMuscle::calcTensionAt(const SimTK::State& state, double activation) const {
    return tensionFrom(kinematicsAt(state, true, activation), activation);
}

double HillMuscle::calcMomentArm(const SimTK::State& state, SimTK::MobilizedBodyIndex body,
                                 SimTK::MobilizerUIndex u) const {
    SimTK::Vector_<SimTK::SpatialVec> bodyForces(matter_.getNumBodies(), SimTK::SpatialVec(Vec3(0), Vec3(0)));
    path_.applyTension(matter_, state, 1.0, bodyForces);
    SimTK::Vector generalized;
    matter_.multiplyBySystemJacobianTranspose(state, bodyForces, generalized);
    const SimTK::MobilizedBody& mobod = matter_.getMobilizedBody(body);
    check(u >= 0 && u < mobod.getNumU(state), name_, "no such mobility on that body");
    return generalized[mobod.getFirstUIndex(state) + u];
}

double HillMuscle::calcMomentArmAboutAxis(const SimTK::State& state, SimTK::MobilizedBodyIndex body,
                                          const Vec3& p_G, const Vec3& axis_G) const {
    check(axis_G.norm() > 0, name_, "moment-arm axis is zero");
    SimTK::Vector_<SimTK::SpatialVec> bodyForces(matter_.getNumBodies(), SimTK::SpatialVec(Vec3(0), Vec3(0)));
    path_.applyTension(matter_, state, 1.0, bodyForces);
    const SimTK::SpatialVec& F = bodyForces[body];  // torque about the body origin, force; in ground
    const Vec3 p_GBo = matter_.getMobilizedBody(body).getBodyOriginLocation(state);
    const Vec3 moment_about_p = F[0] + (p_GBo - p_G) % F[1];
    return ~moment_about_p * axis_G.normalize();
}

void HillMuscle::calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                           SimTK::Vector_<Vec3>&, SimTK::Vector&) const {
    path_.applyTension(matter_, state, calcTension(state), bodyForces);
}

SimTK::Real HillMuscle::calcPotentialEnergy(const SimTK::State& state) const {
    if (options_.curves == HillMuscleOptions::Curves::Unity) return 0;
    const HillMuscleKinematics k = calcKinematics(state, false);
    return max_isometric_force_ * optimal_fibre_length_ *
           passiveForceLengthIntegral(options_.thelen, k.normalized_fibre_length);
}

}  // namespace trochlea
