// Tests of the elastic foundation's free-edge taper: the target's free boundary (MeshScene), the weight against
// its closed form on a flat grid, and a flat indenter sliding off a target plate's free edge (continuous force,
// the closed-form linear-law value while every ray hits w = 1 triangles, zero once all have left, the weighted
// energy consistent with the force, Embree rays agreeing), convergence to the untapered load under refinement; a
// closed target is unchanged.
#include "contact/ElasticFoundationContact.h"
#include "contact/ElasticFoundationLaw.h"
#include "contact/MeshScene.h"

#include "ContactTestMeshes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace trochlea {
namespace {

using SimTK::Transform;
using SimTK::Vec3;

// The grid as a soup: every triangle with its own three vertices (as an STL file gives it).
TriangleMesh soupOf(const TriangleMesh& m) {
    TriangleMesh s;
    s.source = m.source + ":soup";
    for (const auto& t : m.triangles) {
        const int base = static_cast<int>(s.vertices.size());
        for (int k = 0; k < 3; ++k) s.vertices.push_back(m.vertices[t[k]]);
        s.triangles.push_back({base, base + 1, base + 2});
    }
    return s;
}

// A closed cube [-a, a]^3, 12 triangles, outward normals.
TriangleMesh closedCube(double a) {
    TriangleMesh m;
    m.source = "test:cube";
    for (int i = 0; i < 8; ++i) m.vertices.push_back(Vec3(i & 1 ? a : -a, i & 2 ? a : -a, i & 4 ? a : -a));
    // Faces as quads (counter-clockwise seen from outside), split into two triangles each.
    const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& q : quads) {
        m.triangles.push_back({q[0], q[1], q[2]});
        m.triangles.push_back({q[0], q[2], q[3]});
    }
    return m;
}

TEST(FreeEdge, BoundaryVerticesOfGridSoupAndClosedMesh) {
    const int n = 10;
    const MeshScene grid(test::flatGrid(0.01, n)), soup(soupOf(test::flatGrid(0.01, n))), cube(closedCube(0.01));
    EXPECT_EQ(grid.boundaryVertexCount(), 4 * n);  // the grid's perimeter
    EXPECT_EQ(soup.weldedVertexCount(), (n + 1) * (n + 1));
    EXPECT_EQ(soup.boundaryVertexCount(), 4 * n);  // the same once welded
    EXPECT_EQ(cube.boundaryVertexCount(), 0);
    for (int t = 0; t < cube.triangleCount(); ++t) {
        const MeshScene::Triangle& T = cube.triangle(t);
        EXPECT_EQ(cube.freeEdgeWeight(t, (T.a + T.b + T.c) / 3.0), 1.0);
    }
}

// On a grid of spacing e with its free edge at x = half, the weight is 1 on the interior and (half - x)/e across
// the last ring of cells (away from the corners), 0 on the edge.
TEST(FreeEdge, WeightIsLinearAcrossTheLastRingOfTriangles) {
    const double half = 0.01, e = 0.001;
    const MeshScene grid(test::flatGrid(half, 20));
    auto weightAt = [&](double x, double y) {
        for (int t = 0; t < grid.triangleCount(); ++t) {  // the triangle containing (x, y)
            const MeshScene::Triangle& T = grid.triangle(t);
            const Vec3 p(x, y, 0);
            const double s0 = SimTK::cross(T.b - T.a, p - T.a)[2], s1 = SimTK::cross(T.c - T.b, p - T.b)[2],
                         s2 = SimTK::cross(T.a - T.c, p - T.c)[2];
            if (s0 >= 0 && s1 >= 0 && s2 >= 0) return grid.freeEdgeWeight(t, p);
        }
        ADD_FAILURE() << "no triangle at " << x << ", " << y;
        return -1.0;
    };
    for (double y : {-0.0083, 0.0, 0.0041}) {
        EXPECT_EQ(weightAt(0.0031, y), 1.0);
        EXPECT_EQ(weightAt(0.0089, y), 1.0);  // last interior ring: no boundary vertex
        for (double x : {0.0091, 0.00937, 0.0095, 0.0099, 0.01}) {
            EXPECT_NEAR(weightAt(x, y), (half - x) / e, 1e-12) << x << ", " << y;
            EXPECT_NEAR(weightAt(-x, y), (half - x) / e, 1e-12) << -x << ", " << y;  // the opposite edge
            EXPECT_NEAR(weightAt(y, x), (half - x) / e, 1e-12) << y << ", " << x;    // the edges along x
        }
    }
    // A corner cell: both edges' rings; 0 at the corner, 1 at the cell's inner vertex.
    EXPECT_NEAR(weightAt(0.01, 0.01), 0.0, 1e-12);
    EXPECT_NEAR(weightAt(0.009, 0.009), 1.0, 1e-12);
}

