// The quasi-static sweep on the Grand Challenge DM knee (OpenSim import, read where it lies; skipped without
// ../shared): equilibrium at every angle of 0-90 deg in 5-degree steps, the patella pressed on the femoral
// component throughout, its flexion rising with knee flexion, and the sulcus found on the mesh (BOI defined).
#include "TestPaths.h"

#include "engine/ModelLoader.h"
#include "engine/Units.h"
#include "knee/KneeModel.h"
#include "knee/QuasiStaticSweep.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace trochlea;

namespace {

TEST(DmSweep, ConvergesFrom0To90WithPatellarFlexionRising) {
    const std::string dir = test::dmGeometryDir();
    if (dir.empty()) GTEST_SKIP() << "shared DM folder (../shared/geometry/grand-challenge-dm) is absent";
    ModelDescription d = loadAnyModel(dir + "/DM.osim");
    d.sweep.flexion_from = 0;
    d.sweep.flexion_to = units::deg(90);
    d.sweep.flexion_step = units::deg(5);
    KneeModel knee(d);
    EXPECT_FALSE(knee.implants().sulcus_F.empty());
    QuasiStaticSweep sweep(d.sweep);
    const ActivityResult r = sweep.run(knee);
    ASSERT_TRUE(r.ok) << r.failure;
    ASSERT_EQ(r.table.rows().size(), 19u);
    const auto conv = r.table.column("eq_converged");
    const auto resF = r.table.column("eq_residual_force_N");
    const auto force = r.table.column("pf_contact_total_N");
    const auto patFlex = r.table.column("patella_flexion_deg");
    const auto boi = r.table.column("boi");
    for (std::size_t i = 0; i < conv.size(); ++i) {
        EXPECT_EQ(conv[i], 1.0) << "row " << i;
        EXPECT_LE(resF[i], 1e-6) << "row " << i;
        EXPECT_GT(force[i], 0.0) << "row " << i;  // the quadriceps presses the patella on the femur
        EXPECT_TRUE(std::isfinite(boi[i])) << "row " << i;
        if (i > 0) {
            EXPECT_GT(patFlex[i], patFlex[i - 1]) << "row " << i;
        }
    }
}

}  // namespace
