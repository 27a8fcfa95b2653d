// Tests of the cached exact ray cast (MeshMeshQueryCache): the gap bound is a lower bound of the true distance, a
// warm cache gives the same bits as a cold one over a sequence of poses with small steps and jumps, the margins do
// not change the result, and the result agrees with the independent Embree-ray reference on the built-in implant.
#include "contact/ElasticFoundationContact.h"
#include "contact/MeshMeshQuery.h"
#include "contact/MeshMeshQueryCache.h"

#include "ContactTestMeshes.h"
#include "bodies/ParametricFemoralComponent.h"
#include "bodies/ParametricTibialInsert.h"
#include "contact/ClosestPointTriangle.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <random>

namespace trochlea {
namespace {

using SimTK::Rotation;
using SimTK::Transform;
using SimTK::Vec3;

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool sameBits(const Vec3& a, const Vec3& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// A triangle with vertices drawn from u (a, b, c in turn) and its unit normal; false if nearly degenerate.
bool randomTriangle(std::mt19937& rng, std::uniform_real_distribution<double>& u, MeshScene::Triangle& T) {
    T.a = Vec3(u(rng), u(rng), u(rng));
    T.b = Vec3(u(rng), u(rng), u(rng));
    T.c = Vec3(u(rng), u(rng), u(rng));
    const Vec3 nn = SimTK::cross(T.b - T.a, T.c - T.a);
    if (nn.norm() < 1e-8) return false;
    T.n = nn / nn.norm();
    return true;
}

// The proof's key inequality: segmentTriangleGap <= the distance from every point of the segment to the triangle
// (sampled densely, distances by the exact closest point), and it is 0 when the segment crosses the triangle.
TEST(ElasticFoundationCache, GapIsALowerBoundOfTheSegmentTriangleDistance) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1e-3, 1e-3);
    int crossing = 0;
    for (int trial = 0; trial < 2000; ++trial) {
        MeshScene::Triangle T;
        if (!randomTriangle(rng, u, T)) continue;
        const RayTargetTriangle R = prepareRayTarget(T);
        const Vec3 o(u(rng), u(rng), u(rng));
        Vec3 dir(u(rng), u(rng), u(rng));
        dir /= dir.norm();
        const double lo = 0, hi = 2e-3;
        const double gap = segmentTriangleGap(R, o, dir, lo, hi);
        double minDist = SimTK::Infinity;
        for (int k = 0; k <= 2000; ++k) {
            const Vec3 p = o + (lo + (hi - lo) * k / 2000.0) * dir;
            Vec3 w;
            minDist = std::min(minDist, (closestPointOnTriangle(p, T.a, T.b, T.c, w) - p).norm());
        }
        ASSERT_GE(gap, 0.0);
        ASSERT_LE(gap, minDist + 1e-15) << trial;
        // The segment crosses the triangle's plane inside it (either side): the gap is zero.
        const double den = SimTK::dot(T.n, dir);
        if (std::abs(den) > 1e-3) {
            const double s = SimTK::dot(T.n, T.a - o) / den;
            const Vec3 p = o + s * dir;
            Vec3 w;
            if (s > lo && s < hi && (closestPointOnTriangle(p, T.a, T.b, T.c, w) - p).norm() < 1e-12) {
                EXPECT_LE(gap, 1e-15) << trial;
                ++crossing;
            }
        }
    }
    EXPECT_GT(crossing, 20);  // the crossing branch was exercised
}

// segmentTriangleGap finds the smallest value over [lo, hi] of G(s), the largest of its five lines (plane distance
// both ways, three edge distances), by where the rising and falling lines cross. Checked against the minimum taken
// the long way: G at both ends and at every crossing of two of the lines inside the range. Segments that pass
// beside, through and far from triangles, parallel to their planes or to an edge, and ranges that do and do not
// contain the crossing.
TEST(ElasticFoundationCache, GapIsTheSmallestValueOfTheLargestLine) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1e-3, 1e-3);
    int interior = 0, atEnd = 0;
    for (int trial = 0; trial < 20000; ++trial) {
        MeshScene::Triangle T;
        if (!randomTriangle(rng, u, T)) continue;
        const RayTargetTriangle R = prepareRayTarget(T);
        const Vec3 o(u(rng), u(rng), u(rng));
        Vec3 dir(u(rng), u(rng), u(rng));
        if (trial % 5 == 1) dir -= SimTK::dot(dir, T.n) * T.n;  // parallel to the plane
        if (trial % 5 == 2) dir = T.b - T.a;                     // parallel to an edge
        dir /= dir.norm();
        const double lo = trial % 3 == 0 ? 0.0 : 1e-3 * (trial % 7) / 7.0, hi = lo + 2e-3 * (1 + trial % 4) / 4.0;
        double alpha[5], beta[5];
        alpha[0] = SimTK::dot(R.n, o - R.a);
        beta[0] = SimTK::dot(R.n, dir);
        alpha[1] = -alpha[0];
        beta[1] = -beta[0];
        for (int i = 0; i < 3; ++i) {
            alpha[2 + i] = SimTK::dot(R.u[i], o) - R.w[i];
            beta[2 + i] = SimTK::dot(R.u[i], dir);
        }
        const auto G = [&](double s) {
            double g = alpha[0] + beta[0] * s;
            for (int j = 1; j < 5; ++j) g = std::max(g, alpha[j] + beta[j] * s);
            return g;
        };
        double best = std::min(G(lo), G(hi));
        bool inside = false;
        for (int j = 0; j < 5; ++j) {
            for (int l = j + 1; l < 5; ++l) {
                if (beta[j] == beta[l]) continue;
                const double s = (alpha[l] - alpha[j]) / (beta[j] - beta[l]);
                if (s > lo && s < hi && G(s) < best) {
                    best = G(s);
                    inside = true;
                }
            }
        }
        best = std::max(0.0, best);
        const double gap = segmentTriangleGap(R, o, dir, lo, hi);
        ASSERT_NEAR(gap, best, 1e-18 + 1e-12 * best) << trial;
        ++(inside ? interior : atEnd);
    }
    EXPECT_GT(interior, 1000);  // both kinds of minimum were exercised
    EXPECT_GT(atEnd, 1000);
}

