// A warning for a run whose PF sphere contact went beyond the button's spherical cap (edge loading: there the
// sphere model continues the sphere, which a real button need not follow). Reads a results table's
// pf_contact_rim_angle_deg column (deg); the rim is the button's cap half-angle (deg).
#pragma once

#include "engine/CsvTable.h"

#include <string>

namespace trochlea {

// "" when no row's rim angle exceeds rim_deg (or the table has no such column, or rim_deg is not positive); else one
// line naming how many rows, the largest angle and the row (time_s or flexion_deg) where it occurs. NaN rows (no
// contact) are skipped.
std::string edgeLoadingWarning(const CsvTable& table, double rim_deg);

class KneeModel;
// The same for a run of `knee`: its button's cap half-angle; "" unless its PF contact is the sphere model.
std::string edgeLoadingWarning(const CsvTable& table, const KneeModel& knee);

}  // namespace trochlea
