#include "engine/BdfStepper.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace trochlea {

namespace {

// Sets (t, y) into s and realizes it through Velocity, prescribed q and u set from t.
void setAndRealizeKinematics(const SimTK::System& system, SimTK::State& s, double t, const SimTK::Vector& y) {
    s.updTime() = t;
    s.updY() = y;
    system.realize(s, SimTK::Stage::Time);
    system.prescribeQ(s);
    system.realize(s, SimTK::Stage::Position);
    system.prescribeU(s);
    system.realize(s, SimTK::Stage::Velocity);
}

}  // namespace

BdfOptions BdfOptions::simbodyCompatible(double accuracy, int order_limit) {
    BdfOptions o;
    o.accuracy = accuracy;
    o.order_limit = order_limit;
    o.nonlinear_convergence = 0.01;
    return o;
}

// ydot = f(t, y) through a scratch State; an exception or a non-finite derivative is a recoverable error (CPodes
// retries with a smaller step), its message kept for the failure report. Also CPodes' error weights.
class BdfStepper::Rhs : public SimTK::CPodesSystem {
public:
    Rhs(const SimTK::System& system, const SimTK::State& start) : system_(system), work_(start) {}

    int explicitODE(SimTK::Real t, const SimTK::Vector& y, SimTK::Vector& ydot) const override {
        ++evaluations;
        try {
            setAndRealizeKinematics(system_, work_, t, y);
            system_.realize(work_, SimTK::Stage::Acceleration);
        } catch (const std::exception& e) {
            lastError = e.what();
            return SimTK::CPodes::RecoverableError;
        }
        ydot = work_.getYDot();
        for (int i = 0; i < ydot.size(); ++i) {
            if (!std::isfinite(ydot[i])) {
                lastError = "non-finite state derivative";
                return SimTK::CPodes::RecoverableError;
            }
        }
        return SimTK::CPodes::Success;
    }

    // w_i = 1 / (relTol |y_i| + absTol_i): CPodes' own form, with an absolute tolerance per variable.
    int weight(const SimTK::Vector& y, SimTK::Vector& w) const override {
        for (int i = 0; i < y.size(); ++i) w[i] = 1.0 / (relTol * std::abs(y[i]) + absTol[i]);
        return 0;
    }

    // CPodes' own messages are kept (the last one goes into a failure's report), not printed: advanceTo's step
    // limit is CPodes' "mxstep" error by design.
    void errorHandler(int, const char* module, const char* function, char* msg) const override {
        lastSolverMessage =
            std::string(module ? module : "") + " " + (function ? function : "") + ": " + (msg ? msg : "");
    }

    const SimTK::System& system_;
    double relTol = 0;
    SimTK::Vector absTol;
    mutable SimTK::State work_;
    mutable long evaluations = 0;
    mutable std::string lastError;
    mutable std::string lastSolverMessage;
};

BdfStepper::BdfStepper(const SimTK::System& system, const SimTK::State& start, const BdfOptions& options)
    : system_(system), options_(options), state_(start) {
    system_.realize(state_, SimTK::Stage::Velocity);
    if (constrained(state_))
        throw std::invalid_argument("BdfStepper: the system has enabled constraints, which it does not project");
    rhs_ = std::make_unique<Rhs>(system_, state_);
    cpodes_ =
        std::make_unique<SimTK::CPodes>(SimTK::CPodes::ExplicitODE, SimTK::CPodes::BDF, SimTK::CPodes::Newton);
    y_ = state_.getY();
    yp_.resize(y_.size());
    if (rhs_->explicitODE(state_.getTime(), y_, yp_) != SimTK::CPodes::Success)
        throw std::runtime_error("BdfStepper: the starting state's derivatives failed: " + rhs_->lastError);
    setUpTolerances();
    if (cpodes_->init(*rhs_, state_.getTime(), y_, yp_, SimTK::CPodes::WeightFunction, options_.accuracy,
                      nullptr) != SimTK::CPodes::Success ||
        cpodes_->setEwtFn() != SimTK::CPodes::Success || cpodes_->setErrHandlerFn() != SimTK::CPodes::Success)
        throw std::runtime_error("BdfStepper: CPodes init failed");
    cpodes_->lapackDense(y_.size());
    cpodes_->setNonlinConvCoef(options_.nonlinear_convergence);
    cpodes_->setMaxOrd(options_.order_limit);
    cpodes_->setMaxNumSteps(options_.steps_per_call);
    // A step that would have to be shorter than this fails the run instead of creeping on (a force that fails
    // beyond some time would otherwise be approached by ever shorter successful steps, without end).
    cpodes_->setMinStep(options_.min_step_s);
    rhs_->evaluations = 0;  // the integration's from here on (the start's derivative and the probe's were set-up)
}

