// The model file's muscles section: the default model's quadriceps bundles in SI, PCSA times specific tension, and
// one located message per kind of bad muscle input.
#include <algorithm>

#include "ModelFileTestUtil.h"

namespace trochlea {
namespace {

using test::defaultModelText;
using test::editedDefault;
using test::parseAsDefault;
using test::lineOf;
using test::parseError;

std::string at(const std::string& text, const std::string& what, const std::string& message) {
    return "default.yaml:" + std::to_string(lineOf(text, what)) + ": " + message;
}

TEST(ModelFileMuscles, DefaultQuadricepsBundlesInSi) {
    const ModelDescription m = parseAsDefault(defaultModelText());
    ASSERT_EQ(m.muscles.size(), 5u);
    const char* names[] = {"rectus_femoris", "vastus_intermedius", "vastus_lateralis", "vastus_medialis_longus",
                           "vastus_medialis_obliquus"};
    for (int i = 0; i < 5; ++i) {
        EXPECT_EQ(m.muscles[i].name, names[i]);
        EXPECT_EQ(m.muscles[i].type, "HillMuscle");
        EXPECT_EQ(m.muscles[i].path.back().body, BodyId::Patella);
        EXPECT_EQ(m.muscles[i].path.front().body, BodyId::Femur);
    }
    const MuscleDescription& vl = m.muscles[2];
    EXPECT_DOUBLE_EQ(vl.max_isometric_force, 5148.8);
    EXPECT_DOUBLE_EQ(vl.optimal_fiber_length, 0.0994);
    EXPECT_DOUBLE_EQ(vl.tendon_slack_length, 0.2206);
    EXPECT_DOUBLE_EQ(vl.pennation_angle_at_optimal, 14.49 * SimTK::Pi / 180);
    ASSERT_EQ(vl.path.size(), 3u);
    EXPECT_EQ(vl.path[1].body, BodyId::Femur);
    EXPECT_DOUBLE_EQ(vl.path[2].station_B[2], 0.010);
    EXPECT_EQ(m.muscles[4].path.size(), 3u);
}

TEST(ModelFileMuscles, SectionIsOptional) {
    const std::string t = defaultModelText();
    const std::string without = t.substr(0, t.find("\nmuscles:") + 1);
    EXPECT_TRUE(parseAsDefault(without).muscles.empty());
}

TEST(ModelFileMuscles, PcsaTimesSpecificTension) {
    const std::string t = editedDefault("max_isometric_force_N: 2191.7,",
                                        "pcsa_cm2: 35.93, specific_tension_N_per_cm2: 61,");
    EXPECT_DOUBLE_EQ(parseAsDefault(t).muscles[0].max_isometric_force, 35.93 * 61);
}

TEST(ModelFileMusclesErrors, ForceGivenTwiceOrNotAtAll) {
    std::string t = editedDefault("max_isometric_force_N: 2191.7,", "max_isometric_force_N: 2191.7, pcsa_cm2: 3,");
    EXPECT_EQ(parseError(t), at(t, "pcsa_cm2: 3", "key 'muscles[0].pcsa_cm2': give only one of max_isometric_force_N, "
                                                  "pcsa_cm2, not both max_isometric_force_N and pcsa_cm2"));
    t = editedDefault("max_isometric_force_N: 2191.7,", "");
    EXPECT_EQ(parseError(t),
              at(t, "{name: rectus_femoris", "key 'muscles[0]': expected exactly one of "
                                             "'muscles[0].max_isometric_force_N', 'muscles[0].pcsa_cm2', got none"));
    t = editedDefault("max_isometric_force_N: 2191.7,", "pcsa_cm2: 35,");
    EXPECT_EQ(parseError(t), at(t, "{name: rectus_femoris",
                                "key 'muscles[0].specific_tension_N_per_cm2': missing required key (expected a "
                                "number > 0 in N/cm^2)"));
    t = editedDefault("max_isometric_force_N: 2191.7,", "max_isometric_force_N: 2191.7, specific_tension_N_per_cm2: 61,");
    EXPECT_EQ(parseError(t), at(t, "specific_tension_N_per_cm2: 61",
                                "key 'muscles[0].specific_tension_N_per_cm2': not allowed: give it with pcsa_cm2, "
                                "not with max_isometric_force_N"));
}

TEST(ModelFileMusclesErrors, RangesAndNames) {
    std::string t = editedDefault("pennation_deg: 12.43", "pennation_deg: 90");
    EXPECT_EQ(parseError(t), at(t, "pennation_deg: 90",
                                "key 'muscles[0].pennation_deg': expected a number in [0, 90) in deg, got '90'"));
    t = editedDefault("optimal_fibre_length_mm: 75.9", "optimal_fibre_length_mm: -75.9");
    EXPECT_EQ(parseError(t), at(t, "optimal_fibre_length_mm: -75.9",
                                "key 'muscles[0].optimal_fibre_length_mm': expected a number > 0 in mm, got '-75.9'"));
    t = editedDefault("tendon_slack_length_mm: 448.5", "tendon_slack_length_mm: 0");
    EXPECT_EQ(parseError(t), at(t, "tendon_slack_length_mm: 0",
                                "key 'muscles[0].tendon_slack_length_mm': expected a number > 0 in mm, got '0'"));
    t = editedDefault("name: vastus_intermedius", "name: rectus_femoris");
    EXPECT_EQ(parseError(t), at(t, "name: rectus_femoris, max_isometric_force_N: 1697.4",
                                "key 'muscles[1].name': duplicate muscle name 'rectus_femoris' (first used by "
                                "muscles[0])"));
    t = editedDefault("pennation_deg: 12.43", "penation_deg: 12.43");
    const std::string e = parseError(t);
    EXPECT_EQ(e.rfind(at(t, "penation_deg", "key 'muscles[0].penation_deg': unknown key; allowed in 'muscles[0]': "),
                      0),
              0u)
        << e;
}

TEST(ModelFileMusclesErrors, PathChecks) {
    std::string t = editedDefault("{body: patella, point_mm: [8, 21, 0]}", "{body: femur, point_mm: [8, 21, 0]}");
    EXPECT_EQ(parseError(t), at(t, "path: [{body: femur, point_mm: [-31.2",
                                "key 'muscles[0].path': all points are on the femur: a path must join at least two "
                                "bodies"));
    t = editedDefault("{body: patella, point_mm: [8, 21, 0]}", "{body: fibula, point_mm: [8, 21, 0]}");
    EXPECT_EQ(parseError(t), at(t, "body: fibula", "key 'muscles[0].path[1].body': expected one of femur, tibia, "
                                                   "patella, got 'fibula'"));
    t = defaultModelText();
    t = t.substr(0, t.find("\nmuscles:") + 1) + "muscles: 3\n";
    EXPECT_EQ(parseError(t), at(t, "muscles: 3", "key 'muscles': expected a sequence, got '3'"));
}

}  // namespace
}  // namespace trochlea
