// Parses a command-line flexion range "FROM:TO:STEP" (sweep) or "FROM:TO[:STEP]" (dynamic activities) in
// degrees into a SweepActivity (rad).
#pragma once

#include "engine/ModelDescription.h"

#include <string>

namespace trochlea::app {

// Throws InputError naming the option and value when the text is not three finite numbers with STEP > 0 and
// FROM <= TO (sweep), or two or three with FROM != TO (dynamic: the step is then 1 deg when absent).
SweepActivity parseFlexionRange(const std::string& text, bool dynamic = false);

}  // namespace trochlea::app