void BdfStepper::setUpTolerances() {
    const double atol = 0.1 * options_.accuracy;
    rhs_->relTol = options_.accuracy;
    rhs_->absTol.resize(y_.size());
    rhs_->absTol = atol;
    const BdfOptions::StiffVelocities& sv = options_.stiff_velocities;
    if (sv.count <= 0 || !(sv.relax_time_s > 0)) return;
    const int nq = state_.getNQ(), nu = state_.getNU();
    if (sv.first_u < 0 || sv.first_u + sv.count > nu)
        throw std::invalid_argument("BdfStepper: stiff_velocities outside the state's u's");
    // q_i and u_i must be the same coordinate with qdot_i = u_i, so that omega_i^2 is -d(udot_i)/d(q_i): as many
    // q's as u's (no quaternions: then the two orderings coincide), and qdot = u where named.
    if (nq != nu) throw std::invalid_argument("BdfStepper: stiff_velocities needs as many q's as u's");
    const SimTK::Vector& qdot = state_.getQDot();
    const SimTK::Vector& u = state_.getU();
    for (int i = sv.first_u; i < sv.first_u + sv.count; ++i) {
        if (qdot[i] != u[i])
            throw std::invalid_argument("BdfStepper: stiff_velocities names a coordinate with qdot != u");
    }
    const double dq = 1e-6;  // m or rad
    SimTK::Vector plus(y_.size()), minus(y_.size());
    for (int i = sv.first_u; i < sv.first_u + sv.count; ++i) {
        SimTK::Vector y = y_;
        y[i] = y_[i] + dq;
        const bool ok1 = rhs_->explicitODE(state_.getTime(), y, plus) == SimTK::CPodes::Success;
        y[i] = y_[i] - dq;
        const bool ok2 = rhs_->explicitODE(state_.getTime(), y, minus) == SimTK::CPodes::Success;
        const double omega2 = ok1 && ok2 ? -(plus[nq + i] - minus[nq + i]) / (2 * dq) : 0.0;
        StiffCoordinate c;
        c.u = i;
        c.omega = omega2 > 0 ? std::sqrt(omega2) : std::numeric_limits<double>::quiet_NaN();
        c.relaxed = omega2 > 0 && c.omega * sv.relax_time_s > 1;
        if (c.relaxed) rhs_->absTol[nq + i] = atol / sv.relax_time_s;
        stiff_.push_back(c);
    }
}

BdfStepper::~BdfStepper() = default;

bool BdfStepper::constrained(const SimTK::State& state) {
    return state.getNQErr() > 0 || state.getNUErr() > 0 || state.getNUDotErr() > 0;
}

BdfStepper::Status BdfStepper::advanceTo(double t) {
    if (!failure_.empty()) return Status::Failed;
    if (t <= state_.getTime()) return Status::Reached;
    SimTK::Real tret = state_.getTime();
    const int res = cpodes_->step(t, &tret, y_, yp_, SimTK::CPodes::Normal);
    if (res == SimTK::CPodes::Success || res == SimTK::CPodes::TooMuchWork) {
        setAndRealizeKinematics(system_, state_, tret, y_);
        return res == SimTK::CPodes::Success ? Status::Reached : Status::StepLimit;
    }
    SimTK::Real tcur = state_.getTime();
    cpodes_->getCurrentTime(&tcur);
    // The last step that succeeded, as the failure state (kept as it was if it cannot be had).
    SimTK::Vector last(y_.size());
    if (tcur > state_.getTime() && cpodes_->getDky(tcur, 0, last) == SimTK::CPodes::Success) {
        try {
            SimTK::State s = state_;
            setAndRealizeKinematics(system_, s, tcur, last);
            state_ = s;
        } catch (const std::exception&) {
        }
    }
    failure_ = "CPodes step failed (code " + std::to_string(res) + ") at t = " + std::to_string(tcur) + " s";
    if (!rhs_->lastSolverMessage.empty()) failure_ += " (" + rhs_->lastSolverMessage + ")";
    if (!rhs_->lastError.empty()) failure_ += "; last force evaluation error: " + rhs_->lastError;
    return Status::Failed;
}

int BdfStepper::stepsTaken() const {
    int n = 0;
    cpodes_->getNumSteps(&n);
    return n;
}

int BdfStepper::errorTestFailures() const {
    int n = 0;
    cpodes_->getNumErrTestFails(&n);
    return n;
}

int BdfStepper::convergenceFailures() const {
    int n = 0;
    cpodes_->getNumNonlinSolvConvFails(&n);
    return n;
}

int BdfStepper::stepsAttempted() const { return stepsTaken() + errorTestFailures() + convergenceFailures(); }

int BdfStepper::newtonIterations() const {
    int n = 0;
    cpodes_->getNumNonlinSolvIters(&n);
    return n;
}

long BdfStepper::forceEvaluations() const { return rhs_->evaluations; }

}  // namespace trochlea
