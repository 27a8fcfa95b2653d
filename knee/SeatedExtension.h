// Seated knee extension (Michaud et al.; DESIGN.md section 7): the femur fixed horizontally (anterior up, so gravity
// is -X of the femur frame), the tibia-foot hanging under gravity, the tibia and patella free (12 DOF), and the
// quadriceps force driven by a tracking controller so that flexion follows `from` -> `to` -> `from` at constant
// speed. Controller, clamped at 0:
//   F = F_static(target) + Kp (flexion - target) + (Kd / r(target)) (dL/dt - r(target) target rate),
// where F_static is the quadriceps force that holds each flexion in static equilibrium and L the quadriceps line's
// length in that equilibrium (both solved beforehand on a 2 deg grid by continuation from `to` up to `from`,
// joined by natural cubic splines), r = dL/d(flexion) along it (m/rad) and dL/dt the line's own lengthening speed. The rate
// term is the flexion-rate error measured through the tendon (dL/dt / r is the flexion rate when only flexion
// moves): the rate feedback acts where the force acts (collocated), so it can only remove energy. Measured on the
// tibia's angular velocity instead, the same Kd fed a 33 Hz oscillation of the tibia and patella on their contacts
// (DM knee, 80 -> 72 deg onwards: PF 35-160 N, 14,683 integrator steps). Starts from the static equilibrium at
// `from`. Angles rad, speed rad/s.
#pragma once

#include "knee/Activity.h"
#include "knee/DynamicRun.h"

#include <vector>

namespace trochlea {

// The target flexion of the cycle from -> to -> from (rad): each half at constant speed (rad/s) between smooth
// cosine ramps of the speed lasting `ramp` (s) at its start and end, so the motion starts and turns without an
// impulse. Each half lasts |to - from| / speed + ramp.
struct ExtensionProfile {
    double from = 0, to = 0, speed = 0, ramp = 0.25;
    double halfDuration() const;
    double duration() const { return 2 * halfDuration(); }
    double flexion(double t) const;
    double rate(double t) const;
};

class SeatedExtension : public Activity {
public:
    explicit SeatedExtension(const ModelDescription& model);
    std::string name() const override { return "seated-extension"; }
    ActivityResult run(KneeModel& knee) override;
    std::string axisColumn() const override { return "time_s"; }
    std::vector<double> axisValues() const override { return sampleTimes(settings_); }

    static constexpr double kProportionalGain_N_per_rad = 1000;
    static constexpr double kDerivativeGain_Ns_per_rad = 20;
    static constexpr double kTableStepDeg = 2;  // grid of the static quadriceps force and line length
    // Used unless the model file names one: implicit, so the patella's stiff mode does not limit the steps
    // (knee/DynamicRun.h has the measurements).
    static constexpr const char* kDefaultIntegrator = "bdf2";

private:
    ExtensionProfile profile_;
    DynamicRunSettings settings_;
};

}  // namespace trochlea
