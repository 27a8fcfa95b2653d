// The damped Newton solver against systems whose roots are known in closed form.
#include "engine/NewtonSolver.h"

#include <gtest/gtest.h>

#include <cmath>

using trochlea::NewtonOptions;
using trochlea::solveNewton;

namespace {

// Three masses in a line between two walls, joined by four linear springs, under a load along the line: the
// equilibrium solves a tridiagonal linear system, here solved by hand for chosen numbers.
TEST(NewtonSolver, LinearSpringChainMatchesHandSolution) {
    const double k[4] = {100, 200, 300, 400};  // N/m
    const double f[3] = {1, 2, 3};             // N on each mass
    auto r = [&](const Eigen::VectorXd& x, Eigen::VectorXd& out) {
        // displacements x_i from the unstretched positions; walls fixed.
        const double x0 = x[0], x1 = x[1], x2 = x[2];
        out[0] = -k[0] * x0 + k[1] * (x1 - x0) + f[0];
        out[1] = -k[1] * (x1 - x0) + k[2] * (x2 - x1) + f[1];
        out[2] = -k[2] * (x2 - x1) - k[3] * x2 + f[2];
    };
    // Stiffness matrix [[300,-200,0],[-200,500,-300],[0,-300,700]] x = [1,2,3]; by Cramer's rule:
    // det = 300*(500*700-300*300) + 200*(-200*700) = 300*260000 - 28000000 = 50000000.
    const double det = 50000000.0;
    const double x0 = (1 * (500 * 700 - 300 * 300) + 200 * (2 * 700 + 300 * 3)) / det;
    const double x1 = (300 * (2 * 700 + 3 * 300) + 200 * (1 * 700)) / det;  // column 2 replaced
    const double x2 = (300 * (500 * 3 + 300 * 2) + 200 * (-200 * 3) + 1 * (200 * 300)) / det;
    NewtonOptions opt;
    opt.tolerance = 1e-12;
    const auto res = solveNewton(r, Eigen::VectorXd::Zero(3), opt);
    ASSERT_TRUE(res.converged) << res.message;
    EXPECT_NEAR(res.x[0], x0, 1e-12);
    EXPECT_NEAR(res.x[1], x1, 1e-12);
    EXPECT_NEAR(res.x[2], x2, 1e-12);
    EXPECT_LE(res.iterations, 3);
}

// A mass hanging from two springs anchored at (+-a, 0): by symmetry it settles at x = 0 with
// 2 k (L - l0) y / L = m g, L = sqrt(a^2 + y^2); that 1-D equation is solved here by bisection.
TEST(NewtonSolver, TwoSpringHangingMassMatchesOneDimensionalRoot) {
    const double a = 0.1, k = 500, l0 = 0.08, mg = 20;
    auto tension = [&](double dx, double dy, double& fx, double& fy) {
        const double L = std::hypot(dx, dy);
        const double t = k * (L - l0);
        fx = -t * dx / L;
        fy = -t * dy / L;
    };
    auto r = [&](const Eigen::VectorXd& x, Eigen::VectorXd& out) {
        double f1x, f1y, f2x, f2y;
        tension(x[0] - a, x[1], f1x, f1y);
        tension(x[0] + a, x[1], f2x, f2y);
        out[0] = f1x + f2x;
        out[1] = f1y + f2y - mg;
    };
    double lo = -1.0, hi = -1e-6;  // y below the anchors
    auto g = [&](double y) {
        const double L = std::hypot(a, y);
        return 2 * k * (L - l0) * (-y) / L - mg;  // > 0 when springs lift more than the weight
    };
    for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (lo + hi);
        (g(mid) > 0 ? lo : hi) = mid;
    }
    const double yExact = 0.5 * (lo + hi);
    Eigen::VectorXd x0(2);
    x0 << 0.01, -0.02;
    NewtonOptions opt;
    opt.tolerance = 1e-10;
    opt.x_scale = Eigen::Vector2d(0.01, 0.01);
    const auto res = solveNewton(r, x0, opt);
    ASSERT_TRUE(res.converged) << res.message;
    EXPECT_NEAR(res.x[0], 0.0, 1e-10);
    EXPECT_NEAR(res.x[1], yExact, 1e-10);
}

