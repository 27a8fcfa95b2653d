#include "knee/QuasiStaticSweep.h"

#include "engine/Units.h"
#include "knee/KneeCoordinates.h"
#include "knee/KneeRecorder.h"
#include "knee/PatellaEquilibrium.h"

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
std::string describeFailure(double flexion, const EquilibriumReport& rep, Side side) {
    const PatellaPose p = patellaPoseFromQ(rep.q, side);
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "patellar equilibrium did not converge at flexion %.2f deg after %d iterations (%s): residual "
                  "%.3g N, %.3g N mm; best pose flexion %.2f deg, spin %.2f deg, tilt %.2f deg, position "
                  "[%.2f, %.2f, %.2f] mm",
                  units::toDeg(flexion), rep.iterations, rep.message.c_str(), rep.residual_force_N,
                  rep.residual_moment_Nm * 1e3, units::toDeg(p.flexion), units::toDeg(p.spin), units::toDeg(p.tilt),
                  units::toMm(p.p_FP[0]), units::toMm(p.p_FP[1]), units::toMm(p.p_FP[2]));
    return buf;
}
}  // namespace

ActivityResult QuasiStaticSweep::run(KneeModel& knee) {
    const KneeRecorder recorder(knee);
    ActivityResult result;
    result.table = recorder.makeTable(name());
    PatellaEquilibriumSolver solver(knee);
    const Side side = knee.description().side;

    std::vector<SimTK::Vec6> solutions;
    for (const double flexion : sweepAngles(sweep_)) {
        if (deadlinePassed()) {
            result.ok = false;
            char buf[96];
            std::snprintf(buf, sizeof buf, "time limit reached before flexion %.2f deg", units::toDeg(flexion));
            result.failure = buf;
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
            result.failure = describeFailure(flexion, rep, side);
            break;
        }
        solutions.push_back(rep.q);
    }
    return result;
}

}  // namespace trochlea
