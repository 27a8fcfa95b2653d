// The squat in a knee rig: moment balance at the static equilibrium, tracking of 0 -> 90 -> 0 deg, and the
// infeasible muscle sharing reported when the load is beyond the quadriceps.
#include "engine/NaturalCubicSpline.h"
#include "engine/Units.h"
#include "forces/HillMuscle.h"
#include "knee/KneeEquilibrium.h"
#include "knee/KneeModel.h"
#include "knee/KneeRecorder.h"
#include "knee/Squat.h"
#include "KneeTestModels.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace trochlea;

namespace {

// Moment (N m) about the femoral flexion axis (Z through the tibial path's axis point: the transepicondylar axis) of
// a force f_G (N) applied at p_G (m).
double momentAboutAxis(const ModelDescription& d, const SimTK::Vec3& p_G, const SimTK::Vec3& f_G) {
    return SimTK::cross(p_G - d.tibia_path.p_F_axis, f_G)[2];
}

// The moment about that axis of everything one force element applies to the tibia (from its body forces).
double tibiaMomentOf(const KneeModel& knee, const SimTK::Force& force) {
    const SimTK::State& s = knee.state();
    SimTK::Vector_<SimTK::SpatialVec> bodyForces(knee.matter().getNumBodies());
    SimTK::Vector_<SimTK::Vec3> particleForces(0);
    SimTK::Vector mobilityForces(s.getNU());
    bodyForces.setToZero();
    mobilityForces.setToZero();
    force.calcForceContribution(s, bodyForces, particleForces, mobilityForces);
    const SimTK::SpatialVec& F = bodyForces[knee.tibiaIndex()];  // moment about the body origin, force
    const SimTK::Vec3 p_origin = knee.matter().getMobilizedBody(knee.tibiaIndex()).getBodyOriginLocation(s);
    return F[0][2] + momentAboutAxis(knee.description(), p_origin, F[1]);
}

}  // namespace

// At the static equilibrium of the rig (ankle load, single-line quadriceps force unknown, tibia free), the
// quadriceps' extension moment about the knee, carried to the tibia by the patellar tendon, balances the ankle
// load's flexion moment. Both are computed from the forces and their points: the ankle load along the hip-ankle
// line at the ankle, each patellar tendon bundle's tension along its tibial segment at its tibial insertion.
// Tolerance 10 % of the ankle moment: the rest is carried by the other tibiofemoral ligaments and by the contact,
// whose normal forces pass close to (not exactly through) the epicondylar axis. As a check of the bookkeeping, the
// moments of all force elements on the tibia sum to zero within 0.5 % of the ankle moment.
TEST(Squat, QuadricepsMomentBalancesTheAnkleLoadAtStaticEquilibrium) {
    ModelDescription d = test::defaultModel();
    KneeModel knee(d);
    const SquatSettings rig;
    knee.setGravity(SimTK::Vec3(0));
    knee.setAnkleLoad(rig.ankle_T, rig.hip_F, rig.ankleLoad_N());
    for (double deg : {30.0, 50.0}) {
        const KneeEquilibriumReport rep = solveKneeEquilibriumAt(knee, units::deg(deg), true);
        ASSERT_TRUE(rep.eq.converged) << deg << " deg: " << rep.eq.message;
        knee.system().realize(knee.state(), SimTK::Stage::Dynamics);
        const SimTK::State& s = knee.state();
        const double m_ankle = momentAboutAxis(d, knee.ankleLoad().calcAnkle_G(s), knee.ankleLoad().calcForce_G(s));
        double m_pt = 0;
        for (const BundleForce* b : knee.bundles()) {
            if (b->group() != "patellar_tendon") continue;
            const std::vector<SimTK::Vec3> p = b->path().calcPoints_G(knee.matter(), s);
            // The tibial end is the one on the tibia: the path runs patella -> tibia or tibia -> patella.
            const bool tibiaLast = b->path().stations().back().first == knee.tibiaIndex();
            const SimTK::Vec3 at = tibiaLast ? p.back() : p.front();
            const SimTK::Vec3 toward = tibiaLast ? p[p.size() - 2] : p[1];
            m_pt += momentAboutAxis(d, at, b->calcTension(s) * (toward - at).normalize());
        }
        double m_all = 0;
        for (SimTK::SubsystemIndex i(0); i < knee.system().getNumSubsystems(); ++i) {
            const SimTK::Subsystem& sub = knee.system().getSubsystem(i);
            if (!SimTK::ForceSubsystem::isInstanceOf(sub)) continue;
            const auto& fs = SimTK::ForceSubsystem::downcast(sub);
            if (!SimTK::GeneralForceSubsystem::isInstanceOf(fs)) continue;
            const auto& g = SimTK::GeneralForceSubsystem::downcast(fs);
            for (SimTK::ForceIndex f(0); f < g.getNumForces(); ++f)
                if (!g.getForce(f).isDisabled(s)) m_all += tibiaMomentOf(knee, g.getForce(f));
        }
        std::printf("%.0f deg: ankle load moment %.2f N m (flexing), patellar tendon %.2f N m, all forces on the "
                    "tibia %.4f N m; quadriceps %.1f N\n", deg, m_ankle, m_pt, m_all, rep.quadriceps_force_N);
        EXPECT_GT(std::abs(m_ankle), 10.0) << "the rig's load must flex the knee";
        EXPECT_LT(m_ankle * m_pt, 0.0) << "the tendon must extend";
        EXPECT_LT(std::abs(m_ankle + m_pt), 0.10 * std::abs(m_ankle)) << deg << " deg";
        EXPECT_LT(std::abs(m_all), 0.005 * std::abs(m_ankle)) << deg << " deg";
    }
}

