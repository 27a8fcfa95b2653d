// The exact cached ray cast of the mesh-to-mesh overlap query: a BVH over the target triangles, a double-precision
// ray-triangle test, and per casting triangle the list of target triangles its ray segment came within a margin of
// at an anchor pose, each with a lower bound of that distance. Lengths in m; casting mesh frame C, target frame T.
//
// Why the cache is exact. A casting triangle's ray segment is P(s) = X_TC (c - s n), s in [min, max] proximity.
// If the relative pose moves from the anchor X0 to X1 and every point of the casting block's segments moves by at
// most delta < margin, a target triangle k that the new segment hits lies within delta of the old segment, so its
// recorded gap lower bound (see segmentTriangleGap) is <= delta, and k is in the list and gets tested. Triangles
// outside every list (gap > margin at the anchor) cannot be hit. More generally a block's lists hold while its
// segments move by less than the smallest gap bound of any triangle left out of them (validFor): a rebuild that
// looks beyond the margin (a block that had no entries looks up to far_margin) keeps a clear block valid for as
// long as it stays clear instead of for one margin. Blocks with no target triangle within far_margin
// at the classification pose get no lists at all while the whole casting mesh has moved by less than far_margin.
// The answer for each ray is the nearest accepted hit among all target triangles (ties: the lower index), so it
// does not depend on which superset of candidates was tested: a warm cache and a cold one give identical bits.
// Any pose can serve as an anchor, as long as the motion is bounded from it: in steady motion a block is rebuilt
// at a pose extrapolated half a margin ahead along its motion since its last anchor (when the block's motion
// bound from there to the current pose is below 3/4 of the margin), so its lists stay valid for about 1.5
// margins of further motion instead of one. The first such pose of a call serves every block rebuilt ahead in it.
// Two parts per segment. Each segment is cut at depth kSplitDepth into a near part [min, split] and a far part
// [split, max] (when the range spans it), and each part has its own blocks, bounds, anchors and lists, built with
// gap bounds of that part: a target triangle hit at depth s lies within the motion of the part that contains s,
// so it is in that part's list. The near part's bounds are much smaller than the whole segment's (the motion
// bound's rotation term scales with them), so its lists last longer; the far part seldom has a target nearby.
#pragma once

#include "contact/MeshScene.h"

#include <SimTKcommon.h>

#include <cstdint>
#include <vector>

namespace trochlea {

// A rigid transform unpacked into scalars for hot loops: the same arithmetic as SimTK's X * p and R * v (row by
// row, in the same order), without their element-by-element stores that stall the reloads that follow.
struct RigidMap {
    double r[9], p[3];
    explicit RigidMap(const SimTK::Transform& X) {
        const SimTK::Mat33& R = X.R().asMat33();
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) r[3 * i + j] = R(i, j);
            p[i] = X.p()[i];
        }
    }
    SimTK::Vec3 rotate(const SimTK::Vec3& v) const {
        return SimTK::Vec3(r[0] * v[0] + r[1] * v[1] + r[2] * v[2], r[3] * v[0] + r[4] * v[1] + r[5] * v[2],
                           r[6] * v[0] + r[7] * v[1] + r[8] * v[2]);
    }
    SimTK::Vec3 apply(const SimTK::Vec3& v) const {
        return SimTK::Vec3(r[0] * v[0] + r[1] * v[1] + r[2] * v[2] + p[0], r[3] * v[0] + r[4] * v[1] + r[5] * v[2] + p[1],
                           r[6] * v[0] + r[7] * v[1] + r[8] * v[2] + p[2]);
    }
};

// A target triangle prepared for the exact test (frame T, m): vertex a, unit normal n (zero: degenerate, never
// hit), and per edge i the unit in-plane outward normal u[i] with offset w[i], so that u[i].x - w[i] is the
// signed distance of x beyond edge i's line (<= 0 on the triangle's side).
struct RayTargetTriangle {
    SimTK::Vec3 a{0}, n{0};
    SimTK::Vec3 u[3] = {SimTK::Vec3(0), SimTK::Vec3(0), SimTK::Vec3(0)};
    double w[3] = {0, 0, 0};
};
RayTargetTriangle prepareRayTarget(const MeshScene::Triangle& t);

// Absolute tolerance (m) of the inside test: a hit up to this far beyond an edge counts, so that a ray through a
// shared edge is never lost between its two triangles.
constexpr double kRayEdgeTolerance = 1e-12;

