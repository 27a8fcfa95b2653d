// The activity section's squat rig (activity.squat): keys in file units to SI, the defaults when absent, and one
// located message per kind of bad value.
#include <algorithm>
#include <cmath>

#include "ModelFileTestUtil.h"

namespace trochlea {
namespace {

using test::defaultModelText;
using test::editedDefault;
using test::parseAsDefault;
using test::lineOf;
using test::parseError;

const std::string kRange = "  flexion_deg: {from: 0, to: 120, step: 1}\n";

std::string withSquat(const std::string& squat) { return editedDefault(kRange, kRange + "  squat: " + squat + "\n"); }

TEST(ModelFileSquat, RigKeysInSi) {
    const ModelDescription m = parseAsDefault(withSquat(
        "{body_weight_kg: 80, share: 0.4, ankle_mm: [1, -400, 2], hip_mm: [3, 450, -4], kp_N_per_deg: 100, "
        "kd_N_s_per_deg: 2}"));
    const SquatRig& r = m.activity.squat;
    EXPECT_DOUBLE_EQ(r.body_weight_N, 80 * 9.81);
    EXPECT_DOUBLE_EQ(r.share, 0.4);
    EXPECT_NEAR((r.ankle_T - SimTK::Vec3(0.001, -0.400, 0.002)).norm(), 0, 1e-15);
    EXPECT_NEAR((r.hip_F - SimTK::Vec3(0.003, 0.450, -0.004)).norm(), 0, 1e-15);
    EXPECT_NEAR(r.kp_N_per_rad, 100 * 180 / SimTK::Pi, 1e-9);  // N/deg -> N/rad
    EXPECT_NEAR(r.kd_Ns_per_rad, 2 * 180 / SimTK::Pi, 1e-12);
}

TEST(ModelFileSquat, DefaultsWhenAbsentOrPartial) {
    const SquatRig def;
    const ModelDescription m = parseAsDefault(defaultModelText());
    EXPECT_EQ(m.activity.squat.body_weight_N, def.body_weight_N);
    EXPECT_EQ(m.activity.squat.share, def.share);
    EXPECT_EQ(m.activity.squat.ankle_T, def.ankle_T);
    EXPECT_EQ(m.activity.squat.hip_F, def.hip_F);
    const ModelDescription p = parseAsDefault(withSquat("{share: 1}"));
    EXPECT_EQ(p.activity.squat.share, 1.0);
    EXPECT_NEAR(p.activity.squat.body_weight_N, def.body_weight_N, 1e-12);
    EXPECT_NEAR(p.activity.squat.kp_N_per_rad, def.kp_N_per_rad, 1e-9);
    EXPECT_NEAR(p.activity.squat.kd_Ns_per_rad, def.kd_Ns_per_rad, 1e-12);
}

// Each bad value is reported at its line, naming the key.
TEST(ModelFileSquat, BadValuesGiveLocatedErrors) {
    const struct {
        const char* squat;
        const char* key;
    } cases[] = {{"{share: 1.5}", "share"},
                 {"{share: 0}", "share"},
                 {"{body_weight_kg: -75}", "body_weight_kg"},
                 {"{body_weight_kg: .nan}", "body_weight_kg"},
                 {"{ankle_mm: [0, -380]}", "ankle_mm"},
                 {"{hip_mm: [0, .inf, 0]}", "hip_mm"},
                 {"{kp_N_per_deg: 0}", "kp_N_per_deg"},
                 {"{kd_N_s_per_deg: -1}", "kd_N_s_per_deg"},
                 {"{bodyweight_kg: 75}", "bodyweight_kg"}};
    for (const auto& c : cases) {
        const std::string text = withSquat(c.squat);
        const std::string e = parseError(text);
        const std::string prefix = "default.yaml:" + std::to_string(lineOf(text, "  squat: ")) + ":";
        EXPECT_EQ(e.rfind(prefix, 0), 0u) << c.squat << " -> " << e;
        EXPECT_NE(e.find(c.key), std::string::npos) << c.squat << " -> " << e;
    }
}

}  // namespace
}  // namespace trochlea
