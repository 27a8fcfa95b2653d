// The quadriceps load as a Simbody force element: a pull of a given magnitude (N) on the patella at its insertion,
// toward a femoral point (optionally wrapping over a femoral cylinder) or along a fixed femoral direction. SI.
#pragma once

#include "engine/ModelDescription.h"
#include "forces/CylinderWrap.h"

#include <Simbody.h>

#include <memory>

namespace trochlea {

// A magnitude computed from the state (e.g. a tracking controller, from time, positions and velocities), in N.
class QuadricepsMagnitudeLaw {
public:
    virtual ~QuadricepsMagnitudeLaw() = default;
    virtual double calcMagnitude(const SimTK::State& state) const = 0;  // finite and >= 0; Velocity stage
};

// Line of action:
// - TowardFemurPoint: along the straight line from the insertion to p_F_origin or, with `wrap` and when that line
//   would pass through the cylinder, along the geodesic over it (see CylinderWrap.h); the reaction goes to the
//   femur (tendon force at the origin, the wrap resultant at the arc midpoint plus the couple that makes the pair
//   momentum-conserving), so the load is internal between femur and patella.
// - FixedDirection: along direction_F (rotating with the femur), an external load with no reaction; the wrap
//   cylinder is ignored.
// The magnitude lives in a discrete state variable (invalidates Stage::Dynamics), default force_N, unless a
// magnitude law is set. calcPotentialEnergy returns 0: the load is treated as external work (a constant magnitude
// along the path does work F * (shortening of calcPathLength)).
class QuadricepsForce : public SimTK::Force::Custom::Implementation {
public:
    // Throws InputError for a zero fixed direction or wrap axis, or a wrap radius <= 0 when wrap is set.
    QuadricepsForce(const SimTK::SimbodyMatterSubsystem& matter, const QuadricepsLoad& load,
                    SimTK::MobilizedBodyIndex femur, SimTK::MobilizedBodyIndex patella);

    // Magnitude (N, finite and >= 0, else InputError); changes take effect at the next realize(Dynamics).
    void setMagnitude(SimTK::State& state, double magnitude_N) const;
    // The magnitude acting in this state: the law's when one is set, else the discrete variable.
    double getMagnitude(const SimTK::State& state) const;
    // Replaces the discrete variable by a law (nullptr: back to the variable). Not owned by the State: set it
    // before integrating, for the system this force belongs to.
    void setMagnitudeLaw(std::shared_ptr<const QuadricepsMagnitudeLaw> law) { law_ = std::move(law); }
    bool hasMagnitudeLaw() const { return law_ != nullptr; }

    // Unit direction of the pull on the patella, in ground (Position stage); zero if the insertion sits on the
    // femoral point.
    SimTK::Vec3 calcDirection_G(const SimTK::State& state) const;
    bool isWrapping(const SimTK::State& state) const;              // Position stage
    // Length of the tendon line from the insertion to the femoral point, over the cylinder when wrapping (m);
    // for FixedDirection, minus the insertion's coordinate along the pull direction (a length up to a constant).
    // Position stage. A constant magnitude F does work -F * (change of this length) on the patella.
    double calcPathLength(const SimTK::State& state) const;
    // Rate of change of calcPathLength (m/s, > 0 lengthening): minus the insertion's velocity relative to the
    // femur along the pull direction (for a path over a fixed cylinder the length's derivative with respect to its
    // end point is its unit tangent there). Velocity stage.
    double calcLengtheningSpeed(const SimTK::State& state) const;
    SimTK::Vec3 calcInsertion_G(const SimTK::State& state) const;  // Position stage, m

    void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                   SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
    // false: the magnitude is a Dynamics-stage variable, so Simbody's position-only force cache must not be used.
    bool dependsOnlyOnPositions() const override { return false; }
    void realizeTopology(SimTK::State& state) const override;

private:
    // The tendon line in the femur frame F (positions in F, directions in F).
    struct LineF {
        WrapPath path;             // u_I: direction at the insertion; u_O etc. for the femoral reaction
        SimTK::Vec3 p_FI{0};       // insertion in F
    };
    LineF calcLineF(const SimTK::State& state) const;

    const SimTK::SimbodyMatterSubsystem& matter_;
    QuadricepsLoad load_;
    SimTK::MobilizedBodyIndex femur_, patella_;
    // Allocated in realizeTopology (topology information, not state values; Simbody's own idiom).
    mutable SimTK::SubsystemIndex magnitude_subsystem_;
    mutable SimTK::DiscreteVariableIndex magnitude_index_;
    std::shared_ptr<const QuadricepsMagnitudeLaw> law_;
};

}  // namespace trochlea