TEST(NewtonSolver, ReportsFailureWithBestPointWhenNoRootExists) {
    // r = x^2 + 1 has no real root; the best point is x = 0 with |r| = 1.
    auto r = [](const Eigen::VectorXd& x, Eigen::VectorXd& out) { out[0] = x[0] * x[0] + 1; };
    NewtonOptions opt;
    opt.max_iterations = 100;
    const auto res = solveNewton(r, Eigen::VectorXd::Constant(1, 3.0), opt);
    EXPECT_FALSE(res.converged);
    EXPECT_FALSE(res.message.empty());
    EXPECT_NEAR(res.x[0], 0.0, 1e-3);
    EXPECT_NEAR(res.residual_norm, 1.0, 1e-6);
}

TEST(NewtonSolver, NonFiniteInitialResidualIsReported) {
    auto r = [](const Eigen::VectorXd& x, Eigen::VectorXd& out) { out[0] = std::log(x[0]); };
    const auto res = solveNewton(r, Eigen::VectorXd::Constant(1, -1.0), NewtonOptions());
    EXPECT_FALSE(res.converged);
    EXPECT_NE(res.message.find("not finite"), std::string::npos);
}

}  // namespace

namespace {

// A residual with a jump that straddles zero (as faceted contact gives at a mesh edge) has no root; with a step
// tolerance the solver stops when the predicted correction is below it, at the jump, and says why. Beside the
// jump the correction is jump / slope = 1e-5, so a step tolerance of 1e-4 ends there, within 1e-5 of it.
TEST(NewtonSolver, StepToleranceEndsAtAJumpThatStraddlesZero) {
    const double a = 0.3;
    auto r = [&](const Eigen::VectorXd& x, Eigen::VectorXd& out) {
        out[0] = 1e3 * (x[0] - a) + (x[0] > a ? 1e-2 : -1e-2);
    };
    NewtonOptions opt;
    opt.tolerance = 1e-9;
    opt.step_tolerance = 1e-4;
    const auto res = solveNewton(r, Eigen::VectorXd::Constant(1, 0.0), opt);
    EXPECT_TRUE(res.converged) << res.message;
    EXPECT_NE(res.message.find("step tolerance"), std::string::npos);
    EXPECT_NEAR(res.x[0], a, 1.1e-5);
    opt.step_tolerance = 0;  // without it the same problem is reported as not converged
    EXPECT_FALSE(solveNewton(r, Eigen::VectorXd::Constant(1, 0.0), opt).converged);
}

}  // namespace

