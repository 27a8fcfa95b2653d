// The squat in a knee rig (Kebbach et al. 2020; DESIGN.md section 7): femur fixed (ground), tibia and patella free
// (12 DOF), an ankle load of share x body weight on the tibia along the hip-ankle line (AnkleLoad.h: the Oxford rig's
// principle, hip and ankle both pinned so the load line passes through both centres), gravity off (the rig's load
// dominates; the segments' weights are left out), and the quadriceps as the model's Hill-type muscle bundles.
// Flexion follows 0 -> 90 -> 0 deg (ExtensionProfile) from the static equilibrium at the start.
// Controller (computed-muscle-control style, a continuous function of time, flexion and its rate that gives the
// muscles' activations wherever the integrator evaluates forces): the quadriceps command (N),
//   F = F_static(flexion) + Kp (flexion - target) + Kd (flexion rate - target rate),
// is shared among the bundles by Kebbach's min sum V_i a_i^2 (V_i = F_max,i l_opt,i: volume at a common specific
// tension) subject to sum D_i a_i = F - sum P_i, where D_i = (T_i(a=1) - T_i(a=0)) cos(theta_i) is bundle i's active
// tension at the current length and speed projected on the bundles' resultant direction (sum F_max,i u_i, u_i the
// unit pull on the patella; theta_i the angle between u_i and it) and P_i the same for its passive tension.
// F_static, the feedforward: the command that holds each flexion in static equilibrium with these muscles and this
// sharing (12 unknowns: 11 coordinates and F), solved by continuation on a kTableStepDeg grid and interpolated by a
// natural cubic spline, so it matches the bundles' line of action whatever it is (anatomy, QTAx or a point).
// Infeasible sharing (all bundles at a = 1) is recorded in the columns sharing_feasible and sharing_shortfall_N, and
// counted in the header. Angles rad, SI.
#pragma once

#include "knee/Activity.h"
#include "knee/DynamicRun.h"
#include "knee/SeatedExtension.h"

#include <Simbody.h>

#include <string>
#include <vector>

namespace trochlea {

// The rig and controller (SquatRig: body weight, share, ankle and hip points, gains; see there and the comment on
// the derivative gain below) and the motion.
// Derivative gain: low on purpose. The tibia's flexion rate carries the mechanism's kHz vibration (patella on its
// contact, tibia on the insert), and a derivative gain fed back into the quadriceps' pull on the patella acts as a
// stiff damper on it: at Kd 100 N s/rad the explicit integrator's steps fell to ~0.06 ms (17,300 steps per
// simulated second, 0 -> 5 -> 0 deg), at 0-60 N s/rad they stay ~0.3 ms (3,000-3,100 per second) with tracking
// within 0.12 deg; the knee's own damping (contact, ligaments) steadies the loop.
struct SquatSettings : SquatRig {
    double from = 0, to = SimTK::convertDegreesToRadians(90.0);
    double speed = SimTK::convertDegreesToRadians(20.0);  // rad/s
    double ankleLoad_N() const { return body_weight_N * share; }
};

class Squat : public Activity {
public:
    // From the model: speed (activity.speed), range (activity.flexion_deg when given for squat), sampling,
    // integrator, accuracy, and the rig (activity.squat). The second form takes the rig from `settings` instead.
    explicit Squat(const ModelDescription& model);
    Squat(const ModelDescription& model, const SquatSettings& settings);
    std::string name() const override { return "squat"; }
    ActivityResult run(KneeModel& knee) override;
    std::string axisColumn() const override { return "time_s"; }
    std::vector<double> axisValues() const override { return sampleTimes(settings_); }
    const SquatSettings& settings() const { return squat_; }

    // The controller's feedforward alone, solved as run() solves it (the rig's load, gravity off, the muscles sharing
    // the command) but on a grid of step_deg: flexion (rad, ascending) and the static command (N) over the squat's
    // range, `failure` non-empty when a start did not converge. Restores the knee's loads as run() does.
    struct Feedforward {
        std::vector<double> flexion, command_N;
        std::string failure;
    };
    Feedforward solveFeedforward(KneeModel& knee, double step_deg) const;

    // The feedforward table's grid (deg). Interpolation error against the static command solved at every degree
    // (SquatTest): worst 5.5 N at 2 deg (0.03 deg of flexion at the default Kp), at most 0.3 % beyond 10 deg; 3 deg
    // would give 3.4 N, 10 deg 32 N. Solve time (bench_knee BM_SquatFeedforward, both starts included): 0.26 s CPU
    // on the 5 deg grid, 0.55 s on 1 deg.
    static constexpr double kTableStepDeg = 5;
    // bdf2 (DynamicRun.h). The built-in knee's full squat 0 -> 90 -> 0 at 20 deg/s, `taskset -c 0 trochlea run
    // --activity squat`, user time, medians of 3: 1.56 s against 4.65 s with the single-line 1 deg table (main at
    // 43fc9a1, with its contact speed-ups, core not contended); earlier, on a machine loaded by other builds, 1.96 s
    // (3.16 s) against 5.73 s (9.14 s). 2,057 steps / 8,504 force evaluations
    // (before: 3,395 / 10,083): Newton iterations 4,198, about 2,850 spent by Simbody's CPodes wrapper on the 951
    // report times (three realizations each), the rest difference-quotient Jacobians. Accuracy: against the same run
    // at 1e-5 (48,471 steps), PF within 3.1 N of its 5.86 kN peak, TF 2.9 N, flexion 0.007 deg; at 3e-3, 13 N for 6 %
    // less time, so 1e-3 stays. Tracking 0.158 deg (before 0.416: the old table stopped at 58 deg and was
    // extrapolated). SemiExplicitEuler2 took 108,046 steps / 254,724 evaluations and 35.8 s before.
    // Since 2026-12-20 bdf2 runs through BdfStepper at 3e-4 (DynamicRun.h): 2,089 steps / 3,889 evaluations
    // against CPodesIntegrator's 2,522 / 7,012 at 1e-3, with smaller differences from bdf2 at 3e-5 (PF 1.3 / 0.70 N
    // largest / 95th percentile against 4.0 / 1.4 N, TF 1.3 / 0.47 N against 2.4 / 2.0 N).
    static constexpr const char* kDefaultIntegrator = "bdf2";

private:
    SquatSettings squat_;
    ExtensionProfile profile_;
    DynamicRunSettings settings_;
};

}  // namespace trochlea
