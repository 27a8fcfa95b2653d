// The distributed sphere-to-mesh pressure (SphereMeshContactForce with `distributed`): the triangle integral of a
// positive part's power against exact polynomial integrals and fine quadrature; a sphere on a flat against the
// closed form of the local law (Hertz to first order in depth / radius); a sphere on a convex sphere with the mesh's
// curvature against Hertz for the relative radius; two lobes in a shallow V-groove: twice a flank's flat-plane
// force while apart, no jump where they join (where one Hertz force per region jumps), no sideways force by
// symmetry; the total acting through the centre; Hunt-Crossley damping; the potential's slope.
#include "contact/OverlapIntegral.h"
#include "contact/SphereMeshContactForce.h"

#include "ContactTestMeshes.h"
#include "contact/HertzLaw.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace trochlea {
namespace {

using SimTK::Vec3;

// Midpoint rule on n^2 congruent sub-triangles of the triangle with vertex values f0, f1, f2 (area 1).
double quadrature(double f0, double f1, double f2, double p, int n) {
    double sum = 0;
    const double h = 1.0 / n;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n - i; ++j) {
            // upward sub-triangle with corner (i, j) in (u, v) steps, and the downward one beside it
            for (int down = 0; down < 2; ++down) {
                if (down && j == n - i - 1) continue;
                const double u = down ? (i + 2.0 / 3) * h : (i + 1.0 / 3) * h;
                const double v = down ? (j + 2.0 / 3) * h : (j + 1.0 / 3) * h;
                const double f = f0 * (1 - u - v) + f1 * u + f2 * v;
                sum += f > 0 ? std::pow(f, p) : 0.0;
            }
        }
    return sum / (double(n) * n);
}

TEST(OverlapIntegral, ExactForIntegerPowersOfPositiveFields) {
    const double A = 2.5, a = 0.3, b = 1.7, c = 0.9;
    EXPECT_NEAR(positivePowerIntegral(A, a, b, c, 1.0), A * (a + b + c) / 3, 1e-12);
    EXPECT_NEAR(positivePowerIntegral(A, a, b, c, 2.0), A / 6 * (a * a + b * b + c * c + a * b + b * c + c * a),
                1e-12);
    EXPECT_DOUBLE_EQ(positivePowerIntegral(A, 0.4, 0.4, 0.4, 0.5), A * std::sqrt(0.4));
    EXPECT_EQ(positivePowerIntegral(A, -1, -2, 0, 0.5), 0.0);
    // One positive vertex: the positive part is the corner triangle cut at fractions a/(a-b), a/(a-c) of the two
    // edges, over which f falls linearly from a to 0: area x a^p x 2 / ((p+1)(p+2)), the mean of lambda^p.
    for (const double p : {0.5, 1.0, 1.5})
        for (const auto& f : {Vec3(1e-3, -1, -2), Vec3(0.4, -0.1, -0.3), Vec3(2, -1e-6, -5)}) {
            const double corner = A * f[0] / (f[0] - f[1]) * f[0] / (f[0] - f[2]);
            const double expected = corner * std::pow(f[0], p) * 2 / ((p + 1) * (p + 2));
            EXPECT_NEAR(positivePowerIntegral(A, f[1], f[0], f[2], p), expected, 1e-12 * expected + 1e-300)
                << "values " << f << ", p " << p;
        }
}

TEST(OverlapIntegral, MatchesQuadratureWhereTheFieldCrossesZero) {
    const double cases[][3] = {{1, 0.2, -0.7}, {1, -0.5, -1}, {0.6, 0.6, -1}, {1, 1e-9, -1}, {1, -1e-12, -3},
                               {2, 1, 0}, {0.5, 0.499, -0.2}};
    for (const auto& f : cases)
        for (const double p : {0.5, 1.5}) {
            const double exact = positivePowerIntegral(1.0, f[0], f[1], f[2], p);
            const double q = quadrature(f[0], f[1], f[2], p, 600);  // error O(n^-1.5) at the zero line
            EXPECT_NEAR(exact, q, 1.5e-4 * q)
                << "values " << f[0] << ", " << f[1] << ", " << f[2] << ", p " << p;
        }
}

