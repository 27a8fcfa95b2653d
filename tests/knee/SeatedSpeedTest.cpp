// What the seated extension's speed rests on, on the built-in knee: the bdf2 integrator (CPodes BDF, order <= 2)
// against full-order CPodes at a 30 times tighter accuracy over a short cycle, and the static quadriceps-force
// table, now solved by continuation upward from the turning point, against the same table solved downward.
#include "KneeTestModels.h"

#include "engine/NaturalCubicSpline.h"
#include "engine/Units.h"
#include "knee/KneeEquilibrium.h"
#include "knee/KneeModel.h"
#include "knee/SeatedExtension.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace trochlea;

namespace {

ModelDescription shortCycle(const std::string& integrator, double accuracy) {
    ModelDescription d = test::defaultModel();
    d.activity.type = "seated-extension";
    d.activity.range_given = true;
    d.sweep.flexion_from = units::deg(80);
    d.sweep.flexion_to = units::deg(65);
    d.activity.integrator = integrator;
    d.activity.integrator_given = true;
    if (accuracy > 0) {  // else the activity's default
        d.activity.accuracy = accuracy;
        d.activity.accuracy_given = true;
    }
    d.activity.stop_on_lift_off = false;
    return d;
}

// 80 -> 65 -> 80 deg at 20 deg/s (2 s): the default integrator at its default accuracy follows the reference's
// flexion, patellofemoral force and patellar tilt sample by sample (the whole cycle's differences against bdf2 at
// 3e-5 are in knee/DynamicRun.h).
TEST(SeatedExtensionIntegrator, Bdf2AgreesWithFullOrderCpodesAtTighterAccuracy) {
    ASSERT_STREQ(SeatedExtension::kDefaultIntegrator, "bdf2");
    const ModelDescription fast = shortCycle("bdf2", 0), ref = shortCycle("cpodes", 1e-5);
    KneeModel k1(fast), k2(ref);
    SeatedExtension a1(fast), a2(ref);
    const ActivityResult r1 = a1.run(k1), r2 = a2.run(k2);
    ASSERT_TRUE(r1.ok) << r1.failure;
    ASSERT_TRUE(r2.ok) << r2.failure;
    ASSERT_EQ(r1.table.rows().size(), r2.table.rows().size());
    ASSERT_GT(r1.table.rows().size(), 150u);  // 2 s at 0.01 s
    const auto f1 = r1.table.column("flexion_deg"), f2 = r2.table.column("flexion_deg");
    const auto p1 = r1.table.column("pf_contact_total_N"), p2 = r2.table.column("pf_contact_total_N");
    const auto t1 = r1.table.column("patella_tilt_deg"), t2 = r2.table.column("patella_tilt_deg");
    double df = 0, dp = 0, dt = 0, peak = 0;
    for (std::size_t i = 0; i < f1.size(); ++i) {
        df = std::max(df, std::abs(f1[i] - f2[i]));
        dp = std::max(dp, std::abs(p1[i] - p2[i]));
        dt = std::max(dt, std::abs(t1[i] - t2[i]));
        peak = std::max(peak, std::abs(p2[i]));
    }
    EXPECT_GT(peak, 50.0);  // the patella is loaded
    EXPECT_LT(df, 0.05) << "flexion deg";
    EXPECT_LT(dp, 0.01 * peak) << "PF force N";
    EXPECT_LT(dt, 0.1) << "patellar tilt deg";
}

// The table's forces are equilibria, not artefacts of the path that reached them: solved from 60 deg upward and
// from 66 deg downward, in 1 deg steps, they agree at every grid angle.
TEST(SeatedExtensionTable, StaticForceDoesNotDependOnTheContinuationDirection) {
    ModelDescription d = test::defaultModel();
    KneeModel knee(d);
    knee.setGravity(SimTK::Vec3(-d.gravity_F.norm(), 0, 0));  // the seated posture
    const double lo = units::deg(60), hi = units::deg(66), step = units::deg(1);
    const KneeEquilibriumReport atLo = solveKneeEquilibriumAt(knee, lo, true);
    ASSERT_TRUE(atLo.eq.converged) << atLo.eq.message;
    const StaticQuadricepsTable up = solveStaticQuadricepsTable(knee, atLo, lo, hi, step);
    ASSERT_TRUE(up.stopped.empty()) << up.stopped;
    const KneeEquilibriumReport atHi = solveKneeEquilibriumAt(knee, hi, true);
    ASSERT_TRUE(atHi.eq.converged) << atHi.eq.message;
    const StaticQuadricepsTable down = solveStaticQuadricepsTable(knee, atHi, hi, lo, step);
    ASSERT_TRUE(down.stopped.empty()) << down.stopped;
    ASSERT_EQ(up.flexion.size(), 7u);  // 60, 61, ..., 66 deg
    ASSERT_EQ(down.flexion.size(), up.flexion.size());
    for (std::size_t i = 0; i < up.flexion.size(); ++i) {
        EXPECT_NEAR(up.flexion[i], lo + i * step, 1e-12);
        EXPECT_NEAR(up.flexion[i], down.flexion[i], 1e-12);
        EXPECT_GT(up.force[i], 10.0);
        EXPECT_NEAR(up.force[i], down.force[i], 0.01) << "at " << units::toDeg(up.flexion[i]) << " deg";
    }
}

// The step count of a continuation: whole numbers of steps up to rounding in rad get no extra step (6 deg in
// 1 deg steps used to give 7 steps, 8 table points), a fraction rounds up, and a zero span still takes one step.
TEST(SeatedExtensionTable, ContinuationStepsDoNotRoundAWholeSpanUp) {
    const double step = units::deg(1);
    EXPECT_EQ(continuationSteps(units::deg(66) - units::deg(60), step), 6);  // 6.000000000000008 in rad
    EXPECT_EQ(continuationSteps(units::deg(16) - units::deg(10), step), 6);
    EXPECT_EQ(continuationSteps(units::deg(80) - units::deg(10), step), 70);
    EXPECT_EQ(continuationSteps(units::deg(10) - units::deg(80), step), 70);
    EXPECT_EQ(continuationSteps(units::deg(90), units::deg(5)), 18);
    EXPECT_EQ(continuationSteps(units::deg(6.5), step), 7);
    EXPECT_EQ(continuationSteps(units::deg(6.001), step), 7);
    EXPECT_EQ(continuationSteps(0, step), 1);
}

}  // namespace

