// Relaxation of a knee by damped motion (the static solvers' fallback when Newton stalls from a poor guess):
// integrates the knee's working state, whose damping the caller has set, until it settles. SI units.
#pragma once

#include "knee/KneeModel.h"

namespace trochlea {

// Runge-Kutta-Merson (explicit, error-controlled, accuracy 1e-4; deterministic and silent, where CPodes stalled on
// DM's faceted contact printing mxstep errors) from the working state at time 0 until every generalized speed is
// below 1e-4 (rad/s, m/s), max_time_s has passed or 20000 steps were taken; an integrator failure ends it early.
// Leaves the knee at the last state reached (time and speeds as integrated).
void integrateUntilSettled(KneeModel& knee, double max_time_s, double constraint_tolerance = 1e-8);

}  // namespace trochlea