TEST(OverlapIntegral, HalfIntegerFormsAgreeWithTheGeneralOne) {
    const double cases[][3] = {{1, 0.2, -0.7}, {1, 1, 1}, {0.7, 0.7005, 0.6999}, {2, 1e-9, -1}, {0.3, 0.1, 0.2}};
    for (const auto& f : cases) {
        const double s = positivePowerIntegral(1.3, f[0], f[1], f[2], 0.5);
        const double t = positivePowerIntegral(1.3, f[0], f[1], f[2], 1.5);
        EXPECT_NEAR(positiveSqrtIntegral(1.3, f[0], f[1], f[2]), s, 1e-14 * s);
        EXPECT_NEAR(positiveThreeHalvesIntegral(1.3, f[0], f[1], f[2]), t, 1e-14 * t);
    }
}

TEST(OverlapIntegral, VertexMomentsOfTheSquareRoot) {
    // Against the midpoint rule weighted by each barycentric coordinate, and the identities sum_i w_i = the
    // integral of sqrt(f+) and sum_i f_i w_i = the integral of f+^(3/2).
    const double cases[][3] = {{1, 0.2, -0.7}, {0.3, 0.9, 0.5}, {1, -0.5, -1}, {0.7, 0.7, 0.7}};
    for (const auto& f : cases) {
        const VertexWeights m = positiveSqrtMoments(1.0, f[0], f[1], f[2]);
        const double s = positiveSqrtIntegral(1.0, f[0], f[1], f[2]);
        const double t = positiveThreeHalvesIntegral(1.0, f[0], f[1], f[2]);
        EXPECT_NEAR(m.w[0] + m.w[1] + m.w[2], s, 1e-9 * s);
        EXPECT_NEAR(f[0] * m.w[0] + f[1] * m.w[1] + f[2] * m.w[2], t, 1e-9 * s);
        const int n = 600;
        double q[3] = {0, 0, 0};
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n - i; ++j)
                for (int down = 0; down < 2; ++down) {
                    if (down && j == n - i - 1) continue;
                    const double u = (i + (down ? 2.0 : 1.0) / 3) / n, v = (j + (down ? 2.0 : 1.0) / 3) / n;
                    const double l[3] = {1 - u - v, u, v};
                    const double val = f[0] * l[0] + f[1] * l[1] + f[2] * l[2];
                    if (val > 0)
                        for (int k = 0; k < 3; ++k) q[k] += std::sqrt(val) * l[k] / (double(n) * n);
                }
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(m.w[k], q[k], 2e-4 * s) << "vertex " << k << " of " << f[0];
    }
}

TEST(OverlapIntegral, ContinuousThroughNearTies) {
    // Values closing in on a tie, a triple tie and a vertex crossing zero: the result moves smoothly. Halving the
    // gap to a tie halves each change, to first order, across the switch between the quotient and Taylor forms.
    for (const double p : {0.5, 1.5}) {
        double prev = positivePowerIntegral(1, 1.0, 1.0 + 2e-2, 0.2, p), prevStep = NAN;
        for (double e = 1e-2; e > 1e-14; e *= 0.5) {
            const double v = positivePowerIntegral(1, 1.0, 1.0 + e, 0.2, p);
            const double step = prev - v;
            if (!std::isnan(prevStep)) {
                EXPECT_NEAR(step, prevStep / 2, 0.02 * prevStep + 1e-14) << "tie gap " << e;
            }
            prevStep = step;
            prev = v;
        }
        const double tie = positivePowerIntegral(1, 1.0, 1.0, 0.2, p);
        EXPECT_NEAR(prev, tie, 1e-12);
        for (double e = 1e-2; e > 1e-14; e *= 0.5) {
            const double m = 0.7;
            const double v = positivePowerIntegral(1, m + e, m, m - e, p);
            const double mean = std::pow(m, p) + 0.5 * p * (p - 1) * std::pow(m, p - 2) * (e * e / 6);  // Var = e^2 / 6
            EXPECT_NEAR(v, mean, 1e-9 * mean + 0.01 * std::pow(e / m, 4)) << "spread " << e;
        }
        double last = positivePowerIntegral(1, 1.0, 0.5, -1e-3, p);
        for (double z = -1e-3; z <= 1e-3; z += 1e-5) {
            const double v = positivePowerIntegral(1, 1.0, 0.5, z, p);
            EXPECT_NEAR(v, last, 1e-5) << "third vertex " << z;
            last = v;
        }
    }
}

