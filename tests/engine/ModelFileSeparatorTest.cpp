// The model file's cartilage separator (pf_contact: model: separator), its CSV points file, the mpfl_graft section
// and the landmarks section: conversions to SI and one located message per kind of bad input.
#include "ModelFileTestUtil.h"

#include "TestPaths.h"
#include "engine/ModelFileSections.h"

#include <algorithm>
#include <cmath>
#include <fstream>

namespace trochlea {
namespace {

using test::defaultModelText;
using test::lineOf;
using test::parseError;

const std::string kPfContact = "pf_contact:\n  hunt_crossley_damping_s_per_m: 0.5\n  use_mesh_curvature: true\n";

std::string withPf(const std::string& block) {
    std::string t = defaultModelText();
    const auto pos = t.find(kPfContact);
    EXPECT_NE(pos, std::string::npos) << "test bug: the pf_contact section of default.yaml changed";
    if (pos != std::string::npos) t.replace(pos, kPfContact.size(), block);
    return t;
}

std::string at(const std::string& text, const std::string& what, const std::string& key) {
    return "default.yaml:" + std::to_string(lineOf(text, what)) + ": key '" + key + "': ";
}

const char* kInline = R"(pf_contact:
  model: separator
  separator:
    clearance_mm: 0.5
    stiffness_N_per_mm_n: 4
    exponent: 1.5
    damping_s_per_m: 2
    sphere: {centre_mm: [1, 2, 3], radius_mm: 20}
    points_mm:
      - [10, 20, 30, 2, 0, 0]
      - [11, 21, 31, 0, 3, 4]
)";

TEST(ModelFileSeparator, InlinePointsAndLawConvertToSi) {
    const ModelDescription d = test::parseAsDefault(withPf(kInline));
    ASSERT_EQ(d.pf_contact.model, PfContactModel::Model::Separator);
    const CartilageSeparatorModel& s = d.pf_contact.separator;
    EXPECT_EQ(s.source, CartilageSeparatorModel::Points::Given);
    EXPECT_DOUBLE_EQ(s.clearance, 0.5e-3);
    EXPECT_DOUBLE_EQ(s.exponent, 1.5);
    // F = 4 N at 1 mm: k_SI (1e-3 m)^1.5 = 4 N
    EXPECT_NEAR(s.stiffness * std::pow(1e-3, 1.5), 4.0, 1e-12);
    EXPECT_DOUBLE_EQ(s.damping, 2.0);
    ASSERT_TRUE(s.sphere_centre_P && s.sphere_radius);
    EXPECT_NEAR((*s.sphere_centre_P - Vec3(1e-3, 2e-3, 3e-3)).norm(), 0, 1e-15);
    EXPECT_DOUBLE_EQ(*s.sphere_radius, 0.02);
    ASSERT_EQ(s.points.size(), 2u);
    EXPECT_NEAR((s.points[0].p_F - Vec3(0.010, 0.020, 0.030)).norm(), 0, 1e-15);
    EXPECT_NEAR((s.points[0].n_F - Vec3(1, 0, 0)).norm(), 0, 1e-15);
    EXPECT_NEAR((s.points[1].n_F - Vec3(0, 0.6, 0.8)).norm(), 0, 1e-15);
}

TEST(ModelFileSeparator, DefaultIsTheSphereContact) {
    EXPECT_EQ(test::parseAsDefault(defaultModelText()).pf_contact.model, PfContactModel::Model::Sphere);
}

TEST(ModelFileSeparatorErrors, ZeroNormalNamesTheValue) {
    std::string t = withPf(kInline);
    t.replace(t.find("[11, 21, 31, 0, 3, 4]"), 21, "[11, 21, 31, 0, 0, 0]");
    EXPECT_EQ(parseError(t), at(t, "[11, 21, 31, 0, 0, 0]", "pf_contact.separator.points_mm[1][3]") +
                                 "expected a nonzero normal (nx, ny, nz), got (0, 0, 0)");
}

TEST(ModelFileSeparatorErrors, FiveNumbersForAPoint) {
    std::string t = withPf(kInline);
    t.replace(t.find("[11, 21, 31, 0, 3, 4]"), 21, "[11, 21, 31, 0, 3]");
    EXPECT_EQ(parseError(t).rfind(at(t, "[11, 21, 31, 0, 3]", "pf_contact.separator.points_mm[1]") +
                                      "expected [x, y, z, nx, ny, nz]",
                                  0),
              0u)
        << parseError(t);
}

TEST(ModelFileSeparatorErrors, SeparatorNeedsItsSectionAndOnlyThen) {
    const std::string missing = withPf("pf_contact:\n  model: separator\n");
    EXPECT_NE(parseError(missing).find("key 'pf_contact.separator': missing required key"), std::string::npos)
        << parseError(missing);
    const std::string stray = withPf("pf_contact:\n  separator: {clearance_mm: 1}\n");
    EXPECT_NE(parseError(stray).find("applies only with 'model: separator'"), std::string::npos) << parseError(stray);
    const std::string bad = withPf("pf_contact:\n  model: springs\n");
    EXPECT_NE(parseError(bad).find("key 'pf_contact.model'"), std::string::npos) << parseError(bad);
    const std::string none = withPf("pf_contact:\n  model: separator\n  separator: {stiffness_N_per_mm_n: 1}\n");
    EXPECT_NE(parseError(none).find("expected exactly one of 'pf_contact.separator.points_mm', 'pf_contact.separator.points_file', "
                                  "'pf_contact.separator.points_from', got none"), std::string::npos) << parseError(none);
}

TEST(ModelFileSeparator, CsvPointsFileRelativeToTheModelFile) {
    const std::string dir = test::scratchDir("separator_csv");
    {
        std::ofstream f(dir + "/trochlea.csv");
        f << "# separator points, femur frame\nx_mm,y_mm,z_mm,nx,ny,nz\n1,2,3,0,0,2\n\n4,5,6,1,0,0\n";
    }
    const std::string t = withPf(
        "pf_contact:\n  model: separator\n  separator: {stiffness_N_per_mm_n: 1, points_file: trochlea.csv}\n");
    const ModelDescription d = parseModel(t, "default.yaml", dir);
    ASSERT_EQ(d.pf_contact.separator.points.size(), 2u);
    EXPECT_NEAR((d.pf_contact.separator.points[0].n_F - Vec3(0, 0, 1)).norm(), 0, 1e-15);
    EXPECT_NEAR((d.pf_contact.separator.points[1].p_F - Vec3(4e-3, 5e-3, 6e-3)).norm(), 0, 1e-15);
}

TEST(ModelFileSeparatorErrors, CsvBadValueNamesFileLineAndColumn) {
    const std::string dir = test::scratchDir("separator_csv_bad");
    const std::string path = dir + "/pts.csv";
    {
        std::ofstream f(path);
        f << "x_mm,y_mm,z_mm,nx,ny,nz\n1,2,3,0,0,1\n# comment\n4,5,6,1,zero,0\n";
    }
    try {
        modelfile::readSeparatorPointsCsv(path);
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), path + ":4: key 'ny': expected a finite number, got 'zero'");
    }
    {
        std::ofstream f(path);
        f << "x,y,z,nx,ny,nz\n1,2,3,0,0,1\n";
    }
    EXPECT_THROW(modelfile::readSeparatorPointsCsv(path), InputError);
    {
        std::ofstream f(path);
        f << "x_mm,y_mm,z_mm,nx,ny,nz\n1,2,3,0,0,0\n";
    }
    try {
        modelfile::readSeparatorPointsCsv(path);
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), path + ":2: key 'nx': expected a nonzero normal (nx, ny, nz), got (0, 0, 0)");
    }
    const std::string t = withPf(
        "pf_contact:\n  model: separator\n  separator: {stiffness_N_per_mm_n: 1, points_file: missing.csv}\n");
    EXPECT_NE(parseError(t, dir).find("separator points file '" + dir + "/missing.csv' does not exist"),
              std::string::npos)
        << parseError(t, dir);
}