// The target BVH (split at the median of the centres along the longest axis): every triangle in exactly one
// leaf, each leaf's box contains its triangles' vertices, each inner node's box contains its children's, and the
// halves are spatially separated along the split axis (no centre of the left half beyond one of the right).
TEST(ElasticFoundationCache, TargetBvhCoversEveryTriangleOnceInNestedBoxes) {
    const MeshScene scene(makeFemoralComponent(FemoralComponentParams()));
    MeshCullData cull;
    prepareCullData(scene, true, cull);
    TargetBvh bvh;
    bvh.build(scene, cull.order);
    std::vector<int> seen(scene.triangleCount(), 0);
    auto inside = [](const Vec3& p, const Vec3& lo, const Vec3& hi) {
        for (int k = 0; k < 3; ++k) {
            if (p[k] < lo[k] || p[k] > hi[k]) return false;
        }
        return true;
    };
    for (const TargetBvh::Node& node : bvh.nodes) {
        if (node.count > 0) {
            for (int j = node.first; j < node.first + node.count; ++j) {
                const MeshScene::Triangle& T = scene.triangle(bvh.order[j]);
                ++seen[bvh.order[j]];
                for (const Vec3* v : {&T.a, &T.b, &T.c}) ASSERT_TRUE(inside(*v, node.lo, node.hi));
            }
            continue;
        }
        const TargetBvh::Node& left = *(&node + 1);
        const TargetBvh::Node& right = bvh.nodes[node.right];
        for (const TargetBvh::Node* child : {&left, &right}) {
            ASSERT_TRUE(inside(child->lo, node.lo, node.hi));
            ASSERT_TRUE(inside(child->hi, node.lo, node.hi));
        }
    }
    for (int t = 0; t < scene.triangleCount(); ++t) ASSERT_EQ(seen[t], 1) << t;
    // The root's split: the largest centre coordinate of the left half along the longest axis is at most the
    // smallest of the right half.
    const TargetBvh::Node& root = bvh.nodes[0];
    ASSERT_EQ(root.count, 0);
    const int half = scene.triangleCount() / 2;
    Vec3 clo(SimTK::Infinity), chi(-SimTK::Infinity);
    auto centre = [&](int t) { return (scene.triangle(t).a + scene.triangle(t).b + scene.triangle(t).c) / 3.0; };
    for (int t = 0; t < scene.triangleCount(); ++t) {
        for (int k = 0; k < 3; ++k) {
            clo[k] = std::min(clo[k], centre(t)[k]);
            chi[k] = std::max(chi[k], centre(t)[k]);
        }
    }
    const Vec3 ext = chi - clo;
    const int axis = ext[0] >= ext[1] && ext[0] >= ext[2] ? 0 : (ext[1] >= ext[2] ? 1 : 2);
    double leftMax = -SimTK::Infinity, rightMin = SimTK::Infinity;
    for (int j = 0; j < half; ++j) leftMax = std::max(leftMax, centre(bvh.order[j])[axis]);
    for (int j = half; j < scene.triangleCount(); ++j) rightMin = std::min(rightMin, centre(bvh.order[j])[axis]);
    EXPECT_LE(leftMax, rightMin);
}

