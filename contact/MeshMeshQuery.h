// Mesh-to-mesh overlap by ray casting (the geometry of the elastic foundation contact): from the centre of each
// triangle of a casting MeshScene, a ray along minus its normal into a target MeshScene finds the overlap depth.
// Lengths in m; the casting mesh frame C, the target mesh frame T; results in T.
#pragma once

#include "contact/MeshMeshQueryCache.h"
#include "contact/MeshScene.h"

#include <SimTKcommon.h>

#include <vector>

namespace trochlea {

// How the rays are cast. CachedExact (the default): double-precision ray-triangle tests against per-triangle
// candidate lists kept in the workspace between calls and rebuilt only where the pose has moved by more than a
// margin (MeshMeshQueryCache.h); the result is the same, bit for bit, whatever the cache held before. EmbreeRays:
// Embree rays from every triangle that survives a block-bounds cull, Embree's (float) choice of the hit triangle
// and the depth recomputed in double: the independent reference, 10-30x slower on the DM meshes.
enum class MeshOverlapMethod { CachedExact, EmbreeRays };

struct MeshOverlapOptions {
    // Depths accepted along the ray (m), 0 <= min_proximity < max_proximity; rays are cast only over this range.
    double min_proximity = 0;
    double max_proximity = 0.005;
    MeshOverlapMethod method = MeshOverlapMethod::CachedExact;
    // EmbreeRays only: 1 (rtcIntersect1 per ray) or 4, 8, 16 (rtcIntersect4/8/16 packets of consecutive rays).
    int packet_width = 1;
    // CachedExact only (m, 0 < cache_margin <= far_margin): a block of casting triangles keeps its candidate
    // lists while its ray segments have moved by less than cache_margin since they were built; blocks farther
    // than far_margin from the target keep no lists while the whole casting mesh has moved by less than
    // far_margin. They trade list length against rebuilds; they do not change the result.
    double cache_margin = 3e-4;
    double far_margin = 2e-3;
};

// One casting triangle whose ray found the target within [min_proximity, max_proximity].
struct TriangleOverlap {
    int casting_triangle = -1;
    int casting_position = -1;    // its position in the casting mesh's Morton order (MeshCullData::order)
    int target_triangle = -1;
    double depth = 0;             // m, distance along the ray from the casting triangle's centre to the hit
    SimTK::Vec3 hit_point_T{0};   // on the target triangle's plane, computed in double
    SimTK::Vec3 hit_normal_T{0};  // unit outward normal of the target triangle (toward the casting mesh)
};

// Per-mesh data the query derives once per scene (triangle centres, normals, areas; spatial blocks for the cull).
struct MeshCullData {
    const MeshScene* scene = nullptr;
    std::vector<SimTK::Vec3> centre_M, normal_M;  // zero normal: degenerate triangle, never cast
    std::vector<double> area;                     // m^2
    std::vector<int> order;                       // triangles sorted along a Morton curve of their centres
    std::vector<SimTK::Vec3> centreOrdered_M, normalOrdered_M;  // the same data in `order` (sequential access)
    std::vector<double> areaOrdered;
    std::vector<SimTK::Vec3> blockLo, blockHi;    // bounds of each block of `order` (vertices for a target,
                                                  // centres for a casting mesh)
    int blockSize = 0;
};

// Scratch and results of findMeshOverlaps. Reuse one per (casting, target) pair and thread: once warmed (and
// while the cache's lists keep their sizes), calls allocate nothing. Not for concurrent use.
struct MeshOverlapWorkspace {
    std::vector<TriangleOverlap> overlaps;  // in the casting mesh's Morton order: deterministic
    std::vector<double> depth;              // per casting triangle: depth, or 0 where its ray found nothing
    int candidates = 0;                     // casting triangles whose ray was tested (a diagnostic: it depends
                                            // on the cache's state, the overlaps do not)
    MeshCullData casting, target;
    std::vector<int> targetBlocks, castList;  // EmbreeRays cull scratch
    MeshRayCache cache;                       // CachedExact state
};

// Casts, for every casting triangle that can reach the target, a ray from its centre along minus its normal (the
// casting mesh's normals point toward the target) and keeps the nearest target hit whose depth, recomputed in
// double from the hit triangle's plane (Embree's float distance is off by up to ~1e-8 m), lies within
// [min_proximity, max_proximity] and which passes the reverse check: the target triangle faces the casting
// triangle (dot of the two outward normals < 0), i.e. a ray cast back from beyond the hit along the casting
// normal would enter the target from its outer side. A hit failing it (a back face, or outside the range after
// the double recomputation) is skipped and the ray continued past it. CachedExact decides "hit" in double
// (exactRayHit) and takes the nearest accepted hit, ties to the lower target index; EmbreeRays takes Embree's
// nearest hit and casts only from casting triangles whose block's bounds, moved into T and grown by
// max_proximity, overlap the target's bounds and some target block's bounds. X_TC places the casting mesh frame
// in the target mesh frame. Throws std::invalid_argument for a bad range, packet width or margins.
void findMeshOverlaps(const MeshScene& casting, const MeshScene& target, const SimTK::Transform& X_TC,
                      const MeshOverlapOptions& options, MeshOverlapWorkspace& workspace);

// The cull data of a scene (what findMeshOverlaps caches in the workspace), for callers that need the casting
// triangles' centres and areas.
void prepareCullData(const MeshScene& scene, bool asTarget, MeshCullData& data);

// The CachedExact cast (MeshMeshQueryCache.cpp), called by findMeshOverlaps after it has validated the options
// and prepared ws.casting and ws.target; fills ws.overlaps, ws.depth and ws.candidates.
void findMeshOverlapsCached(const MeshScene& casting, const MeshScene& target, const SimTK::Transform& X_TC,
                            const MeshOverlapOptions& options, MeshOverlapWorkspace& ws);

}  // namespace trochlea
