#include "knee/DynamicRun.h"

#include "engine/BdfStepper.h"
#include "engine/Units.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <cstdio>
#include <stdexcept>

namespace trochlea {

namespace {

// The CPodes BDF integrators (bdf2: order <= 2; cpodes: full order).
bool isBdf(const std::string& integrator) { return integrator == "bdf2" || integrator == "cpodes"; }

// BdfStepper's relax_time_s for the patella's velocities (knee/DynamicRun.h: accuracy, measured).
constexpr double kPatellaVelocityRelaxTime_s = 0.01;

std::string at(double t, double flexion_deg) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "at t = %.3f s, flexion %.2f deg", t, flexion_deg);
    return buf;
}

// The knee's pose (tibia and patella in the femur frame, Grood & Suntay angles in deg, origins in mm), one line.
std::string poseLine(const KneeModel& knee) {
    const TibiaPose tp = knee.tibiaPose();
    const PatellaPose pp = knee.patellaPose();
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  "t = %.6f s; tibia flexion %.4f, adduction %.4f, internal rotation %.4f deg, origin [%.4f, %.4f, "
                  "%.4f] mm; patella flexion %.4f, spin %.4f, tilt %.4f deg, origin [%.4f, %.4f, %.4f] mm",
                  knee.state().getTime(), units::toDeg(tp.flexion), units::toDeg(tp.adduction),
                  units::toDeg(tp.internal_rotation), units::toMm(tp.p_FT[0]), units::toMm(tp.p_FT[1]),
                  units::toMm(tp.p_FT[2]), units::toDeg(pp.flexion), units::toDeg(pp.spin), units::toDeg(pp.tilt),
                  units::toMm(pp.p_FP[0]), units::toMm(pp.p_FP[1]), units::toMm(pp.p_FP[2]));
    return buf;
}

// The fault a sample shows, or an empty string.
std::string faultOf(const KneeRecorder& rec, const std::vector<double>& row, const DynamicRunSettings& s) {
    const double boi = rec.value(row, "boi");
    if (std::isfinite(boi) && boi > s.dislocation_boi) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "the patella dislocates laterally (BOI %.3f > %.2f)", boi, s.dislocation_boi);
        return buf;
    }
    const double quad = rec.value(row, "quadriceps_force_N"), pf = rec.value(row, "pf_contact_total_N");
    if (quad > 1 && pf == 0) return "the patella lost contact with the femoral component under quadriceps load";
    if (s.target_flexion) {
        const double flexion = units::deg(rec.value(row, "flexion_deg"));
        const double target = s.target_flexion(rec.value(row, "time_s"));
        if (std::abs(flexion - target) > s.max_tracking_error) {
            char buf[200];
            std::snprintf(buf, sizeof buf,
                          "the knee lost its target flexion (target %.2f deg, %.1f deg away, limit %.1f deg): the "
                          "muscles cannot hold it",
                          units::toDeg(target), units::toDeg(std::abs(flexion - target)),
                          units::toDeg(s.max_tracking_error));
            return buf;
        }
    }
    if (s.stop_on_lift_off) {
        const double med = rec.value(row, "tf_contact_medial_N"), lat = rec.value(row, "tf_contact_lateral_N");
        char buf[160];
        if (med == 0 && lat > s.lift_off_min_load_N) {
            std::snprintf(buf, sizeof buf, "lift-off of the medial condyle (lateral load %.1f N)", lat);
            return buf;
        }
        if (lat == 0 && med > s.lift_off_min_load_N) {
            std::snprintf(buf, sizeof buf, "lift-off of the lateral condyle (medial load %.1f N)", med);
            return buf;
        }
    }
    return "";
}

bool finiteState(const SimTK::State& s) {
    const SimTK::Vector& q = s.getQ();
    const SimTK::Vector& u = s.getU();
    for (int i = 0; i < q.size(); ++i)
        if (!std::isfinite(q[i])) return false;
    for (int i = 0; i < u.size(); ++i)
        if (!std::isfinite(u[i])) return false;
    return true;
}

}  // namespace

double defaultAccuracy(const std::string& integrator) {
    return isBdf(integrator) ? 3e-4 : 1e-3;
}

std::vector<double> sampleTimes(const DynamicRunSettings& s) {
    const int samples = static_cast<int>(std::floor(s.duration_s / s.sample_interval_s + 1e-9));
    std::vector<double> t;
    for (int k = 0; k <= samples; ++k) t.push_back(k * s.sample_interval_s);
    return t;
}

