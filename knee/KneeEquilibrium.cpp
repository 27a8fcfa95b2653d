#include "knee/KneeEquilibrium.h"

#include "knee/DampedSettling.h"
#include "knee/KneeCoordinates.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace trochlea {

namespace {
constexpr double kQuadForceScale_N = 10;   // typical size of the quadriceps force unknown
constexpr double kMomentScale_Nm = 0.01;   // a moment of 0.01 N m weighs like a force of 1 N
}  // namespace

KneeEquilibriumSolver::KneeEquilibriumSolver(KneeModel& knee, bool quadricepsUnknown)
    : knee_(knee), quadricepsUnknown_(quadricepsUnknown) {
    const int n = unknowns();
    options_.x_scale.resize(n);
    options_.r_scale.resize(n);
    // x = tibia q1..q5 (qx, qy: rad; three translations: m), patella q0..q5, [quadriceps force N]
    const double xs[11] = {0.01, 0.01, 1e-3, 1e-3, 1e-3, 0.01, 0.01, 0.01, 1e-3, 1e-3, 1e-3};
    const double rs[11] = {kMomentScale_Nm, kMomentScale_Nm, 1, 1, 1, kMomentScale_Nm, kMomentScale_Nm,
                           kMomentScale_Nm, 1, 1, 1};
    for (int i = 0; i < 11; ++i) {
        options_.x_scale[i] = xs[i];
        options_.r_scale[i] = rs[i];
    }
    if (quadricepsUnknown_) {
        options_.x_scale[11] = kQuadForceScale_N;
        options_.r_scale[11] = kMomentScale_Nm;
    }
    options_.tolerance = 1e-6;  // 1e-6 N and 1e-8 N m
    options_.max_iterations = 200;
    options_.max_step = 2.0;    // 2 mm, 0.02 rad or 20 N per step
}

void KneeEquilibriumSolver::apply(const Eigen::VectorXd& x, double flexion_q) {
    knee_.setTibiaQ(SimTK::Vec6(flexion_q, x[0], x[1], x[2], x[3], x[4]));
    knee_.setPatellaQ(SimTK::Vec6(x[5], x[6], x[7], x[8], x[9], x[10]));
    if (quadricepsUnknown_) setUnknownForce(std::max(0.0, x[11]));
}

void KneeEquilibriumSolver::setUnknownForce(double force_N) {
    if (!applyUnknown_) {
        knee_.setQuadricepsForce(force_N);
        return;
    }
    unknown_N_ = force_N;
    applyUnknown_(force_N);
}

KneeEquilibriumReport KneeEquilibriumSolver::solve(const SimTK::Vec6& tibia_guess, const SimTK::Vec6& patella_guess,
                                                   double quadriceps_guess_N) {
    KneeEquilibriumReport first = newton(tibia_guess, patella_guess, quadriceps_guess_N);
    if (first.eq.converged || !relaxOnFailure_) return first;
    relax(tibia_guess, patella_guess, 2.0);
    KneeEquilibriumReport second = newton(knee_.tibiaQ(), knee_.patellaQ(), first.quadriceps_force_N);
    second.eq.relaxed = true;
    second.eq.iterations += first.eq.iterations;
    second.eq.evaluations += first.eq.evaluations;
    second.total_iterations = first.total_iterations = second.eq.iterations;
    second.total_evaluations = first.total_evaluations = second.eq.evaluations;
    second.total_solves = first.total_solves = 2;
    if (!second.eq.converged) second.eq.message += " (also after damped relaxation)";
    if (second.eq.converged || second.eq.residual_force_N < first.eq.residual_force_N) return second;
    first.eq.message += " (also after damped relaxation)";
    knee_.setTibiaQ(first.tibia_q);
    knee_.setPatellaQ(first.eq.q);
    if (quadricepsUnknown_) setUnknownForce(first.quadriceps_force_N);
    else knee_.setQuadricepsForce(first.quadriceps_force_N);
    return first;
}