// The built-in femoral component (target) and insert (casting), the insert 0.5 mm above the femur's lowest vertex.
struct Implant {
    std::shared_ptr<const MeshScene> femur, insert;
    Vec3 nominal;
};
const Implant& implant() {
    static const Implant c = [] {
        Implant c;
        const TriangleMesh femur = makeFemoralComponent(FemoralComponentParams());
        Vec3 low(0, SimTK::Infinity, 0);
        for (const Vec3& v : femur.vertices) {
            if (v[1] < low[1]) low = v;
        }
        c.femur = std::make_shared<const MeshScene>(femur);
        c.insert = std::make_shared<const MeshScene>(makeTibialInsert(TibialInsertParams()));
        c.nominal = Vec3(low[0], low[1] + 5e-4, 0);
        return c;
    }();
    return c;
}

// Poses of the insert: 1 um steps, 30 um / 0.1 deg steps, jumps of 3 mm and 8 deg, a jump out of contact (and
// far away) and back, and a return to the first pose.
std::vector<Transform> poseSequence(const Vec3& p0) {
    std::vector<Transform> out;
    auto pose = [&](double ax, double ay, double az, const Vec3& dp) {
        return Transform(Rotation(SimTK::BodyRotationSequence, ax, SimTK::XAxis, ay, SimTK::YAxis, az, SimTK::ZAxis),
                         p0 + dp);
    };
    for (int k = 0; k < 6; ++k) out.push_back(pose(0, 0, 0, Vec3(1e-6 * k, -0.5e-6 * k, 0.3e-6 * k)));
    for (int k = 0; k < 8; ++k) {
        out.push_back(pose(0.0017 * k, -0.001 * k, 0.0017 * std::sin(k), Vec3(3e-5 * k, -1e-5 * k, 2e-5 * k)));
    }
    out.push_back(pose(0.14, 0.05, -0.1, Vec3(0.003, -0.0002, -0.002)));   // jump
    out.push_back(pose(0.14, 0.05, -0.1, Vec3(0.003, -0.00021, -0.002)));  // small step after it
    out.push_back(pose(0, 0, 0, Vec3(0, 0.01, 0)));                        // out of contact, 10 mm up
    out.push_back(pose(0, 0, 0, Vec3(0, 0.2, 0)));                         // far away
    out.push_back(pose(-0.05, 0.02, 0.03, Vec3(-0.001, -0.0003, 0.001)));  // back, deeper
    out.push_back(out.front());
    return out;
}

void expectSameOverlaps(const MeshOverlapWorkspace& a, const MeshOverlapWorkspace& b, int pose) {
    ASSERT_EQ(a.overlaps.size(), b.overlaps.size()) << "pose " << pose;
    for (std::size_t i = 0; i < a.overlaps.size(); ++i) {
        const TriangleOverlap &x = a.overlaps[i], &y = b.overlaps[i];
        ASSERT_EQ(x.casting_triangle, y.casting_triangle) << "pose " << pose;
        ASSERT_EQ(x.target_triangle, y.target_triangle) << "pose " << pose;
        ASSERT_TRUE(sameBits(x.depth, y.depth)) << "pose " << pose;
        ASSERT_TRUE(sameBits(x.hit_point_T, y.hit_point_T)) << "pose " << pose;
    }
}