// A flat casting plate, 10 x 10 mm (1 mm cells), overlapping a target plate [-20, 20]^2 mm (1 mm cells, free edge
// at x = 20 mm) by d, slid along +x by s: ray centres at x_i + s. Linear law.
struct SlideOffTheEdge {
    const double half = 0.02, e = 0.001, d = 2e-4, h = 0.01;
    MeshScene casting{test::flatGrid(0.005, 10)};
    MeshScene target{test::flatGrid(0.02, 40)};
    double K = foundationModulus(46.3e6, 0.46);
    double P = K * d / h;  // the law's pressure
    double A = 1e-4;       // the casting plate's area
    Transform X_TC(double s, double depth) const {
        return Transform(SimTK::Rotation(SimTK::Pi, SimTK::XAxis), Vec3(s, 0, -depth));
    }
    ElasticFoundationOptions options(bool taper, MeshOverlapMethod method = MeshOverlapMethod::CachedExact) const {
        ElasticFoundationOptions o;
        o.casting_thickness = o.target_thickness = 0.5 * h;
        o.free_edge_taper = taper;
        o.overlap_method = method;
        return o;
    }
    // The casting triangles' centres' x in T at s = 0, and their areas.
    std::vector<double> centreX() const {
        std::vector<double> x;
        for (int t = 0; t < casting.triangleCount(); ++t) {
            const MeshScene::Triangle& T = casting.triangle(t);
            x.push_back((X_TC(0, d) * ((T.a + T.b + T.c) / 3.0))[0]);
        }
        return x;
    }
    // The closed form: P sum_i A_i clamp((half - x_i - s)/e, 0, 1), the weight of a ray that hits at x_i + s
    // (away from the corners of the target, which the plate never reaches: |y| <= 5 mm).
    double expectedLoad(double s) const {
        const std::vector<double> x = centreX();
        double load = 0;
        for (int t = 0; t < casting.triangleCount(); ++t) {
            const double xi = x[t] + s;
            if (xi > half) continue;  // off the target: no hit
            load += casting.triangle(t).area * std::clamp((half - xi) / e, 0.0, 1.0);
        }
        return P * load;
    }
};