constexpr double kEstar = 695.3e6, kR = 0.0231;

// A sphere on a free body over a mesh fixed in ground; poses set directly.
struct FreeSphereRig {
    SimTK::MultibodySystem system;
    SimTK::SimbodyMatterSubsystem matter{system};
    SimTK::GeneralForceSubsystem forces{system};
    SimTK::MobilizedBody::Free body;
    const SphereMeshContactForce* contact = nullptr;
    SimTK::Force::Custom custom;
    SimTK::State state;

    FreeSphereRig(const TriangleMesh& mesh, bool distributed, bool curvature, double c_H = 0,
                  const Vec3& capAxis = Vec3(0, 0, -1), double radius = kR) {
        SimTK::Body::Rigid b(SimTK::MassProperties(1, Vec3(0), SimTK::UnitInertia(1e-4)));
        body = SimTK::MobilizedBody::Free(matter.Ground(), SimTK::Transform(), b, SimTK::Transform());
        SphereContactParams p;
        p.radius = radius;
        p.cap_axis_P = capAxis;  // the dome faces the mesh (-z by default, the mesh below)
        p.cap_half_angle = SimTK::Pi / 2;
        p.Estar = kEstar;
        p.c_H = c_H;
        p.use_mesh_curvature = curvature;
        p.distributed = distributed;
        auto* impl = new SphereMeshContactForce(matter, SimTK::GroundIndex, SimTK::Transform(),
                                                std::make_shared<const MeshScene>(mesh), body.getMobilizedBodyIndex(), p);
        contact = impl;
        custom = SimTK::Force::Custom(forces, impl);
        system.realizeTopology();
        state = system.getDefaultState();
    }
    PfContactResult at(const Vec3& centre, const Vec3& velocity = Vec3(0)) {
        body.setQToFitTranslation(state, centre);
        body.setUToFitLinearVelocity(state, velocity);
        system.realize(state, SimTK::Stage::Velocity);
        return contact->evaluate(state);
    }
    // The force on the sphere at `centre` is minus the energy's gradient: central differences of 1 nm along the
    // normal (z) and a tangential (x) axis, to 1e-6 of the force.
    void expectForceIsEnergyGradient(const Vec3& centre, const std::string& label) {
        const Vec3 F = at(centre).force_on_sphere_G;
        for (int k : {0, 2}) {
            const double h = 1e-9;
            Vec3 cp = centre, cm = centre;
            cp[k] += h;
            cm[k] -= h;
            const double slope = -(at(cp).elastic_energy - at(cm).elastic_energy) / (2 * h);
            EXPECT_NEAR(slope, F[k], 1e-6 * F.norm()) << label << ", axis " << k;
        }
    }
};

// The local law's resultant on a flat at depth d, exact: each element force c sqrt(D(u)) D'(u) dA points at the
// centre, at height h = R - d, with dA = 2 pi (R - u) du in terms of the overlap u and c = E*/(pi sqrt R), so the
// normal parts integrate to 2 pi c h (2/3) D(d)^1.5 = (4/3) E* sqrt(R) d^1.5 (1 - d / (10 R)) (sneddonOverlap):
// Sneddon's sphere to second order, Hertz to first order in d/R.
double flatLawForce(double d) { return 4.0 / 3 * kEstar * std::sqrt(kR) * (1 - d / (10 * kR)) * std::pow(d, 1.5); }

