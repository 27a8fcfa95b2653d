// Many ligament bundles as one Simbody force element (see BundleSetForce.h).
#include "forces/BundleSetForce.h"

#include <algorithm>
#include <array>

namespace trochlea {

BundleSetForce::BundleSetForce(const SimTK::SimbodyMatterSubsystem& matter,
                               std::vector<std::unique_ptr<BundleForce>> bundles)
    : matter_(matter), bundles_(std::move(bundles)) {
    for (const auto& b : bundles_) {
        view_.push_back(b.get());
        if (!b->dependsOnlyOnPositions()) needsVelocity_ = true;
        if (b->path().segmentWrap()) continue;  // fetches its own kinematics
        for (const auto& station : b->path().stations()) {
            if (std::find(bodies_.begin(), bodies_.end(), station.first) == bodies_.end())
                bodies_.push_back(station.first);
        }
    }
    for (const SimTK::MobilizedBodyIndex i : bodies_) tableSize_ = std::max(tableSize_, int(i) + 1);
}

void BundleSetForce::calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                               SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const {
    constexpr int kInline = 16;
    std::array<BodyKinematics_G, kInline> inlineTable;
    std::vector<BodyKinematics_G> heapTable;
    BodyKinematics_G* table = inlineTable.data();
    if (tableSize_ > kInline) {
        heapTable.resize(tableSize_);
        table = heapTable.data();
    }
    for (const SimTK::MobilizedBodyIndex i : bodies_) {
        const SimTK::MobilizedBody& body = matter_.getMobilizedBody(i);
        table[i].X_GB = &body.getBodyTransform(state);
        table[i].V_GB = needsVelocity_ ? &body.getBodyVelocity(state) : nullptr;
    }
    for (const auto& b : bundles_) b->applyForce(state, table, bodyForces);
}

std::vector<BundleForce::Measures> measureBundles(const SimTK::SimbodyMatterSubsystem& matter,
                                                  const SimTK::State& state,
                                                  const std::vector<const BundleForce*>& bundles) {
    std::vector<BodyKinematics_G> table(matter.getNumBodies());
    std::vector<bool> fetched(matter.getNumBodies(), false);
    std::vector<BundleForce::Measures> out;
    out.reserve(bundles.size());
    for (const BundleForce* b : bundles) {
        if (!b->path().segmentWrap()) {
            for (const auto& station : b->path().stations()) {
                const int i = station.first;
                if (fetched[i]) continue;
                const SimTK::MobilizedBody& body = matter.getMobilizedBody(station.first);
                table[i].X_GB = &body.getBodyTransform(state);
                table[i].V_GB = &body.getBodyVelocity(state);
                fetched[i] = true;
            }
        }
        out.push_back(b->calcMeasures(state, table.data()));
    }
    return out;
}

SimTK::Real BundleSetForce::calcPotentialEnergy(const SimTK::State& state) const {
    SimTK::Real energy = 0;
    for (const auto& b : bundles_) energy += b->calcPotentialEnergy(state);
    return energy;
}

}  // namespace trochlea
