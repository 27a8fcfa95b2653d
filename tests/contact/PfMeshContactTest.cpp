// The PF elastic-foundation contact (contact/PfMeshContact.h): the built-in dome button mesh pressed into a flat
// rigid plate against the closed form of a sphere on an elastic foundation with rays along the sphere's normals
// (linear law F = pi K R d^2 / h exactly, contact area 2 pi R d; nonlinear law by quadrature of the same
// integral), medial = lateral by symmetry, the centre of pressure under the apex, and the PF summary's totals.
#include "contact/PfMeshContact.h"

#include "ContactTestMeshes.h"
#include "bodies/ParametricDomeButton.h"
#include "contact/ElasticFoundationLaw.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace trochlea {
namespace {

using SimTK::Rotation;
using SimTK::Transform;
using SimTK::Vec3;

// Force of a sphere of radius R pressed to depth d into a rigid plane through an elastic foundation whose rays
// run along the sphere's inward normals: the ray at polar angle t (c = cos t) has depth s(c) = R - (R - d)/c, its
// pressure acts along the normal, so F = 2 pi R^2 int_{c0}^{1} P(s(c)) c dc with c0 = (R - d)/R. For the linear
// law P = K s/h this is pi K R d^2 / h exactly; here by composite Simpson for any law.
template <class Law>
double sphereOnPlaneForce(double R, double d, Law pressure) {
    const double c0 = (R - d) / R;
    const int n = 2000;
    const double hstep = (1 - c0) / n;
    double sum = 0;
    for (int i = 0; i <= n; ++i) {
        const double c = c0 + i * hstep;
        const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
        sum += w * pressure(R - (R - d) / c) * c;
    }
    return 2 * SimTK::Pi * R * R * sum * hstep / 3;
}

struct DomeOnPlate {
    DomeButtonParams dome;
    PfMeshLayer layer;
    MeshScene button, plate;
    explicit DomeOnPlate(int divisions)
        : dome(makeDome(divisions)), layer(makeLayer(dome)), button(makeDomeButton(dome)),
          plate(test::flatGrid(0.008, 160)) {}
    static DomeButtonParams makeDome(int divisions) {
        DomeButtonParams p;  // the built-in knee's button: 35 mm base, 8 mm dome, 2 mm base
        p.divisions = divisions;
        return p;
    }
    static PfMeshLayer makeLayer(const DomeButtonParams& p) {
        PfMeshLayer l;  // UHMWPE, E 550 MPa, nu 0.46 (the default knee's button material)
        l.thickness = meshExtentAlong(makeDomeButton(p), Vec3(-1, 0, 0));
        return l;
    }
    // The button (dome toward -X in its frame) turned so that -X points to -Z, the apex at z = -depth below the
    // plate's surface z = 0, shifted in x-y by `offset`.
    Transform X_TC(double depth, const Vec3& offset = Vec3(0)) const {
        const double apex = dome.base_thickness + dome.dome_height;
        return Transform(Rotation(-SimTK::Pi / 2, SimTK::YAxis), Vec3(offset[0], offset[1], apex - depth));
    }
};

TEST(PfMeshContact, ButtonThicknessIsTheDomeApexHeight) {
    DomeButtonParams p;
    EXPECT_NEAR(meshExtentAlong(makeDomeButton(p), Vec3(-2, 0, 0)), p.base_thickness + p.dome_height, 1e-15);
}

TEST(PfMeshContact, DomeOnPlaneMatchesTheSphereFoundationClosedForm) {
    DomeOnPlate s(192);
    const ElasticFoundationOptions o = pfMeshContactOptions(s.layer);
    const double K = foundationModulus(o.E, o.nu), h = foundationThickness(o), R = s.dome.sphereRadius();
    // Compartments split by the sign of the plate's y (F's z along T's y): mirror images under y -> -y.
    const Transform X_TF(Rotation(-SimTK::Pi / 2, SimTK::XAxis), Vec3(0));
    ASSERT_NEAR((X_TF.R() * Vec3(0, 0, 1))[1], 1.0, 1e-15);
    MeshOverlapWorkspace ws;
    EfContactResult r;
    for (double depth : {0.1e-3, 0.2e-3, 0.3e-3}) {
        evaluateElasticFoundation(s.button, s.plate, s.X_TC(depth), X_TF, o, ws, r);
        const double closed = SimTK::Pi * K * R * depth * depth / h;
        const double quad = sphereOnPlaneForce(R, depth, [&](double d) { return linearFoundationPressure(K, h, d); });
        ASSERT_NEAR(quad, closed, 1e-9 * closed);  // the quadrature reproduces the closed form
        const double Fz = r.total.force[2];  // on the button: +z, away from the plate
        std::printf("depth %.2f mm: F %.3f N (closed form %.3f N, err %.3f%%), area %.3f mm^2 (2 pi R d %.3f)\n",
                    depth * 1e3, Fz, closed, 100 * (Fz / closed - 1), r.total.area * 1e6,
                    2 * SimTK::Pi * R * depth * 1e6);
        EXPECT_NEAR(Fz, closed, 0.01 * closed) << depth;
        EXPECT_NEAR(r.total.load_N, closed, 0.01 * closed) << depth;
        // Tangential force and the centre of pressure: zero and under the apex by symmetry.
        EXPECT_LT(std::hypot(r.total.force[0], r.total.force[1]), 1e-9 * Fz);
        EXPECT_LT(std::hypot(r.total.centre_of_pressure[0], r.total.centre_of_pressure[1]), 1e-9);
        EXPECT_NEAR(r.medial.load_N, r.lateral.load_N, 1e-9 * Fz);
        // Area: triangles in contact, against the cap area 2 pi R d (to the patch's edge resolution).
        EXPECT_NEAR(r.total.area, 2 * SimTK::Pi * R * depth, 0.06 * 2 * SimTK::Pi * R * depth);

        const PfContactResult pf = summarizePfMeshContact(r);
        EXPECT_DOUBLE_EQ(pf.total_N, r.total.load_N);
        EXPECT_DOUBLE_EQ(pf.medial_N + pf.lateral_N, pf.total_N);
        ASSERT_EQ(pf.regions.size(), 2u);
        EXPECT_NEAR(pf.regions[0].depth, depth, 0.02 * depth);  // the deepest ray: near the apex
        EXPECT_NEAR(pf.force_on_sphere_G[2], Fz, 1e-12 * Fz);
    }
}

TEST(PfMeshContact, DomeOnPlaneNonlinearLawMatchesQuadrature) {
    DomeOnPlate s(192);
    s.layer.nonlinear = true;
    const ElasticFoundationOptions o = pfMeshContactOptions(s.layer);
    const double K = foundationModulus(o.E, o.nu), h = foundationThickness(o), R = s.dome.sphereRadius();
    MeshOverlapWorkspace ws;
    EfContactResult r;
    for (double depth : {0.2e-3, 0.6e-3}) {
        evaluateElasticFoundation(s.button, s.plate, s.X_TC(depth, Vec3(1e-3, -2e-3, 0)), Transform(), o, ws, r);
        const double quad =
            sphereOnPlaneForce(R, depth, [&](double d) { return nonlinearFoundationPressure(K, h, d); });
        EXPECT_NEAR(r.total.force[2], quad, 0.01 * quad) << depth;
        // Above the linear law's force (-ln(1 - x) > x), by the closed-form margin at this depth.
        EXPECT_GT(r.total.force[2], SimTK::Pi * K * R * depth * depth / h);
    }
}

TEST(PfMeshContact, ErrorShrinksWithTheButtonMeshResolution) {
    const double depth = 0.2e-3;
    double err[2];
    int k = 0;
    for (int divisions : {48, 192}) {
        DomeOnPlate s(divisions);
        const ElasticFoundationOptions o = pfMeshContactOptions(s.layer);
        const double K = foundationModulus(o.E, o.nu), h = foundationThickness(o), R = s.dome.sphereRadius();
        MeshOverlapWorkspace ws;
        EfContactResult r;
        evaluateElasticFoundation(s.button, s.plate, s.X_TC(depth), Transform(), o, ws, r);
        err[k++] = std::abs(r.total.force[2] / (SimTK::Pi * K * R * depth * depth / h) - 1);
        std::printf("divisions %d: relative force error %.4f\n", divisions, err[k - 1]);
    }
    EXPECT_LT(err[1], err[0]);
}

}  // namespace
}  // namespace trochlea
