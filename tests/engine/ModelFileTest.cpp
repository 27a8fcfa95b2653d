// The model-file reader on the default model: values converted to SI, and one located message per kind of bad
// input.
#include <filesystem>
#include <fstream>

#include "ModelFileTestUtil.h"
#include "engine/Units.h"

namespace trochlea {
namespace {

using test::defaultModelText;
using test::editedDefault;
using test::parseAsDefault;
using test::parseError;
using units::deg;

void expectVec(const Vec3& actual, double x, double y, double z) {
    EXPECT_DOUBLE_EQ(actual[0], x);
    EXPECT_DOUBLE_EQ(actual[1], y);
    EXPECT_DOUBLE_EQ(actual[2], z);
}

TEST(ModelFile, DefaultModelParsesToSi) {
    const ModelDescription m = loadModelFile(test::defaultModelDir() + "/default.yaml");
    EXPECT_EQ(m.name, "built-in TKA knee (right)");
    EXPECT_EQ(m.side, Side::Right);
    expectVec(m.gravity_F, 0, -9.81, 0);
    EXPECT_DOUBLE_EQ(m.tibia.mass_kg, 3.5);
    expectVec(m.tibia.p_BCom, 0, -0.18, 0);
    expectVec(m.tibia.inertia_Bcom_kgm2, 0.045, 0.0035, 0.045);
    expectVec(m.patella.inertia_Bcom_kgm2, 6e-6, 4e-6, 6e-6);
    expectVec(m.landmarksOf(BodyId::Patella).at("medial_edge"), 0.002, 0, -0.022);
    expectVec(m.landmarksOf(BodyId::Femur).at("schoettle_point"), -0.003, 0.008, -0.039);
    EXPECT_EQ(m.landmarksOf(BodyId::Femur).size(), 4u);
    EXPECT_EQ(m.tibia_path.kind, TibiaPath::Kind::Axis);
    expectVec(m.tibia_path.p_FT_at_zero, 0, -0.0202, 0);
    expectVec(m.patella_initial.p_FP, 0.048, 0.022, 0);

    ASSERT_TRUE(m.femoral_component.builtin);
    EXPECT_EQ(m.femoral_component.mesh.kind, MeshSource::Kind::Builtin);
    EXPECT_DOUBLE_EQ(m.femoral_component.builtin->posterior_radius, 0.020);
    EXPECT_DOUBLE_EQ(m.femoral_component.builtin->sulcus_angle, 140 * SimTK::Pi / 180);
    EXPECT_DOUBLE_EQ(m.femoral_component.builtin->distal_posterior_transition, 10 * SimTK::Pi / 180);  // default
    EXPECT_EQ(m.femoral_component.builtin->sagittal_divisions, 200);
    EXPECT_DOUBLE_EQ(m.femoral_component.material.youngs_modulus_pa, 193e9);
    EXPECT_DOUBLE_EQ(m.femoral_component.material.poisson_ratio, 0.29);
    ASSERT_TRUE(m.tibial_insert.builtin);
    EXPECT_DOUBLE_EQ(m.tibial_insert.builtin->width, 0.072);
    ASSERT_TRUE(m.patellar_button.builtin);
    EXPECT_DOUBLE_EQ(m.patellar_button.builtin->base_diameter, 0.035);
    EXPECT_DOUBLE_EQ(m.patellar_button.builtin->base_thickness, 0.002);
    EXPECT_DOUBLE_EQ(m.patellar_button.material.youngs_modulus_pa, 550e6);

    EXPECT_DOUBLE_EQ(m.pf_contact.hunt_crossley_damping, 0.5);
    EXPECT_TRUE(m.pf_contact.use_mesh_curvature);
    EXPECT_DOUBLE_EQ(m.quadriceps.force_N, 40);
    EXPECT_EQ(m.quadriceps.line, QuadricepsLoad::Line::TowardFemurPoint);
    expectVec(m.quadriceps.p_F_origin, 0.020, 0.250, 0);
    EXPECT_TRUE(m.quadriceps.wrap);
    EXPECT_DOUBLE_EQ(m.quadriceps.wrap_radius, 0.034);

    ASSERT_EQ(m.bundles.size(), 21u);  // 9 patellofemoral, 12 tibiofemoral
    const BundleDescription& pt = m.bundles[0];
    EXPECT_EQ(pt.name, "PT_medial");
    EXPECT_EQ(pt.group, "patellar_tendon");
    EXPECT_EQ(pt.law, BundleDescription::Law::Blankevoort);
    EXPECT_DOUBLE_EQ(pt.stiffness, 30000);
    ASSERT_TRUE(pt.reference_strain);
    EXPECT_DOUBLE_EQ(*pt.reference_strain, 0.01);
    EXPECT_FALSE(pt.slack_length_m);
    EXPECT_DOUBLE_EQ(pt.transition_strain, 0.06);
    EXPECT_DOUBLE_EQ(pt.damping, 0.003);
    ASSERT_EQ(pt.path.size(), 2u);
    EXPECT_EQ(pt.path[0].body, BodyId::Patella);
    EXPECT_EQ(pt.path[1].body, BodyId::Tibia);
    expectVec(pt.path[0].station_B, 0.005, -0.020, -0.008);
    EXPECT_DOUBLE_EQ(*m.bundles[3].reference_strain, 0.02);

    EXPECT_DOUBLE_EQ(m.sweep.flexion_from, 0);
    EXPECT_DOUBLE_EQ(m.sweep.flexion_to, 120 * SimTK::Pi / 180);
    EXPECT_DOUBLE_EQ(m.sweep.flexion_step, SimTK::Pi / 180);
    EXPECT_NE(m.source_file.find("default.yaml"), std::string::npos);
}

TEST(ModelFile, PlacementsAndAnglesConvertToSi) {
    std::string t = editedDefault("  thickness_mm: 0\n", "  thickness_mm: 2\n");
    t.replace(t.find("\n  tilt_deg: 0\n"), 15, "\n  tilt_deg: 5\n");
    t.replace(t.find("    spin_deg: 0\n"), 16, "    spin_deg: -3\n");
    t.replace(t.find("  internal_external_deg: 0\n"), 27, "  internal_external_deg: 4\n");
    const ModelDescription m = parseAsDefault(t);
    EXPECT_DOUBLE_EQ(m.patellar_button.placement.thickness, 0.002);
    EXPECT_DOUBLE_EQ(m.patellar_button.placement.tilt, deg(5));
    EXPECT_DOUBLE_EQ(m.patella_initial.spin, deg(-3));
    EXPECT_DOUBLE_EQ(m.femoral_component.placement.internal_external, deg(4));
    EXPECT_DOUBLE_EQ(m.tibial_insert.placement.posterior_slope, 0);
}

TEST(ModelFile, SpringDamperLawAndSlackLength) {
    const auto m = parseAsDefault(
        editedDefault("law: blankevoort, stiffness_N: 2000, reference_strain: 0.01,\n     path: [{body: femur, "
                      "point_mm: [0, 4, 39]}",
                      "law: spring_damper, stiffness_N_per_mm: 50, damping_Ns_per_mm: 0.2, slack_length_mm: 30,\n"
                      "     path: [{body: femur, point_mm: [0, 4, 39]}"));
    const BundleDescription& b = m.bundles[6];
    EXPECT_EQ(b.name, "LPFL_proximal");
    EXPECT_EQ(b.law, BundleDescription::Law::SpringDamper);
    EXPECT_DOUBLE_EQ(b.stiffness, 50000);
    EXPECT_DOUBLE_EQ(b.damping, 200);
    ASSERT_TRUE(b.slack_length_m);
    EXPECT_DOUBLE_EQ(*b.slack_length_m, 0.030);
    EXPECT_FALSE(b.reference_strain);
}

TEST(ModelFile, QuadricepsDirectionIsNormalised) {
    const auto m = parseAsDefault(editedDefault("toward_femur_point_mm: [20, 250, 0]", "direction: [0, 3, 4]"));
    EXPECT_EQ(m.quadriceps.line, QuadricepsLoad::Line::FixedDirection);
    expectVec(m.quadriceps.direction_F, 0, 0.6, 0.8);
}

const char* const kAxisBlock = "  axis:\n    point_mm: [0, 0, 0]\n    tibia_origin_at_zero_mm: [0, -20.2, 0]\n";

TEST(ModelFile, TibiaPathTable) {
    const auto m = parseAsDefault(editedDefault(
        kAxisBlock, "  table:\n    rows:\n      - [0, 0, 0, 0, -24, 0]\n      - [120, 2, 10, -5, -20, 1]\n"));
    ASSERT_EQ(m.tibia_path.kind, TibiaPath::Kind::Table);
    ASSERT_EQ(m.tibia_path.rows.size(), 2u);
    EXPECT_DOUBLE_EQ(m.tibia_path.rows[1].flexion, deg(120));
    EXPECT_DOUBLE_EQ(m.tibia_path.rows[1].internal_rotation, deg(10));
    expectVec(m.tibia_path.rows[1].p_FT, -0.005, -0.020, 0.001);
}

TEST(ModelFile, MeshComponentsResolveRelativePathsAndPlacingFrame) {
    const std::string dir = test::scratchDir("model_file_mesh");
    std::ofstream(dir + "/insert.stl") << "solid x\nendsolid x\n";
    std::ofstream(dir + "/femoral.obj") << "v 0 0 0\n";
    std::string t =
        editedDefault("  builtin: {}\n",
                      "  mesh: {file: insert.stl, unit: m, origin_mm: [1, 2, 3], rotation_deg: [0, 0, 90]}\n");
    const std::string fem_builtin =
        t.substr(t.find("  builtin:\n    posterior_radius_mm"),
                 t.find("  varus_valgus_deg: 0\n  internal") - t.find("  builtin:\n    posterior_radius_mm"));
    t.replace(
        t.find(fem_builtin), fem_builtin.size(),
        "  mesh: {file: " + dir + "/femoral.obj, unit: mm}\n  trochlear_sulcus_mm: [[0, 30, 0], [-10, 0, 1]]\n");
    const ModelDescription m = parseModel(t, "knee.yaml", dir);
    EXPECT_EQ(m.tibial_insert.mesh.kind, MeshSource::Kind::File);
    EXPECT_FALSE(m.tibial_insert.builtin);
    EXPECT_EQ(m.tibial_insert.mesh.path, std::filesystem::path(dir + "/insert.stl").lexically_normal().string());
    EXPECT_DOUBLE_EQ(m.tibial_insert.mesh.unit_to_m, 1.0);
    expectVec(m.tibial_insert.mesh.X_BM.p(), 0.001, 0.002, 0.003);
    const Vec3 x_in_B = m.tibial_insert.mesh.X_BM.R() * Vec3(1, 0, 0);  // 90 deg about Z takes X to Y
    EXPECT_NEAR(x_in_B[0], 0, 1e-15);
    EXPECT_NEAR(x_in_B[1], 1, 1e-15);
    EXPECT_DOUBLE_EQ(m.femoral_component.mesh.unit_to_m, 1e-3);
    ASSERT_EQ(m.femoral_component.trochlear_sulcus_M.size(), 2u);
    expectVec(m.femoral_component.trochlear_sulcus_M[1], -0.010, 0, 0.001);
}

// ---- one located message per kind of bad input ----------------------------------------------------------------

TEST(ModelFileErrors, WrongTypeMatchesTheDocumentedMessage) {
    EXPECT_EQ(parseError(editedDefault("thickness_mm: 0", "thickness_mm: thick")),
              "default.yaml:74: key 'patellar_button.thickness_mm': expected a number in mm, got 'thick'");
}

TEST(ModelFileErrors, QuotedNumberIsText) {
    EXPECT_EQ(parseError(editedDefault("thickness_mm: 0", "thickness_mm: \"2\"")),
              "default.yaml:74: key 'patellar_button.thickness_mm': expected a number in mm, got the string '2'");
}

TEST(ModelFileErrors, UnknownKeyListsAllowedKeys) {
    const std::string e =
        parseError(editedDefault("  thickness_mm: 0\n", "  thickness_mm: 0\n  thikness_mm: 2\n"));
    EXPECT_EQ(e.rfind("default.yaml:75: key 'patellar_button.thikness_mm': unknown key; allowed in "
                      "'patellar_button': builtin, mesh, base_centre_mm, thickness_mm, superior_inferior_mm, ",
                      0),
              0u)
        << e;
    EXPECT_NE(e.find("flexion_deg, material"), std::string::npos) << e;
}

TEST(ModelFileErrors, UnknownTopLevelKey) {
    const std::string e = parseError(editedDefault("side: right\n", "side: right\nsid: left\n"));
    EXPECT_EQ(e.rfind("default.yaml:9: key 'sid': unknown key; allowed at the top level: name, side, gravity", 0),
              0u)
        << e;
}

TEST(ModelFileErrors, MissingRequiredKey) {
    EXPECT_EQ(parseError(editedDefault("    mass_kg: 3.5\n", "")),
              "default.yaml:12: key 'bodies.tibia.mass_kg': missing required key (expected a number > 0 in kg)");
    const std::string t = defaultModelText();
    EXPECT_EQ(parseError(t.substr(0, t.find("\nactivity:") + 1)),
              "default.yaml:7: key 'activity': missing required key (expected a mapping of keys)");
}

TEST(ModelFileErrors, ScalarForVectorAndTwoVector) {
    EXPECT_EQ(parseError(editedDefault("com_mm: [0, -180, 0]", "com_mm: 5")),
              "default.yaml:14: key 'bodies.tibia.com_mm': expected [x, y, z]: three numbers in mm, got '5'");
    EXPECT_EQ(
        parseError(editedDefault("position_mm: [48, 22, 0]", "position_mm: [48, 22]")),
        "default.yaml:47: key 'reference_pose.patella.position_mm': expected [x, y, z]: three numbers in mm, "
        "got a sequence of 2 items");
}

TEST(ModelFileErrors, NanAndInfAreRejected) {
    EXPECT_EQ(parseError(editedDefault("mass_kg: 0.035", "mass_kg: .nan")),
              "default.yaml:19: key 'bodies.patella.mass_kg': expected a finite number > 0 in kg, got '.nan'");
    EXPECT_EQ(parseError(editedDefault("com_mm: [6, 0, 0]", "com_mm: [6, .inf, 0]")),
              "default.yaml:20: key 'bodies.patella.com_mm[1]': expected a finite number in mm, got '.inf'");
    EXPECT_EQ(parseError(editedDefault("force_N: 40", "force_N: -.Inf")),
              "default.yaml:87: key 'quadriceps.force_N': expected a finite number >= 0 in N, got '-.Inf'");
    EXPECT_EQ(parseError(editedDefault("force_N: 40", "force_N: 1e400")),
              "default.yaml:87: key 'quadriceps.force_N': expected a number >= 0 in N, got '1e400'");
}

TEST(ModelFileErrors, NegativeStiffness) {
    EXPECT_EQ(parseError(editedDefault("stiffness_N: 2500", "stiffness_N: -2500")),
              "default.yaml:103: key 'ligaments[3].stiffness_N': expected a number > 0 in N per unit strain, got "
              "'-2500'");
}

TEST(ModelFileErrors, ZeroRadius) {
    EXPECT_EQ(parseError(editedDefault("radius_mm: 34", "radius_mm: 0")),
              "default.yaml:93: key 'quadriceps.wrap_cylinder.radius_mm': expected a number > 0 in mm, got '0'");
}

TEST(ModelFileErrors, PoissonHalfIsRejected) {
    EXPECT_EQ(
        parseError(editedDefault("poisson_ratio: 0.29", "poisson_ratio: 0.5")),
        "default.yaml:61: key 'femoral_component.material.poisson_ratio': expected a number in [0, 0.5), got "
        "'0.5'");
}

TEST(ModelFileErrors, DuplicateLigamentName) {
    EXPECT_EQ(parseError(editedDefault("name: MPFL_central", "name: MPFL_proximal")),
              "default.yaml:105: key 'ligaments[4].name': duplicate ligament name 'MPFL_proximal' (first used by "
              "ligaments[3])");
}

TEST(ModelFileErrors, BadBodyName) {
    EXPECT_EQ(parseError(editedDefault("{body: tibia, point_mm: [32, -22, 4]}",
                                       "{body: fibula, point_mm: [32, -22, 4]}")),
              "default.yaml:100: key 'ligaments[1].path[1].body': expected one of femur, tibia, patella, got "
              "'fibula'");
}

TEST(ModelFileErrors, BadEnum) {
    EXPECT_EQ(parseError(editedDefault("side: right", "side: up")),
              "default.yaml:8: key 'side': expected one of right, left, got 'up'");
    EXPECT_EQ(parseError(editedDefault("type: sweep", "type: lunge")),
              "default.yaml:159: key 'activity.type': expected one of sweep, passive-flexion, seated-extension, squat, "
              "got 'lunge'");
}

TEST(ModelFileErrors, UnsortedTable) {
    EXPECT_EQ(parseError(editedDefault(kAxisBlock,
                                       "  table:\n    rows:\n      - [0, 0, 0, 0, -24, 0]\n"
                                       "      - [60, 0, 0, 0, -24, 0]\n      - [30, 0, 0, 0, -24, 0]\n")),
              "default.yaml:40: key 'tibia_path.table.rows[2]': flexion 30 deg is not greater than the previous "
              "row's 60 deg: rows must be sorted by strictly increasing flexion");
}

TEST(ModelFileErrors, TableMustCoverTheSweep) {
    EXPECT_EQ(parseError(editedDefault(kAxisBlock,
                                       "  table:\n    rows: [[0, 0, 0, 0, -24, 0], [90, 0, 0, 0, -24, 0]]\n")),
              "default.yaml:159: key 'activity.flexion_deg.to': flexion 120 deg lies outside the tibia_path table "
              "(0 to 90 deg)");
}

TEST(ModelFileErrors, MissingMeshFile) {
    const std::string base = test::defaultModelDir();
    EXPECT_EQ(parseError(editedDefault("  builtin: {}\n", "  mesh: {file: no_such_insert.stl, unit: mm}\n")),
              "default.yaml:64: key 'tibial_insert.mesh.file': mesh file '" +
                  std::filesystem::path(base + "/no_such_insert.stl").lexically_normal().string() +
                  "' does not exist");
}

TEST(ModelFileErrors, BothBuiltinAndMesh) {
    EXPECT_EQ(
        parseError(editedDefault("  varus_valgus_deg: 0\n  internal",
                                 "  mesh: {file: femoral.stl, unit: mm}\n  varus_valgus_deg: 0\n  internal")),
        "default.yaml:59: key 'femoral_component.mesh': give only one of builtin, mesh, not both builtin and "
        "mesh");
    EXPECT_EQ(parseError(editedDefault("  builtin: {}\n", "")),
              "default.yaml:63: key 'tibial_insert': expected exactly one of 'tibial_insert.builtin', "
              "'tibial_insert.mesh', got none");
}

TEST(ModelFileErrors, YamlSyntaxError) {
    EXPECT_EQ(parseError(editedDefault("  thickness_mm: 0\n", "  thickness_mm: 0: 1\n")),
              "default.yaml:74: YAML syntax error: illegal map value");
    EXPECT_EQ(parseError(editedDefault("tubercle: [32, -22, 4]", "tubercle: [32, -22, 4]]")),
              "default.yaml:17: YAML syntax error: illegal flow end");
}

TEST(ModelFileErrors, MissingModelFile) {
    try {
        loadModelFile("/no/such/dir/knee.yaml");
        ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
        EXPECT_STREQ(e.what(), "/no/such/dir/knee.yaml: model file does not exist");
    }
    try {
        loadModelFile(test::defaultModelDir());
        ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), test::defaultModelDir() + ": expected a model file, got a directory");
    }
}

