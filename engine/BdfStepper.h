// Variable-step BDF integration (SimTK::CPodes: Newton iterations on a dense finite-difference Jacobian, order
// limited) of a Simbody System without enabled constraints, with the solution at requested times taken from the
// integrator's own interpolant. SI units, time in s.
//
// Why not SimTK::CPodesIntegrator behind a TimeStepper (which the knee's dynamic runs used before;
// knee/DynamicRun.h has the figures): for every requested time those realize the interpolated state through
// accelerations and, on the next call, realize the last step's end again. Two force evaluations per sample that
// the integration does not use; here a requested time costs the integrator none, and the caller realizes the state
// it gets as far as its outputs need. With the same settings (BdfOptions::simbodyCompatible) the steps and the
// solution are those of CPodesIntegrator, bit for bit.
//
// Error control: CPodes' weighted RMS norm with weights 1 / (accuracy |y_i| + atol_i); atol_i = accuracy / 10 in
// the units of y_i (m, rad, m/s, rad/s), as CPodesIntegrator sets it, except for the velocities of coordinates
// named in BdfOptions::stiff_velocities (see there).
#pragma once

#include <Simbody.h>

#include <memory>
#include <string>
#include <vector>

namespace trochlea {

struct BdfOptions {
    double accuracy = 1e-3;  // relative tolerance; absolute accuracy / 10 (units of y)
    int order_limit = 2;     // BDF orders 1-2 are A-stable (knee/DynamicRun.h)
    // Newton iterations stop when the estimated correction is below this fraction of the error-test tolerance.
    // 0.1 is SUNDIALS' default; CPodesIntegrator sets 0.01.
    double nonlinear_convergence = 0.1;
    double min_step_s = 1e-10;         // a shorter step fails (the knee's runs take steps down to ~1e-7 s)
    int steps_per_call = 200;  // advanceTo returns StepLimit after this many internal steps

    // Velocities whose absolute tolerance is relaxed to atol / relax_time_s (instead of atol): the u's
    // [first, first + count) of coordinates with qdot = u (checked), each only if it is stiffly held at the start:
    // omega_i^2 = -d(udot_i)/d(q_i) (central differences of +-1e-6 in q_i) with omega_i relax_time_s > 1, so that
    // a velocity error e only makes an oscillation of amplitude e / omega_i < e relax_time_s about where the
    // restraint holds the coordinate, instead of accumulating into its position. A velocity error of the
    // tolerance then moves it by at most the position tolerance within relax_time_s. relax_time_s <= 0: none.
    struct StiffVelocities {
        int first_u = 0, count = 0;
        double relax_time_s = 0;
    } stiff_velocities;

    // CPodesIntegrator's own settings (Newton coefficient 0.01, uniform tolerances), to reproduce its steps.
    static BdfOptions simbodyCompatible(double accuracy, int order_limit);
};

class BdfStepper {
public:
    // Whether the system has enabled constraints at `state` (qerr, uerr or udoterr; realized to Instance at least),
    // which this integration does not project: then it cannot start from there.
    static bool constrained(const SimTK::State& state);

    // Starts from `start` (its time, y and discrete variables). Throws std::invalid_argument if the system has
    // enabled constraints (qerr, uerr or udoterr), which this integration does not project, or if a coordinate
    // named in options.stiff_velocities has qdot != u.
    BdfStepper(const SimTK::System& system, const SimTK::State& start, const BdfOptions& options);
    ~BdfStepper();
    BdfStepper(const BdfStepper&) = delete;
    BdfStepper& operator=(const BdfStepper&) = delete;

    enum class Status { Reached, StepLimit, Failed };
    // Integrates toward t (>= time()). Reached: state() is the solution at t. StepLimit: steps_per_call internal
    // steps were taken first; state() is the solution at the last of them (time() < t): call again to go on.
    // Failed: the integrator gave up (failure() says why and when); state() is the last step that succeeded.
    // state() is realized through Velocity in every case.
    Status advanceTo(double t);

    const SimTK::State& state() const { return state_; }
    double time() const { return state_.getTime(); }
    const std::string& failure() const { return failure_; }

    // What the error control does with options.stiff_velocities: per named coordinate, omega_i (rad/s; NaN where
    // omega_i^2 <= 0) and whether its velocity tolerance was relaxed.
    struct StiffCoordinate {
        int u = 0;
        double omega = 0;
        bool relaxed = false;
    };
    const std::vector<StiffCoordinate>& stiffCoordinates() const { return stiff_; }

    // The integrator's work so far.
    int stepsTaken() const;
    int stepsAttempted() const;  // taken + error-test failures + convergence failures
    int errorTestFailures() const;
    int convergenceFailures() const;
    int newtonIterations() const;
    // Realizations through accelerations by the integration (the Jacobian's columns included; not the
    // constructor's: the start's derivative and, for stiff_velocities, two per named coordinate).
    long forceEvaluations() const;

private:
    class Rhs;
    void setUpTolerances();

    const SimTK::System& system_;
    BdfOptions options_;
    std::unique_ptr<Rhs> rhs_;
    std::unique_ptr<SimTK::CPodes> cpodes_;
    SimTK::State state_;
    SimTK::Vector y_, yp_;
    std::vector<StiffCoordinate> stiff_;
    std::string failure_;
};

}  // namespace trochlea
