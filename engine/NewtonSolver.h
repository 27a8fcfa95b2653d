// Damped Newton-Raphson (Levenberg-Marquardt) for square nonlinear systems r(x) = 0 with a finite-difference
// Jacobian (optionally kept up to date by Broyden's rank-one updates between refreshes), step limit and scaling.
// Units are the caller's: x_scale and r_scale make them comparable.
#pragma once

#include <Eigen/Dense>

#include <functional>
#include <string>

namespace trochlea {

// How the Jacobian follows the iterates. FiniteDifference: recomputed by forward differences (n evaluations) at
// every accepted point. Broyden: forward differences at the first point (or `initial_jacobian`), then Broyden's
// rank-one update J += (dr - J dx) dx^T / (dx^T dx) from each accepted step (no evaluations); refreshed by forward
// differences when a step with an updated Jacobian is not accepted, when an accepted step cuts the residual norm
// by less than broyden_refresh_ratio, and before the step-tolerance test may end the solve. Convergence is judged
// on the residual itself either way, so both stop at the same tolerance.
enum class NewtonJacobian { FiniteDifference, Broyden };

// How a step longer than NewtonOptions::max_step is limited. Scale: the Levenberg-Marquardt step is cut down to
// max_step along its own direction. TrustRegion: the minimizer of the Gauss-Newton model within |dy| <= max_step
// (dy = -(A + mu I)^-1 g, A the damped J^T J), so that a nearly singular direction, whose Newton component can be
// hundreds of radii long, does not take the whole of every step. On the DM knee's start TrustRegion halves the
// iterations (69 -> 35) but costs more time: its steps move the tibia early, and residuals at new tibial poses
// (a cold tibiofemoral ray cache) cost 5-20 times a patella-only step's.
enum class NewtonStepLimit { Scale, TrustRegion };

struct NewtonOptions {
    int max_iterations = 60;
    double tolerance = 1e-6;       // converged when max_i |r_i / r_scale_i| < tolerance
    double fd_relative_step = 1e-6;  // finite-difference step as a fraction of x_scale
    double max_step = 2.0;         // largest step, in units of x_scale (a trust radius)
    NewtonStepLimit step_limit = NewtonStepLimit::Scale;
    // After a rejected trial step, the next trial of the same iteration is at most half the rejected one's length
    // (in x_scale units), besides the damping's increase. Without it the damping's first increases (1e-8 -> 1e-4
    // relative) leave the step nearly unchanged, and each repeat costs a residual far from x.
    bool halve_after_rejection = true;
    // Also converged when the full Newton correction predicted by the current Jacobian is below this, in units of
    // x_scale (0: off): the unknowns are then known to that accuracy even where the residual has kinks (faceted
    // contact geometry) and cannot be driven to `tolerance`.
    double step_tolerance = 0;
    Eigen::VectorXd x_scale;       // typical size of each unknown (empty: all 1)
    Eigen::VectorXd r_scale;       // typical size of each residual (empty: all 1)
    NewtonJacobian jacobian = NewtonJacobian::FiniteDifference;
    double broyden_refresh_ratio = 0.5;  // Broyden: refresh when max|r/rs| falls by less than this factor in a step
    // Broyden: a scaled Jacobian d(r/rs)/d(x/xs) (n x n) to start from instead of forward differences at x0, e.g.
    // the last one of the previous continuation step (NewtonResult::jacobian). Empty: forward differences.
    Eigen::MatrixXd initial_jacobian;
};

struct NewtonResult {
    bool converged = false;
    int iterations = 0;
    int evaluations = 0;           // residual evaluations, the finite-difference ones included
    int jacobians = 0;             // finite-difference Jacobians computed (n evaluations each)
    double residual_norm = 0;      // max_i |r_i / r_scale_i| at x
    Eigen::VectorXd x;             // the solution, or the best point found
    std::string message;           // why it stopped
    Eigen::MatrixXd jacobian;      // the scaled Jacobian d(r/rs)/d(x/xs) last used (Broyden: updated to the last x)
};

// r(x) into r (already sized). Must be deterministic.
using ResidualFunction = std::function<void(const Eigen::VectorXd& x, Eigen::VectorXd& r)>;

NewtonResult solveNewton(const ResidualFunction& residual, const Eigen::VectorXd& x0, const NewtonOptions& options);

}  // namespace trochlea
