// The squat in a knee rig: moment balance at the static equilibrium, tracking of 0 -> 90 -> 0 deg, and the
// infeasible muscle sharing reported when the load is beyond the quadriceps.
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
    KneeModel knee(d);
    Squat squat(d);
    const ActivityResult r = squat.run(knee);
    ASSERT_TRUE(r.ok) << r.failure;
    const auto t = r.table.column("time_s"), flex = r.table.column("flexion_deg");
    const auto target = r.table.column("target_flexion_deg"), feasible = r.table.column("sharing_feasible");
    const auto muscle = r.table.column("muscle_force_total_N");
    ASSERT_GT(t.back(), 2 * (90.0 / 45.0));  // the whole cycle was sampled
    double worst = 0, deepest = 0, muscleAtDeepest = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
        worst = std::max(worst, std::abs(flex[i] - target[i]));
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

// A body weight beyond what the quadriceps can hold: ten times the default (3.7 kN at the ankle). The static
// single-line force grows with flexion (925 N at 30 deg and 1354 N at 40 deg for the default 368 N in the test
// above), so from 0 deg the squat needs more than the five bundles' 11.8 kN of maximum isometric force before
// 40 deg. The sharing then hits full activation and says so in the table (sharing_feasible 0, a positive shortfall,
// every bundle at activation 1) instead of hiding it; the run may fail afterwards (the knee cannot be held).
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
