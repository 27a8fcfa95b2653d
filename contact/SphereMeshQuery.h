// Sphere-to-mesh proximity: the triangles of a MeshScene closer to a sphere's centre than its radius, grouped into
// connected contact regions, each reported at its deepest point. Everything in the mesh frame M, metres.
#pragma once

#include "contact/MeshScene.h"

#include <SimTKcommon.h>

#include <vector>

namespace trochlea {

struct ContactRegion {
    SimTK::Vec3 point_M{0};   // deepest surface point of the region (closest to the centre)
    SimTK::Vec3 normal_M{0};  // unit, from the surface toward the sphere centre
    double depth = 0;         // m, > 0: radius minus distance (radius plus distance if the centre is behind)
    double kappa1 = 0, kappa2 = 0;  // surface principal curvatures at the point, 1/m, + convex, kappa1 >= kappa2
    SimTK::Vec3 dir1_M{0};    // unit direction of kappa1
    int triangle_count = 0;   // triangles of the region closer than the radius
    int deepest_triangle = -1;
};

// How a region's contact normal, point and curvature are taken from its triangles.
//  - DeepestPoint: at the region's deepest point (closest point to the centre). On a faceted mesh this normal is
//    the face normal over a face and rotates only over edges, and the deepest triangle (with its interpolated
//    curvature) jumps where faces meet at a concave fold: the force field has kinks and jumps.
//  - OverlapWeighted: the normal is the mean of the face normals of the region's triangles and the curvature the
//    mean of their shape operators (at each triangle's closest point), each weighted by
//    area * overlap^2 * facing, with overlap = radius - distance of the triangle from the centre and facing =
//    max(0, cos of the angle between its face normal and the direction from its closest point to the centre). A
//    triangle's weight and its slope vanish as it enters or leaves the ball, and its weight vanishes as it turns
//    its back on the centre beyond a crest, so normal and curvature vary smoothly with the pose. With a cap limit,
//    overlaps fade to zero (smoothstep in the cosine) over the outer 3 degrees of the cap, so contact sliding over
//    the dome's rim fades out instead of jumping. The depth is the region's largest (faded) overlap, which is
//    continuous; the point is centre - (radius - depth) * normal (the force passes through the centre). On a flat
//    mesh well inside the cap both modes agree exactly.
enum class RegionSummary { DeepestPoint, OverlapWeighted };

// Scratch memory for findSphereContacts; reuse one per thread so that warmed-up calls allocate nothing.
struct SphereQueryWorkspace {
    struct Hit {
        int triangle;
        double distSqr;
        SimTK::Vec3 point_M, bary;
    };
    std::vector<Hit> hits;
    std::vector<int> parent;                      // union-find over hits
    std::vector<int> regionOfRoot;                // hit root -> region slot
    std::vector<unsigned> vertexStamp;            // welded vertex -> last query that saw it
    std::vector<int> vertexOwner;                 // welded vertex -> its first hit in that query
    std::vector<int> regionOfHit;                 // hit -> region slot
    std::vector<double> weightSum, deepestOverlap;  // per region (RegionSummary::OverlapWeighted)
    std::vector<SimTK::Vec3> normalSum;
    std::vector<SimTK::SymMat33> shapeSum;
    unsigned stamp = 0;
    const MeshScene* scene = nullptr;             // what the vertex arrays were sized for
    // Candidate cache (DESIGN.md section 9, "reuse last step's candidates"): the triangles within
    // candidate_radius of candidate_centre. A later query whose ball lies inside that ball tests only these, in
    // exact double precision, instead of traversing the BVH; the hits, and so the results, are the same.
    std::vector<int> candidates;
    SimTK::Vec3 candidate_centre{0};
    double candidate_radius = -1;                 // < 0: no cache
    const MeshScene* candidate_scene = nullptr;
    double candidate_margin = 0.2e-3;             // m added to the radius when the cache is refilled
    // The last query's inputs and regions: a query whose inputs are bit-identical to them (as when only the
    // velocities of a state change) returns a copy of those regions without recomputing them.
    bool last_valid = false;
    const MeshScene* last_scene = nullptr;
    SimTK::Vec3 last_centre{0}, last_cap_axis{0};
    double last_radius = 0, last_cap_cos = 0;
    RegionSummary last_summary = RegionSummary::DeepestPoint;
    std::vector<ContactRegion> last_regions;
    long bvh_queries = 0, cached_queries = 0, repeated_queries = 0;  // counters, for benchmarks
};

// Finds the contact regions of the sphere (centre_M, radius) with the mesh. A closest point p is accepted only if
// dot(unit(p - c), cap_axis_M) >= cap_cos_half_angle (cap_axis_M unit, from the centre toward the dome's apex);
// pass -1 to accept all directions. Triangles are connected when they share a (welded) vertex; regions come out
// sorted by deepest triangle index. `regions` is cleared first. The result does not depend on the workspace's
// history (its candidate cache only saves BVH traversals; a repeat of the last query's inputs, bit for bit,
// returns a copy of its regions).
// The cap rim's fade (RegionSummary::OverlapWeighted and the distributed sphere contact): overlaps are scaled by
// smoothstep(x), x = (cos of the point's angle from the cap axis - cap_cos_half_angle) / band, rising from 0 at
// the rim to 1 at 3 degrees inside it, so that contact sliding over the dome's rim fades out instead of jumping.
// 1 everywhere for a whole sphere (cap_cos_half_angle <= -1).
class CapRimFade {
public:
    explicit CapRimFade(double cap_cos_half_angle);
    // At surface point p_M, distance d > 0 from the centre (the caller has it).
    double at(const SimTK::Vec3& p_M, const SimTK::Vec3& centre_M, const SimTK::Vec3& cap_axis_M, double d) const;

private:
    double capCos_, band_;
};

void findSphereContacts(const MeshScene& scene, const SimTK::Vec3& centre_M, double radius,
                        const SimTK::Vec3& cap_axis_M, double cap_cos_half_angle, SphereQueryWorkspace& workspace,
                        std::vector<ContactRegion>& regions, RegionSummary summary = RegionSummary::DeepestPoint);

}  // namespace trochlea