TEST(DistributedSphereContact, SphereOnFlatMatchesTheLocalLawAndHertz) {
    // 0.05 mm cells: interpolating the overlap linearly over a triangle of size e lowers it by about
    // e^2 / (16 R), which lowers the force by about 0.1 % at 20 um.
    FreeSphereRig rig(test::flatGrid(0.006, 240), true, false);
    for (const double d : {0.02e-3, 0.1e-3, 0.3e-3}) {
        const PfContactResult r = rig.at(Vec3(0.013e-3, -0.021e-3, kR - d));  // off the grid's symmetry lines
        ASSERT_EQ(r.regions.size(), 1u);
        EXPECT_NEAR(r.force_on_sphere_G[2], flatLawForce(d), 2e-3 * flatLawForce(d)) << "depth " << d;
        EXPECT_NEAR(r.total_N, r.force_on_sphere_G.norm(), 1e-12 * r.total_N);  // one side: the resultant
        const double hertz = hertzSphereForce(kEstar, kR, d);
        EXPECT_NEAR(r.force_on_sphere_G[2] / hertz, 1.0, d / kR + 2e-3) << "depth " << d;
        EXPECT_NEAR(r.force_on_sphere_G[0], 0.0, 1e-6 * r.total_N);
        EXPECT_NEAR(r.force_on_sphere_G[1], 0.0, 1e-6 * r.total_N);
        // Centre of pressure below the centre, on the plane.
        EXPECT_NEAR(r.centre_of_force_G[0], 0.013e-3, 1e-7);
        EXPECT_NEAR(r.centre_of_force_G[1], -0.021e-3, 1e-7);
        EXPECT_NEAR(r.centre_of_force_G[2], 0.0, 1e-12);
    }
}

// Sneddon (1965, Int J Eng Sci 3:47, the spherical punch): a rigid sphere of radius R pressed delta into an
// elastic half-space (frictionless, linear elasticity, the sphere's exact profile where Hertz takes a paraboloid)
// touches over a radius a with delta = (a/2) ln((R + a)/(R - a)) and carries F = (E*/2) [(a^2 + R^2)
// ln((R + a)/(R - a)) - 2 a R]. F at delta, a by bisection (delta grows with a from 0 at a = 0 to infinity at R).
double sneddonForce(double Estar, double R, double delta) {
    double lo = 0, hi = R;
    for (int i = 0; i < 200; ++i) {
        const double a = 0.5 * (lo + hi);
        (0.5 * a * std::log((R + a) / (R - a)) < delta ? lo : hi) = a;
    }
    const double a = 0.5 * (lo + hi), L = std::log((R + a) / (R - a));
    return 0.5 * Estar * ((a * a + R * R) * L - 2 * a * R);
}

TEST(DistributedSphereContact, DeepOverlapOnAFlatFollowsSneddonsSphere) {
    // A 5 mm sphere pressed 5 % to 80 % of its radius into a flat of 0.05 mm cells, 12 mm across (the overlap's
    // radius sqrt(2 R delta - delta^2) stays under 5 mm). The resultant follows Sneddon's rigid sphere (within 1 %
    // of Hertz at 0.1 R, 8 % at 0.8 R, and growing with depth): with the radial overlap itself as the law's
    // depth the element forces' cosines made it Hertz's times (1 - delta / R), 10 % low at 0.1 R and falling
    // beyond 0.6 R.
    const double R = 0.005;
    FreeSphereRig rig(test::flatGrid(0.006, 240), true, false, 0, Vec3(0, 0, -1), R);
    double prev = 0;
    for (const double frac : {0.05, 0.1, 0.2, 0.3, 0.45, 0.6, 0.7, 0.8}) {
        const double d = frac * R;
        const PfContactResult r = rig.at(Vec3(0.013e-3, -0.021e-3, R - d));  // off the grid's symmetry lines
        const double sneddon = sneddonForce(kEstar, R, d);
        EXPECT_NEAR(r.force_on_sphere_G[2], sneddon, 5e-3 * sneddon) << "depth " << frac << " R";
        EXPECT_NEAR(r.force_on_sphere_G[0], 0.0, 1e-6 * r.total_N);
        EXPECT_NEAR(r.force_on_sphere_G[1], 0.0, 1e-6 * r.total_N);
        EXPECT_GT(r.force_on_sphere_G[2], prev) << "depth " << frac << " R";
        prev = r.force_on_sphere_G[2];
    }
    // Still the energy's gradient at depth (the measure's slope enters each vertex weight).
    rig.expectForceIsEnergyGradient(Vec3(0.37e-3, -0.21e-3, 0.5 * R), "half the radius deep");
}