void expectSameResult(const EfContactResult& a, const EfContactResult& b, int pose) {
    using Member = EfCompartment EfContactResult::*;
    for (Member c : {&EfContactResult::total, &EfContactResult::medial, &EfContactResult::lateral}) {
        const EfCompartment& x = a.*c;
        const EfCompartment& y = b.*c;
        EXPECT_TRUE(sameBits(x.force, y.force)) << "pose " << pose;
        EXPECT_TRUE(sameBits(x.moment, y.moment)) << "pose " << pose;
        EXPECT_TRUE(sameBits(x.load_N, y.load_N)) << "pose " << pose;
        EXPECT_EQ(std::memcmp(&x.centre_of_pressure, &y.centre_of_pressure, sizeof(Vec3)), 0) << "pose " << pose;
        EXPECT_EQ(x.triangles, y.triangles) << "pose " << pose;
    }
    EXPECT_TRUE(sameBits(a.energy, b.energy)) << "pose " << pose;
}

// Warm (one workspace through the whole sequence) == cold (a fresh workspace per pose), bit for bit; also with
// tiny and large margins (which change how often lists are rebuilt and how long they are, never the answer).
TEST(ElasticFoundationCache, WarmEqualsColdBitForBitOverPosesWithJumps) {
    const Implant& c = implant();
    const std::vector<Transform> poses = poseSequence(c.nominal);
    ElasticFoundationOptions base;
    ElasticFoundationOptions tiny = base, large = base;
    tiny.cache_margin = 2e-6;
    tiny.far_margin = 1e-5;
    large.cache_margin = 1.5e-3;
    large.far_margin = 6e-3;
    MeshOverlapWorkspace warm, warmTiny, warmLarge;
    EfContactResult rWarm, rTiny, rLarge;
    int inContact = 0;
    for (int k = 0; k < static_cast<int>(poses.size()); ++k) {
        MeshOverlapWorkspace cold;
        EfContactResult rCold;
        evaluateElasticFoundation(*c.insert, *c.femur, poses[k], Transform(), base, cold, rCold);
        evaluateElasticFoundation(*c.insert, *c.femur, poses[k], Transform(), base, warm, rWarm);
        evaluateElasticFoundation(*c.insert, *c.femur, poses[k], Transform(), tiny, warmTiny, rTiny);
        evaluateElasticFoundation(*c.insert, *c.femur, poses[k], Transform(), large, warmLarge, rLarge);
        expectSameOverlaps(warm, cold, k);
        expectSameOverlaps(warmTiny, cold, k);
        expectSameOverlaps(warmLarge, cold, k);
        expectSameResult(rWarm, rCold, k);
        expectSameResult(rTiny, rCold, k);
        expectSameResult(rLarge, rCold, k);
        for (int t = 0; t < c.insert->triangleCount(); ++t) {
            ASSERT_TRUE(sameBits(warm.depth[t], cold.depth[t])) << k;
            ASSERT_TRUE(sameBits(rWarm.pressure[t], rCold.pressure[t])) << k;
        }
        if (!rCold.triangles.empty()) ++inContact;
    }
    EXPECT_GE(inContact, static_cast<int>(poses.size()) - 2);  // only the two poses lifted off are out of contact
    // The warm caches did reuse lists (fewer rebuilds than a cold start per pose) and did rebuild on the jumps.
    EXPECT_GT(warm.cache.blockRebuilds, 0);
    EXPECT_GT(warm.cache.classifications, 1);
    // ... and some rebuilds anchored ahead of the pose (MeshMeshQueryCache.h), so those are checked too.
    EXPECT_GT(warm.cache.predictedRebuilds + warmTiny.cache.predictedRebuilds, 0);
    std::printf("block rebuilds over %zu poses: margin 0.3 mm %lld, 2 um %lld, 1.5 mm %lld; classifications %lld; "
                "anchored ahead %lld, %lld, %lld\n",
                poses.size(), warm.cache.blockRebuilds, warmTiny.cache.blockRebuilds,
                warmLarge.cache.blockRebuilds, warm.cache.classifications, warm.cache.predictedRebuilds,
                warmTiny.cache.predictedRebuilds, warmLarge.cache.predictedRebuilds);
}