void KneeEquilibriumSolver::relax(const SimTK::Vec6& tibia_guess, const SimTK::Vec6& patella_guess,
                                  double max_time_s) {
    knee_.setTibiaQ(tibia_guess);
    knee_.setPatellaQ(patella_guess);
    // Near-critical damping for the contacts (patella ~0.03 kg on ~1e5-1e6 N/m, tibia ~3 kg on ~1e6 N/m).
    knee_.setPatellaDamping(0.02, 200.0);
    knee_.setTibiaDamping(5.0, 2000.0);
    const SimTK::Function::Constant hold(tibia_guess[0], 1);
    knee_.prescribeTibiaFlexion(&hold);
    integrateUntilSettled(knee_, max_time_s);
    knee_.prescribeTibiaFlexion(nullptr);
    knee_.setPatellaDamping(0, 0);
    knee_.setTibiaDamping(0, 0);
    SimTK::Vec6 t = knee_.tibiaQ();
    t[0] = tibia_guess[0];
    const SimTK::Vec6 p = knee_.patellaQ();
    knee_.state().setTime(0);
    knee_.setTibiaQ(t);   // zero velocities again
    knee_.setPatellaQ(p);
}

void KneeEquilibriumSolver::residual(const Eigen::VectorXd& x, double flexion_q, Eigen::VectorXd& r) {
    apply(x, flexion_q);
    SimTK::Vec6 ft, fp;
    knee_.calcGeneralizedForces(ft, fp);
    for (int i = 0; i < 5; ++i) r[i] = ft[i + 1];
    for (int i = 0; i < 6; ++i) r[5 + i] = fp[i];
    if (quadricepsUnknown_) {
        // A negative force is not a quadriceps: below zero the residual keeps growing so Newton turns back.
        r[11] = ft[0] + (x[11] < 0 ? -x[11] * 1e-3 : 0.0);
    }
}

bool KneeEquilibriumSolver::predict(double flexion_q, SimTK::Vec6& tibia_guess, SimTK::Vec6& patella_guess,
                                    double& quadriceps_guess_N) {
    const int n = unknowns();
    if (lastX_.size() != n || lastJacobian_.rows() != n) return false;
    if (!quadricepsUnknown_) knee_.setQuadricepsForce(quadriceps_guess_N);
    constexpr double h = 1e-4;  // rad of flexion
    const double dq = flexion_q - lastFlexion_q_;
    Eigen::VectorXd r0(n), r1(n);
    residual(lastX_, lastFlexion_q_ + (dq < 0 ? -h : h), r1);
    residual(lastX_, lastFlexion_q_, r0);
    const Eigen::VectorXd drScaled = (r1 - r0).cwiseQuotient(options_.r_scale) / (dq < 0 ? -h : h);
    const Eigen::VectorXd dyPerRad = lastJacobian_.fullPivLu().solve(-drScaled);
    if (!dyPerRad.allFinite()) return false;
    const Eigen::VectorXd x = lastX_ + dyPerRad.cwiseProduct(options_.x_scale) * dq;
    tibia_guess = SimTK::Vec6(flexion_q, x[0], x[1], x[2], x[3], x[4]);
    patella_guess = SimTK::Vec6(x[5], x[6], x[7], x[8], x[9], x[10]);
    if (quadricepsUnknown_) quadriceps_guess_N = std::max(0.0, x[11]);
    return true;
}

KneeEquilibriumReport KneeEquilibriumSolver::newton(const SimTK::Vec6& tibia_guess, const SimTK::Vec6& patella_guess,
                                                    double quadriceps_guess_N) {
    const int n = unknowns();
    const double flexion_q = tibia_guess[0];
    if (!quadricepsUnknown_) knee_.setQuadricepsForce(quadriceps_guess_N);
    auto residual = [&](const Eigen::VectorXd& x, Eigen::VectorXd& r) { this->residual(x, flexion_q, r); };
    Eigen::VectorXd x0(n);
    for (int i = 0; i < 5; ++i) x0[i] = tibia_guess[i + 1];
    for (int i = 0; i < 6; ++i) x0[5 + i] = patella_guess[i];
    if (quadricepsUnknown_) x0[11] = quadriceps_guess_N;
    NewtonOptions opt = options_;
    if (reuseJacobian_) opt.initial_jacobian = lastJacobian_;
    const NewtonResult nr = solveNewton(residual, x0, opt);
    if (nr.converged && nr.jacobian.rows() == n) {
        lastJacobian_ = nr.jacobian;
        lastX_ = nr.x;
        lastFlexion_q_ = flexion_q;
    } else {
        lastJacobian_.resize(0, 0);
        lastX_.resize(0);
    }

    KneeEquilibriumReport rep;
    rep.eq.converged = nr.converged;
    rep.eq.iterations = nr.iterations;
    rep.eq.evaluations = nr.evaluations;
    rep.eq.message = nr.message;
    rep.total_iterations = nr.iterations;
    rep.total_evaluations = nr.evaluations;
    rep.total_solves = 1;
    apply(nr.x, flexion_q);
    rep.tibia_q = knee_.tibiaQ();
    rep.eq.q = knee_.patellaQ();
    rep.quadriceps_force_N = quadricepsUnknown_ && applyUnknown_ ? unknown_N_ : knee_.quadricepsForce();
    Eigen::VectorXd r(n);
    residual(nr.x, r);
    apply(nr.x, flexion_q);  // leave the state at the solution (the residual call set the same values)
    for (int i = 0; i < n; ++i) {
        const bool moment = options_.r_scale[i] == kMomentScale_Nm;
        double& worst = moment ? rep.eq.residual_moment_Nm : rep.eq.residual_force_N;
        worst = std::max(worst, std::abs(r[i]));
    }
    return rep;
}