TEST(ModelFileMpflGraft, SpringDamperConvertsToSi) {
    const std::string t = defaultModelText() +
                          "mpfl_graft:\n  femoral_point_mm: [-3, 8, -39]\n  attachment: proximal\n"
                          "  stiffness_N_per_mm: 25\n  damping_N_s_per_mm: 0.01\n  fixation_flexion_deg: 60\n"
                          "  pretension_N: 15\n";
    const ModelDescription d = test::parseAsDefault(t);
    ASSERT_TRUE(d.mpfl_graft);
    const MpflGraftDescription& g = *d.mpfl_graft;
    EXPECT_NEAR((g.p_F_femur - Vec3(-3e-3, 8e-3, -39e-3)).norm(), 0, 1e-15);
    EXPECT_FALSE(g.p_P_patella);
    EXPECT_EQ(g.attachment, "proximal");
    EXPECT_EQ(g.law, BundleDescription::Law::SpringDamper);
    EXPECT_DOUBLE_EQ(g.stiffness, 25000);
    EXPECT_DOUBLE_EQ(g.damping, 10);
    EXPECT_NEAR(g.fixation_flexion, SimTK::Pi / 3, 1e-15);
    EXPECT_DOUBLE_EQ(g.pretension_N, 15);
}

TEST(ModelFileMpflGraftErrors, LocatedMessages) {
    const std::string base = defaultModelText() + "mpfl_graft:\n  femoral_point_mm: [-3, 8, -39]\n";
    const std::string both = base + "  attachment: distal\n  patellar_point_mm: [2, 0, -22]\n";
    EXPECT_NE(parseError(both).find("patellar_point_mm, attachment"), std::string::npos) << parseError(both);
    const std::string wrongKey = base + "  attachment: distal\n  law: blankevoort\n  stiffness_N_per_mm: 20\n";
    EXPECT_EQ(parseError(wrongKey), at(wrongKey, "stiffness_N_per_mm: 20", "mpfl_graft.stiffness_N_per_mm") +
                                        "not allowed: a Blankevoort graft takes stiffness_N (N per unit strain)");
    const std::string negative = base + "  attachment: distal\n  pretension_N: -5\n";
    EXPECT_NE(parseError(negative).find(at(negative, "pretension_N: -5", "mpfl_graft.pretension_N")),
              std::string::npos)
        << parseError(negative);
    const std::string third = base + "  attachment: middle\n";
    EXPECT_NE(parseError(third).find("key 'mpfl_graft.attachment'"), std::string::npos) << parseError(third);
}

}  // namespace
}  // namespace trochlea