// The squat follows 0 -> 90 -> 0 deg within 1 deg over the whole cycle (every sample) at 45 deg/s, with the muscles
// carrying the load (their summed tension above 1000 N at the deepest sample) and every sharing feasible.
TEST(Squat, TracksZeroToNinetyAndBack) {
    ModelDescription d = test::defaultModel();
    d.activity.speed = units::deg(45);
    d.activity.stop_on_lift_off = false;
    const ActivityResult r = test::runSquat(d);
    ASSERT_TRUE(r.ok) << r.failure;
    const auto t = r.table.column("time_s"), flex = r.table.column("flexion_deg");
    const auto feasible = r.table.column("sharing_feasible"), muscle = r.table.column("muscle_force_total_N");
    ASSERT_GT(t.back(), 2 * (90.0 / 45.0));  // the whole cycle was sampled
    const double worst = test::largestTrackingErrorDeg(r);
    double deepest = 0, muscleAtDeepest = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
        EXPECT_EQ(feasible[i], 1.0) << "t " << t[i];
        if (flex[i] > deepest) {
            deepest = flex[i];
            muscleAtDeepest = muscle[i];
        }
    }
    std::printf("largest tracking error %.3f deg, deepest %.2f deg, muscle tension there %.0f N\n", worst, deepest,
                muscleAtDeepest);
    EXPECT_LT(worst, 1.0);
    EXPECT_GT(deepest, 89.0);
    EXPECT_GT(muscleAtDeepest, 1000.0);
}

