#include "knee/DynamicRun.h"

#include "engine/Units.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <cstdio>

namespace trochlea {

namespace {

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

std::vector<double> sampleTimes(const DynamicRunSettings& s) {
    const int samples = static_cast<int>(std::floor(s.duration_s / s.sample_interval_s + 1e-9));
    std::vector<double> t;
    for (int k = 0; k <= samples; ++k) t.push_back(k * s.sample_interval_s);
    return t;
}

void integrateAndRecord(KneeModel& knee, const KneeRecorder& recorder, const DynamicRunSettings& settings,
                        const EquilibriumReport& startReport, ActivityResult& result) {
    SimTK::State start = knee.state();
    start.setTime(0);
    std::unique_ptr<SimTK::Integrator> owned;
    if (settings.integrator == "cpodes" || settings.integrator == "bdf2") {
        auto bdf = std::make_unique<SimTK::CPodesIntegrator>(knee.system(), SimTK::CPodes::BDF, SimTK::CPodes::Newton);
        if (settings.integrator == "bdf2") bdf->setOrderLimit(2);  // A-stable orders only (see the header)
        owned = std::move(bdf);
    }
    else if (settings.integrator == "rk-merson")
        owned = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(knee.system());
    else
        owned = std::make_unique<SimTK::SemiExplicitEuler2Integrator>(knee.system());
    SimTK::Integrator& integ = *owned;
    integ.setAccuracy(settings.accuracy);
    integ.setConstraintTolerance(1e-6);
    integ.setReturnEveryInternalStep(false);
    // Back to us every so many internal steps (ReachedStepLimit, passed on by the TimeStepper when it reports all
    // significant states), so that the time limit is also checked inside a sample interval: a run whose steps have
    // become tiny stops at its limit instead of grinding on within one interval. The steps themselves are unchanged.
    integ.setInternalStepLimit(200);
    SimTK::TimeStepper ts(knee.system(), integ);
    ts.setReportAllSignificantStates(true);
    ts.initialize(start);
    knee.setState(ts.getState());

    struct Stats {  // the integrator's work, written into the table's header when the run ends
        const SimTK::Integrator& i;
        CsvTable& table;
        ~Stats() {
            char buf[400];
            std::snprintf(buf, sizeof buf, "integrator work: %d steps (%d attempted), %d force evaluations, %d "
                          "error-test failures, %d convergence-test failures, %d iterations, %d projections",
                          i.getNumStepsTaken(), i.getNumStepsAttempted(), i.getNumRealizations(),
                          i.getNumErrorTestFailures(), i.getNumConvergenceTestFailures(), i.getNumIterations(),
                          i.getNumProjections());
            table.addComment(buf);
        }
    } stats{integ, result.table};
    const int samples = static_cast<int>(std::floor(settings.duration_s / settings.sample_interval_s + 1e-9));
    EquilibriumReport none;  // the eq_* columns: the start's in row 0, not applicable (NaN) after
    none.iterations = -1;
    for (int k = 0; k <= samples; ++k) {
        const double t = k * settings.sample_interval_s;
        if (k > 0) {
            try {
                while (ts.getTime() < t - 1e-9) {
                    if (settings.time_limit_passed && settings.time_limit_passed()) {
                        knee.setState(ts.getState());
                        result.ok = false;
                        result.failure = "time limit reached " + at(ts.getTime(), units::toDeg(knee.tibiaPose().flexion));
                        result.failure_state = poseLine(knee);
                        return;
                    }
                    const SimTK::Integrator::SuccessfulStepStatus st = ts.stepTo(t);
                    if (st == SimTK::Integrator::EndOfSimulation) {
                        knee.setState(ts.getState());
                        result.ok = false;
                        result.failure = "the integrator stopped " +
                                         at(ts.getTime(), units::toDeg(knee.tibiaPose().flexion)) + " (" +
                                         integ.getTerminationReasonString(integ.getTerminationReason()) + ")";
                        result.failure_state = poseLine(knee);
                        return;
                    }
                }
            } catch (const std::exception& e) {
                knee.setState(ts.getState());
                result.ok = false;
                std::string what;  // one line: Simbody's messages span several
                for (const char c : std::string(e.what())) {
                    if (c == '\n' || c == '\r') {
                        if (!what.empty() && what.back() != ' ') what += ' ';
                    } else if (c != ' ' || (!what.empty() && what.back() != ' '))
                        what += c;
                }
                if (what.size() > 200) what = what.substr(0, 200) + "...";
                result.failure = "the integrator failed " + at(ts.getTime(), units::toDeg(knee.tibiaPose().flexion)) +
                                 ": " + what;
                result.failure_state = poseLine(knee);
                return;
            }
            knee.setState(ts.getState());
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