TEST(FreeEdgeTaper, FlatIndenterSlidingOffTheEdgeHasAContinuousForce) {
    const SlideOffTheEdge c;
    MeshOverlapWorkspace ws;
    EfContactResult r;
    auto load = [&](double s, bool taper) {
        evaluateElasticFoundation(c.casting, c.target, c.X_TC(s, c.d), Transform(), c.options(taper), ws, r);
        return r.total.load_N;
    };
    const double PA = c.P * c.A;
    // Poses 1e-7 m apart: every ray's weight changes by at most 1e-7/e, so the load by at most P A 1e-7/e.
    const double delta = 1e-7, allowed = PA * delta / c.e + 1e-12 * PA;
    double worst = 0;
    for (double s = 0.012; s < 0.026; s += 1e-5) {
        const double f0 = load(s, true), f1 = load(s + delta, true);
        worst = std::max(worst, std::abs(f1 - f0));
        // The closed form everywhere: P A while every ray hits w = 1 triangles (s < 14.33 mm), the tapered sum
        // across the last ring, 0 once every ray has left (s > 24.67 mm).
        EXPECT_NEAR(f0, c.expectedLoad(s), 1e-10 * PA) << "s = " << s;
        if (s < 0.0143) {
            EXPECT_NEAR(f0, PA, 1e-10 * PA) << "s = " << s;
        }
        if (s > 0.0247) {
            EXPECT_EQ(f0, 0.0) << "s = " << s;
        }
    }
    EXPECT_LE(worst, allowed);
    // Where a column of ray centres crosses the free edge (x_i + s = 20 mm): no step with the taper; without it
    // the column's load (10 triangles of 0.5 mm^2: P A / 20) drops at once, so this check can fail.
    std::vector<double> x = c.centreX();
    std::sort(x.begin(), x.end());
    x.erase(std::unique(x.begin(), x.end(), [](double a, double b) { return std::abs(a - b) < 1e-12; }), x.end());
    ASSERT_EQ(x.size(), 20u);  // two centre columns per cell
    for (double xi : x) {
        const double sEdge = c.half - xi;
        const double tapered = std::abs(load(sEdge + 0.5 * delta, true) - load(sEdge - 0.5 * delta, true));
        const double untapered = std::abs(load(sEdge + 0.5 * delta, false) - load(sEdge - 0.5 * delta, false));
        EXPECT_LE(tapered, allowed) << "column at " << xi;
        EXPECT_NEAR(untapered, PA / 20, 1e-9 * PA) << "column at " << xi;
    }
}

// The energy carries the weight: E = sum_i A_i w_i K d^2/(2h), and its derivative along the rays (the depth; a
// flat plate's hit points do not move on the target as d changes, so the weights stay) is the load.
TEST(FreeEdgeTaper, WeightedEnergyMatchesTheClosedFormAndItsDepthDerivativeIsTheLoad) {
    const SlideOffTheEdge c;
    MeshOverlapWorkspace ws;
    EfContactResult r;
    for (double s : {0.0146, 0.0151, 0.0187, 0.0212}) {  // rays in the last ring, partly off the edge
        auto energy = [&](double depth) {
            evaluateElasticFoundation(c.casting, c.target, c.X_TC(s, depth), Transform(), c.options(true), ws, r);
            return r.energy;
        };
        const double eta = 1e-6;
        const double dEdd = (energy(c.d + eta) - energy(c.d - eta)) / (2 * eta);
        const double E = energy(c.d);
        // Linear law: energy density K d^2/(2h) = P d / 2, so E = (d/2) load; the load is the closed form.
        EXPECT_NEAR(r.total.load_N, c.expectedLoad(s), 1e-10 * c.P * c.A) << s;
        EXPECT_NEAR(E, 0.5 * c.d * c.expectedLoad(s), 1e-10 * c.P * c.A * c.d) << s;
        EXPECT_NEAR(dEdd, r.total.load_N, 1e-7 * c.P * c.A) << s;
        EXPECT_GT(r.total.load_N, 0.0);
        EXPECT_LT(r.total.load_N, 0.99 * c.P * c.A);
        for (const EfTriangleContact& t : r.triangles) {
            EXPECT_GE(t.weight, 0.0);
            EXPECT_LE(t.weight, 1.0);
            EXPECT_NEAR(t.pressure, t.weight * c.P, 1e-9 * c.P);
        }
    }
}

// Embree's rays (float hits, its own choice at shared edges) give the same tapered loads: the weight is
// continuous across shared edges and 0 at the free edge, where the two methods may disagree on a hit.
TEST(FreeEdgeTaper, EmbreeRaysAgreeWithTheCachedCast) {
    const SlideOffTheEdge c;
    for (double s : {0.0142, 0.0153, 0.0166, 0.0190, 0.0205, 0.0246}) {
        MeshOverlapWorkspace ws1, ws2;
        EfContactResult r1, r2;
        evaluateElasticFoundation(c.casting, c.target, c.X_TC(s, c.d), Transform(), c.options(true), ws1, r1);
        evaluateElasticFoundation(c.casting, c.target, c.X_TC(s, c.d), Transform(),
                                  c.options(true, MeshOverlapMethod::EmbreeRays), ws2, r2);
        EXPECT_NEAR(r1.total.load_N, r2.total.load_N, 1e-9 * c.P * c.A) << s;
    }
}