// The feedforward is the command that holds each flexion at rest with the muscles and the controller's sharing.
// Solved on the run's kTableStepDeg grid and interpolated by the natural cubic spline, it is compared with the same
// static equilibrium solved independently at every degree of 0..90 deg (its own accuracy 0.1 N). The interpolation
// error, measured: worst 5.5 N (at 2 deg, where the command is 85 N and curves most: the natural end condition),
// at most 0.3 % of the command beyond 10 deg. Bounds: the error moves the loop's equilibrium by error / Kp, which
// must stay below 0.05 deg (8.7 N at the default 10,000 N/rad; the tracking test allows 1 deg), and beyond 10 deg
// below 0.5 % of the command. The command also grows with flexion over the whole range (the ankle load's moment arm
// grows faster than the quadriceps').
TEST(Squat, FeedforwardSplineMatchesTheStaticCommandAtEveryDegree) {
    ModelDescription d = test::defaultModel();
    KneeModel knee(d);
    const Squat squat(d);
    const Squat::Feedforward fine = squat.solveFeedforward(knee, 1.0);
    const Squat::Feedforward coarse = squat.solveFeedforward(knee, Squat::kTableStepDeg);
    ASSERT_TRUE(fine.failure.empty()) << fine.failure;
    ASSERT_TRUE(coarse.failure.empty()) << coarse.failure;
    ASSERT_EQ(fine.flexion.size(), 91u) << "the 1 deg table stopped early";
    ASSERT_EQ(coarse.flexion.size(), static_cast<std::size_t>(90 / Squat::kTableStepDeg + 1));
    const NaturalCubicSpline spline(coarse.flexion, coarse.command_N);
    double worst_N = 0, worst_rel_beyond10 = 0, at_deg = 0;
    for (std::size_t i = 0; i < fine.flexion.size(); ++i) {
        const double deg = units::toDeg(fine.flexion[i]);
        EXPECT_NEAR(deg, double(i), 1e-9);
        const double e = std::abs(spline.valueAt(fine.flexion[i]) - fine.command_N[i]);
        if (e > worst_N) at_deg = deg;
        worst_N = std::max(worst_N, e);
        if (deg > 10) worst_rel_beyond10 = std::max(worst_rel_beyond10, e / fine.command_N[i]);
        if (i > 0) {
            EXPECT_GT(fine.command_N[i], fine.command_N[i - 1]) << deg << " deg";
        }
    }
    const double kp = squat.settings().kp_N_per_rad;
    std::printf("feedforward on %.0f deg + spline vs every degree: worst %.2f N at %.0f deg (%.4f deg at Kp), "
                "beyond 10 deg %.3f %%; command %.1f N at 0 deg, %.1f N at 90 deg\n", Squat::kTableStepDeg, worst_N, at_deg,
                units::toDeg(worst_N / kp), 100 * worst_rel_beyond10, fine.command_N.front(), fine.command_N.back());
    EXPECT_LT(worst_N / kp, units::deg(0.05));
    EXPECT_LT(worst_rel_beyond10, 5e-3);
}

// The bundles re-aimed to QTAx 20 deg (muscles.line_of_action; the single-line quadriceps keeps its anatomical line):
// the feedforward is solved with the bundles as they are, so the squat tracks as well as with the anatomical line
// (within 1 deg over the whole cycle at 45 deg/s, every sharing feasible), and it starts at rest in equilibrium: over
// the first sample (0.01 s, the target moves 0.0006 deg) the flexion moves less than 0.002 deg. (With the single
// line's feedforward and the 11 coordinates re-solved with flexion held, main's start before this test, the flexion
// moment was unbalanced and the knee moved 0.017 deg ahead of the target in that time at 20 deg/s.)
TEST(Squat, TracksWithTheBundlesAtQtax20) {
    ModelDescription d = test::defaultModel();
    d.activity.speed = units::deg(45);
    d.activity.stop_on_lift_off = false;
    d.muscle_line_of_action.kind = MuscleLineOfAction::Kind::Qtax;
    d.muscle_line_of_action.qtax = units::deg(20);
    const ActivityResult r = test::runSquat(d);
    ASSERT_TRUE(r.ok) << r.failure;
    const auto t = r.table.column("time_s"), flex = r.table.column("flexion_deg");
    const auto target = r.table.column("target_flexion_deg"), feasible = r.table.column("sharing_feasible");
    ASSERT_GT(t.back(), 2 * (90.0 / 45.0));
    ASSERT_NEAR(t[1], 0.01, 1e-12);
    const double worst = test::largestTrackingErrorDeg(r);
    double deepest = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
        deepest = std::max(deepest, flex[i]);
        EXPECT_EQ(feasible[i], 1.0) << "t " << t[i];
    }
    const double moved = std::abs(flex[1] - flex[0]);
    std::printf("QTAx 20: largest tracking error %.3f deg, deepest %.2f deg; first 0.01 s: flexion moved %.5f deg, "
                "target %.5f deg\n", worst, deepest, moved, target[1] - target[0]);
    EXPECT_LT(worst, 1.0);
    EXPECT_GT(deepest, 89.0);
    EXPECT_LT(moved, 0.002);
}