TEST(ModelFileErrors, DuplicateKeyAndEmptyDocument) {
    EXPECT_EQ(parseError(editedDefault("\n  tilt_deg: 0\n", "\n  tilt_deg: 0\n  tilt_deg: 3\n")),
              "default.yaml:78: key 'patellar_button.tilt_deg': duplicate key");
    EXPECT_EQ(parseError(""), "default.yaml:1: expected a mapping of keys, got nothing");
    EXPECT_EQ(parseError("name: a\n---\nname: b\n"), "default.yaml:3: expected one YAML document, found 2");
}

TEST(ModelFileErrors, BodyChecks) {
    EXPECT_EQ(parseError(editedDefault("inertia_kg_mm2: [6, 4, 6]", "inertia_kg_mm2: [6, 1, 20]")),
              "default.yaml:21: key 'bodies.patella.inertia_kg_mm2': principal moments [6, 1, 20] kg mm^2 violate "
              "the triangle inequality: each must be at most the sum of the others");
    EXPECT_EQ(parseError(editedDefault("inertia_kg_mm2: [6, 4, 6]", "inertia_kg_mm2: [6, 0, 6]")),
              "default.yaml:21: key 'bodies.patella.inertia_kg_mm2': expected three positive principal moments in "
              "kg mm^2, got 0 at [1]");
    EXPECT_EQ(parseError(editedDefault("      medial_edge: [2, 0, -22]\n", "")),
              "default.yaml:22: key 'bodies.patella.landmarks.medial_edge': missing required landmark (expected "
              "[x, y, z]: three numbers in mm; the bisect offset index needs the patella's medial_edge and "
              "lateral_edge)");
    EXPECT_EQ(
        parseError(editedDefault("  femur:\n    landmarks:\n", "  femur:\n    mass_kg: 9\n    landmarks:\n")),
        "default.yaml:28: key 'bodies.femur.mass_kg': not allowed: the femur is fixed to ground and takes "
        "only landmarks");
}