// Refinement: a casting plate (10 x 10 mm, 0.125 mm cells) half over a target plate's free edge (overlap 5 x
// 10 mm, the edge along a casting grid line). Untapered: F = P A_overlap. Tapered with target cells e (1, 0.5,
// 0.25 mm, multiples of the casting cell, so that w is affine over every casting triangle and its value at the
// centroid is its mean): the last ring loses P L e/2 (L = 10 mm, the edge's length in contact), exactly, and the
// result converges to the untapered one linearly in e.
TEST(FreeEdgeTaper, ConvergesToTheUntaperedLoadAsTheTargetIsRefined) {
    const double d = 2e-4, h = 0.01, L = 0.01, Aov = 5e-5;
    const MeshScene casting(test::flatGrid(0.005, 80));
    const double P = foundationModulus(46.3e6, 0.46) * d / h;
    const Transform X_TC(SimTK::Rotation(SimTK::Pi, SimTK::XAxis), Vec3(0.02, 0, -d));
    double lastLost = 0;
    for (int n : {40, 80, 160}) {
        const double e = 0.04 / n;
        const MeshScene target(test::flatGrid(0.02, n));
        ElasticFoundationOptions o;
        o.casting_thickness = o.target_thickness = 0.5 * h;
        MeshOverlapWorkspace ws;
        EfContactResult tapered, untapered;
        evaluateElasticFoundation(casting, target, X_TC, Transform(), o, ws, tapered);
        o.free_edge_taper = false;
        evaluateElasticFoundation(casting, target, X_TC, Transform(), o, ws, untapered);
        EXPECT_NEAR(untapered.total.load_N, P * Aov, 1e-10 * P * Aov) << "e " << e;
        const double lost = untapered.total.load_N - tapered.total.load_N;
        EXPECT_NEAR(lost, P * L * e / 2, 1e-9 * P * Aov) << "e " << e;
        if (lastLost > 0) {
            EXPECT_NEAR(lost / lastLost, 0.5, 1e-6) << "e " << e;
        }
        lastLost = lost;
    }
}

// A closed target has no free boundary: the taper changes nothing, bit for bit.
TEST(FreeEdgeTaper, ClosedTargetIsUnchanged) {
    const MeshScene cube(closedCube(0.01));
    const MeshScene casting(test::flatGrid(0.004, 8));
    const Transform X_TC(SimTK::Rotation(SimTK::Pi, SimTK::XAxis), Vec3(0.0013, -0.0021, 0.01 - 3e-4));
    ElasticFoundationOptions on, off;
    off.free_edge_taper = false;
    MeshOverlapWorkspace ws1, ws2;
    EfContactResult r1, r2;
    evaluateElasticFoundation(casting, cube, X_TC, Transform(), on, ws1, r1);
    evaluateElasticFoundation(casting, cube, X_TC, Transform(), off, ws2, r2);
    ASSERT_EQ(r1.triangles.size(), static_cast<std::size_t>(casting.triangleCount()));
    EXPECT_GT(r1.total.load_N, 0.0);
    EXPECT_EQ(r1.total.load_N, r2.total.load_N);
    EXPECT_EQ(r1.total.force, r2.total.force);
    EXPECT_EQ(r1.total.moment, r2.total.moment);
    EXPECT_EQ(r1.energy, r2.energy);
    for (std::size_t i = 0; i < r1.triangles.size(); ++i) EXPECT_EQ(r1.triangles[i].weight, 1.0);
}

}  // namespace
}  // namespace trochlea
