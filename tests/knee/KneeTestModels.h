// Model descriptions for the knee tests: the built-in knee, and a mirror-symmetric variant of it.
#pragma once

#include "engine/ModelDescription.h"
#include "knee/Activity.h"

#include <string>

namespace trochlea::test {

std::string defaultModelText();
ModelDescription defaultModel();
// The built-in knee made symmetric about the femoral sagittal plane: equal facet heights, tubercle and tendon
// bundles placed symmetrically, MPFL and LPFL mirror images of each other, quadriceps in the sagittal plane.
ModelDescription symmetricModel();
// The symmetric knee with mirror-symmetric tibiofemoral ligaments (collaterals, PCL and capsule) and the built-in
// tibiofemoral contact, for the free tibia.
ModelDescription symmetricFreeTibiaModel();

// The model's quasi-static sweep from from_deg to to_deg in step_deg steps, on a knee built from `d`; with
// freeTibia the tibia's five other coordinates are in equilibrium too.
ActivityResult runSweep(ModelDescription d, double from_deg, double to_deg, double step_deg, bool freeTibia = false);
// Every row of a sweep converged (residual <= 1e-6 N) with the patella pressing on the femoral component (> 1 N)
// and in the groove: |tilt| < 20 deg, |shift| < 10 mm, 0.3 < BOI < 0.7 (gtest failures name the row).
void expectConvergedInTheGroove(const ActivityResult& sweep);

// The model's squat (activity settings from `d`, the default rig) on a knee built from `d`.
ActivityResult runSquat(const ModelDescription& d);
// Largest |flexion_deg - target_flexion_deg| over the rows of a tracking activity's table (deg).
double largestTrackingErrorDeg(const ActivityResult& r);
// Every row of a sweep of a symmetric knee: |tilt|, |spin| <= angle_deg, |shift| <= shift_mm, |BOI - 0.5| <= boi
// (gtest failures name the row).
void expectSymmetricTracking(const ActivityResult& sweep, double angle_deg, double shift_mm, double boi);

}  // namespace trochlea::test