// A block with no candidates is rebuilt with a search out to the far margin and then keeps its (empty) lists while
// its segments move by less than the smallest gap it found (MeshMeshQueryCache.h). Warm == cold bit for bit while
// the insert slides into contact from 2 mm clear in small steps (so that blocks come near while their extended
// validity runs), and no list is rebuilt while the insert moves away from the femur by less than its clearance.
TEST(ElasticFoundationCache, ClearBlocksStayValidWhileClearAndWarmEqualsColdSlidingIntoContact) {
    const Implant& c = implant();
    ElasticFoundationOptions opt;  // margin 0.3 mm, far margin 2 mm
    auto pose = [&](double down, double forward, double angle) {
        return Transform(Rotation(angle, SimTK::ZAxis), c.nominal + Vec3(forward, -down, 0));
    };
    MeshOverlapWorkspace warm;
    EfContactResult rWarm;
    int inContact = 0;
    // From 2.5 mm below the nominal pose (2 mm clear of the femur's lowest vertex) to the nominal one (0.5 mm
    // overlap) in 60 steps, sliding 2.4 mm forward and turning 3 deg on the way.
    for (int k = 0; k <= 60; ++k) {
        const double f = k / 60.0;
        const Transform X = pose(2.5e-3 * (1 - f), 2.4e-3 * f, SimTK::convertDegreesToRadians(3.0) * f);
        MeshOverlapWorkspace cold;
        EfContactResult rCold;
        evaluateElasticFoundation(*c.insert, *c.femur, X, Transform(), opt, cold, rCold);
        evaluateElasticFoundation(*c.insert, *c.femur, X, Transform(), opt, warm, rWarm);
        expectSameOverlaps(warm, cold, k);
        expectSameResult(rWarm, rCold, k);
        if (!rCold.triangles.empty()) ++inContact;
    }
    EXPECT_GE(inContact, 10);
    EXPECT_LE(inContact, 55);  // the approach started clear

    // Moving away: 1 mm clear, then 0.6 mm farther (the near blocks, all without candidates, are rebuilt with the
    // far search and find gaps of about 1.6 mm or more), then 1 mm farther in 0.1 mm steps. With lists valid for
    // one margin (0.3 mm), as before this search, most near blocks would be rebuilt on the way (221 rebuilds of
    // 184 near blocks, measured with the search disabled); here only blocks with a nearer triangle are (32).
    MeshOverlapWorkspace away;
    EfContactResult rAway;
    evaluateElasticFoundation(*c.insert, *c.femur, pose(1.5e-3, 0, 0), Transform(), opt, away, rAway);
    evaluateElasticFoundation(*c.insert, *c.femur, pose(2.1e-3, 0, 0), Transform(), opt, away, rAway);
    const long long rebuilt = away.cache.blockRebuilds;
    const int nearBlocks = away.cache.lastNearBlocks;
    EXPECT_GT(nearBlocks, 50);
    for (int k = 1; k <= 10; ++k) {
        evaluateElasticFoundation(*c.insert, *c.femur, pose(2.1e-3 + 1e-4 * k, 0, 0), Transform(), opt, away, rAway);
        EXPECT_TRUE(away.overlaps.empty());
    }
    const long long retreatRebuilds = away.cache.blockRebuilds - rebuilt;
    std::printf("near blocks %d; list rebuilds while moving 1 mm away from 1.6 mm clear: %lld\n", nearBlocks,
                retreatRebuilds);
    EXPECT_LT(retreatRebuilds, nearBlocks / 4);
    EXPECT_EQ(away.cache.classifications, 1);
}

// Every casting ray against every target triangle (exactRayHit; the nearest accepted hit, ties to the lower target
// index): the answer the cache must reproduce bit for bit, computed without BVH, lists or margins.
struct BruteHit {
    int target = -1;
    double depth = 0;
};
std::vector<BruteHit> bruteForceCast(const MeshScene& target, const MeshCullData& cd, const Transform& X_TC,
                                     double lo, double hi) {
    std::vector<RayTargetTriangle> tri(target.triangleCount());
    for (int k = 0; k < target.triangleCount(); ++k) tri[k] = prepareRayTarget(target.triangle(k));
    const RigidMap map_TC(X_TC);
    std::vector<BruteHit> out(cd.order.size());
    for (std::size_t i = 0; i < cd.order.size(); ++i) {
        if (cd.normalOrdered_M[i] == Vec3(0)) continue;
        const Vec3 o = map_TC.apply(cd.centreOrdered_M[i]), dir = -map_TC.rotate(cd.normalOrdered_M[i]);
        for (int k = 0; k < target.triangleCount(); ++k) {
            double d;
            if (!exactRayHit(tri[k], o, dir, lo, hi, d)) continue;
            if (out[i].target < 0 || d < out[i].depth) out[i] = {k, d};  // k ascending: ties keep the lower
        }
    }
    return out;
}

