// The quadriceps load as a Simbody force element (see QuadricepsForce.h).
#include "forces/QuadricepsForce.h"

#include "engine/Error.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace trochlea {

using SimTK::Vec3;

namespace {

// Reads the implementation of a Force::Custom handle (a protected accessor, reached through a derived class).
struct CustomImplementationOf : SimTK::Force::Custom {
    static const SimTK::Force::Custom::Implementation* of(const SimTK::Force::Custom& force) {
        constexpr auto accessor = &CustomImplementationOf::getImplementation;
        return &(force.*accessor)();
    }
};

// The subsystem of the GeneralForceSubsystem holding the Force::Custom whose implementation is `impl`.
SimTK::SubsystemIndex forceSubsystemOf(const SimTK::System& system,
                                       const SimTK::Force::Custom::Implementation* impl) {
    for (SimTK::SubsystemIndex i(0); i < system.getNumSubsystems(); ++i) {
        const SimTK::Subsystem& sub = system.getSubsystem(i);
        if (!SimTK::ForceSubsystem::isInstanceOf(sub)) continue;
        const SimTK::ForceSubsystem& force_subsystem = SimTK::ForceSubsystem::downcast(sub);
        if (!SimTK::GeneralForceSubsystem::isInstanceOf(force_subsystem)) continue;
        const auto& forces = SimTK::GeneralForceSubsystem::downcast(force_subsystem);
        for (SimTK::ForceIndex f(0); f < forces.getNumForces(); ++f) {
            const SimTK::Force& force = forces.getForce(f);
            if (SimTK::Force::Custom::isInstanceOf(force) &&
                CustomImplementationOf::of(SimTK::Force::Custom::downcast(force)) == impl)
                return forces.getMySubsystemIndex();
        }
    }
    throw std::logic_error("QuadricepsForce: not found in any GeneralForceSubsystem of its system");
}

}  // namespace

QuadricepsForce::QuadricepsForce(const SimTK::SimbodyMatterSubsystem& matter, const QuadricepsLoad& load,
                                 SimTK::MobilizedBodyIndex femur, SimTK::MobilizedBodyIndex patella)
    : matter_(matter), load_(load), femur_(femur), patella_(patella) {
    if (load_.line == QuadricepsLoad::Line::FixedDirection) {
        if (!(load_.direction_F.norm() > 0)) throw InputError("quadriceps: the fixed direction is zero");
        load_.direction_F = load_.direction_F.normalize();
    }
    if (load_.wrap) {
        if (!(load_.wrap_axis_F.norm() > 0)) throw InputError("quadriceps: the wrap cylinder axis is zero");
        if (!(load_.wrap_radius > 0)) throw InputError("quadriceps: the wrap cylinder radius must be positive");
    }
    if (!(std::isfinite(load_.force_N) && load_.force_N >= 0))
        throw InputError("quadriceps: force must be finite and not negative");
}

void QuadricepsForce::realizeTopology(SimTK::State& state) const {
    magnitude_subsystem_ = forceSubsystemOf(matter_.getSystem(), this);
    magnitude_index_ = state.allocateDiscreteVariable(magnitude_subsystem_, SimTK::Stage::Dynamics,
                                                      new SimTK::Value<double>(load_.force_N));
}

void QuadricepsForce::setMagnitude(SimTK::State& state, double magnitude_N) const {
    if (!(std::isfinite(magnitude_N) && magnitude_N >= 0))
        throw InputError("quadriceps: force " + std::to_string(magnitude_N) + " N must be finite and >= 0");
    SimTK::Value<double>::updDowncast(state.updDiscreteVariable(magnitude_subsystem_, magnitude_index_)).upd() =
        magnitude_N;
}

double QuadricepsForce::getMagnitude(const SimTK::State& state) const {
    if (law_) return law_->calcMagnitude(state);
    return SimTK::Value<double>::downcast(state.getDiscreteVariable(magnitude_subsystem_, magnitude_index_)).get();
}