// The exact test: the ray o + s dir (dir unit, frame T) hits triangle T from its inner side (n.dir > 0: the
// target faces the casting triangle), at a depth s = n.(a - o)/(n.dir) within [lo, hi], inside the triangle
// (within kRayEdgeTolerance). Sets depth and returns true on a hit.
inline bool exactRayHit(const RayTargetTriangle& T, const SimTK::Vec3& o, const SimTK::Vec3& dir, double lo,
                        double hi, double& depth) {
    const double denom = SimTK::dot(T.n, dir);
    if (!(denom > 0)) return false;
    const double d = SimTK::dot(T.n, T.a - o) / denom;
    if (d < lo || d > hi) return false;
    const SimTK::Vec3 p = o + d * dir;
    for (int i = 0; i < 3; ++i) {
        if (SimTK::dot(T.u[i], p) - T.w[i] > kRayEdgeTolerance) return false;
    }
    depth = d;
    return true;
}

// A lower bound (m, >= 0) of the distance between the segment o + s dir, s in [lo, hi], and triangle T: the
// smallest r for which the segment meets the prism |n.(x - a)| <= r, u[i].x - w[i] <= r, which contains every
// point within r of the triangle. Zero when the segment passes through the triangle.
double segmentTriangleGap(const RayTargetTriangle& T, const SimTK::Vec3& o, const SimTK::Vec3& dir, double lo,
                          double hi);

// A bounding volume hierarchy over a target mesh's triangles (axis-aligned boxes of their vertices, frame T),
// built top-down by splitting each node's triangles at the median of their centres along the longest axis.
struct TargetBvh {
    struct Node {
        SimTK::Vec3 lo, hi;
        int first = 0, count = 0;  // leaf: triangles order[first, first + count)
        int triangles = 0;         // in the subtree
        int right = -1;            // inner node: children at (this + 1) and right
    };
    const MeshScene* scene = nullptr;
    std::vector<Node> nodes;
    std::vector<int> order;
    // The prepared triangles in the order of `order` (tri[j] is triangle order[j]): a leaf's triangles, and the
    // triangles of one neighbourhood, lie together in memory. Cache entries and witnesses index this order.
    std::vector<RayTargetTriangle> tri;
    // Per node, its two children's boxes axis by axis ([k][0] the left child's, node + 1; [k][1] the right's), so
    // that a descent tests both children in one pass (zero for leaves).
    struct ChildBoxes {
        alignas(16) double lo[3][2];
        alignas(16) double hi[3][2];
    };
    std::vector<ChildBoxes> childBoxes;

    void build(const MeshScene& target, const std::vector<int>& mortonOrder);
    // True if some leaf box, grown by `grow`, overlaps box [lo, hi].
    bool anyLeafOverlaps(const SimTK::Vec3& lo, const SimTK::Vec3& hi, double grow) const;
    // The leaf nodes whose boxes, grown by `grow`, overlap box [lo, hi] (node indices, into `leaves`).
    void leavesNear(const SimTK::Vec3& lo, const SimTK::Vec3& hi, double grow, std::vector<int>& leaves) const;
    // Euclidean distance from box [lo, hi] to the nearest leaf box, or `cap` if that is nearer (a lower bound of
    // the distance from anything in the box to any target triangle).
    double boxClearance(const SimTK::Vec3& lo, const SimTK::Vec3& hi, double cap) const;
};