// Rays longer than the split depth (MeshMeshQueryCache.h: each segment is cut at 5 mm into a near and a far part
// with their own lists): with max_proximity 20 mm (as in DM.osim) and the insert pushed 7 mm into the femur, rays
// hit on both sides of the split. Along a sliding, turning sequence the warm cache equals a cold one bit for bit,
// and at three of the poses both equal the brute-force cast over all target triangles.
TEST(ElasticFoundationCache, SplitSegmentsWarmEqualsColdAndBruteForceWithHitsBeyondTheSplit) {
    const Implant& c = implant();
    MeshOverlapOptions opt;
    opt.min_proximity = 0;
    opt.max_proximity = 0.02;
    auto pose = [&](int k) {
        return Transform(Rotation(SimTK::BodyRotationSequence, 0.004 * k, SimTK::XAxis, -0.002 * k, SimTK::YAxis,
                                  0.003 * k, SimTK::ZAxis),
                         c.nominal + Vec3(2e-4 * k, 7e-3 - 1e-4 * k, -1.5e-4 * k));
    };
    MeshOverlapWorkspace warm;
    int nearHits = 0, farHits = 0;
    for (int k = 0; k <= 16; ++k) {
        MeshOverlapWorkspace cold;
        findMeshOverlaps(*c.insert, *c.femur, pose(k), opt, cold);
        findMeshOverlaps(*c.insert, *c.femur, pose(k), opt, warm);
        expectSameOverlaps(warm, cold, k);
        for (const TriangleOverlap& ov : cold.overlaps) ++(ov.depth > 5e-3 ? farHits : nearHits);
        if (k % 8 != 0) continue;
        const std::vector<BruteHit> brute = bruteForceCast(*c.femur, warm.casting, pose(k), opt.min_proximity,
                                                           opt.max_proximity);
        std::size_t hits = 0;
        for (const BruteHit& h : brute) hits += h.target >= 0;
        ASSERT_EQ(warm.overlaps.size(), hits) << "pose " << k;
        for (const TriangleOverlap& ov : warm.overlaps) {
            const BruteHit& h = brute[ov.casting_position];
            ASSERT_EQ(ov.target_triangle, h.target) << "pose " << k;
            ASSERT_TRUE(sameBits(ov.depth, h.depth)) << "pose " << k;
        }
    }
    std::printf("hits over 17 poses: %d within 5 mm, %d deeper; block rebuilds %lld\n", nearHits, farHits,
                warm.cache.blockRebuilds);
    EXPECT_GT(farHits, 1000);
    EXPECT_GT(nearHits, 1000);
    EXPECT_EQ(warm.cache.parts, 2);
}

// A near block skips its anchor's motion terms when the anchor's last computed motion plus the whole casting mesh's
// motion bounds of the calls since show it valid with nothing to test (Anchor::movedAt, MeshRayCache::stepSum).
// Solver-like calls: at each step of a slide from 0.6 mm clear into 0.2 mm overlap (0.3 mm forward, 0.5 deg turn:
// less than the far margin in all, so no reclassification refreshes the anchors), the step's pose and four
// perturbations of 2 um and 2e-5 rad around it, as a finite-difference Jacobian. Warm == cold bit for bit at
// every call, and the bound did decide for some blocks.
TEST(ElasticFoundationCache, AccumulatedAnchorBoundWarmEqualsColdOverSolverLikeCalls) {
    const Implant& c = implant();
    ElasticFoundationOptions opt;
    MeshOverlapWorkspace warm;
    EfContactResult rWarm;
    int calls = 0, inContact = 0;
    for (int k = 0; k <= 24; ++k) {
        const double f = k / 24.0;
        const Vec3 p = c.nominal + Vec3(0.3e-3 * f, -1.1e-3 + 0.8e-3 * f, 0);
        const double turn = SimTK::convertDegreesToRadians(0.5) * f;
        for (int j = 0; j < 5; ++j) {
            const double h = j == 0 ? 0 : (j % 2 ? 1 : -1);
            const Transform X(Rotation(turn + (j > 2 ? 2e-5 * h : 0), SimTK::ZAxis),
                              p + Vec3(j <= 2 ? 2e-6 * h : 0, j > 2 ? 2e-6 * h : 0, 0));
            MeshOverlapWorkspace cold;
            EfContactResult rCold;
            evaluateElasticFoundation(*c.insert, *c.femur, X, Transform(), opt, cold, rCold);
            evaluateElasticFoundation(*c.insert, *c.femur, X, Transform(), opt, warm, rWarm);
            expectSameOverlaps(warm, cold, calls);
            expectSameResult(rWarm, rCold, calls);
            ++calls;
            if (!rCold.triangles.empty()) ++inContact;
        }
    }
    std::printf("%d calls (%d in contact): anchor motion terms computed %lld times, blocks decided by the "
                "accumulated bound %lld, block rebuilds %lld\n",
                calls, inContact, warm.cache.anchorUpdates, warm.cache.boundSkips, warm.cache.blockRebuilds);
    EXPECT_GE(inContact, 20);
    EXPECT_LE(inContact, calls - 20);  // the slide started clear
    EXPECT_EQ(warm.cache.classifications, 1);
    EXPECT_GT(warm.cache.boundSkips, 1000);
}

