// Elastic foundation contact between two meshes without Simbody: the ray-cast overlaps of findMeshOverlaps turned
// into per-triangle pressures (Bei & Fregly 2004 laws, tapered to zero at the target's free edge: see
// free_edge_taper), forces -n A P at the casting triangles' centres, and medial/lateral compartment sums, centres
// of pressure, area and energy. SI: m, Pa, N, N m, J; all results in the target mesh frame T (the Simbody force
// maps them to ground).
#pragma once

#include "contact/MeshMeshQuery.h"
#include "contact/MeshScene.h"

#include <SimTKcommon.h>

#include <vector>

namespace trochlea {

struct ElasticFoundationOptions {
    // The lumped layer (see lumpedFoundationLayer): modulus and Poisson ratio, and the two layers' thicknesses,
    // h = casting_thickness + target_thickness. Defaults: the Grand Challenge DM TKA values (DESIGN.md section 6).
    double E = 46.3e6;               // Pa
    double nu = 0.46;
    double casting_thickness = 0.005;  // m
    double target_thickness = 0.005;   // m
    double min_proximity = 0;        // m, depths outside [min, max] give no pressure (see MeshOverlapOptions)
    double max_proximity = 0.005;    // m
    bool linear = true;              // P = K d/h; else P = -K ln(1 - d/h) (see ElasticFoundationLaw.h)
    bool lateral_is_plus_z = true;   // right knee: z > 0 in the compartment frame is lateral; false mirrors
    // How the rays are cast (see MeshOverlapOptions): the cached exact cast, or Embree rays (the reference).
    MeshOverlapMethod overlap_method = MeshOverlapMethod::CachedExact;
    int packet_width = 1;            // EmbreeRays only, see MeshOverlapOptions
    // Hunt-Crossley damping c_H (s/m), applied by the Simbody force only: each triangle's pressure becomes
    // P (1 + 1.5 c_H dd/dt), not below zero, dd/dt the rate of its depth. 0: purely elastic (results and energy
    // here are always the elastic part).
    double hunt_crossley_damping = 0;
    // Free-edge taper: each ray's pressure and energy density are multiplied by the target's free-edge weight at
    // the hit point (MeshScene::freeEdgeWeight: 1 on triangles without a free-boundary vertex, falling linearly to
    // 0 at the target's free edges over its last ring of triangles). The load then goes to zero continuously as a
    // ray slides off the target's free edge instead of dropping by A P at once; no effect on closed targets or
    // away from the edges; converges to the untapered result as the target mesh is refined. false: untapered.
    bool free_edge_taper = true;
    double cache_margin = 3e-4;      // m, CachedExact only: list rebuild margin (no effect on results)
    double far_margin = 2e-3;        // m, CachedExact only: far-block margin (no effect on results)
};

// One casting triangle in contact.
struct EfTriangleContact {
    int triangle = -1;        // casting triangle index
    double depth = 0;         // m
    double pressure = 0;      // Pa, the law's pressure at `depth` times `weight`
    double weight = 1;        // the target's free-edge weight at the hit point (1 without the taper)
    double area = 0;          // m^2
    SimTK::Vec3 centre{0};    // casting triangle centre, where its force acts
    SimTK::Vec3 normal{0};    // casting triangle unit normal; the force on the casting body is -normal area pressure
    bool lateral = false;
};

struct EfCompartment {
    SimTK::Vec3 force{0};   // on the casting body (the target body gets the opposite), N
    SimTK::Vec3 moment{0};  // of those forces about the frame's origin, N m
    double load_N = 0;      // sum of area * pressure (the magnitudes)
    SimTK::Vec3 centre_of_pressure{SimTK::NaN};  // sum(A P x) / sum(A P) over triangle centres; NaN if unloaded
    double area = 0;        // m^2, triangles with pressure > 0
    double max_pressure = 0;  // Pa
    int triangles = 0;
};

struct EfContactResult {
    std::vector<EfTriangleContact> triangles;  // in the query's deterministic order
    std::vector<double> pressure;              // per casting triangle (Pa), 0 out of contact
    EfCompartment total, medial, lateral;      // total = medial + lateral
    double energy = 0;                         // J, sum of area * weight * energy density
    int rays = 0;                              // casting triangles that passed the cull
};

// Lumped thickness h and foundation modulus K of the options (throws std::invalid_argument if not positive).
double foundationThickness(const ElasticFoundationOptions& options);
double foundationModulusOf(const ElasticFoundationOptions& options);

// Evaluates the contact of `casting` (placed in T by X_TC) on `target`. The compartment of a triangle is the sign
// of the z coordinate of its centre in the compartment frame F (placed in T by X_TF). Results in T.
void evaluateElasticFoundation(const MeshScene& casting, const MeshScene& target, const SimTK::Transform& X_TC,
                               const SimTK::Transform& X_TF, const ElasticFoundationOptions& options,
                               MeshOverlapWorkspace& workspace, EfContactResult& result);

// The same evaluation with the results expressed in another frame A placed by X_AT (as reexpress would give them,
// to rounding), without the intermediate copy: the query runs in T, triangle centres, normals, forces, moments
// (about A's origin) and centres of pressure come out in A. X_TF places the compartment frame in T as above.
void evaluateElasticFoundation(const MeshScene& casting, const MeshScene& target, const SimTK::Transform& X_TC,
                               const SimTK::Transform& X_TF, const SimTK::Transform& X_AT,
                               const ElasticFoundationOptions& options, MeshOverlapWorkspace& workspace,
                               EfContactResult& result_A);

// The result re-expressed in another frame A, given X_AT (points moved, vectors rotated, moments shifted to A's
// origin). `pressure` is copied as is.
void reexpress(const SimTK::Transform& X_AT, const EfContactResult& in_T, EfContactResult& out_A);

}  // namespace trochlea
