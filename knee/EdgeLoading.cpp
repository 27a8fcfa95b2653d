#include "knee/EdgeLoading.h"

#include "engine/Units.h"
#include "knee/KneeModel.h"

#include <cmath>
#include <cstdio>

namespace trochlea {

std::string edgeLoadingWarning(const CsvTable& table, double rim_deg) {
    const int rimCol = table.columnIndex("pf_contact_rim_angle_deg");
    if (rimCol < 0 || !(rim_deg > 0)) return "";
    const int timeCol = table.columnIndex("time_s"), flexCol = table.columnIndex("flexion_deg");
    int beyond = 0, worst = -1, rows = 0;
    double largest = 0;
    for (const auto& row : table.rows()) {
        const double a = row[rimCol];
        if (std::isfinite(a) && a > rim_deg) {
            ++beyond;
            if (a > largest) {
                largest = a;
                worst = rows;
            }
        }
        ++rows;
    }
    if (beyond == 0) return "";
    const auto& w = table.rows()[worst];
    char where[96] = "";
    if (timeCol >= 0 && flexCol >= 0)
        std::snprintf(where, sizeof where, " (time %g s, flexion %.1f deg)", w[timeCol], w[flexCol]);
    else if (flexCol >= 0)
        std::snprintf(where, sizeof where, " (flexion %.1f deg)", w[flexCol]);
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "warning: the PF contact went beyond the button's spherical cap (rim %.1f deg) in %d of %d rows, "
                  "up to %.1f deg%s; there the sphere model continues the sphere, which the button itself may not "
                  "(pf_contact model: mesh uses the button mesh; docs/model-file.md)",
                  rim_deg, beyond, rows, largest, where);
    return buf;
}

std::string edgeLoadingWarning(const CsvTable& table, const KneeModel& knee) {
    if (knee.description().pf_contact.model != PfContactModel::Model::Sphere) return "";
    return edgeLoadingWarning(table, units::toDeg(knee.implants().button_cap_half_angle));
}

}  // namespace trochlea