SimTK::Vec6 unloadedTibiaGuess(KneeModel& knee, const SimTK::Vec6& tibia_q, double max_load_N) {
    if (!knee.tfContact()) return tibia_q;
    const Side side = knee.description().side;
    const TibiaPose start = tibiaPoseFromQ(tibia_q, side);
    const SimTK::Vec3 down_F = bushingTransform(tibia_q).R() * SimTK::Vec3(0, -1, 0);  // the tibia's -Y in F
    auto at = [&](double d) {
        TibiaPose p = start;
        p.p_FT += d * down_F;
        SimTK::Vec6 q = tibiaPoseToQ(p, side);
        q[0] = tibia_q[0];
        return q;
    };
    auto load = [&](double d) {
        knee.setTibiaQ(at(d));
        knee.system().realize(knee.state(), SimTK::Stage::Position);
        return knee.tfContact()->evaluate(knee.state()).total.load_N;
    };
    if (load(0) <= max_load_N) return tibia_q;
    double lo = 0, hi = 0.25e-3;
    while (load(hi) > max_load_N) {
        lo = hi;
        hi *= 2;
        if (hi > 8e-3) return at(8e-3);
    }
    while (hi - lo > 1e-5) {
        const double mid = 0.5 * (lo + hi);
        (load(mid) > max_load_N ? lo : hi) = mid;
    }
    const SimTK::Vec6 q = at(hi);
    knee.setTibiaQ(q);
    return q;
}

KneeEquilibriumReport solveKneeEquilibriumAt(KneeModel& knee, double flexion, bool quadricepsUnknown) {
    const ModelDescription& d = knee.description();
    KneeEquilibriumSolver solver(knee, quadricepsUnknown);
    const double from = d.reference_flexion;
    const int steps = continuationSteps(flexion - from, SimTK::convertDegreesToRadians(5.0));
    SimTK::Vec6 tib = unloadedTibiaGuess(knee, tibiaPoseToQ(tibiaPoseAt(d.tibia_path, from), d.side), 50.0);
    SimTK::Vec6 pat = patellaPoseToQ(d.patella_initial, d.side);
    double quad = d.quadriceps.force_N;
    KneeEquilibriumReport rep;
    int evaluations = 0, iterations = 0, solves = 0;
    for (int i = 0; i <= steps; ++i) {
        const double a = from + (flexion - from) * i / steps;
        tib[0] = tibiaPoseToQ(tibiaPoseAt(d.tibia_path, a), d.side)[0];
        // From the second step on, the last solution moved along its tangent; from the last solution itself
        // when that solve fails (the relaxation only then).
        SimTK::Vec6 ptib = tib, ppat = pat;
        double pquad = quad;
        if (i > 0 && solver.predict(tib[0], ptib, ppat, pquad)) {
            solver.setRelaxOnFailure(false);
            rep = solver.solve(ptib, ppat, pquad);
            solver.setRelaxOnFailure(true);
            if (!rep.eq.converged) {
                evaluations += rep.total_evaluations;
                iterations += rep.total_iterations;
                solves += rep.total_solves;
                rep = solver.solve(tib, pat, quad);
            }
        } else {
            rep = solver.solve(tib, pat, quad);
        }
        rep.total_evaluations = evaluations += rep.total_evaluations;
        rep.total_iterations = iterations += rep.total_iterations;
        rep.total_solves = solves += rep.total_solves;
        if (!rep.eq.converged) return rep;
        tib = rep.tibia_q;
        pat = rep.eq.q;
        quad = rep.quadriceps_force_N;
    }
    return rep;
}

