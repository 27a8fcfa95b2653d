#include "knee/PatellaEquilibrium.h"

#include "knee/DampedSettling.h"

#include <algorithm>
#include <cmath>

namespace trochlea {

PatellaEquilibriumSolver::PatellaEquilibriumSolver(KneeModel& knee) : knee_(knee) {
    options_.x_scale.resize(6);
    options_.x_scale << 0.01, 0.01, 0.01, 1e-3, 1e-3, 1e-3;  // rad, rad, rad, m, m, m
    options_.r_scale.resize(6);
    options_.r_scale << 0.01, 0.01, 0.01, 1, 1, 1;  // N m, N m, N m, N, N, N: a moment of 0.01 N m ~ 1 N
    options_.tolerance = 1e-6;                       // 1e-6 N and 1e-8 N m
    options_.max_iterations = 200;
    options_.max_step = 2.0;                         // 2 mm or 0.02 rad per step
}

EquilibriumReport PatellaEquilibriumSolver::solve(const SimTK::Vec6& q_guess) {
    EquilibriumReport rep = newton(q_guess);
    if (rep.converged) return rep;
    const SimTK::Vec6 settled = relax(q_guess, 2.0);
    EquilibriumReport second = newton(settled);
    second.relaxed = true;
    second.iterations += rep.iterations;
    second.evaluations += rep.evaluations;
    if (!second.converged) second.message += " (also after damped relaxation)";
    if (second.converged || second.residual_force_N < rep.residual_force_N) return second;
    rep.message += " (also after damped relaxation)";
    knee_.setPatellaQ(rep.q);
    return rep;
}

SimTK::Vec6 PatellaEquilibriumSolver::relax(const SimTK::Vec6& q, double max_time_s) {
    // Damping near critical for the contact (patella ~0.03 kg on ~1e5 N/m) and slow enough not to stall in the
    // soft directions; it only acts during this motion.
    knee_.setPatellaQ(q);
    knee_.setPatellaDamping(0.02, 200.0);
    knee_.lockTibia(true);
    integrateUntilSettled(knee_, max_time_s);
    knee_.lockTibia(false);
    knee_.setPatellaDamping(0, 0);
    const SimTK::Vec6 settled = knee_.patellaQ();
    knee_.setPatellaQ(settled);  // zero velocity again
    knee_.state().setTime(0);
    return settled;
}

EquilibriumReport PatellaEquilibriumSolver::newton(const SimTK::Vec6& q_guess) {
    auto residual = [this](const Eigen::VectorXd& x, Eigen::VectorXd& r) {
        knee_.setPatellaQ(SimTK::Vec6(x[0], x[1], x[2], x[3], x[4], x[5]));
        const SimTK::Vec6 f = knee_.calcPatellaGeneralizedForce();
        for (int i = 0; i < 6; ++i) r[i] = f[i];
    };
    Eigen::VectorXd x0(6);
    for (int i = 0; i < 6; ++i) x0[i] = q_guess[i];
    const NewtonResult nr = solveNewton(residual, x0, options_);

    EquilibriumReport rep;
    rep.converged = nr.converged;
    rep.iterations = nr.iterations;
    rep.evaluations = nr.evaluations;
    rep.message = nr.message;
    for (int i = 0; i < 6; ++i) rep.q[i] = nr.x[i];
    knee_.setPatellaQ(rep.q);
    const SimTK::Vec6 f = knee_.calcPatellaGeneralizedForce();
    for (int i = 0; i < 3; ++i) rep.residual_moment_Nm = std::max(rep.residual_moment_Nm, std::abs(f[i]));
    for (int i = 3; i < 6; ++i) rep.residual_force_N = std::max(rep.residual_force_N, std::abs(f[i]));
    return rep;
}

}  // namespace trochlea