// Cached candidate lists for one (casting, target) pair and one set of options; lives in MeshOverlapWorkspace.
struct MeshRayCache {
    struct Entry {
        std::int32_t target;  // position in TargetBvh::order (the triangle is order[target])
        float gap;  // lower bound of the anchor segment's distance to the target triangle, m, rounded down
    };
    // A pose at which some blocks' lists were built, shared by them; motion since then is computed once per call.
    struct Anchor {
        SimTK::Transform X_TC;
        int users = 0;
        long long stamp = -1;     // call for which the motion below was computed
        SimTK::Mat33 dR;          // R_now - R_anchor
        SimTK::Vec3 dp;           // p_now - p_anchor
        double dRnorm = 0;        // 2-norm bound of dR (rotationChange)
        double allMoved = 0;      // motion bound of every casting segment point since the anchor
        // allMoved as last computed (+inf: never) and MeshRayCache::stepSum then: allMoved now is at most
        // movedAt + (stepSum now - stepSumAt) kStepUnit (triangle inequality over the calls in between).
        double movedAt = SimTK::Infinity;
        long long stepSumAt = 0;
        // Blocks leaving this anchor in call successorCall were rebuilt at anchor `successor` (-1: at the call's
        // own pose), a pose extrapolated ahead along the motion (MeshRayCache::callPredicted).
        long long successorCall = -1;
        int successor = -1;
    };
    struct Block {
        bool near = false;
        int anchor = -1;             // index into anchors
        float minGap = 0;            // smallest gap of its entries (+inf if none), rounded down
        double validFor = 0;         // m: the lists hold while the block's segments move by less than this
                                     // (>= the margin: the smallest gap bound of a triangle not listed)
        int witness = -1;            // the unlisted target triangle with that smallest gap at the last rebuild
                                     // (its position in TargetBvh::order)
                                     // (-1: none found); where the next rebuild's search starts
        std::vector<int> start;      // per triangle of the block: entries[start[i], start[i + 1])
        std::vector<Entry> entries;  // per triangle sorted by (gap, target)
    };

    // What the cache was built for; any change rebuilds it from scratch.
    const MeshScene* casting = nullptr;
    const MeshScene* target = nullptr;
    double lo = 0, hi = 0, margin = 0, farMargin = 0;

    TargetBvh bvh;
    int blockSize = 0;
    // Blocks: for part p (0 near, 1 far) and casting block r (triangles [r blockSize, (r + 1) blockSize) of the
    // Morton order), block p * rayBlocks + r, over depths [partLo[p], partHi[p]].
    int rayBlocks = 0, parts = 1;
    double partLo[2] = {0, 0}, partHi[2] = {0, 0};
    std::vector<SimTK::Vec3> hullLo_C, hullHi_C, centre_C;  // per block: bounds of its segment parts (C)
    std::vector<double> radius;                             // per block: segment parts within radius of centre_C
    SimTK::Vec3 allCentre_C{0};
    double allRadius = 0;

    bool classified = false;
    SimTK::Transform X_TC_classified;
    std::vector<Block> blocks;
    std::vector<Anchor> anchors;  // slots with users == 0 are free
    int firstFreeAnchor = 0;      // no slot below this index is free (a hint for claiming the lowest free slot)
    long long calls = 0;
    // Sum over the calls of the motion bound of every casting segment point from the previous call's pose, in
    // units of kStepUnit (each rounded up, so the sum is exact and an upper bound); the previous pose.
    static constexpr double kStepUnit = 1e-12;  // m
    long long stepSum = 0;
    bool haveLastPose = false;
    SimTK::Transform X_TC_last;
    int callAnchor = -1;  // anchor made in the current call, if any
    // The anchor predicted ahead in the current call, if any (the first block rebuilt ahead made it): shared by
    // every block rebuilt ahead in the call, whichever anchor it leaves, so that few anchors are alive and few
    // anchors' motion terms are computed per call (one per block rebuilt ahead before: DM seated extension 1.73 M
    // anchor updates, now 146 k; 3 % more rebuilds; 2 % fewer instructions).
    int callPredicted = -1;
    std::vector<int> leafScratch;
    std::vector<int> frontier, stack;  // rebuild scratch: a block's BVH frontier, a segment's descent stack
    std::vector<TargetBvh::ChildBoxes> frontierBoxes;  // rebuild scratch: the frontier's boxes two by two

    // Counters (diagnostics, not results): block list rebuilds and far/near classifications since construction;
    // near blocks and exact ray-triangle tests of the last call.
    long long blockRebuilds = 0, classifications = 0, predictedRebuilds = 0;
    // Work of the list rebuilds since construction (diagnostics): BVH box tests (frontiers' and segments'),
    // prism tests, gap bounds.
    long long nodeTests = 0, prismTests = 0, gapTests = 0;
    // Anchor motion terms computed, and near blocks shown valid with nothing to test by the accumulated bound
    // (Anchor::movedAt) without them, since construction (diagnostics).
    long long anchorUpdates = 0, boundSkips = 0;
    int lastNearBlocks = 0, lastExactTests = 0;

    // Forgets every list and classification (the next call is cold); the target BVH is kept.
    void forgetLists() { casting = nullptr; }
};

}  // namespace trochlea