// A body weight beyond what the quadriceps can hold: ten times the default (3.7 kN at the ankle). The static
// single-line force grows with flexion (925 N at 30 deg and 1354 N at 40 deg for the default 368 N in the test
// above), so from 0 deg the squat needs more than the five bundles' 11.8 kN of maximum isometric force before
// 40 deg. The sharing then hits full activation and says so in the table (sharing_feasible 0, a positive shortfall,
// every bundle at activation 1) instead of hiding it. The knee then cannot be held: the run stops, rows kept, once
// flexion leaves its target by more than DynamicRunSettings::max_tracking_error (20 deg), well before 90 deg.
TEST(Squat, ReportsInfeasibleSharingWhenTheLoadIsHuge) {
    ModelDescription d = test::defaultModel();
    d.activity.range_given = true;
    d.activity.type = "squat";
    d.activity.speed = units::deg(45);
    d.activity.stop_on_lift_off = false;
    d.sweep.flexion_from = 0;
    d.sweep.flexion_to = units::deg(45);
    KneeModel knee(d);
    SquatSettings rig;
    rig.body_weight_N *= 10;
    Squat squat(d, rig);
    const ActivityResult r = squat.run(knee);
    std::printf("huge load: %s\n", r.ok ? "run completed" : r.failure.c_str());
    ASSERT_FALSE(r.table.rows().empty()) << r.failure;
    EXPECT_FALSE(r.ok);
    EXPECT_NE(r.failure.find("the knee lost its target flexion"), std::string::npos) << r.failure;
    const auto flexion = r.table.column("flexion_deg"), target = r.table.column("target_flexion_deg");
    EXPECT_GT(std::abs(flexion.back() - target.back()), 20.0);  // the last row shows the loss
    for (std::size_t i = 0; i + 1 < flexion.size(); ++i) EXPECT_LE(std::abs(flexion[i] - target[i]), 20.0) << i;
    const auto feasible = r.table.column("sharing_feasible"), shortfall = r.table.column("sharing_shortfall_N");
    const auto command = r.table.column("quadriceps_command_N");
    EXPECT_EQ(feasible.front(), 1.0) << "the start (0 deg) is within the muscles' capacity";
    std::size_t first = feasible.size();
    for (std::size_t i = 0; i < feasible.size(); ++i)
        if (feasible[i] == 0.0) {
            first = i;
            break;
        }
    ASSERT_LT(first, feasible.size()) << "no infeasible sharing reported";
    EXPECT_GT(shortfall[first], 0.0);
    EXPECT_GT(command[first], 10000.0);
    for (const HillMuscle* m : knee.muscles())
        EXPECT_EQ(r.table.column(m->name() + "_activation")[first], 1.0) << m->name();
}

