// KneeEquilibriumSolver::predict (the first-order continuation predictor x + dx/dflexion * step, dx/dflexion =
// -J^-1 dr/dflexion) and the Broyden table against the finite-difference one, on the built-in knee seated (gravity
// along -X of the femur, quadriceps force unknown: 12 unknowns).
#include "KneeTestModels.h"

#include "engine/Units.h"
#include "knee/KneeEquilibrium.h"
#include "knee/KneeModel.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace trochlea;

namespace {

// The unknowns of a report in the solver's units of x_scale (rad / 0.01, m / 1e-3, N / 10): tibia 1..5, patella
// 0..5, quadriceps force.
Eigen::VectorXd scaledUnknowns(const KneeEquilibriumReport& r) {
    Eigen::VectorXd x(12);
    const double xs[12] = {0.01, 0.01, 1e-3, 1e-3, 1e-3, 0.01, 0.01, 0.01, 1e-3, 1e-3, 1e-3, 10};
    for (int i = 0; i < 5; ++i) x[i] = r.tibia_q[i + 1] / xs[i];
    for (int i = 0; i < 6; ++i) x[5 + i] = r.eq.q[i] / xs[5 + i];
    x[11] = r.quadriceps_force_N / xs[11];
    return x;
}

ModelDescription seatedModel() {
    ModelDescription d = test::defaultModel();
    d.gravity_F = SimTK::Vec3(-d.gravity_F.norm(), 0, 0);
    return d;
}

// The tangent predictor against the solved equilibria 1 and 2 deg beyond the 40 deg solution: it must miss each by
// far less than the solution moves (the zeroth-order guess, the 40 deg solution itself, misses by all of it). On a
// smooth residual the miss would be second order in the step; the faceted contact makes the local Jacobian differ
// from the path's average slope, so here it grows about linearly (0.025 and 0.051 x_scale units at 1 and 2 deg, where
// the solution moves by 0.70 and 1.39); a wrong sign or scale of the tangent fails the bound.
TEST(KneeEquilibriumPredictor, TangentPredictionMissesFarLessThanTheSolutionMoves) {
    const ModelDescription d = seatedModel();
    KneeModel knee(d);
    const double sign = knee.tibiaFlexionSign();
    const KneeEquilibriumReport at39 = solveKneeEquilibriumAt(knee, units::deg(39), true);
    ASSERT_TRUE(at39.eq.converged) << at39.eq.message;
    KneeEquilibriumSolver solver(knee, true);
    SimTK::Vec6 t = at39.tibia_q;
    t[0] = units::deg(40) * sign;
    const KneeEquilibriumReport at40 = solver.solve(t, at39.eq.q, at39.quadriceps_force_N);
    ASSERT_TRUE(at40.eq.converged) << at40.eq.message;
    ASSERT_GT(at40.eq.iterations, 0);  // so that the solver holds a Jacobian at the 40 deg solution
    double miss[2] = {0, 0}, change[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
        const double to = units::deg(40 + (k + 1)) * sign;
        SimTK::Vec6 pt = at40.tibia_q, pp = at40.eq.q;
        double pf = at40.quadriceps_force_N;
        KneeEquilibriumSolver predictor(knee, true);  // a fresh solver has nothing to predict from
        EXPECT_FALSE(predictor.predict(to, pt, pp, pf));
        // Re-solve at 40 deg (from a slightly moved guess, so Newton iterates) to leave its Jacobian in `solver`.
        SimTK::Vec6 g = at40.tibia_q;
        g[3] += 1e-4;
        const KneeEquilibriumReport again = solver.solve(g, at40.eq.q, at40.quadriceps_force_N);
        ASSERT_TRUE(again.eq.converged);
        ASSERT_TRUE(solver.predict(to, pt, pp, pf));
        EXPECT_EQ(pt[0], to);
        SimTK::Vec6 zt = again.tibia_q;
        zt[0] = to;
        const KneeEquilibriumReport exact = solver.solve(zt, again.eq.q, again.quadriceps_force_N);
        ASSERT_TRUE(exact.eq.converged) << exact.eq.message;
        KneeEquilibriumReport predicted = exact;
        predicted.tibia_q = pt;
        predicted.eq.q = pp;
        predicted.quadriceps_force_N = pf;
        miss[k] = (scaledUnknowns(predicted) - scaledUnknowns(exact)).cwiseAbs().maxCoeff();
        change[k] = (scaledUnknowns(exact) - scaledUnknowns(again)).cwiseAbs().maxCoeff();
        EXPECT_LT(miss[k], 0.1 * change[k]) << k + 1 << " deg: miss " << miss[k] << ", change " << change[k];
    }
    std::printf("tangent predictor: miss %.4f / %.4f, solution change %.4f / %.4f (x_scale units, 1 / 2 deg)\n",
                miss[0], miss[1], change[0], change[1]);
}

// The static quadriceps table solved with Broyden updates (as solveStaticQuadricepsTable does) and with a
// forward-difference Jacobian at every iteration reach the same equilibria: both stop at |r| < 1e-6 N (1e-8 N m),
// so their forces agree to the force's sensitivity to a residual of that size (here within 1e-4 N).
TEST(KneeEquilibriumPredictor, BroydenAndFiniteDifferenceSolvesAgreeToTheTolerance) {
    const ModelDescription d = seatedModel();
    KneeModel knee(d);
    const double sign = knee.tibiaFlexionSign();
    const KneeEquilibriumReport start = solveKneeEquilibriumAt(knee, units::deg(30), true);
    ASSERT_TRUE(start.eq.converged) << start.eq.message;
    KneeEquilibriumSolver fd(knee, true), broyden(knee, true);
    broyden.options().jacobian = NewtonJacobian::Broyden;
    for (double deg = 32; deg <= 40; deg += 2) {
        SimTK::Vec6 t = start.tibia_q;
        t[0] = units::deg(deg) * sign;
        const KneeEquilibriumReport a = fd.solve(t, start.eq.q, start.quadriceps_force_N);
        const KneeEquilibriumReport b = broyden.solve(t, start.eq.q, start.quadriceps_force_N);
        ASSERT_TRUE(a.eq.converged && b.eq.converged) << deg;
        EXPECT_LE(b.eq.residual_force_N, 1e-6);
        EXPECT_LE(b.eq.residual_moment_Nm, 1e-8);
        EXPECT_NEAR(a.quadriceps_force_N, b.quadriceps_force_N, 1e-4) << deg;
        for (int i = 0; i < 6; ++i) {
            EXPECT_NEAR(a.eq.q[i], b.eq.q[i], 1e-7) << deg << " patella q" << i;
            EXPECT_NEAR(a.tibia_q[i], b.tibia_q[i], 1e-7) << deg << " tibia q" << i;
        }
    }
}

}  // namespace