TEST(DistributedSphereContact, DeepOverlapMeasureIsSneddonsExpansion) {
    // sneddonOverlap: D = d to first order, the flat's closed form 2 pi (R - d) c (2/3) D^(3/2) with
    // c = E* / (pi sqrt(R)) within 3.5e-4 of Sneddon to 0.8 R (3.25e-4 there, 2e-4 at 0.5 R), and its slope the
    // derivative of D.
    const double R = 0.005;
    for (const double frac : {1e-4, 0.01, 0.1, 0.3, 0.5, 0.8}) {
        const double d = frac * R;
        const DeepOverlap q = sneddonOverlap(d, R);
        const double closed = 2 * SimTK::Pi * (R - d) * kEstar / (SimTK::Pi * std::sqrt(R)) * (2.0 / 3.0) *
                              std::pow(q.D, 1.5);
        const double sneddon = sneddonForce(kEstar, R, d);
        EXPECT_NEAR(closed, sneddon, 3.5e-4 * sneddon) << "depth " << frac << " R";
        const double h = 1e-7 * R;
        EXPECT_NEAR(q.slope, (sneddonOverlap(d + h, R).D - sneddonOverlap(d - h, R).D) / (2 * h), 1e-6 * q.slope);
    }
    EXPECT_NEAR(sneddonOverlap(1e-6 * R, R).D / (1e-6 * R), 1.0, 1e-6);
    EXPECT_EQ(sneddonOverlap(0, R).D, 0.0);
}

TEST(DistributedSphereContact, ConvexSphereWithMeshCurvatureMatchesHertzOfTheRelativeRadius) {
    const double R2 = 0.04;  // the mesh: a sphere of 40 mm about the origin, its top patch
    FreeSphereRig rig(test::spherePatch(R2, 0, 0.25, 100, 0, 2 * SimTK::Pi, 400), true, true);
    const double Reff = kR * R2 / (kR + R2);
    for (const double d : {0.05e-3, 0.15e-3}) {
        const PfContactResult r = rig.at(Vec3(0, 0, R2 + kR - d));
        ASSERT_EQ(r.regions.size(), 1u);
        const double hertz = hertzSphereForce(kEstar, Reff, d);
        EXPECT_NEAR(r.force_on_sphere_G[2] / hertz, 1.0, d / Reff + 1e-2) << "depth " << d;
    }
}

TEST(DistributedSphereContact, ConformingGrooveMatchesEllipticHertzAtSmallOverlap) {
    // A 10 mm sphere in a concave cylindrical groove of 12.5 mm (the trochlea's kind of conformity): relative radii
    // Rx = R along the groove and Ry = R Rg / (Rg - R) = 50 mm across, Hertz's elliptic contact (non-conforming in
    // Hertz's sense while the contact stays small against Rg). Both laws, with the mesh's curvature, within
    // d / R + 1 % of it at 10 and 30 um (the geometric overlap 1.7 x 0.8 mm across at 30 um, on 0.02 mm cells).
    const double R = 0.010, Rg = 0.0125, Ry = R * Rg / (Rg - R);
    const TriangleMesh groove = test::cylindricalGroove(Rg, 0.16, 100, 0.0012, 120);
    FreeSphereRig dist(groove, true, true, 0, Vec3(0, 0, -1), R), perRegion(groove, false, true, 0, Vec3(0, 0, -1), R);
    for (const double d : {10e-6, 30e-6}) {
        const Vec3 centre(0.003e-3, 0, R - d);
        const double hertz = hertzEllipticForce(kEstar, R, Ry, d);
        const PfContactResult a = dist.at(centre), b = perRegion.at(centre);
        EXPECT_NEAR(a.force_on_sphere_G[2] / hertz, 1.0, d / R + 1e-2) << "distributed, depth " << d;
        EXPECT_NEAR(b.force_on_sphere_G[2] / hertz, 1.0, d / R + 1e-2) << "per-region, depth " << d;
        EXPECT_NEAR(a.force_on_sphere_G[1], 0.0, 1e-6 * a.total_N);
    }
}