// The distance from the segment o + s dir, s in [lo, hi], to triangle T (convex in s: golden-section search on the
// exact closest point, to ~1e-15 m).
double segmentTriangleDistance(const MeshScene::Triangle& T, const Vec3& o, const Vec3& dir, double lo, double hi) {
    auto dist = [&](double s) {
        const Vec3 p = o + s * dir;
        Vec3 w;
        return (closestPointOnTriangle(p, T.a, T.b, T.c, w) - p).norm();
    };
    const double g = 0.5 * (std::sqrt(5.0) - 1);
    double a = lo, b = hi;
    double x1 = b - g * (b - a), x2 = a + g * (b - a), f1 = dist(x1), f2 = dist(x2);
    for (int it = 0; it < 80; ++it) {
        if (f1 < f2) {
            b = x2;
            x2 = x1;
            f2 = f1;
            x1 = b - g * (b - a);
            f1 = dist(x1);
        } else {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + g * (b - a);
            f2 = dist(x2);
        }
    }
    return std::min({f1, f2, dist(lo), dist(hi)});
}

// What makes a block's lists valid (MeshMeshQueryCache.h): every target triangle left out of them is at least
// validFor from each of the block's segments at its anchor pose. Checked by brute force over all target triangles
// for every near block without entries (validFor from the search beyond the margin, which starts at the last
// rebuild's nearest unlisted triangle, Block::witness) at two poses of a slide into contact from 2 mm clear;
// where a block has a witness and validFor is above the margin, validFor is the witness's gap (less kSlack).
TEST(ElasticFoundationCache, ClearBlocksAreAtLeastValidForFromEveryTargetTriangle) {
    const Implant& c = implant();
    ElasticFoundationOptions opt;
    const int nt = c.femur->triangleCount();
    std::vector<RayTargetTriangle> tri(nt);
    std::vector<Vec3> boxLo(nt), boxHi(nt);
    for (int k = 0; k < nt; ++k) {
        const MeshScene::Triangle& T = c.femur->triangle(k);
        tri[k] = prepareRayTarget(T);
        for (int d = 0; d < 3; ++d) {
            boxLo[k][d] = std::min({T.a[d], T.b[d], T.c[d]});
            boxHi[k][d] = std::max({T.a[d], T.b[d], T.c[d]});
        }
    }
    MeshOverlapWorkspace warm;
    EfContactResult r;
    int checked = 0, byWitness = 0, closeCalls = 0;
    for (int k = 0; k <= 40; ++k) {
        const double f = k / 40.0;
        const Transform X(Rotation(SimTK::convertDegreesToRadians(3.0) * f, SimTK::ZAxis),
                          c.nominal + Vec3(2.4e-3 * f, -2.5e-3 * (1 - f), 0));
        evaluateElasticFoundation(*c.insert, *c.femur, X, Transform(), opt, warm, r);
        if (k != 15 && k != 35) continue;
        const MeshRayCache& cache = warm.cache;
        const MeshCullData& cd = warm.casting;
        for (int b = 0; b < static_cast<int>(cache.blocks.size()); ++b) {
            const MeshRayCache::Block& blk = cache.blocks[b];
            if (!blk.near || !blk.entries.empty()) continue;
            const RigidMap map_TC(cache.anchors[blk.anchor].X_TC);
            const int part = b / cache.rayBlocks;
            const int begin = (b % cache.rayBlocks) * cache.blockSize;
            const int end = std::min(static_cast<int>(cd.order.size()), begin + cache.blockSize);
            bool witnessGives = false;  // validFor is the witness's gap to one of the segments, less kSlack
            for (int i = begin; i < end; ++i) {
                if (cd.normalOrdered_M[i] == Vec3(0)) continue;
                const Vec3 o = map_TC.apply(cd.centreOrdered_M[i]), dir = -map_TC.rotate(cd.normalOrdered_M[i]);
                const double sLo = cache.partLo[part], sHi = cache.partHi[part];
                if (blk.witness >= 0) {
                    const double gap = segmentTriangleGap(tri[cache.bvh.order[blk.witness]], o, dir, sLo, sHi);
                    if (std::abs(gap - 1e-10 - blk.validFor) < 1e-15) witnessGives = true;
                }
                Vec3 segLo, segHi;  // the segment's bounds: their distance to a triangle's box is a lower bound
                for (int d = 0; d < 3; ++d) {
                    segLo[d] = std::min(o[d] + sLo * dir[d], o[d] + sHi * dir[d]);
                    segHi[d] = std::max(o[d] + sLo * dir[d], o[d] + sHi * dir[d]);
                }
                for (int t = 0; t < nt; ++t) {
                    if (tri[t].n == Vec3(0)) continue;
                    double boxGap2 = 0;
                    for (int d = 0; d < 3; ++d) {
                        const double e = std::max({0.0, boxLo[t][d] - segHi[d], segLo[d] - boxHi[t][d]});
                        boxGap2 += e * e;
                    }
                    if (boxGap2 >= blk.validFor * blk.validFor) continue;
                    const double gap = segmentTriangleGap(tri[t], o, dir, sLo, sHi);
                    if (gap >= blk.validFor) continue;  // the gap is a lower bound of the distance
                    ++closeCalls;
                    ASSERT_GE(segmentTriangleDistance(c.femur->triangle(t), o, dir, sLo, sHi), blk.validFor)
                        << "pose " << k << " block " << b << " triangle " << t;
                }
            }
            ++checked;
            if (blk.witness >= 0 && blk.validFor > opt.cache_margin + 1e-9) {
                EXPECT_TRUE(witnessGives) << "pose " << k << " block " << b;
                ++byWitness;
            }
        }
    }
    std::printf("clear near blocks checked %d (validFor from a witness: %d), triangles within validFor "
                "by box and gap bound (distance computed): %d\n", checked, byWitness, closeCalls);
    EXPECT_GT(checked, 100);
    EXPECT_GT(byWitness, 50);
}

