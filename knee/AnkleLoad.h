// The knee rig's ankle load: a force of a given magnitude (N) on the tibia at an ankle point (m, tibia frame),
// directed from the ankle toward a hip point fixed in the femur frame (m). In a rig with the hip and the ankle both
// pinned and no other load on the leg (Oxford rig principle), the ground reaction at the ankle lies on this
// hip-ankle line. The reaction goes to the femur (ground). Magnitude in a Dynamics-stage discrete variable (0 by
// default, so the knee is unchanged until an activity sets it). SI.
#pragma once

#include <Simbody.h>

namespace trochlea {

class AnkleLoad : public SimTK::Force::Custom::Implementation {
public:
    AnkleLoad(const SimTK::GeneralForceSubsystem& forces, const SimTK::SimbodyMatterSubsystem& matter,
              SimTK::MobilizedBodyIndex tibia);

    // Geometry (not state): set before the state is used; p_TA ankle in the tibia frame, p_FH hip in the femur.
    void setLine(const SimTK::Vec3& p_TA, const SimTK::Vec3& p_FH) { p_TA_ = p_TA; p_FH_ = p_FH; }
    const SimTK::Vec3& ankle_T() const { return p_TA_; }
    const SimTK::Vec3& hip_F() const { return p_FH_; }

    void setMagnitude(SimTK::State& state, double magnitude_N) const;  // finite, >= 0 (InputError otherwise)
    double getMagnitude(const SimTK::State& state) const;
    SimTK::Vec3 calcAnkle_G(const SimTK::State& state) const;  // Position stage
    SimTK::Vec3 calcForce_G(const SimTK::State& state) const;  // the force on the tibia (N), Position stage

    void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                   SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
    bool dependsOnlyOnPositions() const override { return false; }
    void realizeTopology(SimTK::State& state) const override;

private:
    const SimTK::GeneralForceSubsystem& forces_;
    const SimTK::SimbodyMatterSubsystem& matter_;
    SimTK::MobilizedBodyIndex tibia_;
    SimTK::Vec3 p_TA_{0}, p_FH_{0};
    mutable SimTK::DiscreteVariableIndex magnitude_index_;
};

}  // namespace trochlea
