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
//   force evaluations for the seated extension at 1e-3, 147,500 at 1e-2). Orders 1-2 are A-stable. The default of
//   the seated extension and the squat.
// - cpodes: the same BDF at its full order (5); rk-merson: explicit 4th/5th order.
// bdf2 and cpodes run through engine/BdfStepper.h when no constraint is enabled (the seated extension, the squat),
// else through Simbody's CPodesIntegrator and TimeStepper (passive flexion prescribes the tibia's flexion by a
// constraint). BdfStepper differs from CPodesIntegrator in three ways, each measured on the seated extension
// (2026-12-20; differences against bdf2 at accuracy 3e-5 with CPodesIntegrator's settings, largest / 95th
// percentile over the 751 samples):
//   1. A sample costs the integrator no force evaluation (CPodesIntegrator: two). Same steps and bits: DM 5,318
//      steps, 11,341 -> 9,839 force evaluations, results.csv identical.
//   2. Newton's convergence coefficient 0.1 (SUNDIALS' default) instead of CPodesIntegrator's 0.01: DM 8,946
//      evaluations instead of 9,839, the differences unchanged (PF force 5.9 / 0.19 N against 5.1 / 0.19 N).
//   3. The patella's six velocities get an absolute tolerance of (position tolerance) / 10 ms instead of the
//      position tolerance itself (BdfOptions::stiff_velocities), each only where the start pose holds it stiffly
//      (omega > 100 rad/s; DM 181-1718, built-in 669-6330 rad/s). With uniform tolerances the patella's angular
//      velocities set nearly every step (CPodes' local error estimates over DM's run: u6-u8, the patella's
//      rotation rates, were the largest component at 4,998 of the first 5,000 steps), though a velocity error there
//      only rocks the 35 g patella about where its contact holds it, by e / omega, and does not accumulate. The
//      tibia keeps the uniform tolerance: its flexion is not held (omega^2 < 0), and relaxing its five held
//      coordinates as well made DM's TF force differences 55 / 2.5 N.
//   With all three, accuracy 1e-3 gives larger differences than CPodesIntegrator's 1e-3 (DM: PF force 3.0 / 0.42 N
//   against 5.1 / 0.19 N; built-in 1.2 / 0.55 N against 0.27 / 0.11 N), so activities on bdf2 and cpodes default
//   to 3e-4 (defaultAccuracy), where they match or beat it at a third of the evaluations:
//     DM seated extension:       2,222 steps, 3,562 evaluations (CPodesIntegrator at 1e-3: 5,318 and 11,341).
//       PF force 3.7 / 0.29 N (was 5.1 / 0.19) of 36-103 N; tilt 0.18 / 0.11 deg (0.13 / 0.09); shift 0.030 /
//       0.022 mm (0.027 / 0.020); flexion 0.013 / 0.010 deg (0.007 / 0.003); quadriceps 2.6 / 0.23 N (2.6 /
//       0.10); TF force 0.41 / 0.24 N (0.23 / 0.10) of 84-180 N.
//     built-in seated extension: 1,891 steps, 3,480 evaluations (3,950 and about 10,600). PF force 0.25 / 0.14 N
//       (0.27 / 0.11) of a 157 N peak; tilt 0.018 / 0.014 deg (0.020 / 0.015); flexion 0.006 / 0.005 deg (0.008 /
//       0.005); TF force 0.18 / 0.11 N (0.26 / 0.13).
//     built-in squat 0 -> 90 -> 0 (reference bdf2 at 3e-5): 2,089 steps, 3,889 evaluations (2,522 and 7,012). PF
//       force 1.3 / 0.70 N (4.0 / 1.4); TF force 1.3 / 0.47 N (2.4 / 2.0); flexion 0.004 / 0.002 deg (0.012 /
//       0.003).
//   For comparison, uniform tolerances at 1e-2 (CPodesIntegrator): DM 1,599 steps with PF 13 / 0.97 N and
//   quadriceps 9.6 / 1.1 N; at 3e-3 the built-in knee's PF differences were 3.0 / 1.7 N.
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

// The accuracy an activity without a given one runs its integrator at: 3e-4 for bdf2 and cpodes (BdfStepper's
// relaxed patellar velocities; at 3e-4 its differences match CPodesIntegrator's at 1e-3, above), 1e-3 for the others.
double defaultAccuracy(const std::string& integrator);

// Integrates from the knee's working state (time reset to 0) to duration_s, appending one row per sample to
// result.table (which must come from recorder.makeTable; row 0 carries startReport's eq_* values). Stops with result.ok = false and a one-line reason
// naming the time, flexion and what happened on an integrator failure, a non-finite output, a dislocating
// patella, (when enabled) a condyle lifting off or (with a target) a flexion that left its target by more than
// max_tracking_error; the rows so far stay, the knee is left at the last state. A stop inside the integrator (its
// failure or the time limit) also sets result.failure_state: the pose where it stopped, which no row need hold.
void integrateAndRecord(KneeModel& knee, const KneeRecorder& recorder, const DynamicRunSettings& settings,
                        const EquilibriumReport& startReport, ActivityResult& result);

}  // namespace trochlea
