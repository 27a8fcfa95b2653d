// Faults in motion (issue 4 part 5): a dislocating patella and a condyle lifting off stop a dynamic run with a
// message naming the fault, the time and the flexion; the rows so far are kept, all finite, and the last one is the
// sample at which the fault was seen. Real physics provokes each fault on the built-in knee; a control run without
// the provocation goes through the same motion past the fault. A run whose integrator grinds stops at its time limit.
// (The non-finite-state branch of knee/DynamicRun.cpp is not provoked here, nor an integrator failure mid-run: no model
// found makes the state non-finite or an integrator throw mid-run; the force elements guard their divisions. An
// integrator that refuses its accuracy at the first step is tested.) A patella pulled off the femoral component
// under quadriceps load stops the run as well.
#include "KneeTestModels.h"

#include "engine/Units.h"
#include "knee/KneeModel.h"
#include "knee/PassiveFlexion.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

namespace trochlea {
namespace {

// Passive flexion from_deg -> to_deg at speed_deg_s (the model's constant 40 N quadriceps).
ActivityResult passiveFlexion(ModelDescription d, double from_deg, double to_deg, double speed_deg_s) {
    d.activity.type = "passive-flexion";
    d.activity.range_given = true;
    d.activity.speed = units::deg(speed_deg_s);
    d.sweep.flexion_from = units::deg(from_deg);
    d.sweep.flexion_to = units::deg(to_deg);
    KneeModel knee(d);
    PassiveFlexion act(d);
    return act.run(knee);
}

double cell(const ActivityResult& r, std::size_t row, const char* column) {
    return r.table.rows().at(row).at(r.table.columnIndex(column));
}

// Every column that is finite in every row of the normal run is finite in every row of the faulting one, except
// where a contact carries no load: the centre of pressure of an unloaded tibial compartment (tf_<side>_cop_*) and
// the point and rim angle of an absent PF contact (pf_contact_x/y/z_mm, pf_contact_rim_angle_deg) are undefined.
void expectFiniteWhereNormalIs(const ActivityResult& faulting, const ActivityResult& normal) {
    ASSERT_EQ(faulting.table.columns(), normal.table.columns());
    const auto undefinedCop = [&](const std::string& column, std::size_t row) {
        for (const std::string side : {"medial", "lateral"})
            if (column.rfind("tf_" + side + "_cop_", 0) == 0)
                return cell(faulting, row, ("tf_contact_" + side + "_N").c_str()) == 0;
        for (const char* pf : {"pf_contact_x_mm", "pf_contact_y_mm", "pf_contact_z_mm", "pf_contact_rim_angle_deg"})
            if (column == pf) return cell(faulting, row, "pf_contact_total_N") == 0;
        return false;
    };
    for (std::size_t c = 0; c < normal.table.columns().size(); ++c) {
        bool finiteInNormal = true;
        for (const auto& row : normal.table.rows()) finiteInNormal = finiteInNormal && std::isfinite(row[c]);
        if (!finiteInNormal) continue;
        const std::string& name = normal.table.columns()[c];
        for (std::size_t i = 0; i < faulting.table.rows().size(); ++i) {
            if (!undefinedCop(name, i)) {
                EXPECT_TRUE(std::isfinite(faulting.table.rows()[i][c])) << name << " in row " << i << " of the faulting run";
            }
        }
    }
}

// The failure names the time and flexion of the table's last row (the sample where the fault was seen).
void expectMessageNamesTheLastRow(const ActivityResult& r) {
    const std::size_t last = r.table.rows().size() - 1;
    char at[96];
    std::snprintf(at, sizeof at, "at t = %.3f s, flexion %.2f deg", cell(r, last, "time_s"), cell(r, last, "flexion_deg"));
    EXPECT_NE(r.failure.find(at), std::string::npos) << r.failure << " (want '" << at << "')";
}

// A quadriceps pulling 52 deg lateral of the femoral axis in the frontal plane (its femoral point 300 mm lateral,
// 230 mm above the patella) drags the patella out of the groove as the knee flexes from 20 deg: BOI passes 1 (all of
// the patella lateral of the sulcus) and the run stops there. The same knee with the model's sagittal quadriceps
// stays in the groove past that flexion.
TEST(DynamicFaults, LateralQuadricepsPullDislocatesThePatellaInPassiveFlexion) {
    ModelDescription d = test::defaultModel();
    d.quadriceps.p_F_origin = SimTK::Vec3(0.020, 0.250, 0.300);
    const double duration_s = 70.0 / 40.0;
    const ActivityResult r = passiveFlexion(d, 20, 90, 40);
    ASSERT_FALSE(r.ok);
    EXPECT_NE(r.failure.find("the patella dislocates laterally (BOI"), std::string::npos) << r.failure;
    EXPECT_TRUE(r.failure_state.empty()) << "seen at a sample, whose row is the state: " << r.failure_state;
    expectMessageNamesTheLastRow(r);
    const std::size_t last = r.table.rows().size() - 1;
    ASSERT_GT(last, 5u) << "the patella should dislocate during the motion, not at its start";
    EXPECT_GT(cell(r, last, "boi"), 1.0);
    for (std::size_t i = 0; i < last; ++i) EXPECT_LE(cell(r, i, "boi"), 1.0) << "row " << i;  // the first sample beyond
    EXPECT_LT(cell(r, last, "time_s"), duration_s - 0.5);
    EXPECT_GT(cell(r, last, "patella_shift_mm"), cell(r, 0, "patella_shift_mm"));  // it went laterally

    const ActivityResult normal = passiveFlexion(test::defaultModel(), 20, 50, 40);
    ASSERT_TRUE(normal.ok) << normal.failure;
    EXPECT_GT(cell(normal, normal.table.rows().size() - 1, "flexion_deg"), cell(r, last, "flexion_deg"));
    for (std::size_t i = 0; i < normal.table.rows().size(); ++i) EXPECT_LT(cell(normal, i, "boi"), 0.75) << "row " << i;
    expectFiniteWhereNormalIs(r, normal);
}

// The mirror-symmetric knee lying on its side: gravity tilted 27 deg from the tibia's long axis toward lateral
// (+Z) pulls the shank into valgus and unloads the medial condyle as the knee extends from 30 deg; tilted toward
// medial it unloads the lateral condyle, at the same time and flexion (mirror symmetry). With gravity along the
// leg both condyles stay loaded over the same motion. (27 deg: at 20 deg both condyles stay loaded from 30 to 90
// deg, at 35 deg the medial one is off at the start.)
TEST(DynamicFaults, SidewaysGravityLiftsOffOneCondyleMirrorSymmetrically) {
    const double g = 9.81, tilt = units::deg(27.0), duration_s = 1.0;
    ActivityResult run[2];  // [0] gravity tilted laterally, [1] medially
    for (int side = 0; side < 2; ++side) {
        ModelDescription d = test::symmetricFreeTibiaModel();
        d.gravity_F = SimTK::Vec3(0, -g * std::cos(tilt), (side == 0 ? 1 : -1) * g * std::sin(tilt));
        run[side] = passiveFlexion(d, 30, 0, 30);
        const ActivityResult& r = run[side];
        ASSERT_FALSE(r.ok) << "side " << side;
        const char* off = side == 0 ? "tf_contact_medial_N" : "tf_contact_lateral_N";
        const char* on = side == 0 ? "tf_contact_lateral_N" : "tf_contact_medial_N";
        EXPECT_NE(r.failure.find(side == 0 ? "lift-off of the medial condyle (lateral load"
                                           : "lift-off of the lateral condyle (medial load"),
                  std::string::npos)
            << r.failure;
        expectMessageNamesTheLastRow(r);
        const std::size_t last = r.table.rows().size() - 1;
        ASSERT_GT(last, 5u) << "the condyle should lift off during the motion, not at its start";
        EXPECT_EQ(cell(r, last, off), 0.0);
        EXPECT_GT(cell(r, last, on), 20.0);
        for (std::size_t i = 0; i < last; ++i) EXPECT_GT(cell(r, i, off), 0.0) << "row " << i;
        EXPECT_LT(cell(r, last, "time_s"), duration_s - 0.2);
    }
    const std::size_t last0 = run[0].table.rows().size() - 1, last1 = run[1].table.rows().size() - 1;
    EXPECT_EQ(last0, last1);  // the same sample
    EXPECT_NEAR(cell(run[0], last0, "flexion_deg"), cell(run[1], last1, "flexion_deg"), 1e-6);
    EXPECT_NEAR(cell(run[0], last0, "tf_contact_lateral_N"), cell(run[1], last1, "tf_contact_medial_N"),
                0.02 * cell(run[1], last1, "tf_contact_medial_N"));
    EXPECT_NEAR(cell(run[0], last0, "patella_shift_mm"), -cell(run[1], last1, "patella_shift_mm"), 0.05);

    const ActivityResult normal = passiveFlexion(test::symmetricFreeTibiaModel(), 30, 0, 30);
    ASSERT_TRUE(normal.ok) << normal.failure;
    for (std::size_t i = 0; i < normal.table.rows().size(); ++i) {
        EXPECT_GT(cell(normal, i, "tf_contact_medial_N"), 0.0) << "row " << i;
        EXPECT_GT(cell(normal, i, "tf_contact_lateral_N"), 0.0) << "row " << i;
    }
    expectFiniteWhereNormalIs(run[0], normal);
    expectFiniteWhereNormalIs(run[1], normal);
}

// A run whose integrator grinds (an accuracy of 1e-14, far beyond the file's limit of 1e-8: steps too small to
// finish even one 0.01 s sample interval in minutes) stops at its time limit with the rows so far instead of hanging:
// the limit is checked every 200 internal steps, not only between samples (before that, this run went on > 120 s).
// The wall-time bound only tells a stop from a hang; it is not a speed test.
TEST(DynamicFaults, AGrindingRunStopsAtItsTimeLimit) {
    ModelDescription d = test::defaultModel();
    d.activity.type = "passive-flexion";
    d.activity.range_given = true;
    d.sweep.flexion_from = 0;
    d.sweep.flexion_to = units::deg(40);
    d.activity.accuracy = 1e-14;
    KneeModel knee(d);
    PassiveFlexion act(d);
    const auto start = Activity::Clock::now();
    act.setDeadline(start + std::chrono::milliseconds(300));
    const ActivityResult r = act.run(knee);
    const double wall_s = std::chrono::duration<double>(Activity::Clock::now() - start).count();
    ASSERT_FALSE(r.ok);
    EXPECT_NE(r.failure.find("time limit reached at t = "), std::string::npos) << r.failure;
    EXPECT_NE(r.failure.find(" s, flexion "), std::string::npos) << r.failure;
    EXPECT_LT(wall_s, 20.0);
    ASSERT_GE(r.table.rows().size(), 1u);  // the start
    // The state where it stopped, between samples (no row holds it): at or after the last row, the same flexion
    // as the message, and the patella's pose.
    double tStop = -1, flexStop = -1, flexMessage = -2, tMessage = -2;
    ASSERT_EQ(std::sscanf(r.failure_state.c_str(), "t = %lf s; tibia flexion %lf", &tStop, &flexStop), 2)
        << r.failure_state;
    ASSERT_EQ(std::sscanf(r.failure.c_str(), "time limit reached at t = %lf s, flexion %lf", &tMessage, &flexMessage),
              2)
        << r.failure;
    EXPECT_NEAR(tStop, tMessage, 5e-4);
    EXPECT_NEAR(flexStop, flexMessage, 5e-3);
    EXPECT_GE(tStop, r.table.rows().back()[r.table.columnIndex("time_s")]);
    EXPECT_NE(r.failure_state.find("; patella flexion "), std::string::npos) << r.failure_state;
    for (const auto& row : r.table.rows()) {
        EXPECT_LT(row[r.table.columnIndex("time_s")], 1.0);
        for (const char* c : {"flexion_deg", "patella_tilt_deg", "boi", "pf_contact_total_N"})
            EXPECT_TRUE(std::isfinite(row[r.table.columnIndex(c)])) << c;
    }
}

// An integrator that gives up: CPodes refuses an accuracy of 1e-20 (far beyond double precision and the file's
// limit of 1e-8) on its first step. The run stops at once with the integrator's reason on one line (the failure goes
// into results.csv's header as a comment), the starting row kept: the state where it failed.
TEST(DynamicFaults, AnIntegratorThatGivesUpStopsTheRunWithItsReason) {
    ModelDescription d = test::defaultModel();
    d.activity.integrator = "cpodes";
    d.activity.accuracy = 1e-20;
    const ActivityResult r = passiveFlexion(d, 0, 40, 20);
    ASSERT_FALSE(r.ok);
    EXPECT_EQ(r.failure.rfind("the integrator failed at t = 0.000 s, flexion 0.00 deg: ", 0), 0u) << r.failure;
    EXPECT_NE(r.failure.find("Integrator step failed at time 0"), std::string::npos) << r.failure;
    EXPECT_EQ(r.failure.find('\n'), std::string::npos) << r.failure;
    ASSERT_EQ(r.table.rows().size(), 1u);
    for (const char* c : {"time_s", "flexion_deg", "patella_tilt_deg", "boi", "pf_contact_total_N"})
        EXPECT_TRUE(std::isfinite(cell(r, 0, c))) << c;
    // The state it stopped in is the start's: the row's tilt, to the 4 decimals of the line.
    double tStop = -1, tilt = 99;
    ASSERT_EQ(std::sscanf(r.failure_state.c_str(), "t = %lf s;", &tStop), 1) << r.failure_state;
    EXPECT_EQ(tStop, 0.0);
    const auto at = r.failure_state.find("tilt ");
    ASSERT_NE(at, std::string::npos) << r.failure_state;
    ASSERT_EQ(std::sscanf(r.failure_state.c_str() + at, "tilt %lf", &tilt), 1);
    EXPECT_NEAR(tilt, cell(r, 0, "patella_tilt_deg"), 1e-4);
}

// A quadriceps pulling along a fixed direction 35 deg anterior of the femoral axis (no wrap) holds the patella in
// the groove in flexion, where the tendon bends over the condyles, and lifts it off the femoral component as the
// knee extends (at about 29 deg): the run stops at the first sample with the quadriceps loaded and no PF contact.
// (20 deg keeps the contact down to 0 deg; 50 deg loses it at about 52 deg.) The model's quadriceps keeps the
// contact over the same motion.
TEST(DynamicFaults, AnteriorQuadricepsPullLiftsThePatellaOffTheFemoralComponent) {
    ModelDescription d = test::defaultModel();
    d.quadriceps.line = QuadricepsLoad::Line::FixedDirection;
    const double a = units::deg(35.0);
    d.quadriceps.direction_F = SimTK::Vec3(std::sin(a), std::cos(a), 0);
    d.quadriceps.wrap = false;
    const ActivityResult r = passiveFlexion(d, 60, 0, 40);
    ASSERT_FALSE(r.ok);
    ASSERT_GT(r.table.rows().size(), 10u) << "the contact should be lost during the motion: " << r.failure;
    EXPECT_NE(r.failure.find("the patella lost contact with the femoral component under quadriceps load"),
              std::string::npos) << r.failure;
    expectMessageNamesTheLastRow(r);
    const std::size_t last = r.table.rows().size() - 1;
    EXPECT_EQ(cell(r, last, "pf_contact_total_N"), 0.0);
    EXPECT_GT(cell(r, last, "quadriceps_force_N"), 1.0);
    for (std::size_t i = 0; i < last; ++i) EXPECT_GT(cell(r, i, "pf_contact_total_N"), 0.0) << "row " << i;
    const ActivityResult normal = passiveFlexion(test::defaultModel(), 60, 0, 40);
    ASSERT_TRUE(normal.ok) << normal.failure;
    for (std::size_t i = 0; i < normal.table.rows().size(); ++i)
        EXPECT_GT(cell(normal, i, "pf_contact_total_N"), 0.0) << "row " << i;
    expectFiniteWhereNormalIs(r, normal);
}

}  // namespace
}  // namespace trochlea
