// The free tibia on the Grand Challenge DM knee (OpenSim import, read where it lies; skipped without ../shared):
// the quasi-static sweep 0-120 deg with the tibia's other five coordinates in equilibrium, and the seated extension end to
// end, both from the model's default pose.
#include "KneeTestModels.h"
#include "TestPaths.h"

#include "engine/ModelLoader.h"
#include "engine/Units.h"
#include "knee/KneeModel.h"
#include "knee/QuasiStaticSweep.h"
#include "knee/SeatedExtension.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace trochlea;

namespace {

TEST(DmFreeTibia, SweepConvergesFrom0To120WithThePatellaInTheGroove) {
    // Issue 4 part 3: from the model's default pose, equilibrium at every angle of 0-120 deg. Until the
    // quadriceps line kept to its wrap cylinder's quadrant (+x, anterior), its straight line crossed the
    // cylinder's axis near 120 deg, the "shorter way around" jumped to the posterior side, and the patella was
    // pulled out of the groove (no PF contact, patellar flexion 45 deg at 120 deg of knee flexion).
    const std::string dir = test::dmGeometryDir();
    if (dir.empty()) GTEST_SKIP() << "shared DM folder (../shared/geometry/grand-challenge-dm) is absent";
    ModelDescription d = loadAnyModel(dir + "/DM.osim");
    ASSERT_TRUE(d.tf_contact.has_value());  // from the femur-tibia Smith2018ArticularContactForce
    const ActivityResult r = test::runSweep(d, 0, 120, 10, true);
    ASSERT_TRUE(r.ok) << r.failure;
    ASSERT_EQ(r.table.rows().size(), 13u);
    test::expectConvergedInTheGroove(r);
    const auto med = r.table.column("tf_contact_medial_N"), lat = r.table.column("tf_contact_lateral_N"),
               knee_flex = r.table.column("flexion_deg"), pat_flex = r.table.column("patella_flexion_deg");
    for (std::size_t i = 0; i < med.size(); ++i) {
        EXPECT_GT(med[i] + lat[i], 1.0) << "row " << i;  // the tibia rests on the femur
        // The patella flexes with the knee and less than it (about 0.6-0.8 x in flexion).
        if (i > 0) {
            EXPECT_GT(pat_flex[i], pat_flex[i - 1]) << "row " << i;
        }
        if (knee_flex[i] >= 30) {
            EXPECT_LT(pat_flex[i], knee_flex[i]) << "row " << i;
        }
    }
}

TEST(DmFreeTibia, SeatedExtensionRunsEndToEnd) {
    const std::string dir = test::dmGeometryDir();
    if (dir.empty()) GTEST_SKIP() << "shared DM folder (../shared/geometry/grand-challenge-dm) is absent";
    ModelDescription d = loadAnyModel(dir + "/DM.osim");
    KneeModel knee(d);
    SeatedExtension act(d);
    const ActivityResult r = act.run(knee);
    ASSERT_TRUE(r.ok) << r.failure;
    const auto time = r.table.column("time_s"), flex = r.table.column("flexion_deg");
    const ExtensionProfile p{units::deg(80), units::deg(10), d.activity.speed, 0.25};
    ASSERT_GT(time.back(), p.duration() - d.activity.sample_interval - 1e-9);
    double worst = 0;
    for (std::size_t i = 0; i < time.size(); ++i)
        worst = std::max(worst, std::abs(flex[i] - units::toDeg(p.flexion(time[i]))));
    EXPECT_LT(worst, 1.5) << "largest tracking error " << worst << " deg";  // measured 0.66 deg
    const auto pf = r.table.column("pf_contact_total_N");
    EXPECT_GT(*std::min_element(pf.begin(), pf.end()), 0.0);  // never lost
    // A slow (20 deg/s) extension is nearly quasi-static: from one 0.01 s sample to the next the PF force moves
    // by about its static slope, 1-2 N. The 99th percentile of those changes stays below 5 N; with the
    // controller's rate feedback on the tibia's angular velocity a 33 Hz oscillation (PF 35-160 N) made it 86 N.
    std::vector<double> change;
    for (std::size_t i = 1; i < pf.size(); ++i) change.push_back(std::abs(pf[i] - pf[i - 1]));
    std::sort(change.begin(), change.end());
    EXPECT_LT(change[change.size() * 99 / 100], 5.0) << "PF force oscillates between samples";
}

}  // namespace
