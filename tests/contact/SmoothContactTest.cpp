// RegionSummary::OverlapWeighted (the smooth contact): Hertz on a finely tessellated convex sphere, agreement
// with the deepest-point summary on a flat, and continuity of the force across a coarse, slightly noisy groove
// where the deepest-point summary jumps (its deepest triangle, normal and curvature switch between facets).
#include "contact/SphereMeshQuery.h"

#include "ContactTestMeshes.h"
#include "contact/HertzLaw.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace trochlea {
namespace {

using SimTK::Vec3;
constexpr double kEstar = 695.3e6;  // UHMWPE on CoCr

double regionForce(const ContactRegion& r, double R) {
    const RelativeRadii rr = sphereOnSurfaceRadii(R, r.kappa1, r.kappa2);
    return hertzEllipticForce(kEstar, rr.Rx, rr.Ry, r.depth);
}

// Sphere (R1 = 20 mm) on the outside of a sphere (R2 = 40 mm) tessellated at ~0.08 mm: Hertz with the relative
// radius R1 R2 / (R1 + R2). A face lies below the sphere by at most its circumradius^2 / (2 R2): cells of
// 0.08 x 0.079 mm give right triangles of circumradius 0.0566 mm, so 4.0e-8 m; the depth is within 4.1e-8 m, the
// force within (3/2) 4.1e-8 / depth plus 0.2 % for the fitted curvature, the normal within 1e-3 rad.
TEST(SmoothContact, SphereOnFineSphereMatchesHertz) {
    const double R1 = 0.02, R2 = 0.04;
    const MeshScene scene(test::spherePatch(R2, 0.15, 0.35, 100, 0.0, 0.6, 75));
    const double th = 0.251, ph = 0.301;
    const Vec3 u(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
    SphereQueryWorkspace ws;
    std::vector<ContactRegion> regions;
    for (double depth : {1e-5, 3e-5, 1e-4}) {
        const Vec3 c = (R1 + R2 - depth) * u;
        findSphereContacts(scene, c, R1, -u, -1, ws, regions, RegionSummary::OverlapWeighted);
        ASSERT_EQ(regions.size(), 1u) << depth;
        const ContactRegion& r = regions[0];
        EXPECT_NEAR(r.depth, depth, 4.1e-8) << depth;
        EXPECT_LT((r.normal_M - u).norm(), 1e-3) << depth;
        EXPECT_NEAR(r.kappa1 * R2, 1.0, 0.01);
        EXPECT_NEAR(r.kappa2 * R2, 1.0, 0.01);
        const double expected = hertzSphereForce(kEstar, R1 * R2 / (R1 + R2), depth);
        EXPECT_NEAR(regionForce(r, R1), expected, (1.5 * 4.1e-8 / depth + 0.002) * expected) << depth;
        EXPECT_NEAR((c - r.point_M).norm(), R1 - r.depth, 1e-12);
    }
}

TEST(SmoothContact, FlatPlaneAgreesWithDeepestPoint) {
    const MeshScene scene(test::flatGrid(0.02, 40));
    const double R = 0.02;
    SphereQueryWorkspace ws;
    std::vector<ContactRegion> smooth, deepest;
    for (double depth : {1e-5, 1e-4, 3e-4}) {
        const Vec3 c(0.00031, -0.00017, R - depth);
        findSphereContacts(scene, c, R, Vec3(0, 0, -1), std::cos(1.0), ws, smooth, RegionSummary::OverlapWeighted);
        findSphereContacts(scene, c, R, Vec3(0, 0, -1), std::cos(1.0), ws, deepest, RegionSummary::DeepestPoint);
        ASSERT_EQ(smooth.size(), 1u);
        ASSERT_EQ(deepest.size(), 1u);
        EXPECT_NEAR(smooth[0].depth, depth, 1e-15);
        EXPECT_NEAR((smooth[0].normal_M - Vec3(0, 0, 1)).norm(), 0.0, 1e-12);
        EXPECT_NEAR((smooth[0].point_M - deepest[0].point_M).norm(), 0.0, 1e-15);
        EXPECT_NEAR(regionForce(smooth[0], R), hertzSphereForce(kEstar, R, depth),
                    0.005 * hertzSphereForce(kEstar, R, depth));
    }
}

// A groove (Rg = 30 mm) faceted at ~1 mm with +-5 micrometre vertex noise (a scanned or exported STL): the sphere
// (R = 20 mm, 0.1 mm deep) slides 2 mm across it in 0.05 micrometre steps. A continuous force field changes per
// step by about |dF/dx| * step, i.e. (3/2) (F / depth) * 5e-8 m = 7.5e-4 F at most; the test allows 2e-3 F per
// step for the smooth summary. The deepest-point summary on the same path jumps by more than 1 % of F (its
// normal and curvature switch with the deepest triangle), which shows the check can fail.
TEST(SmoothContact, ForceIsContinuousAcrossANoisyFacetedGroove) {
    const double R = 0.02, Rg = 0.03, depth = 1e-4;
    TriangleMesh mesh = test::cylindricalGroove(Rg, 0.4, 24, 0.01, 20);
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
        const double h = std::sin(12.9898 * double(i) + 78.233) * 43758.5453;
        mesh.vertices[i][2] += 5e-6 * (2 * (h - std::floor(h)) - 1);
    }
    const MeshScene scene(mesh);
    SphereQueryWorkspace ws;
    std::vector<ContactRegion> regions;
    auto force = [&](double y, RegionSummary mode) {
        // At constant height: the depth grows from 0.1 mm at the bottom as the groove wall rises.
        findSphereContacts(scene, Vec3(0.0003, y, R - depth), R, Vec3(0, 0, -1), -1, ws, regions, mode);
        Vec3 f(0);
        for (const ContactRegion& r : regions) f += regionForce(r, R) * r.normal_M;
        return f;
    };
    for (RegionSummary mode : {RegionSummary::OverlapWeighted, RegionSummary::DeepestPoint}) {
        const double step = 5e-8;
        Vec3 prev = force(-1e-3, mode);
        double worst = 0, fmax = prev.norm();
        for (int k = 1; k <= 40000; ++k) {
            const Vec3 f = force(-1e-3 + k * step, mode);
            worst = std::max(worst, (f - prev).norm());
            fmax = std::max(fmax, f.norm());
            prev = f;
        }
        ASSERT_GT(fmax, 0);
        if (mode == RegionSummary::OverlapWeighted) {
            EXPECT_LT(worst, 2e-3 * fmax) << "smooth summary: largest change per step " << worst << " N of " << fmax;
        } else {
            EXPECT_GT(worst, 1e-2 * fmax) << "deepest point: largest change per step " << worst << " N of " << fmax;
        }
    }
}

}  // namespace
}  // namespace trochlea
