// Static equilibrium of the tibia and the patella together (DESIGN.md section 7): the tibia's flexion is given and
// its other five coordinates and the patella's six are unknown (11), or in addition the quadriceps force is the
// unknown that holds the given flexion, with the tibia's flexion moment as its residual (12). Levenberg-Marquardt
// Newton (engine/NewtonSolver.h) on the net generalized forces at zero velocity. When Newton stalls, the knee is
// relaxed by heavily damped motion (flexion held, Runge-Kutta-Merson, at most 2 s or 20000 steps) and Newton
// restarts from where it settled. SI units.
#pragma once

#include "engine/NewtonSolver.h"
#include "knee/KneeModel.h"
#include "knee/PatellaEquilibrium.h"

#include <functional>
#include <string>
#include <vector>

namespace trochlea {

struct KneeEquilibriumReport {
    EquilibriumReport eq;          // over all unknowns; eq.q is the patella's solution (or best pose)
    SimTK::Vec6 tibia_q;           // the tibia's coordinates (flexion as given)
    double quadriceps_force_N = 0; // solved, or as given
    // Work of every Newton solve that led to this report (continuation steps and retries included; eq's counts
    // are the last solve's): residual evaluations, iterations, solves.
    int total_evaluations = 0, total_iterations = 0, total_solves = 0;
};

class KneeEquilibriumSolver {
public:
    // quadricepsUnknown: the quadriceps force is solved for so that the tibia's flexion moment vanishes.
    KneeEquilibriumSolver(KneeModel& knee, bool quadricepsUnknown);
    // Solves from the guesses (the tibia's flexion stays at tibia_guess's) and leaves the knee's working state at
    // the returned pose, with the returned quadriceps force.
    KneeEquilibriumReport solve(const SimTK::Vec6& tibia_guess, const SimTK::Vec6& patella_guess,
                                double quadriceps_guess_N);
    NewtonOptions& options() { return options_; }
    int unknowns() const { return quadricepsUnknown_ ? 12 : 11; }
    // With quadricepsUnknown: the unknown force (N, >= 0) goes to `apply` instead of the single-line quadriceps'
    // magnitude (e.g. muscles sharing it, as the squat's controller does); the report's quadriceps_force_N is then
    // that unknown. Empty: the single line again.
    void setUnknownForceApplier(std::function<void(double force_N)> apply) { applyUnknown_ = std::move(apply); }
    // Whether a stalled Newton is followed by the damped relaxation and a second Newton (default true). Off, a
    // failed solve costs Newton's iterations only (the relaxation can take seconds, e.g. with muscles pulling).
    void setRelaxOnFailure(bool relax) { relaxOnFailure_ = relax; }
    // The last converged solve's solution moved to the tibial flexion coordinate flexion_q along its tangent,
    // dx/dflexion = -J^-1 dr/dflexion (J: that solve's last Jacobian; dr/dflexion by a forward difference of 1e-4
    // rad at the solution, two residual evaluations): a first-order predictor for a continuation step. False (and
    // the guesses untouched) without a converged solve, or when the tangent is not finite. Moves the knee's state.
    bool predict(double flexion_q, SimTK::Vec6& tibia_guess, SimTK::Vec6& patella_guess, double& quadriceps_guess_N);
    // Whether a solve starts from the last converged solve's Jacobian (Broyden-updated to its solution) instead of
    // forward differences at its guess (default false), e.g. along a continuation in small steps.
    void setReuseJacobian(bool reuse) { reuseJacobian_ = reuse; }

private:
    void apply(const Eigen::VectorXd& x, double flexion_q);
    void residual(const Eigen::VectorXd& x, double flexion_q, Eigen::VectorXd& r);
    KneeEquilibriumReport newton(const SimTK::Vec6& tibia_guess, const SimTK::Vec6& patella_guess,
                                 double quadriceps_guess_N);
    // Damped motion from the guess with flexion held; leaves the knee at rest where it settled.
    void relax(const SimTK::Vec6& tibia_guess, const SimTK::Vec6& patella_guess, double max_time_s);
    void setUnknownForce(double force_N);
    KneeModel& knee_;
    bool quadricepsUnknown_;
    NewtonOptions options_;
    std::function<void(double)> applyUnknown_;
    double unknown_N_ = 0;  // the last unknown force applied (through applyUnknown_)
    bool relaxOnFailure_ = true;
    bool reuseJacobian_ = false;
    Eigen::MatrixXd lastJacobian_;  // scaled (NewtonOptions::initial_jacobian) at the last converged solution
    Eigen::VectorXd lastX_;         // the last converged solution's unknowns (empty: none)
    double lastFlexion_q_ = 0;      // and its flexion coordinate
};

}  // namespace trochlea

namespace trochlea {

// A first guess for the tibia that does not start deep in the insert: when the tibiofemoral contact carries more
// than max_load_N at tibia_q, the tibia is moved along its own long axis (away from the femur) by the smallest
// distance (bisection to 0.01 mm, at most 8 mm) that brings the load to max_load_N or below. Models' default poses
// (e.g. DM's) can overlap the meshes by millimetres, where Newton's first steps fail. Leaves the knee there.
SimTK::Vec6 unloadedTibiaGuess(KneeModel& knee, const SimTK::Vec6& tibia_q, double max_load_N);

// The equilibrium at `flexion` (rad) reached by continuation from the model's reference flexion in steps of at most
// 5 deg, the tibia starting on its path (unloaded as above, to 50 N) and the patella at the model's initial pose; with quadricepsUnknown the
// quadriceps force is solved for at every step (guess: the model's force). From the second step on, each solve starts
// from the last solution moved along its tangent (KneeEquilibriumSolver::predict), and again from the last solution
// itself when that fails. The report's total_* counts cover all steps. Leaves the knee at the solution.
KneeEquilibriumReport solveKneeEquilibriumAt(KneeModel& knee, double flexion, bool quadricepsUnknown);

// The number of equal continuation steps of at most step_rad (rad) that cover span_rad: ceil(|span| / step), but a
// span that is a whole number of steps up to rounding gets no extra step. At least 1.
int continuationSteps(double span_rad, double step_rad);

// The quadriceps force that holds each flexion in static equilibrium (12 unknowns), from `start` (solved at `from`)
// by continuation toward `to` in continuationSteps(to - from, step_rad) equal steps, each solve starting from the
// secant through the last two solutions (from the last one at the first step, and again when the secant's solve
// fails), with Broyden updates of the previous step's Jacobian (NewtonJacobian::Broyden); flexion ascending (rad),
// force in N. The table stops
// early where a solve fails (`stopped` says where and why) or when `stop` returns true. Leaves the knee's state at
// the last solution; call it with the knee at start's solution. quadriceps_length: the quadriceps line's calcPathLength (m) in each solution.
struct StaticQuadricepsTable {
    std::vector<double> flexion, force, quadriceps_length;
    std::string stopped;  // empty when the whole range was solved
    int evaluations = 0, iterations = 0, solves = 0;  // Newton work of all the table's solves (retries included)
};
StaticQuadricepsTable solveStaticQuadricepsTable(KneeModel& knee, const KneeEquilibriumReport& start, double from,
                                                 double to, double step_rad,
                                                 const std::function<bool()>& stop = {});

}  // namespace trochlea
