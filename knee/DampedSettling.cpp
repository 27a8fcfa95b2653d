#include "knee/DampedSettling.h"

#include <algorithm>
#include <cmath>

namespace trochlea {

void integrateUntilSettled(KneeModel& knee, double max_time_s, double constraint_tolerance) {
    SimTK::State s = knee.state();
    s.setTime(0);
    SimTK::RungeKuttaMersonIntegrator integ(knee.system());
    integ.setAccuracy(1e-4);
    integ.setConstraintTolerance(constraint_tolerance);
    integ.setInternalStepLimit(2000);
    SimTK::TimeStepper ts(knee.system(), integ);
    ts.initialize(s);
    for (double t = 0.02; t <= max_time_s + 1e-12; t += 0.02) {
        try {
            if (ts.stepTo(t) != SimTK::Integrator::ReachedReportTime && ts.getTime() < t - 1e-12) break;
        } catch (const std::exception&) {
            break;
        }
        if (integ.getNumStepsTaken() > 20000) break;
        const SimTK::Vector& u = ts.getState().getU();
        double umax = 0;
        for (int i = 0; i < u.size(); ++i) umax = std::max(umax, std::abs(u[i]));
        if (umax < 1e-4) break;  // rad/s and m/s: settled
    }
    knee.setState(ts.getState());
}

}  // namespace trochlea
