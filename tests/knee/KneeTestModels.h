// Model descriptions for the knee tests: the built-in knee, and a mirror-symmetric variant of it.
#pragma once

#include "engine/ModelDescription.h"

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

}  // namespace trochlea::test
