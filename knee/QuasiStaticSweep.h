// Quasi-static passive flexion: at each flexion angle of a range, the patella in static equilibrium with the tibia
// prescribed along its path or, with a free tibia, the tibia's other five coordinates and the patella together
// (knee/KneeEquilibrium.h); continuation from the previous solutions. Angles rad.
#pragma once

#include "knee/Activity.h"

namespace trochlea {

// The flexion angles of a sweep: from, from + step, ... up to `to` (included when the step lands on it).
std::vector<double> sweepAngles(const SweepActivity& sweep);

class QuasiStaticSweep : public Activity {
public:
    explicit QuasiStaticSweep(const SweepActivity& sweep, bool tibiaFree = false) : sweep_(sweep), tibiaFree_(tibiaFree) {}
    std::string name() const override { return "sweep"; }
    std::vector<double> axisValues() const override;
    ActivityResult run(KneeModel& knee) override;

private:
    ActivityResult runPrescribedTibia(KneeModel& knee);
    ActivityResult runFreeTibia(KneeModel& knee);
    SweepActivity sweep_;
    bool tibiaFree_;
};

}  // namespace trochlea