int continuationSteps(double span_rad, double step_rad) {
    // The span in steps of at most step_rad; a span that is a whole number of steps up to rounding (70 deg in
    // 1 deg steps is 70.00000000000001 steps in rad) is not given an extra step.
    const double steps = std::abs(span_rad) / step_rad;
    return std::max(1, static_cast<int>(std::ceil(steps - 1e-9 * std::max(1.0, steps))));
}

StaticQuadricepsTable solveStaticQuadricepsTable(KneeModel& knee, const KneeEquilibriumReport& start, double from,
                                                 double to, double step_rad, const std::function<bool()>& stop) {
    KneeEquilibriumSolver solver(knee, true);
    // Broyden updates from the previous step's Jacobian: the secant-predicted solves start close enough that rank-one
    // updates replace most forward-difference Jacobians. DM, 35 steps of 2 deg: 130 -> 291 iterations, 1731 -> 836
    // residual evaluations, thread CPU 0.59 -> 0.54 s (median of 3 interleaved); a residual at a new pose costs
    // about six small perturbations, so the extra iterations eat most of what the skipped Jacobians save.
    solver.options().jacobian = NewtonJacobian::Broyden;
    solver.setReuseJacobian(true);
    const int n = continuationSteps(to - from, step_rad);
    struct Row {
        double flexion, force, length;
        bool operator<(const Row& o) const { return flexion < o.flexion; }
    };
    const auto lengthNow = [&knee] {  // the knee is left at each solution (and called at start's)
        knee.system().realize(knee.state(), SimTK::Stage::Position);
        return knee.quadriceps().calcPathLength(knee.state());
    };
    std::vector<Row> rows{{from, start.quadriceps_force_N, lengthNow()}};
    StaticQuadricepsTable table;
    KneeEquilibriumReport prev = start, prev2;
    bool havePrev2 = false;
    for (int i = 1; i <= n; ++i) {
        if (stop && stop()) {
            table.stopped = "time limit";
            break;
        }
        const double a = from + (to - from) * i / n;
        // Predictor: the secant through the last two solutions (equal steps), i.e. the neighbour's pose moved
        // along the path's tangent; from the neighbour itself at the first step. On the DM knee this cut the
        // Newton iterations per 1 deg step from 10-21 to 3.
        SimTK::Vec6 tq = prev.tibia_q, pq = prev.eq.q;
        double fq = prev.quadriceps_force_N;
        if (havePrev2) {
            tq = 2 * prev.tibia_q - prev2.tibia_q;
            pq = 2 * prev.eq.q - prev2.eq.q;
            fq = std::max(0.0, 2 * prev.quadriceps_force_N - prev2.quadriceps_force_N);
        }
        tq[0] = a * knee.tibiaFlexionSign();
        KneeEquilibriumReport rep = solver.solve(tq, pq, fq);
        const auto count = [&table](const KneeEquilibriumReport& r) {
            table.evaluations += r.total_evaluations;
            table.iterations += r.total_iterations;
            table.solves += r.total_solves;
        };
        count(rep);
        if (!rep.eq.converged && havePrev2) {  // the predictor overshot (a kink in the path): from the neighbour
            SimTK::Vec6 t = prev.tibia_q;
            t[0] = tq[0];
            const KneeEquilibriumReport again = solver.solve(t, prev.eq.q, prev.quadriceps_force_N);
            count(again);
            if (again.eq.converged || again.eq.residual_force_N < rep.eq.residual_force_N) rep = again;
        }
        if (!rep.eq.converged) {
            char buf[300];
            std::snprintf(buf, sizeof buf, "the static quadriceps force at %.1f deg did not converge (%s); the "
                          "table stops at %.1f deg", SimTK::convertRadiansToDegrees(a), rep.eq.message.c_str(),
                          SimTK::convertRadiansToDegrees(rows.back().flexion));
            table.stopped = buf;
            break;
        }
        rows.push_back({a, rep.quadriceps_force_N, lengthNow()});
        prev2 = prev;
        prev = rep;
        havePrev2 = true;
    }
    std::sort(rows.begin(), rows.end());
    for (const Row& r : rows) {
        table.flexion.push_back(r.flexion);
        table.force.push_back(r.force);
        table.quadriceps_length.push_back(r.length);
    }
    return table;
}

}  // namespace trochlea
