#include "knee/AnkleLoad.h"

#include "engine/Error.h"

#include <cmath>
#include <string>

namespace trochlea {

AnkleLoad::AnkleLoad(const SimTK::GeneralForceSubsystem& forces, const SimTK::SimbodyMatterSubsystem& matter,
                     SimTK::MobilizedBodyIndex tibia)
    : forces_(forces), matter_(matter), tibia_(tibia) {}

void AnkleLoad::realizeTopology(SimTK::State& state) const {
    magnitude_index_ = state.allocateDiscreteVariable(forces_.getMySubsystemIndex(), SimTK::Stage::Dynamics,
                                                      new SimTK::Value<double>(0.0));
}

void AnkleLoad::setMagnitude(SimTK::State& state, double magnitude_N) const {
    if (!(std::isfinite(magnitude_N) && magnitude_N >= 0))
        throw InputError("ankle load: " + std::to_string(magnitude_N) + " N must be finite and >= 0");
    SimTK::Value<double>::updDowncast(state.updDiscreteVariable(forces_.getMySubsystemIndex(), magnitude_index_))
        .upd() = magnitude_N;
}

double AnkleLoad::getMagnitude(const SimTK::State& state) const {
    return SimTK::Value<double>::downcast(state.getDiscreteVariable(forces_.getMySubsystemIndex(), magnitude_index_))
        .get();
}

SimTK::Vec3 AnkleLoad::calcAnkle_G(const SimTK::State& state) const {
    return matter_.getMobilizedBody(tibia_).findStationLocationInGround(state, p_TA_);
}

SimTK::Vec3 AnkleLoad::calcForce_G(const SimTK::State& state) const {
    const double f = getMagnitude(state);
    if (f == 0) return SimTK::Vec3(0);
    const SimTK::Vec3 d = p_FH_ - calcAnkle_G(state);  // femur = ground
    const double n = d.norm();
    return n > 0 ? SimTK::Vec3(f * d / n) : SimTK::Vec3(0);
}

void AnkleLoad::calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                          SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const {
    const SimTK::Vec3 f_G = calcForce_G(state);
    if (f_G == SimTK::Vec3(0)) return;
    matter_.getMobilizedBody(tibia_).applyForceToBodyPoint(state, p_TA_, f_G, bodyForces);
}

}  // namespace trochlea