// The cached exact cast against the Embree-ray reference (float ray traversal choosing the hit triangle, depth
// recomputed in double): the same casting triangles in contact up to rays that graze an edge, the same depths
// where both hit the same triangle, and totals within 1e-4.
TEST(ElasticFoundationCache, AgreesWithEmbreeReference) {
    const Implant& c = implant();
    const std::vector<Transform> poses = poseSequence(c.nominal);
    ElasticFoundationOptions cached, embree;
    embree.overlap_method = MeshOverlapMethod::EmbreeRays;
    MeshOverlapWorkspace wc, we;
    EfContactResult rc, re;
    int compared = 0;
    for (int k = 0; k < static_cast<int>(poses.size()); ++k) {
        evaluateElasticFoundation(*c.insert, *c.femur, poses[k], Transform(), cached, wc, rc);
        evaluateElasticFoundation(*c.insert, *c.femur, poses[k], Transform(), embree, we, re);
        int differ = 0, same = 0;
        for (int t = 0; t < c.insert->triangleCount(); ++t) {
            if ((wc.depth[t] > 0) != (we.depth[t] > 0)) ++differ;
            if (wc.depth[t] > 0 && we.depth[t] > 0) {
                ++same;
                ASSERT_NEAR(wc.depth[t], we.depth[t], 1e-9) << "pose " << k << " triangle " << t;
            }
        }
        EXPECT_LE(differ, 1 + same / 500) << "pose " << k;
        if (re.total.load_N > 0) {
            ++compared;
            EXPECT_NEAR(rc.total.load_N, re.total.load_N, 1e-4 * re.total.load_N) << "pose " << k;
            EXPECT_NEAR((rc.total.force - re.total.force).norm(), 0.0, 1e-4 * re.total.load_N) << "pose " << k;
        } else {
            EXPECT_EQ(rc.total.load_N, 0.0);
        }
    }
    EXPECT_GE(compared, 15);
}

}  // namespace
}  // namespace trochlea
