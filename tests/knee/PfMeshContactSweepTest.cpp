// The PF contact's two models on the built-in knee (pf_contact model: sphere, Hertz per region, against model:
// mesh, the button mesh on the femoral mesh by elastic foundation with the button's own UHMWPE layer): the
// quasi-static sweep 0-90 deg converges with both, and they agree on the PF force and the patella's tracking
// within bands set by the physics (see the comments), not tuned to the result. On the DM knee (skipped without
// ../shared) the mesh model runs the same sweep.
#include "KneeTestModels.h"
#include "TestPaths.h"

#include "engine/ModelLoader.h"
#include "engine/Units.h"
#include "knee/KneeModel.h"
#include "knee/QuasiStaticSweep.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace trochlea;

namespace {

ActivityResult sweep0To90(ModelDescription d) { return test::runSweep(std::move(d), 0, 90, 5); }

ModelDescription meshModel(ModelDescription d) {
    d.pf_contact.model = PfContactModel::Model::Mesh;
    // The casting (button) mesh sets the elastic foundation's resolution: 192 divisions put the dome-on-plate
    // force within 0.7 % of its closed form at 0.1-0.3 mm depth (tests/contact/PfMeshContactTest.cpp; 48: 6 %).
    if (d.patellar_button.builtin) d.patellar_button.builtin->divisions = 192;
    return d;
}

void expectConverged(const ActivityResult& r, const char* what) {
    ASSERT_TRUE(r.ok) << what << ": " << r.failure;
    const auto conv = r.table.column("eq_converged");
    const auto resF = r.table.column("eq_residual_force_N");
    const auto force = r.table.column("pf_contact_total_N");
    for (std::size_t i = 0; i < conv.size(); ++i) {
        EXPECT_EQ(conv[i], 1.0) << what << " row " << i;
        EXPECT_LE(resF[i], 1e-6) << what << " row " << i;
        EXPECT_GT(force[i], 0.0) << what << " row " << i;
    }
}

TEST(PfMeshContactSweep, BuiltInKneeMeshModelAgreesWithTheSphereModel) {
    const ModelDescription d = test::defaultModel();
    const ActivityResult sphere = sweep0To90(d);
    const ActivityResult mesh = sweep0To90(meshModel(d));
    expectConverged(sphere, "sphere");
    expectConverged(mesh, "mesh");
    ASSERT_EQ(sphere.table.rows().size(), 19u);
    ASSERT_EQ(mesh.table.rows().size(), 19u);
    const auto flex = sphere.table.column("flexion_deg");
    const auto fs = sphere.table.column("pf_contact_total_N"), fm = mesh.table.column("pf_contact_total_N");
    const auto ts = sphere.table.column("patella_tilt_deg"), tm = mesh.table.column("patella_tilt_deg");
    const auto ss = sphere.table.column("patella_shift_mm"), sm = mesh.table.column("patella_shift_mm");
    const auto ds = sphere.table.column("pf_contact_max_depth_mm"), dm = mesh.table.column("pf_contact_max_depth_mm");
    const auto am = mesh.table.column("pf_contact_area_mm2");
    std::printf("flexion | PF force N sphere mesh | tilt deg sphere mesh | shift mm sphere mesh | depth mm sphere "
                "mesh | area mm2 mesh\n");
    for (std::size_t i = 0; i < flex.size(); ++i) {
        std::printf("%5.0f | %8.2f %8.2f | %7.3f %7.3f | %7.3f %7.3f | %6.4f %6.4f | %6.2f\n", flex[i], fs[i], fm[i],
                    ts[i], tm[i], ss[i], sm[i], ds[i], dm[i], am[i]);
        // The PF force is set by the statics of the patella (quadriceps, tendon and retinacula acting about the
        // contact), not by the contact law: the two laws give different depths for one force (Hertz
        // F ~ d^1.5 sqrt(R) E*, foundation F ~ pi K R d^2 / h), and a few hundredths of a mm of depth move the
        // patella too little to change its force balance much. 5 % allows for the mesh model's contact spreading
        // over the groove's two facets (the force's line through the centre of pressure, not through the sphere's
        // deepest points).
        EXPECT_NEAR(fm[i], fs[i], 0.05 * fs[i]) << "flexion " << flex[i];
        // Tracking: both contacts act normal to the same femoral surface on the same dome; within 1 deg and 0.5 mm.
        EXPECT_NEAR(tm[i], ts[i], 1.0) << "flexion " << flex[i];
        EXPECT_NEAR(sm[i], ss[i], 0.5) << "flexion " << flex[i];
        EXPECT_GT(am[i], 0.0) << "flexion " << flex[i];
    }
}

TEST(PfMeshContactSweep, DmKneeMeshModelConvergesFrom0To90) {
    const std::string dir = test::dmGeometryDir();
    if (dir.empty()) GTEST_SKIP() << "shared DM folder (../shared/geometry/grand-challenge-dm) is absent";
    const ModelDescription d = loadAnyModel(dir + "/DM.osim");
    const ActivityResult sphere = sweep0To90(d);
    const ActivityResult mesh = sweep0To90(meshModel(d));
    expectConverged(sphere, "sphere");
    expectConverged(mesh, "mesh");
    const auto flex = mesh.table.column("flexion_deg");
    const auto fs = sphere.table.column("pf_contact_total_N"), fm = mesh.table.column("pf_contact_total_N");
    const auto ts = sphere.table.column("patella_tilt_deg"), tm = mesh.table.column("patella_tilt_deg");
    const auto ss = sphere.table.column("patella_shift_mm"), sm = mesh.table.column("patella_shift_mm");
    std::printf("DM flexion | PF force N sphere mesh | tilt deg sphere mesh | shift mm sphere mesh\n");
    for (std::size_t i = 0; i < flex.size(); ++i)
        std::printf("%5.0f | %8.2f %8.2f | %7.3f %7.3f | %7.3f %7.3f\n", flex[i], fs[i], fm[i], ts[i], tm[i], ss[i],
                    sm[i]);
}

}  // namespace
