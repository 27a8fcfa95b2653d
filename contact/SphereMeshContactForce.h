// Simbody force between a sphere fixed in one body (the dome of a patellar button) and a MeshScene fixed in
// another (the femoral component): Hertz per contact region with Hunt-Crossley damping. SI: m, N, Pa, s/m, J.
#pragma once

#include "contact/MeshScene.h"
#include "contact/SphereMeshQuery.h"

#include <Simbody.h>

#include <memory>
#include <vector>

namespace trochlea {

struct SphereContactParams {
    SimTK::Vec3 p_PS{0};           // sphere centre in the sphere body P (m)
    double radius = 0;             // m
    SimTK::Vec3 cap_axis_P{-1, 0, 0};  // unit, from the centre toward the dome's apex, in P
    double cap_half_angle = SimTK::Pi;  // rad; contact points outside the cap are ignored (Pi: whole sphere)
    double Estar = 0;              // effective modulus (Pa), see effectiveModulus()
    double c_H = 0;                // Hunt-Crossley damping (s/m)
    bool use_mesh_curvature = true;    // elliptic Hertz with the surface's curvature, else sphere on a flat
    bool lateral_is_plus_z = true;     // a region with z > 0 in P is lateral (right knee); false mirrors
    // Normal and curvature of each region (SphereMeshQuery.h): overlap-weighted means over its triangles (smooth
    // in the pose, the default) or at the deepest point only (the faceted field, kept for comparison).
    RegionSummary region_summary = RegionSummary::OverlapWeighted;
};

struct PfRegionResult {
    SimTK::Vec3 point_G{0};   // deepest surface point, where the force acts on both bodies
    SimTK::Vec3 normal_G{0};  // unit, from the surface toward the sphere centre
    double depth = 0;         // m
    double force_N = 0;       // normal force magnitude, damping included
    bool lateral = false;
};

struct PfContactResult {
    std::vector<PfRegionResult> regions;
    double total_N = 0, medial_N = 0, lateral_N = 0;  // sums of region force magnitudes
    SimTK::Vec3 centre_of_force_G{SimTK::NaN};         // force-weighted mean of region points; NaN without contact
    SimTK::Vec3 force_on_sphere_G{0};                  // vector sum of the forces on the sphere body
    double elastic_energy = 0;                         // J, the Hertz part only
};

class SphereMeshContactForce : public SimTK::Force::Custom::Implementation {
public:
    // X_BM places the mesh frame M in the mesh body B. Throws std::invalid_argument on a non-positive radius or
    // modulus, a zero cap axis, or a null scene.
    SphereMeshContactForce(const SimTK::SimbodyMatterSubsystem& matter, SimTK::MobilizedBodyIndex meshBody,
                           const SimTK::Transform& X_BM, std::shared_ptr<const MeshScene> scene,
                           SimTK::MobilizedBodyIndex sphereBody, const SphereContactParams& params);

    // The contact as calcForce applies it (state realized to Velocity at least).
    PfContactResult evaluate(const SimTK::State& state) const;

    void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                   SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
    // The Hertz elastic energy (damping is not conservative; with mesh curvature the field is only approximately
    // conservative, since the relative radii change along the surface).
    SimTK::Real calcPotentialEnergy(const SimTK::State& state) const override;
    bool dependsOnlyOnPositions() const override { return false; }

    const SphereContactParams& params() const { return params_; }
    const MeshScene& scene() const { return *scene_; }

private:
    // Fills `out` (regions cleared, vectors reused); the one place the contact is computed. Without velocities
    // (state realized to Position only) the damping is left out.
    void computeInto(const SimTK::State& state, bool withVelocity, PfContactResult& out) const;

    const SimTK::SimbodyMatterSubsystem& matter_;
    SimTK::MobilizedBodyIndex meshBody_, sphereBody_;
    SimTK::Transform X_BM_;
    std::shared_ptr<const MeshScene> scene_;
    SphereContactParams params_;
    double capCos_;
    // Scratch (one System per thread; not for concurrent use of one force).
    mutable SphereQueryWorkspace workspace_;
    mutable std::vector<ContactRegion> regions_M_;
    mutable PfContactResult scratch_;
};

}  // namespace trochlea
