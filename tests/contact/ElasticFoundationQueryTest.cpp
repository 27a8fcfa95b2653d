// Tests of the mesh-to-mesh elastic foundation without Simbody (findMeshOverlaps + evaluateElasticFoundation):
// flat plate on plate, sphere on plate (linear closed form, nonlinear by quadrature), rigid-motion invariance,
// the proximity window, and the medial/lateral split.
#include "contact/ElasticFoundationContact.h"
#include "contact/ElasticFoundationLaw.h"
#include "contact/MeshMeshQuery.h"

#include "ContactTestMeshes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

namespace trochlea {
namespace {

using SimTK::Transform;
using SimTK::Vec3;

constexpr double kR = 0.02;       // sphere radius
constexpr double kD = 1e-4;       // sphere depth, d/R = 0.005
constexpr double kSphereTol = 2e-3;

// Sphere patch about the direction (1, 0, 0), +-0.15 rad each way (the contact spans +-0.1 rad at kD), 150 x 150
// cells: edges of 40 um. Discretization error of the force: triangle centroids sit ~e^2/(9R) = 9 nm inside the
// sphere (-2 x 9e-9 / 1e-4 = -1.8e-4 relative) and triangles straddling the contact edge, where the pressure
// vanishes linearly, add O((e/a)^2) = 4e-4 (a = 2 mm the contact radius); kSphereTol = 2e-3 is ~4x their sum.
TriangleMesh fineSphere() { return test::spherePatch(kR, SimTK::Pi / 2 - 0.15, SimTK::Pi / 2 + 0.15, 150, -0.15, 0.15, 150); }

TriangleMesh merged(const TriangleMesh& a, const TriangleMesh& b) {
    TriangleMesh m = a;
    const int base = static_cast<int>(a.vertices.size());
    m.vertices.insert(m.vertices.end(), b.vertices.begin(), b.vertices.end());
    for (auto t : b.triangles) m.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
    m.source = a.source + "+" + b.source;
    return m;
}

ElasticFoundationOptions options(bool linear, double h = 0.01) {
    ElasticFoundationOptions o;
    o.linear = linear;
    o.casting_thickness = 0.5 * h;
    o.target_thickness = 0.5 * h;
    return o;
}

// Sphere (mesh frame: patch centre along +x) turned so that +x points to -z, centre at (x0, y0, R - d): its
// lowest point is d below the plate z = 0.
Transform spherePose(double x0, double y0, double d) {
    return Transform(SimTK::Rotation(SimTK::Pi / 2, SimTK::YAxis), Vec3(x0, y0, kR - d));
}

// (a) Casting plate [-10, 10]^2 mm (1 mm cells) facing -z at z = -d under a target plate [-4, 16] x [-6, 14] mm
// facing +z at z = 0 (0.71 mm cells): the overlap [-4, 10] x [-6, 10] mm is bounded by casting grid lines, so
// every casting triangle is wholly in or out and the area is exact; P = K d/h (linear) or -K ln(1 - d/h)
// (nonlinear) everywhere, F = P A, energy A times the closed-form energy density. Both ray methods; Embree with
// every packet width. The overlap ends at the target's free edges, so the free-edge taper (tested in
// FreeEdgeTaperTest.cpp) is off here: this checks the untapered law and the exact area.
TEST(ElasticFoundationQuery, FlatPlateOnPlateUniformPressureExactAreaAndCentroid) {
    const MeshScene casting(test::flatGrid(0.01, 20));
    const MeshScene target(test::transformed(test::flatGrid(0.01, 28), Transform(Vec3(0.006, 0.004, 0))));
    const double d = 2e-4, h = 0.01;
    const Transform X_TC(SimTK::Rotation(SimTK::Pi, SimTK::XAxis), Vec3(0, 0, -d));
    struct Variant {
        MeshOverlapMethod method;
        int width;
    };
    for (bool linear : {true, false}) {
        for (Variant v : {Variant{MeshOverlapMethod::CachedExact, 1}, Variant{MeshOverlapMethod::EmbreeRays, 1},
                          Variant{MeshOverlapMethod::EmbreeRays, 4}, Variant{MeshOverlapMethod::EmbreeRays, 8},
                          Variant{MeshOverlapMethod::EmbreeRays, 16}}) {
            ElasticFoundationOptions o = options(linear, h);
            o.overlap_method = v.method;
            o.packet_width = v.width;
            o.free_edge_taper = false;
            MeshOverlapWorkspace ws;
            EfContactResult r;
            evaluateElasticFoundation(casting, target, X_TC, Transform(), o, ws, r);
            const double K = foundationModulus(o.E, o.nu), A = 0.014 * 0.016;
            // Closed forms written out here: P = K d/h, or -K ln(1 - d/h); energy density K d^2/(2h), or
            // K ((h - d) ln(1 - d/h) + d).
            const double P = linear ? K * d / h : -K * std::log(1 - d / h);
            const double e = linear ? 0.5 * K * d * d / h : K * ((h - d) * std::log(1 - d / h) + d);
            const std::string what = std::string(linear ? "linear" : "nonlinear") + " width " +
                                     std::to_string(v.width) +
                                     (v.method == MeshOverlapMethod::CachedExact ? " cached" : " embree");
            ASSERT_EQ(r.triangles.size(), 2u * 14 * 16) << what;
            for (const EfTriangleContact& t : r.triangles) {
                EXPECT_NEAR(t.depth, d, 1e-15) << what;  // double recomputation: exact to rounding
                EXPECT_NEAR(t.pressure, P, 1e-10 * P) << what;
            }
            EXPECT_NEAR(r.total.area, A, 1e-15);
            EXPECT_NEAR(r.total.load_N, P * A, 1e-10 * P * A) << what;
            EXPECT_NEAR((r.total.force - Vec3(0, 0, P * A)).norm(), 0.0, 1e-10 * P * A) << what;  // pushes up
            EXPECT_NEAR((r.total.centre_of_pressure - Vec3(0.003, 0.002, -d)).norm(), 0.0, 1e-12) << what;
            EXPECT_NEAR(r.total.max_pressure, P, 1e-10 * P);
            EXPECT_NEAR(r.energy, e * A, 1e-9 * r.energy) << what;
            EXPECT_LE(r.rays, casting.triangleCount());
            EXPECT_GE(r.rays, static_cast<int>(r.triangles.size()));
            // Compartments split by the sign of z in F = T: every centre is at z = -d < 0, so all is medial.
            EXPECT_EQ(r.medial.triangles, r.total.triangles);
            EXPECT_EQ(r.lateral.triangles, 0);
        }
    }
}

// (b) Sphere on a plate, linear law: rays along the sphere's radii give P = K t/h with t = R - (R - d)/cos(theta),
// and F_z = integral of P cos(theta) over the sphere = pi K R d^2 / h exactly (no small-depth approximation).
TEST(ElasticFoundationQuery, SphereOnPlateLinearClosedForm) {
    const MeshScene casting(fineSphere());
    const MeshScene target(test::flatGrid(0.01, 10));
    const double x0 = 0.0013, y0 = -0.0021;
    ElasticFoundationOptions o = options(true);
    MeshOverlapWorkspace ws;
    EfContactResult r;
    evaluateElasticFoundation(casting, target, spherePose(x0, y0, kD), Transform(), o, ws, r);
    const double K = foundationModulus(o.E, o.nu), F = SimTK::Pi * K * kR * kD * kD / 0.01;
    EXPECT_NEAR(r.total.force[2], F, kSphereTol * F);
    EXPECT_NEAR(r.total.load_N, F, kSphereTol * F);  // cos(theta) >= 0.995: magnitudes within 0.5 %... and
    EXPECT_GT(r.total.load_N, r.total.force[2]);      // larger than the vertical sum
    EXPECT_NEAR(r.total.force[0], 0.0, 1e-3 * F);     // symmetric patch
    EXPECT_NEAR(r.total.force[1], 0.0, 1e-3 * F);
    EXPECT_NEAR(r.total.centre_of_pressure[0], x0, 2e-6);  // 1/20 of an edge
    EXPECT_NEAR(r.total.centre_of_pressure[1], y0, 2e-6);
    EXPECT_NEAR(r.total.max_pressure, K * kD / 0.01, 0.01 * K * kD / 0.01);  // apex triangle ~ 1 % off centre
    EXPECT_NEAR(r.total.area, SimTK::Pi * 2 * kR * kD, 0.01 * SimTK::Pi * 2 * kR * kD);  // cap area 2 pi R d
    std::printf("sphere linear: F = %.6f N (closed form %.6f, rel %.2e), %zu triangles, %d rays\n",
                r.total.force[2], F, r.total.force[2] / F - 1, r.triangles.size(), r.rays);
}

// Nonlinear law against Simpson quadrature of F_z = 2 pi R^2 int_0^theta0 P(t(theta)) cos sin dtheta, written
// here independently of the code path; h = 0.5 mm so that d/h = 0.2 and the laws differ by ~7 %.
TEST(ElasticFoundationQuery, SphereOnPlateNonlinearQuadrature) {
    const MeshScene casting(fineSphere());
    const MeshScene target(test::flatGrid(0.01, 10));
    const double h = 5e-4;
    ElasticFoundationOptions o = options(false, h);
    MeshOverlapWorkspace ws;
    EfContactResult r;
    evaluateElasticFoundation(casting, target, spherePose(0, 0, kD), Transform(), o, ws, r);
    const double K = (1 - o.nu) * o.E / ((1 + o.nu) * (1 - 2 * o.nu));
    const double th0 = std::acos((kR - kD) / kR);
    auto f = [&](double th) {
        const double t = kR - (kR - kD) / std::cos(th);
        return t > 0 ? -K * std::log(1 - t / h) * std::cos(th) * std::sin(th) : 0.0;
    };
    const int n = 20000;
    double s = f(0) + f(th0);
    for (int i = 1; i < n; ++i) s += (i % 2 ? 4 : 2) * f(th0 * i / n);
    const double F = 2 * SimTK::Pi * kR * kR * s * th0 / (3 * n);
    const double Flin = SimTK::Pi * K * kR * kD * kD / h;
    EXPECT_GT(F / Flin, 1.05);  // the test distinguishes the laws
    EXPECT_NEAR(r.total.force[2], F, kSphereTol * F);
    std::printf("sphere nonlinear: F = %.6f N (quadrature %.6f, rel %.2e; linear would be %.6f)\n",
                r.total.force[2], F, r.total.force[2] / F - 1, Flin);
}

// (c) Moving both meshes by one rigid motion (vertices rewritten, scenes rebuilt) moves the results with it.
TEST(ElasticFoundationQuery, InvariantUnderCommonRigidMotion) {
    const TriangleMesh sphere = test::transformed(fineSphere(), spherePose(0.001, 0.0005, kD));
    const TriangleMesh plate = test::flatGrid(0.01, 10);
    const Transform X_M(SimTK::Rotation(SimTK::BodyRotationSequence, 0.7, SimTK::XAxis, -1.1, SimTK::YAxis, 0.4,
                                        SimTK::ZAxis), Vec3(0.03, -0.05, 0.02));
    const MeshScene c0(sphere), t0(plate), c1(test::transformed(sphere, X_M)), t1(test::transformed(plate, X_M));
    const ElasticFoundationOptions o = options(true);
    MeshOverlapWorkspace ws0, ws1;
    EfContactResult r0, r1;
    evaluateElasticFoundation(c0, t0, Transform(), Transform(), o, ws0, r0);
    evaluateElasticFoundation(c1, t1, Transform(), X_M, o, ws1, r1);  // compartment frame moved along
    ASSERT_GT(r0.triangles.size(), 100u);
    ASSERT_EQ(r0.triangles.size(), r1.triangles.size());
    const double F = r0.total.load_N;
    EXPECT_NEAR(r1.total.load_N, F, 1e-9 * F);
    EXPECT_NEAR((r1.total.force - X_M.R() * r0.total.force).norm(), 0.0, 1e-9 * F);
    EXPECT_NEAR((r1.total.centre_of_pressure - X_M * r0.total.centre_of_pressure).norm(), 0.0, 1e-10);
    EXPECT_NEAR(r1.lateral.load_N, r0.lateral.load_N, 1e-9 * F);
    for (int t = 0; t < c0.triangleCount(); ++t) {
        ASSERT_NEAR(ws1.depth[t], ws0.depth[t], 1e-13) << t;  // same triangles, same depths to rounding
    }
}

// (d) A stepped target: z = 0 under x < 0 and z = 0.5 mm under x > 0; the casting plate at z = -0.2 mm overlaps
// them by 0.2 and 0.7 mm. The proximity window keeps one step, the other or none. The casting plate covers both
// steps' free edges, so the free-edge taper is off here (this checks the window, not the taper).
TEST(ElasticFoundationQuery, ProximityWindowExcludesTriangles) {
    const MeshScene casting(test::flatGrid(0.005, 10));
    const TriangleMesh lo = test::transformed(test::flatGrid(0.005, 7), Transform(Vec3(-0.005, 0, 0)));
    const TriangleMesh hi = test::transformed(test::flatGrid(0.005, 7), Transform(Vec3(0.005, 0, 5e-4)));
    const MeshScene target(merged(lo, hi));
    const double d = 2e-4, A = 5e-5;  // each half of the casting plate: 5 x 10 mm
    const Transform X_TC(SimTK::Rotation(SimTK::Pi, SimTK::XAxis), Vec3(0, 0, -d));
    auto run = [&](double minP, double maxP) {
        ElasticFoundationOptions o = options(true);
        o.min_proximity = minP;
        o.max_proximity = maxP;
        o.free_edge_taper = false;
        MeshOverlapWorkspace ws;
        EfContactResult r;
        evaluateElasticFoundation(casting, target, X_TC, Transform(), o, ws, r);
        return r;
    };
    const double k = foundationModulus(46.3e6, 0.46) / 0.01;
    const EfContactResult both = run(0, 0.005), shallow = run(0, 4.5e-4), deep = run(4.5e-4, 0.005),
                          none = run(0, 1.5e-4);
    EXPECT_NEAR(both.total.load_N, k * (d + (d + 5e-4)) * A, 1e-9 * both.total.load_N);
    EXPECT_NEAR(shallow.total.load_N, k * d * A, 1e-9 * shallow.total.load_N);
    EXPECT_NEAR(shallow.total.centre_of_pressure[0], -0.0025, 1e-12);
    EXPECT_NEAR(deep.total.load_N, k * (d + 5e-4) * A, 1e-9 * deep.total.load_N);
    EXPECT_NEAR(deep.total.centre_of_pressure[0], 0.0025, 1e-12);
    EXPECT_TRUE(none.triangles.empty());
    EXPECT_EQ(none.total.load_N, 0.0);
    EXPECT_TRUE(std::isnan(none.total.centre_of_pressure[0]));
    // Far away: culled, no rays at all.
    MeshOverlapWorkspace ws;
    EfContactResult far;
    evaluateElasticFoundation(casting, target, Transform(SimTK::Rotation(SimTK::Pi, SimTK::XAxis), Vec3(0, 0, 0.1)),
                              Transform(), options(true), ws, far);
    EXPECT_EQ(far.rays, 0);
    EXPECT_TRUE(far.triangles.empty());
}

// A back face is skipped: the same plate seen from behind (normal -z) gives no contact.
TEST(ElasticFoundationQuery, ReverseCheckRejectsBackFaces) {
    const MeshScene casting(test::flatGrid(0.005, 10));
    const MeshScene backwards(test::transformed(test::flatGrid(0.01, 10), Transform(SimTK::Rotation(SimTK::Pi, SimTK::XAxis), Vec3(0))));
    const Transform X_TC(SimTK::Rotation(SimTK::Pi, SimTK::XAxis), Vec3(0, 0, -2e-4));
    MeshOverlapWorkspace ws;
    EfContactResult r;
    evaluateElasticFoundation(casting, backwards, X_TC, Transform(), options(true), ws, r);
    EXPECT_GT(r.rays, 0);
    EXPECT_TRUE(r.triangles.empty());
}

// (e) Two spheres (one casting mesh) on a plate facing +y, at z = +20 mm (depth d1) and z = -20 mm (d2): each
// compartment gets its sphere's pi K R d^2/h; mirrored with lateral_is_plus_z = false; a compartment frame moved
// past both puts everything on one side.
TEST(ElasticFoundationQuery, MedialLateralSplitOfTwoContacts) {
    const double d1 = 1e-4, d2 = 0.6e-4;
    const SimTK::Rotation toMinusY(-SimTK::Pi / 2, SimTK::ZAxis);
    const TriangleMesh s1 = test::transformed(fineSphere(), Transform(toMinusY, Vec3(0.001, kR - d1, 0.02)));
    const TriangleMesh s2 = test::transformed(fineSphere(), Transform(toMinusY, Vec3(-0.002, kR - d2, -0.02)));
    const MeshScene casting(merged(s1, s2));
    const MeshScene plate(test::transformed(test::flatGrid(0.03, 12), Transform(SimTK::Rotation(-SimTK::Pi / 2, SimTK::XAxis), Vec3(0))));
    ElasticFoundationOptions o = options(true);
    const double K = foundationModulus(o.E, o.nu);
    const double F1 = SimTK::Pi * K * kR * d1 * d1 / 0.01, F2 = SimTK::Pi * K * kR * d2 * d2 / 0.01;
    for (bool right : {true, false}) {
        o.lateral_is_plus_z = right;
        MeshOverlapWorkspace ws;
        EfContactResult r;
        evaluateElasticFoundation(casting, plate, Transform(), Transform(), o, ws, r);
        const EfCompartment& plus = right ? r.lateral : r.medial;
        const EfCompartment& minus = right ? r.medial : r.lateral;
        EXPECT_NEAR(plus.force[1], F1, kSphereTol * F1);
        EXPECT_NEAR(minus.force[1], F2, kSphereTol * F2);
        EXPECT_NEAR(plus.centre_of_pressure[2], 0.02, 1e-5);
        EXPECT_NEAR(plus.centre_of_pressure[0], 0.001, 2e-6);
        EXPECT_NEAR(minus.centre_of_pressure[2], -0.02, 1e-5);
        EXPECT_NEAR(minus.centre_of_pressure[0], -0.002, 2e-6);
        EXPECT_NEAR((r.total.force - plus.force - minus.force).norm(), 0.0, 1e-12 * r.total.load_N);
        EXPECT_NEAR(r.total.area, plus.area + minus.area, 1e-18);
        EXPECT_EQ(r.total.triangles, plus.triangles + minus.triangles);
    }
    MeshOverlapWorkspace ws;
    EfContactResult r;
    o.lateral_is_plus_z = true;
    evaluateElasticFoundation(casting, plate, Transform(), Transform(Vec3(0, 0, 0.03)), o, ws, r);
    EXPECT_EQ(r.lateral.triangles, 0);
    EXPECT_NEAR(r.medial.load_N, r.total.load_N, 1e-15 * r.total.load_N);
}

// Warm workspace: a second evaluation at another pose gives what a fresh workspace gives (sparse resets).
TEST(ElasticFoundationQuery, WarmWorkspaceMatchesFresh) {
    const MeshScene casting(fineSphere());
    const MeshScene target(test::flatGrid(0.01, 10));
    const ElasticFoundationOptions o = options(true);
    MeshOverlapWorkspace warm, fresh;
    EfContactResult rw, rf;
    evaluateElasticFoundation(casting, target, spherePose(0, 0, 2 * kD), Transform(), o, warm, rw);
    evaluateElasticFoundation(casting, target, spherePose(0.002, 0, kD), Transform(), o, warm, rw);
    evaluateElasticFoundation(casting, target, spherePose(0.002, 0, kD), Transform(), o, fresh, rf);
    EXPECT_EQ(rw.total.load_N, rf.total.load_N);
    for (int t = 0; t < casting.triangleCount(); ++t) {
        ASSERT_EQ(warm.depth[t], fresh.depth[t]);
        ASSERT_EQ(rw.pressure[t], rf.pressure[t]);
    }
}

}  // namespace
}  // namespace trochlea
