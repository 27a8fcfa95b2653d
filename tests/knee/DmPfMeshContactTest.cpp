// The DM knee's patellofemoral contact as the elastic foundation DM.osim states (pf_contact model: mesh, as in
// data/models/dm_pf_mesh.yaml: the button's 46.3 MPa, nu 0.46 layer, h = 10 mm, the lumped thickness of JAM's
// Smith2018ArticularContactForce, linear law). Skipped without ../shared/geometry/grand-challenge-dm.
// 1. Resolution: DM's own button mesh (16,791 triangles, edges ~0.48 mm) pressed into a rigid flat plate gives the
//    closed form of a sphere on a rigid-backed linear foundation, F = pi K R d^2 / h (rays along the sphere's
//    normals; R the fitted dome radius), at the depths the DM activities reach.
// 2. The DM squat with that contact runs end to end with the patella kept on the femoral component, and no ray is
//    deeper than the button's 5 mm layer, unlike the Hertz half-space default, whose sphere sinks 8.3 mm into the
//    femoral mesh at 90 deg.
#include "KneeTestModels.h"
#include "TestPaths.h"
#include "contact/ContactTestMeshes.h"

#include "bodies/ImplantGeometry.h"
#include "contact/ElasticFoundationContact.h"
#include "contact/ElasticFoundationLaw.h"
#include "contact/MeshScene.h"
#include "contact/PfMeshContact.h"
#include "engine/ModelLoader.h"
#include "knee/KneeModel.h"
#include "knee/Squat.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

using namespace trochlea;
using SimTK::Rotation;
using SimTK::Transform;
using SimTK::UnitVec3;
using SimTK::Vec3;

