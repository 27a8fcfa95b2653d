// The edge-loading warning: rows whose PF contact rim angle exceeds the button's cap are counted and the largest
// named; rows without contact (NaN) and tables without the column give no warning.
#include "knee/EdgeLoading.h"

#include <gtest/gtest.h>

#include <limits>

namespace trochlea {
namespace {

CsvTable table(const std::vector<std::vector<double>>& rows) {
    CsvTable t({"time_s", "flexion_deg", "pf_contact_rim_angle_deg"});
    for (const auto& r : rows) t.addRow(r);
    return t;
}

TEST(EdgeLoading, CountsTheRowsBeyondTheRimAndNamesTheLargest) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const CsvTable t = table({{0, 80, 20}, {0.5, 70, 33.5}, {1, 60, 49.25}, {1.5, 50, nan}, {2, 40, 31}});
    const std::string w = edgeLoadingWarning(t, 31.0);
    EXPECT_NE(w.find("rim 31.0 deg"), std::string::npos) << w;
    EXPECT_NE(w.find("in 2 of 5 rows"), std::string::npos) << w;  // 31 exactly is on the rim, not beyond
    EXPECT_NE(w.find("up to 49.2 deg"), std::string::npos) << w;
    EXPECT_NE(w.find("time 1 s, flexion 60.0 deg"), std::string::npos) << w;
}

TEST(EdgeLoading, NoWarningWithinTheCapWithoutContactOrWithoutTheColumn) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(edgeLoadingWarning(table({{0, 80, 20}, {1, 60, 30.9}, {2, 40, nan}}), 31.0), "");
    CsvTable noColumn({"flexion_deg", "pf_contact_total_N"});
    noColumn.addRow({30, 100});
    EXPECT_EQ(edgeLoadingWarning(noColumn, 31.0), "");
    EXPECT_EQ(edgeLoadingWarning(table({{0, 80, 50}}), 0.0), "");  // no cap angle known
}

}  // namespace
}  // namespace trochlea