TEST(DistributedSphereContact, TwoLobesJoinWithoutAJumpAndPushStraightUp) {
    // Shallow concave V (flanks at 5 deg), its crease along ground x and its flanks toward ground -z and +z (the
    // sphere body's medial and lateral sides), the sphere lowered along -y over the crease: it meets both flanks,
    // and the two patches join through the crease when the sphere's lowest point passes it, at centre height R.
    const double alpha = 5 * SimTK::Pi / 180;
    const SimTK::Transform heightToY(SimTK::Rotation(-SimTK::Pi / 2, SimTK::XAxis), Vec3(0));  // (x,y,z) -> (x,z,-y)
    const TriangleMesh groove = test::transformed(test::vGroove(alpha, 0.006, 120, 0.006, 240), heightToY);
    FreeSphereRig dist(groove, true, false, 0, Vec3(0, -1, 0)), perRegion(groove, false, false, 0, Vec3(0, -1, 0));
    double prev = -1, prevRegion = -1, largestStep = 0, largestRegionStep = 0;
    double prevTotal = -1, prevMedial = -1, largestTotalStep = 0, largestMedialStep = 0;
    int apart = 0, joined = 0;
    for (int i = 0; i <= 80; ++i) {
        const double h = kR + 0.02e-3 - i * 0.5e-6;  // through the join at kR
        const PfContactResult r = dist.at(Vec3(0.011e-3, h, 0));
        const PfContactResult q = perRegion.at(Vec3(0.011e-3, h, 0));
        ASSERT_FALSE(r.regions.empty());
        // Symmetric but for the grid's diagonals, which all run one way: no sideways force beyond that, and equal
        // medial and lateral forces.
        EXPECT_NEAR(r.force_on_sphere_G[2], 0.0, 1e-6 * r.total_N) << "height " << h;
        EXPECT_NEAR(r.medial_N, r.lateral_N, 1e-6 * r.total_N) << "height " << h;
        const double up = r.force_on_sphere_G[1];
        if (r.regions.size() == 2) {
            ++apart;
            // Apart, each lobe is a sphere on a flat flank at depth R - h cos(alpha).
            const double d = kR - h * std::cos(alpha);
            EXPECT_NEAR(up, 2 * std::cos(alpha) * flatLawForce(d), 3e-3 * up) << "height " << h;
            EXPECT_NEAR(r.total_N, 2 * flatLawForce(d), 3e-3 * r.total_N) << "height " << h;
        } else {
            ++joined;
        }
        if (prev >= 0) {
            largestStep = std::max(largestStep, std::abs(up - prev));
            largestTotalStep = std::max(largestTotalStep, std::abs(r.total_N - prevTotal));
            largestMedialStep = std::max(largestMedialStep, std::abs(r.medial_N - prevMedial));
            largestRegionStep = std::max(largestRegionStep, std::abs(q.force_on_sphere_G[1] - prevRegion));
        }
        prev = up;
        prevTotal = r.total_N;
        prevMedial = r.medial_N;
        prevRegion = q.force_on_sphere_G[1];
    }
    ASSERT_GT(apart, 10);
    ASSERT_GT(joined, 10);
    // Smooth: 0.5 um steps change the force by at most the slope times the step (dF/dh = 1.5 F / d at most, here
    // under 4 % of the final force); per region, the join drops about half of it.
    EXPECT_LT(largestStep, 0.04 * prev);
    EXPECT_LT(largestTotalStep, 0.04 * prevTotal);
    EXPECT_LT(largestMedialStep, 0.04 * prevMedial);
    EXPECT_GT(largestRegionStep, 0.3 * prevRegion);
}