TEST(ModelFileErrors, LigamentChecks) {
    EXPECT_EQ(parseError(editedDefault("reference_strain: 0.02,", "reference_strain: 0.02, slack_length_mm: 30,")),
              "default.yaml:103: key 'ligaments[3].reference_strain': give only one of slack_length_mm, "
              "reference_strain, not both slack_length_mm and reference_strain");
    EXPECT_EQ(parseError(editedDefault("stiffness_N: 2500, reference_strain: 0.02,", "stiffness_N: 2500,")),
              "default.yaml:103: key 'ligaments[3]': expected exactly one of 'ligaments[3].slack_length_mm', "
              "'ligaments[3].reference_strain', got none");
    EXPECT_EQ(parseError(editedDefault("reference_strain: 0.02,", "reference_strain: -1,")),
              "default.yaml:103: key 'ligaments[3].reference_strain': expected a number > -1, got '-1'");
    EXPECT_EQ(
        parseError(editedDefault("law: blankevoort, stiffness_N: 2500", "law: spring_damper, stiffness_N: 2500")),
        "default.yaml:103: key 'ligaments[3].stiffness_N': not allowed: law spring_damper takes "
        "stiffness_N_per_mm and damping_Ns_per_mm");
    EXPECT_EQ(parseError(editedDefault("{body: tibia, point_mm: [32, -22, -4]}",
                                       "{body: patella, point_mm: [5, -20, -8]}")),
              "default.yaml:98: key 'ligaments[0].path[1]': point [5, -20, -8] mm on the patella repeats the "
              "previous point: consecutive points on the same body must be distinct");
    EXPECT_EQ(parseError(editedDefault("{body: tibia, point_mm: [32, -22, -4]}",
                                       "{body: patella, point_mm: [6, -20, -8]}")),
              "default.yaml:98: key 'ligaments[0].path': all points are on the patella: a path must join at least "
              "two bodies");
    EXPECT_EQ(
        parseError(editedDefault("path: [{body: patella, point_mm: [5, -20, -8]}, ", "path: [")),
        "default.yaml:98: key 'ligaments[0].path': expected a sequence of at least 2 items, got a sequence of "
        "1 item");
}

