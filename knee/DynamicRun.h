// Time integration of the knee from its working state with outputs at a fixed sampling interval, independent of the
// integrator's steps, and the faults that stop a run (DESIGN.md section 7; issue 4 part 5). SI units.
//
// Integrators (Simbody, error-controlled, chosen by ActivitySettings::integrator):
// - semi-explicit-euler2: Simbody's SemiExplicitEuler2, first-order semi-explicit (symplectic) Euler with a
//   second-order error estimate. The stiff part is the patella (0.035 kg) on its Hertz contact (about 1e6 N/m:
//   modes near 1 kHz) and the tibia on the elastic foundation; an explicit method's steps stay at its stability
//   limit there (~0.3 ms, whatever the accuracy: the seated extension took 59,800 force evaluations at 1e-3 and
//   60,800 at 1e-2; with the patella's mass and inertia ten times larger, as an experiment, 21,100). On the
//   built-in knee's passive flexion 0-30 deg (1 s) it used 6300 force evaluations at accuracy 1e-2 against 15100
//   for CPodes BDF at 1e-4 and 14800 for Runge-Kutta-Merson at 1e-3, with PF forces within 0.15 N (0.4 %) of CPodes
//   at 1e-4. The default of passive flexion and the squat.
// - bdf2: CPodes BDF with Newton iterations (implicit, so the patella's stiff mode does not limit the step), its
//   order limited to 2. BDF orders 3-5 are not A-stable: the lightly damped contact modes (eigenvalues near the
//   imaginary axis) lie in their unstable regions, and full-order CPodes had to keep steps near 0.1 ms (116,200
//   force evaluations for the seated extension at 1e-3, 147,500 at 1e-2). Orders 1-2 are A-stable. Seated
//   extension, built-in knee, accuracy 1e-3: 4700 steps, 11,500 force evaluations (1e-2: 720 steps, 5000); PF
//   force within 0.31 N (0.2 % of its 157 N peak), flexion within 0.009 deg and patellar tilt within 0.04 deg of
//   full-order CPodes at 1e-5 (SemiExplicitEuler2 at 1e-3: 0.59 N, 0.0005 deg, 0.006 deg). The seated
//   extension's default. DM knee, accuracy 1e-3: 5,300 steps and 11,400 force evaluations. (It once took
//   14,700 and 30,800, and SemiExplicitEuler2 about the same, which was blamed on the faceted contact; two thirds
//   of those steps fell in 0.25-2.25 s, where the seated-extension controller's rate feedback on the tibia fed a
//   33 Hz oscillation: knee/SeatedExtension.h.)
// - cpodes: the same BDF at its full order (5); rk-merson: explicit 4th/5th order.
// Accuracy of the seated extension's default (bdf2 at 1e-3), against bdf2 at 3e-5 (largest / 95th percentile of the
// differences over the 751 samples; measured 2026-12-14 with `trochlea run ... --accuracy A`):
//   built-in: PF force 0.29 / 0.12 N, patellar tilt 0.014 / 0.011 deg, flexion 0.008 / 0.005 deg (3892 steps,
//     1.28 s user); at 3e-3 PF 3.0 / 1.7 N (1577 steps, 1.07 s); at 1e-2 PF 6.6 / 3.6 N, flexion 0.29 deg (799
//     steps, 0.97 s).
//   DM: PF force 4.5 / 0.19 N (the largest where the PF contact regions join, a jump whose time shifts by one
//     step), tilt 0.13 / 0.095 deg, flexion 0.007 / 0.002 deg (5388 steps, 5.4 s); at 1e-2 PF 13 / 0.97 N,
//     quadriceps 9.6 / 1.1 N, tilt 0.21 / 0.12 deg (1599 steps, 3.6 s).
//   1e-3 stays the default: 3e-3 already makes the built-in knee's PF error ten times larger.
// Constraint tolerance 1e-6.
#pragma once

#include "knee/Activity.h"
#include "knee/KneeModel.h"
#include "knee/KneeRecorder.h"
#include "knee/PatellaEquilibrium.h"

#include <functional>
#include <string>

namespace trochlea {

struct DynamicRunSettings {
    double duration_s = 1;
    double sample_interval_s = 0.01;
    std::string integrator = "semi-explicit-euler2";
    double accuracy = 1e-3;
    bool stop_on_lift_off = true;
    double lift_off_min_load_N = 20;   // a condyle lifts off: zero load while the other carries more than this
    double dislocation_boi = 1.0;      // the patella dislocates: BOI beyond this (all of it lateral of the sulcus)
    std::function<bool()> time_limit_passed;  // checked every 200 integrator steps (a study case's time limit); may be empty
    // A tracking activity's target flexion at time t (rad; may be empty) and the largest |flexion - target| (rad)
    // a sample may show before the run stops as a knee that lost control (the muscles cannot hold it).
    std::function<double(double)> target_flexion;
    double max_tracking_error = SimTK::convertDegreesToRadians(20.0);
};

// The sample times of a run (s): 0, interval, ... up to duration.
std::vector<double> sampleTimes(const DynamicRunSettings& settings);

// Integrates from the knee's working state (time reset to 0) to duration_s, appending one row per sample to
// result.table (which must come from recorder.makeTable; row 0 carries startReport's eq_* values). Stops with result.ok = false and a one-line reason
// naming the time, flexion and what happened on an integrator failure, a non-finite output, a dislocating
// patella, (when enabled) a condyle lifting off or (with a target) a flexion that left its target by more than
// max_tracking_error; the rows so far stay, the knee is left at the last state. A stop inside the integrator (its
// failure or the time limit) also sets result.failure_state: the pose where it stopped, which no row need hold.
void integrateAndRecord(KneeModel& knee, const KneeRecorder& recorder, const DynamicRunSettings& settings,
                        const EquilibriumReport& startReport, ActivityResult& result);

}  // namespace trochlea