namespace {

using trochlea::NewtonJacobian;

NewtonOptions broydenOptions(double tolerance) {
    NewtonOptions opt;
    opt.tolerance = tolerance;
    opt.jacobian = NewtonJacobian::Broyden;
    return opt;
}

// The linear spring chain of the first test: a linear residual's forward-difference Jacobian is exact up to rounding,
// so Broyden's first step is Newton's and lands on the hand solution; one Jacobian, no refresh.
TEST(NewtonSolverBroyden, LinearSpringChainInOneStep) {
    const double k[4] = {100, 200, 300, 400};
    const double f[3] = {1, 2, 3};
    auto r = [&](const Eigen::VectorXd& x, Eigen::VectorXd& out) {
        out[0] = -k[0] * x[0] + k[1] * (x[1] - x[0]) + f[0];
        out[1] = -k[1] * (x[1] - x[0]) + k[2] * (x[2] - x[1]) + f[1];
        out[2] = -k[2] * (x[2] - x[1]) - k[3] * x[2] + f[2];
    };
    const double det = 50000000.0;  // Cramer's rule, as above
    const Eigen::Vector3d exact((1 * (500 * 700 - 300 * 300) + 200 * (2 * 700 + 300 * 3)) / det,
                                (300 * (2 * 700 + 3 * 300) + 200 * (1 * 700)) / det,
                                (300 * (500 * 3 + 300 * 2) + 200 * (-200 * 3) + 1 * (200 * 300)) / det);
    const auto res = solveNewton(r, Eigen::VectorXd::Zero(3), broydenOptions(1e-12));
    ASSERT_TRUE(res.converged) << res.message;
    EXPECT_LE((res.x - exact).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_EQ(res.jacobians, 1);
    EXPECT_LE(res.iterations, 2);
    EXPECT_EQ(res.evaluations, 1 + 3 + res.iterations);  // r(x0), three differences, one trial per iteration
}

// With the exact Jacobian of a linear system given as initial_jacobian (scaled: d(r/rs)/d(x/xs)), the solve needs
// no finite differences at all: each trial step cuts the error by the Levenberg-Marquardt damping's 1e-8, so two
// steps reach the root to rounding. Here r = A x - b with x_scale 0.5, r_scale 2.
TEST(NewtonSolverBroyden, GivenExactJacobianNeedsNoDifferences) {
    Eigen::Matrix2d A;
    A << 4, 1, 2, 3;
    const Eigen::Vector2d b(1, 2);
    auto r = [&](const Eigen::VectorXd& x, Eigen::VectorXd& out) { out = A * x - b; };
    NewtonOptions opt = broydenOptions(1e-12);
    opt.x_scale = Eigen::Vector2d::Constant(0.5);
    opt.r_scale = Eigen::Vector2d::Constant(2.0);
    opt.initial_jacobian = A * 0.5 / 2.0;
    const auto res = solveNewton(r, Eigen::VectorXd::Zero(2), opt);
    ASSERT_TRUE(res.converged) << res.message;
    const Eigen::Vector2d exact((1 * 3 - 1 * 2) / 10.0, (4 * 2 - 2 * 1) / 10.0);  // det A = 10
    EXPECT_LE((res.x - exact).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_EQ(res.jacobians, 0);
    EXPECT_LE(res.evaluations, 3);  // r(x0) and two trials
}

// A wrong initial Jacobian (the exact one's negative: every step goes uphill) is refreshed by forward differences
// when its first step is not accepted, and the solve still reaches the root.
TEST(NewtonSolverBroyden, WrongInitialJacobianIsRefreshed) {
    Eigen::Matrix2d A;
    A << 4, 1, 2, 3;
    const Eigen::Vector2d b(1, 2);
    auto r = [&](const Eigen::VectorXd& x, Eigen::VectorXd& out) { out = A * x - b; };
    NewtonOptions opt = broydenOptions(1e-12);
    opt.initial_jacobian = -A;
    const auto res = solveNewton(r, Eigen::VectorXd::Zero(2), opt);
    ASSERT_TRUE(res.converged) << res.message;
    EXPECT_LE((res.x - Eigen::Vector2d(0.1, 0.6)).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_GE(res.jacobians, 1);
}

// Rosenbrock's function as a square system: r = (10 (x2 - x1^2), 1 - x1), single root (1, 1), from the classic
// start (-1.2, 1). Broyden reaches it to the same tolerance as finite differences, with fewer Jacobians than
// iterations (some steps use the rank-one update only).
TEST(NewtonSolverBroyden, RosenbrockSystemReachesItsRoot) {
    auto r = [](const Eigen::VectorXd& x, Eigen::VectorXd& out) {
        out[0] = 10 * (x[1] - x[0] * x[0]);
        out[1] = 1 - x[0];
    };
    const Eigen::Vector2d x0(-1.2, 1.0);
    NewtonOptions fd;
    fd.tolerance = 1e-10;
    const auto a = solveNewton(r, x0, fd);
    const auto b = solveNewton(r, x0, broydenOptions(1e-10));
    ASSERT_TRUE(a.converged) << a.message;
    ASSERT_TRUE(b.converged) << b.message;
    // |r| < 1e-10 bounds the error: x1 = 1 - r1 exactly, x2 = x1^2 + r0 / 10.
    EXPECT_NEAR(b.x[0], 1.0, 1e-10);
    EXPECT_NEAR(b.x[1], 1.0, 3e-10);
    EXPECT_NEAR(a.x[0], 1.0, 1e-10);
    EXPECT_LT(b.jacobians, b.iterations);
}

// A stiff chain of five masses between two walls on hardening springs, tension t(e) = k (e + e^3 / c^2), k from
// 1e2 to 1e6 N/m (four decades), c = 1 mm: the loads are made from a chosen displacement field x*, so x* is the
// root by construction (the residual is strictly monotone, so it is the only one). Both Jacobian modes find it.
TEST(NewtonSolverBroyden, StiffHardeningSpringChainFindsManufacturedRoot) {
    const int n = 5;
    const double k[n + 1] = {1e2, 1e6, 3e3, 1e5, 1e4, 5e2};
    const double c = 1e-3;
    const auto tension = [&](int i, double e) { return k[i] * (e + e * e * e / (c * c)); };
    Eigen::VectorXd xStar(n);
    xStar << 1e-3, 1.2e-3, -0.5e-3, 2e-3, 0.3e-3;
    const auto net = [&](const Eigen::VectorXd& x, Eigen::VectorXd& out) {
        for (int i = 0; i < n; ++i) {
            const double left = i == 0 ? x[0] : x[i] - x[i - 1];         // spring i stretch
            const double right = i == n - 1 ? -x[i] : x[i + 1] - x[i];   // spring i + 1 stretch
            out[i] = -tension(i, left) + tension(i + 1, right);
        }
    };
    Eigen::VectorXd load(n);
    net(xStar, load);  // the internal forces at x*; the external loads cancel them
    auto r = [&](const Eigen::VectorXd& x, Eigen::VectorXd& out) {
        net(x, out);
        out -= load;
    };
    for (const NewtonJacobian mode : {NewtonJacobian::FiniteDifference, NewtonJacobian::Broyden}) {
        NewtonOptions opt;
        opt.jacobian = mode;
        opt.tolerance = 1e-9;  // in units of r_scale = 1 N
        opt.x_scale = Eigen::VectorXd::Constant(n, 1e-3);
        opt.max_iterations = 200;
        const auto res = solveNewton(r, Eigen::VectorXd::Zero(n), opt);
        ASSERT_TRUE(res.converged) << res.message;
        // The softest spring pair around a mass is >= 600 N/m, so a residual below 1e-9 N is within 1e-11 m.
        EXPECT_LE((res.x - xStar).cwiseAbs().maxCoeff(), 2e-11) << int(mode);
    }
}

// The step tolerance is judged with a fresh Jacobian only: with Broyden the jump of the test above still ends the
// solve beside the jump, and says so.
TEST(NewtonSolverBroyden, StepToleranceAtAJumpWithFreshJacobian) {
    const double a = 0.3;
    auto r = [&](const Eigen::VectorXd& x, Eigen::VectorXd& out) {
        out[0] = 1e3 * (x[0] - a) + 1e-3 * std::pow(x[0] - a, 3) * 1e6 + (x[0] > a ? 1e-2 : -1e-2);
    };
    NewtonOptions opt = broydenOptions(1e-9);
    opt.step_tolerance = 1e-4;
    const auto res = solveNewton(r, Eigen::VectorXd::Constant(1, 0.0), opt);
    EXPECT_TRUE(res.converged) << res.message;
    EXPECT_NE(res.message.find("step tolerance"), std::string::npos);
    EXPECT_NEAR(res.x[0], a, 1.1e-5);
}

}  // namespace

namespace {

using trochlea::NewtonStepLimit;

// r = atan(x) from x0 = 2 without a step limit (max_step 100): the Newton step -atan(2) (1 + 2^2) = -5.54 lands at
// -3.54 where |atan| is larger, and is rejected. Raising the damping alone needs a relative damping above 0.38 to
// shorten the step enough (seven rejected trials: 1e-6, 1e-5, ... 1); halving the rejected step's length lands at
// 2 - 2.77 = -0.77 and is accepted at the second trial. Both end at the root x = 0.
TEST(NewtonSolver, HalvingAfterARejectedStepSavesTrials) {
    auto r = [](const Eigen::VectorXd& x, Eigen::VectorXd& out) { out[0] = std::atan(x[0]); };
    NewtonOptions opt;
    opt.max_step = 100;
    opt.tolerance = 1e-12;
    opt.max_iterations = 1;
    opt.halve_after_rejection = false;
    const auto damped = solveNewton(r, Eigen::VectorXd::Constant(1, 2.0), opt);
    opt.halve_after_rejection = true;
    const auto halved = solveNewton(r, Eigen::VectorXd::Constant(1, 2.0), opt);
    // One iteration: the initial residual, one forward difference and the trials.
    EXPECT_EQ(damped.evaluations, 2 + 8);
    EXPECT_EQ(halved.evaluations, 2 + 2);
    EXPECT_NEAR(halved.x[0], 2.0 - 0.5 * std::atan(2.0) * 5.0, 1e-5);  // forward-difference slope
    for (bool halve : {false, true}) {
        opt.halve_after_rejection = halve;
        opt.max_iterations = 60;
        const auto res = solveNewton(r, Eigen::VectorXd::Constant(1, 2.0), opt);
        EXPECT_TRUE(res.converged) << res.message;
        EXPECT_LT(std::abs(res.x[0]), 1e-12);
    }
}

// A linear system with a nearly singular direction: r = (x0 - 10, 1e-3 (x1 - 1000)) from 0, step limit 2. The
// Newton step (10, 1000) lies almost along x1, so cut down to length 2 it moves x0 by only 0.02 per iteration. The
// trust-region step minimizes |r|^2/2 within the radius: (10 / (1 + mu), 1e-3 / (1e-6 + mu)) with mu ~ 4 for length
// 2, i.e. (2.000, 2.5e-4) to first order, so x0 is at its root to 1e-3 after 6 iterations (the fifth, from 8, also
// moves x1) while Scale leaves r0 at 9.88.
TEST(NewtonSolver, TrustRegionStepFollowsTheWellDeterminedDirection) {
    auto r = [](const Eigen::VectorXd& x, Eigen::VectorXd& out) {
        out[0] = x[0] - 10;
        out[1] = 1e-3 * (x[1] - 1000);
    };
    NewtonOptions opt;
    opt.max_step = 2;
    opt.max_iterations = 1;
    opt.step_limit = NewtonStepLimit::TrustRegion;
    const auto one = solveNewton(r, Eigen::VectorXd::Zero(2), opt);
    EXPECT_NEAR(one.x.norm(), 2.0, 2e-3);   // on the radius, to the bisection's 0.1 %
    EXPECT_NEAR(one.x[0], 2.0, 2e-3);
    EXPECT_NEAR(one.x[1], 2.5e-4, 1e-5);    // 1e-3 / (1e-6 + mu), mu = 10 / x0 - 1
    opt.max_iterations = 6;
    const auto tr = solveNewton(r, Eigen::VectorXd::Zero(2), opt);
    opt.step_limit = NewtonStepLimit::Scale;
    const auto cut = solveNewton(r, Eigen::VectorXd::Zero(2), opt);
    EXPECT_LT(std::abs(tr.x[0] - 10), 1e-3);
    EXPECT_NEAR(tr.residual_norm, 1.0, 1e-2);    // r1: x1 has hardly moved
    EXPECT_NEAR(cut.x[0], 6 * 0.02, 1e-4);       // (10, 1000) cut to length 2, six times
    EXPECT_NEAR(cut.residual_norm, 10 - 0.12, 1e-3);
}

}  // namespace