TEST(ModelFileErrors, QuadricepsAndActivityChecks) {
    EXPECT_EQ(
        parseError(editedDefault("toward_femur_point_mm: [20, 250, 0]", "direction: [0, 0, 0]")),
        "default.yaml:89: key 'quadriceps.direction': expected a nonzero direction [x, y, z], got a sequence "
        "of 3 items of length 0");
    EXPECT_EQ(
        parseError(
            editedDefault("  insertion_mm: [8, 21, 0]", "  direction: [0, 1, 0]\n  insertion_mm: [8, 21, 0]")),
        "default.yaml:88: key 'quadriceps.direction': give only one of toward_femur_point_mm, direction, not "
        "both toward_femur_point_mm and direction");
    EXPECT_EQ(parseError(editedDefault("step: 1}", "step: 0}")),
              "default.yaml:160: key 'activity.flexion_deg.step': expected a number > 0 in deg, got '0'");
    EXPECT_EQ(
        parseError(editedDefault("to: 120", "to: -10")),
        "default.yaml:160: key 'activity.flexion_deg.to': expected a number greater than from (0) in deg, got "
        "'-10'");
}

TEST(ModelFileErrors, BuiltinOnlyOptions) {
    EXPECT_EQ(parseError(editedDefault(
                  "  varus_valgus_deg: 0\n  internal",
                  "  trochlear_sulcus_mm: [[0, 0, 0], [1, 1, 1]]\n  varus_valgus_deg: 0\n  internal")),
              "default.yaml:59: key 'femoral_component.trochlear_sulcus_mm': not allowed: the built-in component "
              "generates its own sulcus line; give trochlear_sulcus_mm only with 'mesh'");
    EXPECT_EQ(
        parseError(editedDefault("dome_height_mm: 8", "dome_height_mm: 18")),
        "default.yaml:71: key 'patellar_button.builtin.dome_height_mm': must be at most the base radius (17.5 "
        "mm): the dome is a spherical cap no taller than a hemisphere");
    EXPECT_EQ(
        parseError(editedDefault("  builtin: {}\n", "  builtin: {divisions: 2.5}\n")),
        "default.yaml:64: key 'tibial_insert.builtin.divisions': expected an integer in [4, 4096], got '2.5'");
}

}  // namespace
}  // namespace trochlea