Vec3 QuadricepsForce::calcInsertion_G(const SimTK::State& state) const {
    return matter_.getMobilizedBody(patella_).findStationLocationInGround(state, load_.p_P_insertion);
}

QuadricepsForce::LineF QuadricepsForce::calcLineF(const SimTK::State& state) const {
    LineF line;
    const SimTK::Transform& X_GF = matter_.getMobilizedBody(femur_).getBodyTransform(state);
    line.p_FI = ~X_GF * calcInsertion_G(state);
    if (load_.line == QuadricepsLoad::Line::FixedDirection) {
        line.path.u_I = load_.direction_F;
        return line;
    }
    if ((load_.p_F_origin - line.p_FI).norm() == 0) return line;  // no direction: zero force
    WrapCylinder cylinder;
    if (load_.wrap) cylinder = {load_.wrap_centre_F, load_.wrap_axis_F, load_.wrap_radius, load_.wrap_side_F};
    line.path = calcCylinderWrap(line.p_FI, load_.p_F_origin, cylinder);  // radius 0: straight
    return line;
}

Vec3 QuadricepsForce::calcDirection_G(const SimTK::State& state) const {
    const SimTK::Rotation& R_GF = matter_.getMobilizedBody(femur_).getBodyRotation(state);
    return R_GF * calcLineF(state).path.u_I;
}

bool QuadricepsForce::isWrapping(const SimTK::State& state) const { return calcLineF(state).path.wraps; }

double QuadricepsForce::calcPathLength(const SimTK::State& state) const {
    const LineF line = calcLineF(state);
    if (load_.line == QuadricepsLoad::Line::FixedDirection) return -SimTK::dot(load_.direction_F, line.p_FI);
    return line.path.length > 0 ? line.path.length : (load_.p_F_origin - line.p_FI).norm();
}

double QuadricepsForce::calcLengtheningSpeed(const SimTK::State& state) const {
    const LineF line = calcLineF(state);
    const Vec3 v_FI = matter_.getMobilizedBody(patella_).findStationVelocityInAnotherBody(
        state, load_.p_P_insertion, matter_.getMobilizedBody(femur_));
    return -SimTK::dot(line.path.u_I, v_FI);
}

void QuadricepsForce::calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                                SimTK::Vector_<Vec3>&, SimTK::Vector&) const {
    const double magnitude = getMagnitude(state);
    if (magnitude == 0) return;
    const LineF line = calcLineF(state);
    const auto& femur = matter_.getMobilizedBody(femur_);
    const SimTK::Transform& X_GF = femur.getBodyTransform(state);
    const Vec3 f_patella_G = X_GF.R() * (magnitude * line.path.u_I);
    matter_.getMobilizedBody(patella_).applyForceToBodyPoint(state, load_.p_P_insertion, f_patella_G, bodyForces);
    if (load_.line == QuadricepsLoad::Line::FixedDirection) return;  // external load, no reaction

    // Reaction on the femur, computed in F then expressed in G: the tendon pulls the origin toward the cylinder
    // (or the insertion); the wrap resultant acts at the arc midpoint, plus the couple cancelling the net moment.
    const Vec3 f_origin_F = magnitude * line.path.u_O;
    femur.applyForceToBodyPoint(state, load_.p_F_origin, X_GF.R() * f_origin_F, bodyForces);
    if (!line.path.wraps) return;
    const Vec3 f_patella_F = magnitude * line.path.u_I;
    const Vec3 f_wrap_F = -(f_patella_F + f_origin_F);
    const Vec3 m_F = line.p_FI % f_patella_F + load_.p_F_origin % f_origin_F + line.path.p_arc_mid % f_wrap_F;
    femur.applyForceToBodyPoint(state, line.path.p_arc_mid, X_GF.R() * f_wrap_F, bodyForces);
    femur.applyBodyTorque(state, X_GF.R() * (-m_F), bodyForces);
}

}  // namespace trochlea