namespace {

// DM.osim imported with pf_contact model: mesh, as data/models/dm_pf_mesh.yaml selects (docs/model-file.md,
// "The DM knee's PF contact").
ModelDescription dmWithMeshPf(const std::string& dir) {
    ModelDescription d = loadAnyModel(dir + "/DM.osim");
    d.pf_contact.model = PfContactModel::Model::Mesh;  // the layer, depths and law: the import's (DM.osim's pair)
    EXPECT_EQ(d.pf_contact.layer_thickness, 0.010);      // JAM lumped h: button 5 mm + femoral component 5 mm
    EXPECT_EQ(d.pf_contact.max_proximity, 0.020);        // DM.osim pf_contact max_proximity
    EXPECT_FALSE(d.pf_contact.nonlinear);                // elastic_foundation_formulation linear
    return d;
}

TEST(DmPfMeshContact, TheMappingFileGivesDmOsimsLayer) {
    const std::string dir = test::dmGeometryDir();
    if (dir.empty()) GTEST_SKIP() << "shared DM folder (../shared/geometry/grand-challenge-dm) is absent";
    const std::string yaml = test::dataDir() + "/models/dm_pf_mesh.yaml";
    // Its model path is relative to the file, for a checkout beside ../shared (as data/models/dm_mpfl.yaml).
    if (!std::filesystem::exists(std::filesystem::path(test::dataDir()) / "../../shared/geometry/grand-challenge-dm"))
        GTEST_SKIP() << yaml << ": its model path ../../../shared/... does not resolve from this checkout";
    const ModelDescription m = loadAnyModel(yaml);
    EXPECT_EQ(m.pf_contact.model, PfContactModel::Model::Mesh);
    EXPECT_DOUBLE_EQ(m.pf_contact.layer_thickness, 0.010);
    EXPECT_DOUBLE_EQ(m.pf_contact.max_proximity, 0.020);
    EXPECT_FALSE(m.pf_contact.nonlinear);
    EXPECT_EQ(m.patellar_button.material.youngs_modulus_pa, 46.3e6);
    EXPECT_EQ(m.patellar_button.material.poisson_ratio, 0.46);
    // The import alone gives model: mesh the same layer (OsimImport: the PF pair's).
    const ModelDescription d = dmWithMeshPf(dir), imported = loadAnyModel(dir + "/DM.osim");
    EXPECT_EQ(imported.pf_contact.layer_thickness, d.pf_contact.layer_thickness);
    EXPECT_EQ(imported.pf_contact.max_proximity, d.pf_contact.max_proximity);
}

TEST(DmPfMeshContact, DmButtonMeshOnAPlateMatchesTheSphereFoundationClosedForm) {
    const std::string dir = test::dmGeometryDir();
    if (dir.empty()) GTEST_SKIP() << "shared DM folder (../shared/geometry/grand-challenge-dm) is absent";
    const ModelDescription d = dmWithMeshPf(dir);
    const ImplantGeometry g = buildImplantGeometry(d);
    ASSERT_TRUE(g.button_cap_fitted);
    const double R = g.button_sphere_P.radius;
    // The cap axis in the button mesh frame, and the mesh's apex along it (its extreme vertex).
    const Vec3 axis_M = ~g.X_PM_button.R() * g.button_cap_axis_P;
    double apex = -std::numeric_limits<double>::infinity();
    for (const Vec3& v : g.button_M.vertices) apex = std::max(apex, SimTK::dot(v, axis_M));
    const Vec3 centre_M = ~g.X_PM_button * g.button_sphere_P.centre;
    std::printf("DM button: fitted sphere apex - mesh apex %.4f mm\n", (SimTK::dot(centre_M, axis_M) + R - apex) * 1e3);

    PfMeshLayer layer;
    layer.E = d.patellar_button.material.youngs_modulus_pa;
    layer.nu = d.patellar_button.material.poisson_ratio;
    layer.thickness = d.pf_contact.layer_thickness;
    layer.max_proximity = d.pf_contact.max_proximity;
    EXPECT_EQ(layer.E, 46.3e6);  // the import: DM.osim's patella_implant elastic_modulus and poissons_ratio
    EXPECT_EQ(layer.nu, 0.46);
    const ElasticFoundationOptions o = pfMeshContactOptions(layer);
    const double K = foundationModulus(o.E, o.nu), h = foundationThickness(o);
    EXPECT_NEAR(K, 0.54 * 46.3e6 / (1.46 * 0.08), 1e-6 * K);  // (1 - nu) E / ((1 + nu)(1 - 2 nu))
    EXPECT_EQ(h, 0.010);

    const MeshScene button(g.button_M), flat(test::flatGrid(0.015, 150));  // plate cells 0.2 mm
    MeshOverlapWorkspace ws;
    EfContactResult r;
    // Button frame M turned so that its cap axis points to -z, the apex `depth` below the plate's surface.
    const Rotation R_align =
        Rotation(UnitVec3(Vec3(0, 0, -1)), SimTK::ZAxis) * ~Rotation(UnitVec3(axis_M), SimTK::ZAxis);
    const Vec3 c_T = R_align * centre_M;  // the sphere's centre over the plate's origin
    ASSERT_NEAR((R_align * axis_M - Vec3(0, 0, -1)).norm(), 0, 1e-12);
    // The rays start at the triangles' centres, which lie inside the sphere through the vertices by the facets'
    // sagitta: every ray's depth is short by about that much. Its mean over the dome's central 20 deg.
    double sag = 0;
    int nSag = 0;
    for (const auto& t : g.button_M.triangles) {
        const Vec3 c = (g.button_M.vertices[t[0]] + g.button_M.vertices[t[1]] + g.button_M.vertices[t[2]]) / 3;
        const Vec3 u = c - centre_M;
        if (SimTK::dot(u, axis_M) < std::cos(SimTK::Pi / 9) * u.norm()) continue;
        sag += R - u.norm();
        ++nSag;
    }
    ASSERT_GT(nSag, 0);
    sag /= nSag;
    std::printf("DM button on a plate: R %.3f mm, K %.1f MPa, h %.0f mm, %zu button triangles, mean centre sagitta "
                "%.4f mm\n", R * 1e3, K * 1e-6, h * 1e3, g.button_M.triangleCount(), sag * 1e3);
    EXPECT_GT(sag, 0);
    EXPECT_LT(sag, 5e-6);  // facets of ~0.1 mm^2 on R 19 mm: circumradius^2 / 2R ~ 2 um
    for (double depth : {0.1e-3, 0.3e-3, 0.6e-3, 1.0e-3}) {
        const Transform X_TC(R_align, Vec3(-c_T[0], -c_T[1], apex - depth));  // the mesh's apex at z = -depth
        evaluateElasticFoundation(button, flat, X_TC, Transform(), o, ws, r);
        const double closed = SimTK::Pi * K * R * depth * depth / h;
        const double shifted = SimTK::Pi * K * R * (depth - sag) * (depth - sag) / h;  // rays short by the sagitta
        const double Fz = r.total.force[2];
        std::printf("  depth %.2f mm: F %.3f N, closed form %.3f N (err %+.3f %%; with d - sagitta %+.3f %%), area "
                    "%.2f mm^2 (2 pi R d %.2f)\n", depth * 1e3, Fz, closed, 100 * (Fz / closed - 1),
                    100 * (Fz / shifted - 1), r.total.area * 1e6, 2 * SimTK::Pi * R * depth * 1e6);
        // Each ray's depth is short by between 0 (a vertex) and the centre's sagitta, so F lies between the closed
        // form at d - sagitta and at d (-2.4 % at 0.1 mm to -0.26 % at 1 mm against the latter: the facets, a fixed
        // depth offset ~ 1 um, not the patch's size), with 0.5 % for the contact circle cutting the 0.48 mm facets.
        EXPECT_GT(Fz, (1 - 0.005) * shifted) << depth;
        EXPECT_LT(Fz, (1 + 0.005) * closed) << depth;
        EXPECT_NEAR(r.total.area, 2 * SimTK::Pi * R * depth, 0.10 * 2 * SimTK::Pi * R * depth) << depth;
    }
}

TEST(DmPfMeshContact, SquatWithTheDmFoundationStaysWithinTheLayer) {
    const std::string dir = test::dmGeometryDir();
    if (dir.empty()) GTEST_SKIP() << "shared DM folder (../shared/geometry/grand-challenge-dm) is absent";
    const ModelDescription d = dmWithMeshPf(dir);
    KneeModel knee(d);
    Squat squat(d);
    const ActivityResult r = squat.run(knee);
    ASSERT_TRUE(r.ok) << r.failure;
    const auto t = r.table.column("time_s"), flex = r.table.column("flexion_deg");
    const auto pf = r.table.column("pf_contact_total_N"), depth = r.table.column("pf_contact_max_depth_mm");
    const auto boi = r.table.column("boi"), tilt = r.table.column("patella_tilt_deg");
    const double half_s = std::abs(squat.settings().to - squat.settings().from) / squat.settings().speed;
    ASSERT_GT(t.back(), 2 * half_s);  // the whole cycle was sampled
    double deepest = 0, maxDepth = 0, maxPf = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
        EXPECT_GT(pf[i], 1.0) << "t " << t[i];  // PF contact kept
        EXPECT_LT(std::abs(tilt[i]), 30.0) << "t " << t[i];
        EXPECT_LT(boi[i], 0.75) << "t " << t[i];  // not subluxed
        deepest = std::max(deepest, flex[i]);
        maxDepth = std::max(maxDepth, depth[i]);
        maxPf = std::max(maxPf, pf[i]);
    }
    std::printf("DM squat, mesh PF: deepest %.2f deg, PF peak %.0f N, deepest ray %.3f mm\n", deepest, maxPf, maxDepth);
    EXPECT_GT(deepest, 87.0);
    // The deepest ray stays within the button's own 5 mm polyethylene layer (DM.osim's thickness; the lumped h is
    // 10 mm), where the foundation means something: the default Hertz sphere overlaps the femoral mesh by 8.3 mm
    // at 90 deg. (Measured 2.84 mm, at the button's flat periphery, beyond the spherical dome: see
    // docs/model-file.md, "The DM knee's PF contact".)
    EXPECT_LT(maxDepth, 5.0);
    EXPECT_GT(maxPf, 500.0);  // the squat loads the PF joint (1.8 kN by 50 deg with the sphere model)
}

}  // namespace
