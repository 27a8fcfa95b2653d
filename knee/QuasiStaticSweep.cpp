#include "knee/QuasiStaticSweep.h"

#include "engine/Units.h"
#include "knee/KneeCoordinates.h"
#include "knee/KneeEquilibrium.h"
#include "knee/KneeRecorder.h"
#include "knee/PatellaEquilibrium.h"

#include "engine/Error.h"

#include <cmath>
#include <cstdio>

namespace trochlea {

std::vector<double> sweepAngles(const SweepActivity& s) {
    std::vector<double> angles;
    const int n = static_cast<int>(std::floor((s.flexion_to - s.flexion_from) / s.flexion_step + 1e-9));
    for (int i = 0; i <= n; ++i) angles.push_back(s.flexion_from + i * s.flexion_step);
    return angles;
}

namespace {
std::string timeLimitMessage(double flexion) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "time limit reached before flexion %.2f deg", units::toDeg(flexion));
    return buf;
}

std::string describeFailure(const char* what, double flexion, const EquilibriumReport& rep, Side side) {
    const PatellaPose p = patellaPoseFromQ(rep.q, side);
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "%s did not converge at flexion %.2f deg after %d iterations (%s): residual "
                  "%.3g N, %.3g N mm; best pose flexion %.2f deg, spin %.2f deg, tilt %.2f deg, position "
                  "[%.2f, %.2f, %.2f] mm",
                  what, units::toDeg(flexion), rep.iterations, rep.message.c_str(), rep.residual_force_N,
                  rep.residual_moment_Nm * 1e3, units::toDeg(p.flexion), units::toDeg(p.spin), units::toDeg(p.tilt),
                  units::toMm(p.p_FP[0]), units::toMm(p.p_FP[1]), units::toMm(p.p_FP[2]));
    return buf;
}
}  // namespace

std::vector<double> QuasiStaticSweep::axisValues() const {
    std::vector<double> deg;
    for (const double a : sweepAngles(sweep_)) deg.push_back(std::round(units::toDeg(a) * 1e9) / 1e9);  // as recorded
    return deg;
}

ActivityResult QuasiStaticSweep::run(KneeModel& knee) {
    return tibiaFree_ ? runFreeTibia(knee) : runPrescribedTibia(knee);
}

ActivityResult QuasiStaticSweep::runFreeTibia(KneeModel& knee) {
    if (!knee.tfContact())
        throw InputError(knee.description().source_file, 0, "activity.tibia",
                         "a free tibia needs tibiofemoral contact (a tf_contact section or an OpenSim contact pair)");
    const KneeRecorder recorder(knee);
    ActivityResult result;
    result.table = recorder.makeTable(name() + " (tibia free)");
    KneeEquilibriumSolver solver(knee, false);
    const ModelDescription& d = knee.description();
    const double quad_N = knee.quadricepsForce();
    std::vector<SimTK::Vec6> tib, pat;
    for (const double flexion : sweepAngles(sweep_)) {
        if (deadlinePassed()) {
            result.ok = false;
            result.failure = timeLimitMessage(flexion);
            break;
        }
        const SimTK::Vec6 onPath = tibiaPoseToQ(tibiaPoseAt(d.tibia_path, flexion), d.side);
        SimTK::Vec6 gt = onPath, gp = knee.patellaQ();
        const std::size_t n = tib.size();
        if (n >= 2) {
            gt = 2 * tib[n - 1] - tib[n - 2];
            gp = 2 * pat[n - 1] - pat[n - 2];
        } else if (n == 1) {
            gt = tib[0];
            gp = pat[0];
        }
        gt[0] = onPath[0];
        if (n == 0) gt = unloadedTibiaGuess(knee, gt, 50.0);
        KneeEquilibriumReport rep = solver.solve(gt, gp, quad_N);
        if (!rep.eq.converged && n >= 1) {
            SimTK::Vec6 t = tib[n - 1];
            t[0] = onPath[0];
            const KneeEquilibriumReport again = solver.solve(t, pat[n - 1], quad_N);
            if (again.eq.converged || again.eq.residual_force_N < rep.eq.residual_force_N) rep = again;
        }
        knee.setTibiaQ(rep.tibia_q);
        knee.setPatellaQ(rep.eq.q);
        result.table.addRow(recorder.sample(knee, rep.eq));
        if (!rep.eq.converged) {
            result.ok = false;
            result.failure = describeFailure("equilibrium of the tibia and patella", flexion, rep.eq, d.side);
            break;
        }
        tib.push_back(rep.tibia_q);
        pat.push_back(rep.eq.q);
    }
    return result;
}

ActivityResult QuasiStaticSweep::runPrescribedTibia(KneeModel& knee) {
    const KneeRecorder recorder(knee, false, false);
    ActivityResult result;
    result.table = recorder.makeTable(name());
    PatellaEquilibriumSolver solver(knee);
    const Side side = knee.description().side;
    // The tibia is prescribed, so the tibiofemoral contact cannot move the patella: it is off for the whole run.
    struct TfOff {
        KneeModel& k;
        explicit TfOff(KneeModel& kk) : k(kk) { k.enableTfContact(false); }
        ~TfOff() { k.enableTfContact(true); }
    } const off(knee);

    std::vector<SimTK::Vec6> solutions;
    for (const double flexion : sweepAngles(sweep_)) {
        if (deadlinePassed()) {
            result.ok = false;
            result.failure = timeLimitMessage(flexion);
            break;
        }
        knee.setTibiaPose(tibiaPoseAt(knee.description().tibia_path, flexion));
        SimTK::Vec6 guess = knee.patellaQ();
        if (solutions.size() >= 2) guess = 2 * solutions.back() - solutions[solutions.size() - 2];
        else if (solutions.size() == 1) guess = solutions.back();
        EquilibriumReport rep = solver.solve(guess);
        if (!rep.converged && !solutions.empty()) rep = solver.solve(solutions.back());
        result.table.addRow(recorder.sample(knee, rep));
        if (!rep.converged) {
            result.ok = false;
            result.failure = describeFailure("patellar equilibrium", flexion, rep, side);
            break;
        }
        solutions.push_back(rep.q);
    }
    return result;
}

}  // namespace trochlea
