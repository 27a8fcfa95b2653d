// The squat 0 -> 90 -> 0 deg on the Grand Challenge DM knee (issue 5; OpenSim import, read where it lies; skipped
// without ../shared): the four imported quadriceps bundles that end on the patella (rectus femoris and the three
// vasti, wrapping over their femoral cylinders on the quadrant's side) carry the rig's ankle load. It completes,
// tracks the target flexion within 3 deg at every sample (measured 2.33 deg, the lag at the turn near 90 deg),
// every sharing is feasible and the patella stays pressed on the femoral component, in the groove.
#include "KneeTestModels.h"
#include "TestPaths.h"

#include "engine/ModelLoader.h"
#include "engine/Units.h"
#include "knee/KneeModel.h"
#include "knee/Squat.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace trochlea;

namespace {

TEST(DmSquat, RunsZeroToNinetyAndBackTrackingWithPfContact) {
    const std::string dir = test::dmGeometryDir();
    if (dir.empty()) GTEST_SKIP() << "shared DM folder (../shared/geometry/grand-challenge-dm) is absent";
    ModelDescription d = loadAnyModel(dir + "/DM.osim");
    KneeModel knee(d);
    Squat squat(d);
    const ActivityResult r = squat.run(knee);
    ASSERT_TRUE(r.ok) << r.failure;
    const auto t = r.table.column("time_s"), flex = r.table.column("flexion_deg");
    const auto feasible = r.table.column("sharing_feasible");
    const auto pf = r.table.column("pf_contact_total_N"), tilt = r.table.column("patella_tilt_deg");
    const auto boi = r.table.column("boi"), muscle = r.table.column("muscle_force_total_N");
    const double half_s = std::abs(squat.settings().to - squat.settings().from) / squat.settings().speed;
    ASSERT_GT(t.back(), 2 * half_s);  // the whole cycle was sampled
    const double worst = test::largestTrackingErrorDeg(r);
    double deepest = 0, muscleAtDeepest = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
        EXPECT_EQ(feasible[i], 1.0) << "t " << t[i];
        EXPECT_GT(pf[i], 1.0) << "t " << t[i];  // PF contact kept
        EXPECT_LT(std::abs(tilt[i]), 30.0) << "t " << t[i];
        EXPECT_LT(boi[i], 0.75) << "t " << t[i];  // not subluxed
        if (flex[i] > deepest) {
            deepest = flex[i];
            muscleAtDeepest = muscle[i];
        }
    }
    std::printf("DM squat: largest tracking error %.3f deg, deepest %.2f deg, muscle tension there %.0f N\n", worst,
                deepest, muscleAtDeepest);
    EXPECT_LT(worst, 3.0);
    EXPECT_GT(deepest, 87.0);
    // The muscles hold the ankle load's flexion moment: far more than the load itself at depth.
    EXPECT_GT(muscleAtDeepest, 3.0 * squat.settings().ankleLoad_N());
}

}  // namespace