// Each bundle's recorded moment arm about the knee's flexion axis (r x f of a unit pull on the patella, extension
// positive, mm) equals -dL/dtheta, the shortening of its path when the patella alone is turned rigidly by theta
// about that axis in the extension sense (virtual work; central differences, h = 1e-6 rad), at a general pose.
TEST(Squat, RecordedMomentArmsAreMinusDLengthDTheta) {
    ModelDescription d = test::defaultModel();
    KneeModel knee(d);
    knee.setTibiaPose([&] { TibiaPose p = knee.tibiaPose(); p.flexion = units::deg(40); return p; }());
    knee.setPatellaQ(knee.patellaQ() + SimTK::Vec6(-0.5, 0.05, 0.08, 0.004, -0.02, 0.003));
    knee.enableMuscles(true);
    KneeRecorderOptions ro;
    ro.muscles = true;
    const KneeRecorder rec(knee, true, ro);
    EquilibriumReport none;
    none.iterations = -1;
    const std::vector<double> row = rec.sample(knee, none);

    const SimTK::Vec3 c = d.tibia_path.p_F_axis;
    const SimTK::UnitVec3 extension(-knee.tibiaFlexionSign() * SimTK::Vec3(0, 0, 1));
    const SimTK::MobilizedBody& patella = knee.matter().getMobilizedBody(knee.patellaIndex());
    const SimTK::State s0 = knee.state();
    auto lengthsTurnedBy = [&](double theta) {
        SimTK::State s = s0;
        knee.system().realize(s, SimTK::Stage::Position);
        const SimTK::Rotation R(theta, extension);
        const SimTK::Transform X_GB = SimTK::Transform(R, c - R * c) * patella.getBodyTransform(s);
        const SimTK::Transform X_GF = patella.getParentMobilizedBody().getBodyTransform(s) * patella.getInboardFrame(s);
        patella.setQToFitTransform(s, ~X_GF * X_GB * patella.getOutboardFrame(s));
        knee.system().realize(s, SimTK::Stage::Position);
        EXPECT_NEAR((patella.getBodyTransform(s).p() - X_GB.p()).norm(), 0.0, 1e-12);
        std::vector<double> l;
        for (const HillMuscle* m : knee.muscles()) l.push_back(m->path().calcLength(knee.matter(), s));
        return l;
    };
    const double h = 1e-6;
    const std::vector<double> plus = lengthsTurnedBy(h), minus = lengthsTurnedBy(-h);
    ASSERT_FALSE(knee.muscles().empty());
    for (std::size_t i = 0; i < knee.muscles().size(); ++i) {
        const std::string& name = knee.muscles()[i]->name();
        const double recorded_m = rec.value(row, name + "_moment_arm_mm") * 1e-3;
        const double fd_m = -(plus[i] - minus[i]) / (2 * h);
        std::printf("%s: moment arm %.4f mm (recorded), %.4f mm (-dL/dtheta)\n", name.c_str(), recorded_m * 1e3,
                    fd_m * 1e3);
        EXPECT_GT(std::abs(fd_m), 1e-3) << name << ": a quadriceps bundle has a moment arm of millimetres";
        EXPECT_NEAR(recorded_m, fd_m, 1e-8) << name;  // 0.01 micrometre
    }
}

// The model's activity.squat rig (body weight, share, points, gains) reaches the activity.
TEST(Squat, TakesItsRigFromTheModel) {
    ModelDescription d = test::defaultModel();
    d.activity.squat.body_weight_N = 800;
    d.activity.squat.share = 0.25;
    d.activity.squat.ankle_T = SimTK::Vec3(0.01, -0.4, 0.005);
    d.activity.squat.hip_F = SimTK::Vec3(-0.02, 0.45, 0);
    d.activity.squat.kp_N_per_rad = 5000;
    d.activity.squat.kd_Ns_per_rad = 10;
    const Squat squat(d);
    const SquatSettings& s = squat.settings();
    EXPECT_EQ(s.body_weight_N, 800);
    EXPECT_EQ(s.share, 0.25);
    EXPECT_EQ(s.ankleLoad_N(), 200);
    EXPECT_EQ(s.ankle_T, d.activity.squat.ankle_T);
    EXPECT_EQ(s.hip_F, d.activity.squat.hip_F);
    EXPECT_EQ(s.kp_N_per_rad, 5000);
    EXPECT_EQ(s.kd_Ns_per_rad, 10);
}
