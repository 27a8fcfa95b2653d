// The squat in a knee rig (Kebbach et al. 2020; DESIGN.md section 7): femur fixed (ground), tibia and patella free
// (12 DOF), an ankle load of share x body weight on the tibia along the hip-ankle line (AnkleLoad.h: the Oxford rig's
// principle, hip and ankle both pinned so the load line passes through both centres), gravity off (the rig's load
// dominates; the segments' weights are left out), and the quadriceps as the model's Hill-type muscle bundles.
// Flexion follows 0 -> 90 -> 0 deg (ExtensionProfile) from the static equilibrium at the start.
// Controller (computed-muscle-control style, updated every control_interval_s and held): the quadriceps force needed,
//   F = F_static(target) + Kp (flexion - target) + Kd (flexion rate - target rate),
// with F_static the single-line quadriceps force of the static equilibrium on a 1 deg grid, is shared among the
// bundles by Kebbach's min sum V_i a_i^2 (V_i = F_max,i l_opt,i: volume at a common specific tension) subject to
// sum D_i a_i = F - sum P_i, where D_i = (T_i(a=1) - T_i(a=0)) cos(theta_i) is bundle i's active tension at the
// current length and speed projected on the single-line quadriceps direction (theta_i: angle between the two pulls
// on the patella) and P_i the same for its passive tension. Infeasible sharing (all bundles at a = 1) is recorded
// in the columns sharing_feasible and sharing_shortfall_N, and counted in the header. Angles rad, SI.
#pragma once

#include "knee/Activity.h"
#include "knee/DynamicRun.h"
#include "knee/SeatedExtension.h"

#include <Simbody.h>

namespace trochlea {

struct SquatSettings {
    double body_weight_N = 75 * 9.81;                 // 75 kg
    double share = 0.5;                               // of body weight on this leg (two-legged squat)
    SimTK::Vec3 ankle_T{0, -0.380, 0};                // ankle centre in the tibia frame, m (400 mm below the TEA)
    SimTK::Vec3 hip_F{0, 0.440, 0};                   // hip centre in the femur frame, m (440 mm above the TEA)
    double from = 0, to = SimTK::convertDegreesToRadians(90.0);
    double speed = SimTK::convertDegreesToRadians(20.0);  // rad/s
    double kp_N_per_rad = 10000;     // controller gains on the flexion error and its rate
    double kd_Ns_per_rad = 100;
    double control_interval_s = 0.005;
    double ankleLoad_N() const { return body_weight_N * share; }
};

class Squat : public Activity {
public:
    // From the model: speed (activity.speed), range (activity.flexion_deg when given for squat), sampling,
    // integrator, accuracy; the rig's load and geometry are SquatSettings' defaults.
    explicit Squat(const ModelDescription& model);
    Squat(const ModelDescription& model, const SquatSettings& settings);
    std::string name() const override { return "squat"; }
    ActivityResult run(KneeModel& knee) override;
    std::string axisColumn() const override { return "time_s"; }
    std::vector<double> axisValues() const override { return sampleTimes(settings_); }
    const SquatSettings& settings() const { return squat_; }

    static constexpr double kTableStepDeg = 1;

private:
    SquatSettings squat_;
    ExtensionProfile profile_;
    DynamicRunSettings settings_;
};

}  // namespace trochlea
