// Dynamic passive flexion (DESIGN.md section 7; Heegaard et al. 1995): the tibia's flexion prescribed at constant
// speed from `from` to `to` (a Simbody PrescribedMotion constraint), a constant quadriceps force, the tibia's other
// five coordinates and the patella free; starts from the static equilibrium at `from`. Angles rad, speed rad/s.
#pragma once

#include "knee/Activity.h"
#include "knee/DynamicRun.h"

namespace trochlea {

class PassiveFlexion : public Activity {
public:
    explicit PassiveFlexion(const ModelDescription& model);
    std::string name() const override { return "passive-flexion"; }
    ActivityResult run(KneeModel& knee) override;
    std::string axisColumn() const override { return "time_s"; }
    std::vector<double> axisValues() const override { return sampleTimes(settings_); }

private:
    double from_, to_, speed_;
    DynamicRunSettings settings_;
};

}  // namespace trochlea