TEST(DistributedSphereContact, DampingAndThePotentialsSlope) {
    FreeSphereRig rig(test::flatGrid(0.006, 120), true, false, 0.5);
    const double d = 0.1e-3;
    const PfContactResult still = rig.at(Vec3(0, 0, kR - d));
    const PfContactResult closing = rig.at(Vec3(0, 0, kR - d), Vec3(0, 0, -0.01));  // approaching at 1 cm/s
    // Each element's depth rate is the approach speed times the cosine of its angle from the normal (up to about
    // sqrt(2 d / R)), so the damping part is 1.5 c_H v F less a fraction of order d / R.
    const double damping = 1.5 * 0.5 * 0.01 * still.total_N;
    EXPECT_NEAR(closing.total_N - still.total_N, damping, damping * d / kR);
    EXPECT_LT(closing.total_N - still.total_N, damping);
    // The force is the discrete energy's gradient: -dV/dx_k = F_k by central differences, on these 0.1 mm cells
    // and on 1 mm ones, in the normal and a tangential direction (a sphere slid over a faceted flat).
    for (const int cells : {120, 12}) {
        FreeSphereRig elastic(test::flatGrid(0.006, cells), true, false);
        elastic.expectForceIsEnergyGradient(Vec3(0.37e-3, -0.21e-3, kR - d), std::to_string(cells) + " cells");
    }
}

TEST(DistributedSphereContact, TotalActsThroughTheCentre) {
    // Tilted flat under an offset sphere: the body force's moment about the sphere centre vanishes, and the forces
    // on the two bodies are equal and opposite.
    const SimTK::Transform tilt(SimTK::Rotation(0.3, SimTK::XAxis), Vec3(0));
    FreeSphereRig rig(test::transformed(test::flatGrid(0.01, 150), tilt), true, false);
    const Vec3 centre = tilt * Vec3(0.002, 0.001, kR - 0.15e-3);
    rig.at(centre);
    rig.system.realize(rig.state, SimTK::Stage::Dynamics);
    SimTK::Vector_<SimTK::SpatialVec> bodyForces(rig.matter.getNumBodies());
    bodyForces.setToZero();
    SimTK::Vector_<Vec3> particleForces(0);
    SimTK::Vector mobilityForces(rig.matter.getNumMobilities());
    mobilityForces.setToZero();
    rig.custom.calcForceContribution(rig.state, bodyForces, particleForces, mobilityForces);
    const SimTK::SpatialVec& onSphere = bodyForces[rig.body.getMobilizedBodyIndex()];
    const SimTK::SpatialVec& onGround = bodyForces[SimTK::GroundIndex];
    const double F = onSphere[1].norm();
    ASSERT_GT(F, 1.0);
    EXPECT_NEAR((onSphere[1] - rig.contact->evaluate(rig.state).force_on_sphere_G).norm(), 0.0, 1e-9 * F);
    EXPECT_NEAR((onSphere[1] + onGround[1]).norm(), 0.0, 1e-9 * F);
    // The body origin is at the centre: no moment on the sphere body; ground's moment is centre x (-F).
    EXPECT_NEAR(onSphere[0].norm(), 0.0, 1e-9 * F * kR);
    EXPECT_NEAR((onGround[0] - SimTK::cross(centre, onGround[1])).norm(), 0.0, 1e-9 * F * kR);
    // Along the tilted plane's normal.
    EXPECT_NEAR(SimTK::dot(onSphere[1] / F, tilt.R() * Vec3(0, 0, 1)), 1.0, 1e-9);
}

}  // namespace
}  // namespace trochlea