namespace {

// How a run advances: BdfStepper (bdf2 and cpodes, when no constraint is enabled), else Simbody's integrator
// behind a TimeStepper. advance() goes toward t and may stop short of it (after so many internal steps), so that
// the caller can check the time limit between calls. An integrator failure throws; EndOfSimulation sets `ended`.
class Stepping {
public:
    virtual ~Stepping() = default;
    virtual void advance(double t) = 0;
    virtual const SimTK::State& state() const = 0;
    virtual std::string work() const = 0;  // the integrator's counts, one line
    bool ended = false;
    std::string end_reason;  // why, when ended
};

class BdfStepping : public Stepping {
public:
    BdfStepping(const KneeModel& knee, const SimTK::State& start, const BdfOptions& o)
        : bdf_(knee.system(), start, o), order_(o.order_limit), relax_(o.stiff_velocities.relax_time_s) {}
    void advance(double t) override {
        if (bdf_.advanceTo(t) == BdfStepper::Status::Failed) throw std::runtime_error(bdf_.failure());
    }
    const SimTK::State& state() const override { return bdf_.state(); }
    std::string work() const override {
        int relaxed = 0;
        double wmin = SimTK::Infinity, wmax = 0;
        for (const BdfStepper::StiffCoordinate& c : bdf_.stiffCoordinates()) {
            if (!c.relaxed) continue;
            ++relaxed;
            wmin = std::min(wmin, c.omega);
            wmax = std::max(wmax, c.omega);
        }
        char stiff[200];
        if (relaxed > 0)
            std::snprintf(stiff, sizeof stiff, "; velocity tolerance / %.3f s on %d of the patella's %d coordinates "
                          "(omega %.0f-%.0f rad/s at the start)", relax_, relaxed,
                          static_cast<int>(bdf_.stiffCoordinates().size()), wmin, wmax);
        else
            std::snprintf(stiff, sizeof stiff,
                          "; uniform tolerances (no patellar coordinate stiffly held at the start)");
        char buf[600];
        std::snprintf(buf, sizeof buf, "integrator work: %d steps (%d attempted), %ld force evaluations, %d "
                      "error-test failures, %d convergence-test failures, %d iterations (BDF order <= %d through "
                      "BdfStepper%s)",
                      bdf_.stepsTaken(), bdf_.stepsAttempted(), bdf_.forceEvaluations(), bdf_.errorTestFailures(),
                      bdf_.convergenceFailures(), bdf_.newtonIterations(), order_, stiff);
        return buf;
    }

private:
    BdfStepper bdf_;
    int order_;
    double relax_;
};

class SimbodyStepping : public Stepping {
public:
    SimbodyStepping(const KneeModel& knee, const SimTK::State& start, const DynamicRunSettings& settings) {
        if (isBdf(settings.integrator)) {
            auto bdf =
                std::make_unique<SimTK::CPodesIntegrator>(knee.system(), SimTK::CPodes::BDF, SimTK::CPodes::Newton);
            if (settings.integrator == "bdf2") bdf->setOrderLimit(2);  // A-stable orders only (see the header)
            integ_ = std::move(bdf);
        } else if (settings.integrator == "rk-merson")
            integ_ = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(knee.system());
        else
            integ_ = std::make_unique<SimTK::SemiExplicitEuler2Integrator>(knee.system());
        integ_->setAccuracy(settings.accuracy);
        integ_->setConstraintTolerance(1e-6);
        integ_->setReturnEveryInternalStep(false);
        // Back to us every so many internal steps (ReachedStepLimit, passed on by the TimeStepper when it reports
        // all significant states), so that the time limit is also checked inside a sample interval: a run whose
        // steps have become tiny stops at its limit instead of grinding on within one interval. The steps
        // themselves are unchanged.
        integ_->setInternalStepLimit(200);
        ts_ = std::make_unique<SimTK::TimeStepper>(knee.system(), *integ_);
        ts_->setReportAllSignificantStates(true);
        ts_->initialize(start);
    }
    void advance(double t) override {
        const SimTK::Integrator::SuccessfulStepStatus st = ts_->stepTo(t);
        if (st == SimTK::Integrator::EndOfSimulation) {
            ended = true;
            end_reason = integ_->getTerminationReasonString(integ_->getTerminationReason());
        }
    }
    const SimTK::State& state() const override { return ts_->getState(); }
    std::string work() const override {
        const SimTK::Integrator& i = *integ_;
        char buf[400];
        std::snprintf(buf, sizeof buf, "integrator work: %d steps (%d attempted), %d force evaluations, %d "
                      "error-test failures, %d convergence-test failures, %d iterations, %d projections",
                      i.getNumStepsTaken(), i.getNumStepsAttempted(), i.getNumRealizations(),
                      i.getNumErrorTestFailures(), i.getNumConvergenceTestFailures(), i.getNumIterations(),
                      i.getNumProjections());
        return buf;
    }
private:
    std::unique_ptr<SimTK::Integrator> integ_;
    std::unique_ptr<SimTK::TimeStepper> ts_;
};

std::unique_ptr<Stepping> makeStepping(const KneeModel& knee, const SimTK::State& start,
                                       const DynamicRunSettings& settings) {
    SimTK::State probe = start;
    knee.system().realize(probe, SimTK::Stage::Velocity);
    if (!isBdf(settings.integrator) || BdfStepper::constrained(probe)) return std::make_unique<SimbodyStepping>(knee, start, settings);
    BdfOptions o;
    o.accuracy = settings.accuracy;
    o.order_limit = settings.integrator == "bdf2" ? 2 : 5;
    // The patella's six velocities (header): stiffly held by its contact and tendon, light.
    const SimTK::MobilizedBody& patella = knee.matter().getMobilizedBody(knee.patellaIndex());
    o.stiff_velocities.first_u = patella.getFirstUIndex(probe);
    o.stiff_velocities.count = patella.getNumU(probe);
    o.stiff_velocities.relax_time_s = kPatellaVelocityRelaxTime_s;
    return std::make_unique<BdfStepping>(knee, start, o);
}

}  // namespace

