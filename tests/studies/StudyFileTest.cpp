// Study files: variation expansion (the shipped Kebbach study: 13 + 10 cases), case names, edited models, and
// one located message per bad input.
#include "studies/StudyFile.h"

#include "TestPaths.h"
#include "engine/Error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>

namespace trochlea {
namespace {

Study parse(const std::string& body) {
    const std::string text = "name: t\nbase_model: default.yaml\n"
                             "activity: {type: sweep, flexion_deg: {from: 0, to: 30, step: 10}}\n" + body;
    return parseStudy(text, "t.yaml", test::dataDir() + "/models");
}

// The message of the InputError that parsing `body` throws ("" if none).
std::string errorOf(const std::string& body) {
    try {
        parse(body);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

TEST(StudyFile, KebbachStudyExpandsTo13Plus10Cases) {
    const Study s = loadStudyFile(test::dataDir() + "/studies/kebbach_patellar_component.yaml");
    ASSERT_EQ(s.cases.size(), 23u);
    EXPECT_EQ(s.activity, "sweep");
    EXPECT_NEAR(s.sweep.flexion_to * 180 / M_PI, 90, 1e-12);
    EXPECT_EQ(s.cases[0].name, "nominal");
    EXPECT_EQ(s.cases[1].name, "thickness_mm-2");
    EXPECT_EQ(s.cases[2].name, "thickness_mm+2");
    EXPECT_EQ(s.cases[12].name, "flexion_deg+5");
    EXPECT_EQ(s.cases[13].name, "thickness_mm+2__superior_inferior_mm-3");
    EXPECT_EQ(s.cases[22].name, "thickness_mm+2__flexion_deg+5");
    int single = 0, coupled = 0;
    for (const auto& c : s.cases) (c.settings.size() == 1 ? single : c.settings.size() == 2 ? coupled : single)++;
    EXPECT_EQ(single, 13);  // incl. the nominal (no settings)
    EXPECT_EQ(coupled, 10);
    // The models carry the settings in SI.
    EXPECT_DOUBLE_EQ(s.cases[0].model.patellar_button.placement.thickness, 0);
    EXPECT_NEAR(s.cases[2].model.patellar_button.placement.thickness, 0.002, 1e-15);
    EXPECT_NEAR(s.cases[13].model.patellar_button.placement.thickness, 0.002, 1e-15);
    EXPECT_NEAR(s.cases[13].model.patellar_button.placement.superior_inferior, -0.003, 1e-15);
    EXPECT_NEAR(s.cases[12].model.patellar_button.placement.flexion, 5 * M_PI / 180, 1e-15);
    EXPECT_EQ(s.cases[13].describeSettings(),
              "patellar_button.thickness_mm = 2; patellar_button.superior_inferior_mm = -3");
}

TEST(StudyFile, ListsGridsOffsetsAndUniqueLabels) {
    const Study s = parse("variations:\n"
                          "  - ofat: {path: quadriceps.force_N, values: [20, 80]}\n"
                          "  - grid:\n"
                          "      - {path: femoral_component.varus_valgus_deg, offsets: [-3, 3]}\n"
                          "      - {path: tibial_insert.varus_valgus_deg, values: [1, 2, 3]}\n");
    ASSERT_EQ(s.cases.size(), 1u + 2 + 6);
    EXPECT_EQ(s.cases[1].name, "force_N=20");
    EXPECT_NEAR(s.cases[2].model.quadriceps.force_N, 80, 1e-12);
    // Two paths end in varus_valgus_deg: labels keep their parent.
    EXPECT_EQ(s.cases[3].name, "femoral_component.varus_valgus_deg-3__tibial_insert.varus_valgus_deg=1");
    EXPECT_EQ(s.cases[8].name, "femoral_component.varus_valgus_deg+3__tibial_insert.varus_valgus_deg=3");
    EXPECT_EQ(s.outputs.size(), 8u);
}

TEST(StudyFile, DuplicateCasesAreRunOnce) {
    const Study s = parse("variations:\n"
                          "  - ofat: {path: quadriceps.force_N, delta: 5}\n"
                          "  - ofat: {path: quadriceps.force_N, offsets: [5, 10]}\n");
    ASSERT_EQ(s.cases.size(), 4u);  // nominal, -5, +5, +10
    EXPECT_EQ(s.cases[3].name, "force_N+10");
}

TEST(StudyFile, BadInputsAreLocated) {
    EXPECT_EQ(errorOf("variations:\n  - ofat: {path: patellar_button.thicknes_mm, delta: 2}\n"),
              "t.yaml:5: key 'variations[0].ofat.path': not a parameter of the base model: no key 'thicknes_mm' in "
              "'patellar_button' (keys there: builtin, base_centre_mm, thickness_mm, superior_inferior_mm, "
              "medial_lateral_mm, tilt_deg, spin_deg, flexion_deg, material)");
    // A value the model's own rules reject: tilt is limited to [-90, 90] deg.
    const std::string tilt = errorOf("variations:\n  - ofat:\n      path: patellar_button.tilt_deg\n"
                                     "      values: [10, 100]\n");
    EXPECT_EQ(tilt.rfind("t.yaml:7: key 'variations[0].ofat.values[1]': the model rejects "
                         "patellar_button.tilt_deg = 100: key 'patellar_button.tilt_deg'", 0), 0u) << tilt;
    EXPECT_NE(tilt.find("[-90, 90]"), std::string::npos) << tilt;
    EXPECT_EQ(errorOf("variations:\n  - ofat: {path: quadriceps.force_N, delta: -2}\n"),
              "t.yaml:5: key 'variations[0].ofat.delta': expected a number > 0, got '-2'");
    EXPECT_EQ(errorOf("variations:\n  - ofat: {path: quadriceps.force_N, delta: 50}\n").rfind(
                  "t.yaml:5: key 'variations[0].ofat.delta': the model rejects quadriceps.force_N = -10", 0),
              0u);
    EXPECT_EQ(errorOf("variations:\n  - ofat: {path: name, delta: 1}\n"),
              "t.yaml:5: key 'variations[0].ofat.path': an offset needs a number in the base model, but 'name' is "
              "'built-in TKA knee (right)'");
    EXPECT_NE(errorOf("variations:\n  - sweep: {path: quadriceps.force_N, delta: 1}\n")
                  .find("t.yaml:5: key 'variations[0]': expected exactly one of"), std::string::npos);
    const std::string both = errorOf("variations:\n  - ofat: {path: quadriceps.force_N, delta: 1, values: [3]}\n");
    EXPECT_EQ(both, "t.yaml:5: key 'variations[0].ofat.values': give only one of delta, offsets, values, not both "
                    "delta and values");
    EXPECT_EQ(errorOf("variations:\n  - couple:\n      hold: {path: quadriceps.force_N, offset: 2}\n"
                      "      vary: [{path: quadriceps.force_N, delta: 1}]\n"),
              "t.yaml:7: key 'variations[0].couple.vary[0]': 'quadriceps.force_N' is the held parameter");
    EXPECT_EQ(errorOf("variations: []\noutputs: [pf_contact_total_N, tilt]\n"),
              "t.yaml:5: key 'outputs[1]': not an output column of this model (e.g. pf_contact_total_N, "
              "patella_tilt_deg, <bundle>_force_N)");
    EXPECT_NE(errorOf("variations: []\nextra: 1\n").find("t.yaml:5: key 'extra'"), std::string::npos);
}

TEST(StudyFile, BadHeaderAndActivity) {
    const auto err = [](const std::string& text) {
        try {
            parseStudy(text, "t.yaml", test::dataDir() + "/models");
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_EQ(err("name: t\nbase_model: nothere.yaml\nactivity: {type: sweep}\nvariations: []\n")
                  .rfind("t.yaml:2: key 'base_model': model file '", 0), 0u);
    EXPECT_NE(err("name: t\nbase_model: default.yaml\nactivity: {type: lunge, flexion_deg: {from: 0, to: 9, "
                  "step: 1}}\nvariations: []\n").find("t.yaml:3: key 'activity.type'"), std::string::npos);
    EXPECT_EQ(err("name: t\nbase_model: default.yaml\nactivity: {type: sweep, flexion_deg: {from: 9, to: 0, "
                  "step: 1}}\nvariations: []\n"),
              "t.yaml:3: key 'activity.flexion_deg': expected 'to' > 'from', got from 9, to 0");
}

}  // namespace
}  // namespace trochlea

namespace trochlea {
namespace {

TEST(StudyFile, CaseTimeLimit) {
    EXPECT_EQ(parse("variations: []\n").case_time_limit_s, 0);
    EXPECT_EQ(parse("variations: []\ncase_time_limit_s: 30\n").case_time_limit_s, 30);
    EXPECT_EQ(errorOf("variations: []\ncase_time_limit_s: 0\n"),
              "t.yaml:5: key 'case_time_limit_s': expected a number > 0 in s, got '0'");
}

}  // namespace
}  // namespace trochlea

namespace trochlea {
namespace {

TEST(StudyFile, LinkedFactorSetsEveryPathToEachValue) {
    const Study s = parse("variations:\n  - ofat:\n      name: pfl_prestrain\n"
                          "      paths:\n        - ligaments[MPFL_distal].reference_strain\n"
                          "        - ligaments[LPFL_distal].reference_strain\n"
                          "      values: [0.1, 0.001]\n");
    ASSERT_EQ(s.cases.size(), 3u);
    EXPECT_EQ(s.cases[1].name, "pfl_prestrain=0.1");
    EXPECT_EQ(s.cases[2].name, "pfl_prestrain=0.001");
    ASSERT_EQ(s.cases[1].settings.size(), 2u);
    int n = 0;
    for (const auto& b : s.cases[1].model.bundles)
        if (b.name == "MPFL_distal" || b.name == "LPFL_distal") {
            EXPECT_DOUBLE_EQ(b.reference_strain.value_or(-1), 0.1) << b.name;
            ++n;
        }
    EXPECT_EQ(n, 2);
    EXPECT_EQ(errorOf("variations:\n  - ofat: {name: x, paths: [quadriceps.force_N, quadriceps.force_N], "
                      "values: [1]}\n"),
              "t.yaml:5: key 'variations[0].ofat.paths[1]': 'quadriceps.force_N' is listed twice");
    EXPECT_NE(errorOf("variations:\n  - ofat: {name: x, paths: [quadriceps.force_N, tibial_insert.varus_valgus_deg], "
                      "delta: 1}\n").find("a factor with 'paths' takes 'values' only"), std::string::npos);
    EXPECT_NE(errorOf("variations:\n  - ofat: {paths: [quadriceps.force_N, tibial_insert.varus_valgus_deg], "
                      "values: [1]}\n").find("key 'variations[0].ofat.name'"), std::string::npos);
}

}  // namespace
}  // namespace trochlea

namespace trochlea {
namespace {

TEST(StudyFile, NamedCaseSetsSeveralParametersTogether) {
    const Study s = parse("variations:\n  - case:\n      name: large_dome\n      set:\n"
                          "        patellar_button.builtin.base_diameter_mm: 40\n"
                          "        patellar_button.builtin.dome_height_mm: 10.5\n"
                          "  - ofat: {path: quadriceps.force_N, delta: 10}\n");
    ASSERT_EQ(s.cases.size(), 4u);
    EXPECT_EQ(s.cases[1].name, "large_dome");
    ASSERT_EQ(s.cases[1].settings.size(), 2u);
    EXPECT_EQ(s.cases[1].describeSettings(),
              "patellar_button.builtin.base_diameter_mm = 40; patellar_button.builtin.dome_height_mm = 10.5");
    EXPECT_EQ(s.cases[2].name, "force_N-10");
    // A dome higher than its base radius is valid only with the larger base: checked as a whole case.
    EXPECT_NO_THROW(parse("variations:\n  - case:\n      name: tall\n      set:\n"
                          "        patellar_button.builtin.base_diameter_mm: 40\n"
                          "        patellar_button.builtin.dome_height_mm: 19\n"));
    const std::string bad = errorOf("variations:\n  - case:\n      name: x\n      set:\n"
                                    "        patellar_button.builtin.base_diametr_mm: 40\n");
    EXPECT_EQ(bad.rfind("t.yaml:8: key 'variations[0].case.set.patellar_button.builtin.base_diametr_mm': the "
                        "model rejects patellar_button.builtin.base_diametr_mm = 40: ", 0), 0u) << bad;
    EXPECT_NE(bad.find("unknown key"), std::string::npos) << bad;
    EXPECT_NE(errorOf("variations:\n  - case: {name: x, set: {}}\n").find("at least one"), std::string::npos);
}

}  // namespace
}  // namespace trochlea

namespace trochlea {
namespace {

// Every study shipped in data/studies parses and validates against its base model as it is.
TEST(StudyFile, ShippedStudiesLoad) {
    const std::map<std::string, std::pair<std::size_t, std::string>> expected = {
        {"kebbach_patellar_component.yaml", {23, "sweep"}},
        {"michaud_alignment_quadriceps.yaml", {9, "seated-extension"}},
        {"customised_tkr_dome_pfcl.yaml", {8, "sweep"}},
        {"heegaard_passive_flexion.yaml", {1, "sweep"}}};
    std::size_t n = 0;
    for (const auto& e : std::filesystem::directory_iterator(test::dataDir() + "/studies")) {
        if (e.path().extension() != ".yaml") continue;
        const std::string name = e.path().filename().string();
        SCOPED_TRACE(name);
        Study s;
        ASSERT_NO_THROW(s = loadStudyFile(e.path().string()));
        ASSERT_TRUE(expected.count(name)) << "a study file this test does not know";
        EXPECT_EQ(s.cases.size(), expected.at(name).first);
        EXPECT_EQ(s.activity, expected.at(name).second);
        ++n;
    }
    EXPECT_EQ(n, expected.size());
    const Study m = loadStudyFile(test::dataDir() + "/studies/michaud_alignment_quadriceps.yaml");
    EXPECT_EQ(m.cases.back().name, "quadriceps_ASIS");
    EXPECT_NEAR(m.sweep.flexion_from, 80 * M_PI / 180, 1e-12);  // seated extension 80 -> 10 -> 80 deg
    EXPECT_NEAR(m.sweep.flexion_to, 10 * M_PI / 180, 1e-12);
    EXPECT_EQ(m.axis_column, "time_s");
    const Study h = loadStudyFile(test::dataDir() + "/studies/heegaard_passive_flexion.yaml");
    EXPECT_NEAR(h.cases[0].model.quadriceps.force_N, 40, 1e-12);
    EXPECT_NEAR(h.sweep.flexion_to, 135 * M_PI / 180, 1e-12);
}

}  // namespace
}  // namespace trochlea
