// Simbody force between a sphere fixed in one body (the dome of a patellar button) and a MeshScene fixed in
// another (the femoral component): Hertz per contact region, or a distributed Hertz-consistent pressure, with
// Hunt-Crossley damping. SI: m, N, Pa, s/m, J.
//
// Distributed pressure (SphereContactParams::distributed): p = c sqrt(D) at each surface point, D = D(d) the
// deep-overlap measure below of d = radius minus its distance from the centre, integrated over the overlapping
// triangles with D interpolated linearly from their vertices (contact/OverlapIntegral.h). The forces are the
// gradient of that discrete energy, c (2/3) times the integral of D^(3/2): each triangle pushes the centre by
// c sum_i w_i D'(d_i) u_i, u_i the unit vector from its vertex i to the centre and w_i the vertex's moment of
// sqrt(D), so the field is conservative. Deep overlap: the element forces point at the centre, so on a flat at
// depth delta only the cosine (R - delta) / l of each counts, and with D = d the resultant was Hertz's times
// (1 - delta / R), with a maximum at delta = 0.6 R beyond which it fell (a sphere pressed harder sank without
// bound: the DM knee's soft E = 46.3 MPa needs 4.5-8 mm of overlap on its 19 mm sphere in the squat, and the
// law's force there saturated near 2 kN). D(d) = d ((R - d / 10) / (R - d))^(2/3) makes the flat's resultant
// 2 pi (R - delta) c (2/3) D(delta)^(3/2) = (4/3) E* sqrt(R) delta^(3/2) (1 - delta / (10 R)), the expansion of
// Sneddon's exact force of a rigid sphere indenting an elastic half-space (sneddonOverlap below); D = d to first
// order in d / R, so the shallow law is unchanged to that order. c = k / ((4 pi / 3) sqrt(Rx Ry)), with Rx, Ry the sphere-surface relative radii and k the elliptic Hertz
// stiffness at the triangle's centroid (the sphere's radius and k = (4/3) E* sqrt(R) without mesh curvature),
// makes the total force of any single smooth lobe Hertz's: for d = delta - x^2/(2 Rx) - y^2/(2 Ry),
// the integral of sqrt(d) is (4 pi / 3) sqrt(Rx Ry) delta^(3/2). Being a sum over triangles, the force stays
// continuous where two lobes join or part (one Hertz force per connected region drops the shallower lobe's force
// the moment a neck of triangles joins them). Its pressure is not Hertz's: it spreads over the whole geometric
// overlap, sqrt(2) times Hertz's contact radius, with half the peak. All the element forces pass through the
// sphere centre, where the total is applied; a region's reported point is its centre of pressure on the surface.
// Reported forces: medial and lateral are the magnitudes of the resultants of the elements on each side (by the
// side of the sphere body's XY plane each element's point lies on), the total their sum (as the per-region model's
// is the sum of its regions', so two separate lobes on the two sides report the same in both), a region's the
// magnitude of its elements' resultant, the centre of force the element-force-weighted mean of their points.
// None of them jumps where regions join or part; an element crossing the XY plane moves its small share between
// the sides.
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
    bool distributed = false;      // the distributed pressure above instead of one Hertz force per region
};

struct PfRegionResult {
    SimTK::Vec3 point_G{0};   // deepest surface point, where the force acts on both bodies (distributed: the
                              // centre of pressure; the force acts through the sphere centre)
    SimTK::Vec3 normal_G{0};  // unit, from the surface toward the sphere centre
    double depth = 0;         // m
    double force_N = 0;       // normal force magnitude, damping included (distributed: of its elements' resultant)
    bool lateral = false;
};

struct PfContactResult {
    std::vector<PfRegionResult> regions;
    double total_N = 0, medial_N = 0, lateral_N = 0;  // sums of region force magnitudes (distributed: see above)
    SimTK::Vec3 centre_of_force_G{SimTK::NaN};         // force-weighted mean of region points; NaN without contact
    SimTK::Vec3 force_on_sphere_G{0};                  // vector sum of the forces on the sphere body
    double elastic_energy = 0;                         // J, the Hertz part only
};

// The distributed law's deep-overlap measure D(d) = d ((R - d / 10) / (R - d))^(2/3) of a radial overlap d (m) of
// a sphere of radius R (m), and its slope dD/dd, smooth and increasing for d < R (D(0) = 0, D'(0) = 1; R - d is
// floored at 1e-6 R, where a vertex reaches the centre). With it a flat's resultant is
// (4/3) E* sqrt(R) delta^(3/2) (1 - delta / (10 R)): Sneddon (1965) for a rigid sphere, F = (E*/2) [(a^2 + R^2)
// ln((R + a)/(R - a)) - 2 a R] at delta = (a/2) ln((R + a)/(R - a)), is Hertz's times 1 - delta / (10 R) +
// O(delta^2 / R^2), within 3.5e-4 of it for delta <= 0.8 R (DistributedSphereContactTest).
struct DeepOverlap {
    double D = 0, slope = 1;
};
DeepOverlap sneddonOverlap(double d, double R);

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
    // withEnergy false: the distributed pressure leaves elastic_energy at 0 (calcForce does not need it).
    void computeInto(const SimTK::State& state, bool withVelocity, PfContactResult& out, bool withEnergy = true) const;
    // The distributed pressure's part of computeInto, over the query's hits (regions_M_ and workspace_ filled).
    void computeDistributed(const SimTK::State& state, bool withVelocity, bool withEnergy,
                            const SimTK::Transform& X_GM, const SimTK::Vec3& centre_M, const SimTK::Vec3& capAxis_M,
                            PfContactResult& out) const;
    // Distributed: the pressure coefficient c = k / ((4 pi / 3) sqrt(Rx Ry)) of triangle t (Pa / sqrt(m)), from
    // the surface's curvature at its centroid (so constant over the triangle), computed on first use.
    double pressureCoefficient(int t) const;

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
    mutable std::vector<SimTK::Vec3> regionForce_G_, regionMoment_G_;  // distributed: per-region sums
    mutable std::vector<double> regionMagnitude_;
    mutable std::vector<double> coefficient_;  // per triangle, NaN until computed
};

}  // namespace trochlea
