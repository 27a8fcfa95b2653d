// Many ligament bundles as one Simbody force element: each evaluation fetches the transforms (and, with damping,
// velocities) of the bodies the bundles touch once, then adds every bundle's force (BundleForce::applyForce) in
// the given order, the same sums as one Force::Custom per bundle. SI: forces N, energy J.
#pragma once

#include "forces/BundleForce.h"

#include <Simbody.h>

#include <memory>
#include <vector>

namespace trochlea {

class BundleSetForce : public SimTK::Force::Custom::Implementation {
public:
    // Owns the bundles; they keep their accessors (calcLength, calcTension, ...) through bundles().
    BundleSetForce(const SimTK::SimbodyMatterSubsystem& matter, std::vector<std::unique_ptr<BundleForce>> bundles);

    const std::vector<const BundleForce*>& bundles() const { return view_; }

    void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                   SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
    // The bundles' spring energies summed in order from zero.
    SimTK::Real calcPotentialEnergy(const SimTK::State& state) const override;
    // True when no bundle has damping. Simbody accumulates position-only forces apart from the others (and adds
    // them afterwards), so a set mixing both would sum in another order than separate elements: keep damped and
    // undamped bundles in separate sets for bit-identical results.
    bool dependsOnlyOnPositions() const override { return !needsVelocity_; }

private:
    const SimTK::SimbodyMatterSubsystem& matter_;
    std::vector<std::unique_ptr<BundleForce>> bundles_;
    std::vector<const BundleForce*> view_;
    std::vector<SimTK::MobilizedBodyIndex> bodies_;  // every body of the straight paths, each once
    int tableSize_ = 0;                               // 1 + the largest of bodies_
    bool needsVelocity_ = false;                      // some bundle has damping
};

// Every bundle's length, strain and tension (BundleForce::calcMeasures), in the given order, with the transforms and
// velocities of the bodies the straight paths touch fetched from the state once (Velocity stage). The same bits as
// calling calcMeasures(state) on each.
std::vector<BundleForce::Measures> measureBundles(const SimTK::SimbodyMatterSubsystem& matter,
                                                  const SimTK::State& state,
                                                  const std::vector<const BundleForce*>& bundles);

}  // namespace trochlea
