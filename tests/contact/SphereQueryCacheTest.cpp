// Tests of findSphereContacts' candidate cache and repeat check: along a path of small steps and jumps, a warm
// workspace (default margin, and a wide margin that serves most queries from the cache), also when asked the same
// query twice, gives the same bits as a fresh workspace per query, in both region summaries, with and without a
// cap limit, on a V-groove (two regions) and a dome patch.
#include "contact/SphereMeshQuery.h"

#include "ContactTestMeshes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

namespace trochlea {
namespace {

using SimTK::Vec3;
constexpr double kPi = 3.14159265358979323846;

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool sameBits(const Vec3& a, const Vec3& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expectSameRegions(const std::vector<ContactRegion>& cold, const std::vector<ContactRegion>& warm, int step) {
    ASSERT_EQ(cold.size(), warm.size()) << "step " << step;
    for (std::size_t r = 0; r < cold.size(); ++r) {
        const ContactRegion& a = cold[r];
        const ContactRegion& b = warm[r];
        EXPECT_TRUE(sameBits(a.point_M, b.point_M)) << "step " << step;
        EXPECT_TRUE(sameBits(a.normal_M, b.normal_M)) << "step " << step;
        EXPECT_TRUE(sameBits(a.depth, b.depth)) << "step " << step;
        EXPECT_TRUE(sameBits(a.kappa1, b.kappa1)) << "step " << step;
        EXPECT_TRUE(sameBits(a.kappa2, b.kappa2)) << "step " << step;
        EXPECT_TRUE(sameBits(a.dir1_M, b.dir1_M)) << "step " << step;
        EXPECT_EQ(a.triangle_count, b.triangle_count) << "step " << step;
        EXPECT_EQ(a.deepest_triangle, b.deepest_triangle) << "step " << step;
    }
}

// Centres near `start`: mostly steps of up to 20 um (inside the default margin's reuse), every 25th a jump of up
// to 1.5 mm, with depth varying so that triangles enter and leave the ball.
std::vector<Vec3> wanderingPath(const Vec3& start, const Vec3& inward, int n, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> step(-20e-6, 20e-6), jump(-1.5e-3, 1.5e-3), depth(-40e-6, 60e-6);
    std::vector<Vec3> path;
    Vec3 c = start;
    for (int k = 0; k < n; ++k) {
        if (k % 25 == 24) c = start + Vec3(jump(rng), jump(rng), 0) + depth(rng) * inward;
        else c += Vec3(step(rng), step(rng), 0.3 * step(rng));
        path.push_back(c);
    }
    return path;
}

void checkWarmEqualsCold(const MeshScene& scene, const std::vector<Vec3>& path, double R, const Vec3& capAxis,
                         double capCos, bool expectTwoRegions) {
    for (const RegionSummary summary : {RegionSummary::DeepestPoint, RegionSummary::OverlapWeighted}) {
        SphereQueryWorkspace warm, wide;
        wide.candidate_margin = 2e-3;
        std::vector<ContactRegion> cold, w, wd;
        int inContact = 0, multiRegion = 0;
        for (int k = 0; k < static_cast<int>(path.size()); ++k) {
            SphereQueryWorkspace fresh;
            findSphereContacts(scene, path[k], R, capAxis, capCos, fresh, cold, summary);
            findSphereContacts(scene, path[k], R, capAxis, capCos, warm, w, summary);
            findSphereContacts(scene, path[k], R, capAxis, capCos, wide, wd, summary);
            expectSameRegions(cold, w, k);
            findSphereContacts(scene, path[k], R, capAxis, capCos, warm, w, summary);  // a repeat
            expectSameRegions(cold, w, k);
            expectSameRegions(cold, wd, k);
            inContact += !cold.empty();
            multiRegion += cold.size() > 1;
        }
        // The path must exercise the cache and the contact, or the comparison proves nothing.
        EXPECT_GT(warm.cached_queries, static_cast<long>(path.size() / 2));
        EXPECT_GT(wide.cached_queries, static_cast<long>(path.size() * 9 / 10));
        EXPECT_EQ(warm.repeated_queries, static_cast<long>(path.size()));
        EXPECT_EQ(wide.repeated_queries, 0);
        EXPECT_GT(inContact, static_cast<int>(path.size() / 2));
        if (expectTwoRegions) {
            EXPECT_GT(multiRegion, 0);
        }
    }
}

TEST(SphereQueryCache, WarmEqualsColdOnAVGroove) {
    const MeshScene scene(test::vGroove(kPi / 6, 0.01, 40, 0.02, 80));
    const double R = 0.02;
    const Vec3 start(0.0002, 1e-4, (R - 1e-4) / std::cos(kPi / 6));
    const std::vector<Vec3> path = wanderingPath(start, Vec3(0, 0, -1), 400, 11);
    checkWarmEqualsCold(scene, path, R, Vec3(0, 0, -1), -1, true);
    checkWarmEqualsCold(scene, path, R, Vec3(0, 0, -1), std::cos(35 * kPi / 180), true);
}

TEST(SphereQueryCache, WarmEqualsColdOnADome) {
    // Convex dome (radius 30 mm) under a 12 mm sphere pressed onto its top (+z).
    const MeshScene scene(test::spherePatch(0.03, 0, 0.5, 30, -kPi, kPi, 90));
    const double R = 0.012;
    const Vec3 start(0, 0, 0.03 + R - 50e-6);
    const std::vector<Vec3> path = wanderingPath(start, Vec3(0, 0, -1), 400, 5);
    checkWarmEqualsCold(scene, path, R, Vec3(0, 0, -1), std::cos(60 * kPi / 180), false);
}

}  // namespace
}  // namespace trochlea