// The controller's feedforward and lever arm come from natural cubic splines through the table on its
// kTableStepDeg grid. Against the table solved at every degree of 10-80 deg: the spline's force stays within
// 1 N or 1 % of the static force at the angles between its points, and its slope of the line length (the lever
// arm dL/dflexion) within 2 % of the central difference of the 1 deg lengths.
TEST(SeatedExtensionTable, SplineOnTheCoarseGridReproducesTheFineTable) {
    ModelDescription d = test::defaultModel();
    KneeModel knee(d);
    knee.setGravity(SimTK::Vec3(-d.gravity_F.norm(), 0, 0));
    const double lo = units::deg(10), hi = units::deg(80);
    const KneeEquilibriumReport start = solveKneeEquilibriumAt(knee, lo, true);
    ASSERT_TRUE(start.eq.converged) << start.eq.message;
    const StaticQuadricepsTable coarse =
        solveStaticQuadricepsTable(knee, start, lo, hi, units::deg(SeatedExtension::kTableStepDeg));
    ASSERT_TRUE(coarse.stopped.empty()) << coarse.stopped;
    const KneeEquilibriumReport again = solveKneeEquilibriumAt(knee, lo, true);
    ASSERT_TRUE(again.eq.converged) << again.eq.message;
    const StaticQuadricepsTable fine = solveStaticQuadricepsTable(knee, again, lo, hi, units::deg(1));
    ASSERT_TRUE(fine.stopped.empty()) << fine.stopped;
    ASSERT_EQ(fine.flexion.size(), 71u);
    ASSERT_LT(coarse.flexion.size(), fine.flexion.size());
    const NaturalCubicSpline force(coarse.flexion, coarse.force), length(coarse.flexion, coarse.quadriceps_length);
    double worstForce = 0, worstLever = 0;
    for (std::size_t i = 1; i + 1 < fine.flexion.size(); ++i) {
        const double a = fine.flexion[i];
        const double e = std::abs(force.valueAt(a) - fine.force[i]);
        EXPECT_LT(e, std::max(1.0, 0.01 * fine.force[i])) << "force at " << units::toDeg(a) << " deg";
        worstForce = std::max(worstForce, e);
        const double lever = (fine.quadriceps_length[i + 1] - fine.quadriceps_length[i - 1]) /
                             (fine.flexion[i + 1] - fine.flexion[i - 1]);
        ASSERT_GT(lever, 0.0);  // the line lengthens with flexion
        const double el = std::abs(length.slopeAt(a) - lever) / lever;
        EXPECT_LT(el, 0.02) << "lever arm at " << units::toDeg(a) << " deg";
        worstLever = std::max(worstLever, el);
    }
    std::printf("[ spline   ] worst force error %.3f N, worst lever-arm error %.2f %%\n", worstForce,
                100 * worstLever);
}
