// The free tibia: the 11- and 12-unknown equilibrium of the tibia and patella, its symmetry, its independence of
// the starting guess, and the dynamic activities started from it (near-zero accelerations, energy balance,
// tracking), on the built-in knee.
#include "KneeTestModels.h"

#include "engine/Units.h"
#include "knee/KneeCoordinates.h"
#include "knee/KneeEquilibrium.h"
#include "knee/KneeModel.h"
#include "knee/PassiveFlexion.h"
#include "knee/QuasiStaticSweep.h"
#include "knee/SeatedExtension.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace trochlea;

namespace {

double maxAbs(const std::vector<double>& v) {
    double m = 0;
    for (double x : v) m = std::max(m, std::abs(x));
    return m;
}

// A symmetric knee (geometry, ligaments, loads) keeps the tibia without varus/valgus or rotation and the patella
// without tilt or spin. The meshes' triangulation (one diagonal direction per quad) is the only asymmetry left.
TEST(FreeTibia, SymmetricKneeKeepsZeroVarusRotationAndTilt) {
    const ActivityResult r = test::runSweep(test::symmetricFreeTibiaModel(), 0, 90, 10, true);
    ASSERT_TRUE(r.ok) << r.failure;
    EXPECT_LT(maxAbs(r.table.column("tibia_adduction_deg")), 0.01);
    EXPECT_LT(maxAbs(r.table.column("tibia_internal_rotation_deg")), 0.01);
    EXPECT_LT(maxAbs(r.table.column("tibia_z_mm")), 0.01);
    EXPECT_LT(maxAbs(r.table.column("patella_tilt_deg")), 0.01);
    EXPECT_LT(maxAbs(r.table.column("patella_spin_deg")), 0.01);
    const auto med = r.table.column("tf_contact_medial_N"), lat = r.table.column("tf_contact_lateral_N");
    for (std::size_t i = 0; i < med.size(); ++i) {
        EXPECT_GT(med[i] + lat[i], 1.0) << "row " << i;  // the condyles carry the load
        EXPECT_NEAR(med[i], lat[i], 0.01 * (med[i] + lat[i]) + 0.05) << "row " << i;
    }
}

// The built-in knee's free-tibia sweep 0-120 deg (as `trochlea run --activity sweep --tibia free --flexion
// 0:120:10`) converges at every angle with both condyles loaded and the patella in the groove. At 120 deg the TF
// contact reaches the end of the femoral component's posterior condyles (its free edge): before the elastic
// foundation's free-edge taper a ray crossing that edge changed the load by a whole triangle's share at once
// (92.49 -> 96.54 N as one more insert triangle came into contact) and Newton stalled at a residual of 0.03 N.
TEST(FreeTibia, BuiltinSweepConvergesFrom0To120WithBothCondylesAndThePatellaInTheGroove) {
    const ActivityResult r = test::runSweep(test::defaultModel(), 0, 120, 10, true);
    ASSERT_TRUE(r.ok) << r.failure;
    ASSERT_EQ(r.table.rows().size(), 13u);
    test::expectConvergedInTheGroove(r);
    const auto med = r.table.column("tf_contact_medial_N"), lat = r.table.column("tf_contact_lateral_N");
    for (std::size_t i = 0; i < med.size(); ++i) {
        EXPECT_GT(med[i], 1.0) << "row " << i;  // both condyles carry load
        EXPECT_GT(lat[i], 1.0) << "row " << i;
    }
}

// The equilibrium does not depend on where Newton starts: a perturbed start returns to the same pose.
TEST(FreeTibia, PerturbedStartReturnsToTheSameEquilibrium) {
    const ModelDescription d = test::defaultModel();
    KneeModel knee(d);
    const KneeEquilibriumReport ref = solveKneeEquilibriumAt(knee, units::deg(30), false);
    ASSERT_TRUE(ref.eq.converged) << ref.eq.message;
    SimTK::Vec6 t = ref.tibia_q, p = ref.eq.q;
    t[1] += 0.02;   // 1.1 deg of the second rotation
    t[2] -= 0.02;
    t[3] += 1e-3;   // 1 mm in each translation
    t[4] -= 1e-3;
    t[5] += 1e-3;
    p[1] += 0.03;
    p[3] += 1e-3;
    p[4] -= 1e-3;
    KneeEquilibriumSolver solver(knee, false);
    const KneeEquilibriumReport again = solver.solve(t, p, knee.quadricepsForce());
    ASSERT_TRUE(again.eq.converged) << again.eq.message;
    for (int i = 0; i < 6; ++i) {
        const double tol = i < 3 ? 1e-5 : 1e-7;  // rad, m
        EXPECT_NEAR(again.tibia_q[i], ref.tibia_q[i], tol) << "tibia q" << i;
        EXPECT_NEAR(again.eq.q[i], ref.eq.q[i], tol) << "patella q" << i;
    }
}

// Started from the static equilibrium that holds 80 deg of seated flexion with the quadriceps force held at its
// solved value, the knee begins with near-zero accelerations: the static residual and Simbody's equations of
// motion at rest agree (gravity, constraints off, every force element).
TEST(FreeTibia, SeatedEquilibriumStartsAtRest) {
    ModelDescription d = test::defaultModel();
    const double g = d.gravity_F.norm();
    d.gravity_F = SimTK::Vec3(-g, 0, 0);  // femur horizontal, anterior up
    KneeModel knee(d);
    const KneeEquilibriumReport rep = solveKneeEquilibriumAt(knee, units::deg(80), true);
    ASSERT_TRUE(rep.eq.converged) << rep.eq.message;
    EXPECT_GT(rep.quadriceps_force_N, 10.0);  // the quadriceps holds the leg against gravity
    knee.system().realize(knee.state(), SimTK::Stage::Acceleration);
    const SimTK::Vector& udot = knee.state().getUDot();
    const int t0 = knee.matter().getMobilizedBody(knee.tibiaIndex()).getFirstUIndex(knee.state());
    // A residual of 1e-6 N on a 3.5 kg tibia is 3e-7 m/s^2; on the 0.035 kg patella 3e-5 m/s^2. Gravity is 9.8.
    for (int i = 0; i < udot.size(); ++i) EXPECT_LT(std::abs(udot[i]), 1e-3) << "udot " << i << " (tibia from " << t0 << ")";
}

// Energy balance with damping off: over a free motion from a perturbed pose under a constant quadriceps force,
// the change of kinetic + potential energy (gravity, ligaments, PF Hertz, TF foundation) equals the work of the
// quadriceps, F times the shortening of its path.
TEST(FreeTibia, EnergyChangeEqualsQuadricepsWorkWithoutDamping) {
    ModelDescription d = test::defaultModel();
    d.pf_contact.hunt_crossley_damping = 0;
    d.tf_contact->hunt_crossley_damping = 0;
    for (auto& b : d.bundles) b.damping = 0;
    KneeModel knee(d);
    const KneeEquilibriumReport rep = solveKneeEquilibriumAt(knee, units::deg(30), false);
    ASSERT_TRUE(rep.eq.converged) << rep.eq.message;
    SimTK::Vec6 t = rep.tibia_q;
    t[4] += 0.5e-3;  // push the tibia 0.5 mm and let it go
    knee.setTibiaQ(t);
    SimTK::State s = knee.state();
    s.setTime(0);
    knee.system().realize(s, SimTK::Stage::Dynamics);
    const double e0 = knee.system().calcEnergy(s), l0 = knee.quadriceps().calcPathLength(s);
    SimTK::RungeKuttaMersonIntegrator integ(knee.system());
    integ.setAccuracy(1e-7);
    SimTK::TimeStepper ts(knee.system(), integ);
    ts.initialize(s);
    ts.stepTo(0.05);
    SimTK::State s1 = ts.getState();
    knee.system().realize(s1, SimTK::Stage::Dynamics);
    const double e1 = knee.system().calcEnergy(s1), l1 = knee.quadriceps().calcPathLength(s1);
    const double work = knee.quadricepsForce() * (l0 - l1);
    const double ke1 = knee.system().calcKineticEnergy(s1);
    EXPECT_GT(ke1, 1e-5);  // it did move
    EXPECT_NEAR(e1 - e0, work, 0.01 * ke1 + 1e-6) << "dE " << e1 - e0 << " J, work " << work << " J, KE " << ke1;
}

// The target profile: its ends, its turning point and its rate (the derivative of its value).
TEST(SeatedExtension, ProfileReachesItsEndsWithSmoothRates) {
    const ExtensionProfile p{units::deg(80), units::deg(10), units::deg(20), 0.25};
    EXPECT_NEAR(p.flexion(0), units::deg(80), 1e-15);
    EXPECT_NEAR(p.flexion(p.halfDuration()), units::deg(10), 1e-12);
    EXPECT_NEAR(p.flexion(p.duration()), units::deg(80), 1e-12);
    EXPECT_EQ(p.rate(0), 0.0);
    EXPECT_NEAR(p.rate(p.halfDuration()), 0.0, 1e-15);
    EXPECT_NEAR(p.rate(1.0), -units::deg(20), 1e-15);  // cruising extension
    for (double t = 0.01; t < p.duration(); t += 0.173) {
        const double h = 1e-6, fd = (p.flexion(t + h) - p.flexion(t - h)) / (2 * h);
        EXPECT_NEAR(p.rate(t), fd, 1e-8) << "t " << t;
    }
}

// The seated extension follows its target flexion 80 -> 10 -> 80 deg over the whole cycle (a condyle lifting off
// is not what this test is about, so it does not stop the run).
TEST(SeatedExtension, TracksTheTargetFlexion) {
    ModelDescription d = test::defaultModel();
    d.activity.speed = units::deg(20);  // the default speed
    d.activity.stop_on_lift_off = false;
    KneeModel knee(d);
    SeatedExtension act(d);
    const ActivityResult r = act.run(knee);
    ASSERT_TRUE(r.ok) << r.failure;
    const auto time = r.table.column("time_s"), flex = r.table.column("flexion_deg");
    ExtensionProfile p{units::deg(80), units::deg(10), units::deg(20), 0.25};
    ASSERT_GT(time.back(), p.duration() - d.activity.sample_interval - 1e-9);  // the whole cycle was sampled
    double worst = 0;
    for (std::size_t i = 0; i < time.size(); ++i)
        worst = std::max(worst, std::abs(flex[i] - units::toDeg(p.flexion(time[i]))));
    EXPECT_LT(worst, 1.5) << "largest tracking error " << worst << " deg";  // measured 1.0 deg
    EXPECT_LT(*std::min_element(flex.begin(), flex.end()), 12.0);
}

// Passive flexion started from equilibrium agrees with the quasi-static sweep when slow (the same knee, the same
// constant quadriceps force): dynamic effects are small at 30 deg/s.
TEST(PassiveFlexion, SlowMotionAgreesWithTheQuasiStaticSweep) {
    ModelDescription d = test::defaultModel();
    d.activity.speed = units::deg(30);
    d.activity.type = "passive-flexion";
    d.activity.range_given = true;
    d.sweep.flexion_from = 0;
    d.sweep.flexion_to = units::deg(30);
    d.sweep.flexion_step = units::deg(15);
    KneeModel knee(d);
    PassiveFlexion dyn(d);
    const ActivityResult rd = dyn.run(knee);
    ASSERT_TRUE(rd.ok) << rd.failure;
    KneeModel knee2(d);
    QuasiStaticSweep qs(d.sweep, true);
    const ActivityResult rq = qs.run(knee2);
    ASSERT_TRUE(rq.ok) << rq.failure;
    const auto fd = rd.table.column("flexion_deg"), pd = rd.table.column("patella_flexion_deg");
    const auto fq = rq.table.column("flexion_deg"), pq = rq.table.column("patella_flexion_deg");
    for (std::size_t j = 0; j < fq.size(); ++j)
        for (std::size_t i = 0; i < fd.size(); ++i)
            if (std::abs(fd[i] - fq[j]) < 1e-6) {
                EXPECT_NEAR(pd[i], pq[j], 0.5) << "at " << fq[j] << " deg";
            }
}

}  // namespace