void integrateAndRecord(KneeModel& knee, const KneeRecorder& recorder, const DynamicRunSettings& settings,
                        const EquilibriumReport& startReport, ActivityResult& result) {
    SimTK::State start = knee.state();
    start.setTime(0);
    const std::unique_ptr<Stepping> stepping = makeStepping(knee, start, settings);
    knee.setState(stepping->state());

    struct Stats {  // the integrator's work, written into the table's header when the run ends
        const Stepping& s;
        CsvTable& table;
        ~Stats() { table.addComment(s.work()); }
    } stats{*stepping, result.table};
    const int samples = static_cast<int>(std::floor(settings.duration_s / settings.sample_interval_s + 1e-9));
    EquilibriumReport none;  // the eq_* columns: the start's in row 0, not applicable (NaN) after
    none.iterations = -1;
    for (int k = 0; k <= samples; ++k) {
        const double t = k * settings.sample_interval_s;
        if (k > 0) {
            try {
                while (stepping->state().getTime() < t - 1e-9) {
                    if (settings.time_limit_passed && settings.time_limit_passed()) {
                        knee.setState(stepping->state());
                        result.ok = false;
                        result.failure = "time limit reached " + at(stepping->state().getTime(),
                                                                    units::toDeg(knee.tibiaPose().flexion));
                        result.failure_state = poseLine(knee);
                        return;
                    }
                    stepping->advance(t);
                    if (stepping->ended) {
                        knee.setState(stepping->state());
                        result.ok = false;
                        result.failure = "the integrator stopped " +
                                         at(stepping->state().getTime(), units::toDeg(knee.tibiaPose().flexion)) +
                                         " (" + stepping->end_reason + ")";
                        result.failure_state = poseLine(knee);
                        return;
                    }
                }
            } catch (const std::exception& e) {
                knee.setState(stepping->state());
                result.ok = false;
                std::string what;  // one line: Simbody's messages span several
                for (const char c : std::string(e.what())) {
                    if (c == '\n' || c == '\r') {
                        if (!what.empty() && what.back() != ' ') what += ' ';
                    } else if (c != ' ' || (!what.empty() && what.back() != ' '))
                        what += c;
                }
                if (what.size() > 200) what = what.substr(0, 200) + "...";
                result.failure = "the integrator failed " +
                                 at(stepping->state().getTime(), units::toDeg(knee.tibiaPose().flexion)) + ": " + what;
                result.failure_state = poseLine(knee);
                return;
            }
            knee.setState(stepping->state());
        }
        if (!finiteState(knee.state())) {
            result.ok = false;
            // No NaN in the message: the time it was found, and the last finite sample (the table's last row).
            const auto& rows = result.table.rows();
            result.failure = rows.empty() ? "the starting state is non-finite"
                                          : "the state became non-finite by t = " + std::to_string(t) +
                                                " s (last finite sample " +
                                                at(recorder.value(rows.back(), "time_s"),
                                                   recorder.value(rows.back(), "flexion_deg")) + ")";
            return;
        }
        const std::vector<double> row = recorder.sample(knee, k == 0 ? startReport : none);
        result.table.addRow(row);
        const std::string fault = faultOf(recorder, row, settings);
        if (!fault.empty()) {
            result.ok = false;
            result.failure = fault + " " + at(t, recorder.value(row, "flexion_deg"));
            return;
        }
    }
}

}  // namespace trochlea
