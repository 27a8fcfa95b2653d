// The OpenSim importer on a small hand-written model (tests/engine/OsimTestModel.h): each supported element, and
// one malformed file per error case.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "OsimTestModel.h"
#include "TestPaths.h"
#include "engine/Error.h"
#include "engine/ModelLoader.h"
#include "engine/OsimImport.h"

namespace trochlea {
namespace {

using SimTK::Rotation;
using SimTK::Transform;
using SimTK::Vec3;

std::string errorOf(const std::string& dir, const std::string& text) {
    try {
        importOsimModel(test::writeSmallModel(dir, text));
    } catch (const InputError& e) {
        return e.what();
    }
    ADD_FAILURE() << "expected an InputError";
    return "";
}

const BundleDescription& bundle(const ModelDescription& m, const std::string& name) {
    for (const auto& b : m.bundles)
        if (b.name == name) return b;
    throw std::runtime_error("no bundle " + name);
}

TEST(OsimSmallModel, ImportsEachSupportedElement) {
    const std::string dir = test::scratchDir("osim_small");
    const ModelDescription m = importOsimModel(test::writeSmallModel(dir, test::smallOsimText()));
    EXPECT_EQ(m.name, "small");
    ASSERT_EQ(m.bundles.size(), 2u);
    const BundleDescription& pt = bundle(m, "PT1");
    EXPECT_EQ(pt.group, "patellar_tendon");
    EXPECT_DOUBLE_EQ(*pt.slack_length_m, 0.045);
    EXPECT_DOUBLE_EQ(pt.stiffness, 3000);
    EXPECT_DOUBLE_EQ(pt.transition_strain, 0.06);  // OpenSim's defaults
    EXPECT_DOUBLE_EQ(pt.damping, 0.003);
    const BundleDescription& mcl = bundle(m, "MCLs12");
    EXPECT_EQ(mcl.group, "MCLs");
    EXPECT_DOUBLE_EQ(mcl.transition_strain, 0.05);
    EXPECT_DOUBLE_EQ(mcl.damping, 0.01);
    // The femoral point: on femur_implant (0.01, -0.40, 0; rotated 0.1 about Z) -> femur -> the knee's parent
    // frame at (0, -0.42, 0) in the femur.
    const Vec3 p_femur = Transform(Rotation(0.1, SimTK::ZAxis), Vec3(0.01, -0.40, 0)) * Vec3(0, 0, -0.04);
    EXPECT_EQ(mcl.path[0].body, BodyId::Femur);
    EXPECT_LT((mcl.path[0].station_B - (p_femur - Vec3(0, -0.42, 0))).norm(), 1e-12);
    EXPECT_EQ(mcl.path[1].body, BodyId::Tibia);
    EXPECT_LT((mcl.path[1].station_B - Vec3(0, -0.06, -0.04)).norm(), 1e-12);

    ASSERT_EQ(m.muscles.size(), 1u);
    EXPECT_EQ(m.muscles[0].type, "Thelen2003Muscle");
    EXPECT_DOUBLE_EQ(m.muscles[0].tendon_slack_length, 0.13);
    EXPECT_DOUBLE_EQ(m.muscles[0].pennation_angle_at_optimal, 0.05);
    ASSERT_EQ(m.wrap_surfaces.size(), 1u);
    EXPECT_EQ(m.wrap_surfaces[0].kind, WrapSurfaceDescription::Kind::Cylinder);
    EXPECT_LT((m.wrap_surfaces[0].X_BW.p() - Vec3(0.01, 0.01, 0)).norm(), 1e-12);
    EXPECT_TRUE(m.quadriceps.wrap);
    // Quadrant "x": the tendon wraps on the side of the wrap frame's +x axis, whatever way around is shorter.
    EXPECT_LT((m.quadriceps.wrap_side_F - m.wrap_surfaces[0].X_BW.R().x().asVec3()).norm(), 1e-12);
    EXPECT_LT((m.quadriceps.p_F_origin - Vec3(0.03, 0.22, 0.02)).norm(), 1e-12);

    ASSERT_EQ(m.contact_pairs.size(), 1u);
    const ContactPairDescription& c = m.contact_pairs[0];
    EXPECT_TRUE(c.nonlinear);
    EXPECT_FALSE(c.lumped);
    EXPECT_DOUBLE_EQ(c.max_proximity, 0.015);
    EXPECT_EQ(c.casting.body, BodyId::Patella);
    EXPECT_EQ(c.casting.triangles, 2u);
    EXPECT_DOUBLE_EQ(c.casting.material.youngs_modulus_pa, 1e6);  // OpenSim's defaults when absent
    EXPECT_DOUBLE_EQ(c.casting.material.poisson_ratio, 0.5);
    EXPECT_DOUBLE_EQ(c.target.material.youngs_modulus_pa, 5e6);
    EXPECT_DOUBLE_EQ(c.target.thickness, 0.004);
    EXPECT_EQ(m.femoral_component.mesh.kind, MeshSource::Kind::File);
    EXPECT_NE(m.femoral_component.mesh.path.find("Geometry"), std::string::npos);

    // Starting pose: pf coordinates; tibia table from the SpatialTransform (spline translation, constant y).
    EXPECT_NEAR(m.patella_initial.flexion, 0.3, 1e-12);
    EXPECT_LT((m.patella_initial.p_FP - Vec3(0.05, 0.01, 0)).norm(), 1e-12);
    EXPECT_NEAR(m.reference_flexion, 0.2, 1e-12);
    EXPECT_EQ(m.tibia_path.kind, TibiaPath::Kind::Table);
    const TibiaPose& row1 = m.tibia_path.rows[1];  // -5 deg ... rows start at -0.1 rad rounded up to -5 deg
    EXPECT_NEAR(row1.adduction, 0.05, 1e-12);
    EXPECT_NEAR(row1.p_FT[1], -0.01, 1e-12);
    for (const auto& r : m.tibia_path.rows)
        if (std::abs(r.flexion - 1.0) < 1e-9) {
            EXPECT_NEAR(r.p_FT[0], -0.005, 1e-12);  // a spline knot
        }

    ASSERT_TRUE(m.landmarksOf(BodyId::Patella).count("medial_edge"));
    EXPECT_NEAR(m.landmarksOf(BodyId::Patella).at("medial_edge")[2], -0.018, 1e-9);
    EXPECT_NEAR(m.landmarksOf(BodyId::Patella).at("lateral_edge")[2], 0.02, 1e-9);

    bool noted = false, normalised = false;
    for (const auto& n : m.import_notes) {
        noted |= n.find("ExpressionBasedBushingForce 'odd_force'") != std::string::npos;
        normalised |= n.find("'Patella Button.stl' found as") != std::string::npos;
    }
    EXPECT_TRUE(noted) << "the unsupported force is not listed in the notes";
    EXPECT_TRUE(normalised);
}

TEST(OsimSmallModel, MappingFileNamesTheModel) {
    const std::string dir = test::scratchDir("osim_mapping");
    test::writeSmallModel(dir, test::smallOsimText());
    std::ofstream(dir + "/knee.yaml") << "opensim:\n  model: small.osim\n  quadriceps_force_N: 55\n";
    const ModelDescription m = loadAnyModel(dir + "/knee.yaml");
    EXPECT_DOUBLE_EQ(m.quadriceps.force_N, 55);
    std::ofstream(dir + "/bad.yaml") << "opensim:\n  model: small.osim\n  femur: femur_r\n";
    EXPECT_THROW(loadAnyModel(dir + "/bad.yaml"), InputError);
    // A pf_contact section over the imported one: the keys it names change, the others keep the import's values.
    const ModelDescription imported = loadAnyModel(dir + "/knee.yaml");
    std::ofstream(dir + "/dist.yaml") << "opensim:\n  model: small.osim\npf_contact:\n  pressure: distributed\n";
    const ModelDescription d = loadAnyModel(dir + "/dist.yaml");
    EXPECT_TRUE(d.pf_contact.distributed_pressure);
    EXPECT_FALSE(imported.pf_contact.distributed_pressure);
    EXPECT_EQ(d.pf_contact.hunt_crossley_damping, imported.pf_contact.hunt_crossley_damping);
    EXPECT_EQ(d.pf_contact.use_mesh_curvature, imported.pf_contact.use_mesh_curvature);
    std::ofstream(dir + "/badpf.yaml") << "opensim:\n  model: small.osim\npf_contact:\n  pressure: yes\n";
    EXPECT_THROW(loadAnyModel(dir + "/badpf.yaml"), InputError);
}

TEST(OsimSmallModel, MalformedXmlNamesFileAndLine) {
    const std::string dir = test::scratchDir("osim_malformed");
    const std::string text = test::smallOsimText();
    const std::string bad = "<mass>3</mass>";  // the tibia's: the mismatch sits on one line
    const auto line = 1 + std::count(text.begin(), text.begin() + text.find(bad), '\n');
    const std::string msg = errorOf(dir, test::replaced(text, bad, "<mass>3</masss>"));
    EXPECT_NE(msg.find("small.osim:" + std::to_string(line) + ":"), std::string::npos) << msg << " (line " << line << ")";
    EXPECT_NE(msg.find("malformed XML"), std::string::npos) << msg;
}

TEST(OsimSmallModel, MissingMeshFileNamesElementAndFile) {
    const std::string dir = test::scratchDir("osim_nomesh");
    const std::string msg = errorOf(dir, test::replaced(test::smallOsimText(), "femur.stl", "nowhere.stl"));
    EXPECT_NE(msg.find("Smith2018ContactMesh 'femur_implant'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("nowhere.stl"), std::string::npos) << msg;
    EXPECT_NE(msg.find("small.osim:"), std::string::npos) << msg;
}

TEST(OsimSmallModel, UnsupportedKneeJointType) {
    const std::string dir = test::scratchDir("osim_balljoint");
    std::string text = test::replaced(test::smallOsimText(), "<CustomJoint name=\"knee_r\">", "<BallJoint name=\"knee_r\">");
    text = test::replaced(text, "</CustomJoint>", "</BallJoint>");
    const std::string msg = errorOf(dir, text);
    EXPECT_NE(msg.find("BallJoint"), std::string::npos) << msg;
    EXPECT_NE(msg.find("knee_r"), std::string::npos) << msg;
}

TEST(OsimSmallModel, UnknownLengthUnit) {
    const std::string dir = test::scratchDir("osim_unit");
    const std::string msg =
        errorOf(dir, test::replaced(test::smallOsimText(), "<length_units>meters", "<length_units>mm"));
    EXPECT_NE(msg.find("length_units"), std::string::npos) << msg;
    EXPECT_NE(msg.find("'mm'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("small.osim:6:"), std::string::npos) << msg;
}

TEST(OsimSmallModel, BadNumberAndMissingBody) {
    const std::string dir = test::scratchDir("osim_badnumber");
    std::string msg = errorOf(dir, test::replaced(test::smallOsimText(), "<slack_length>0.045", "<slack_length>long"));
    EXPECT_NE(msg.find("Blankevoort1991Ligament 'PT1' > slack_length"), std::string::npos) << msg;
    msg = errorOf(dir, test::replaced(test::smallOsimText(), "<Body name=\"patella_r\">", "<Body name=\"kneecap\">"));
    EXPECT_NE(msg.find("patella_r"), std::string::npos) << msg;
}

}  // namespace
}  // namespace trochlea
