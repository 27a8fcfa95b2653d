// Import of the shared DM TKA model (skipped when ../shared is absent). Expected values are read from DM.osim
// and the STL files here in the test, independently of the importer; no numbers of the model are copied.
#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "TestPaths.h"
#include "engine/OsimImport.h"

namespace trochlea {
namespace {

using SimTK::Rotation;
using SimTK::Transform;
using SimTK::Vec3;

struct Dm {
    std::string dir, osim;
    tinyxml2::XMLDocument xml;
    ModelDescription model;
};

Dm* dm() {
    static Dm* d = [] {
        auto* x = new Dm;
        x->dir = test::dmGeometryDir();
        if (x->dir.empty()) return x;
        x->osim = x->dir + "/DM.osim";
        x->xml.LoadFile(x->osim.c_str());
        x->model = importOsimModel(x->osim);
        return x;
    }();
    return d;
}

#define REQUIRE_DM()                                                                               \
    if (dm()->dir.empty()) GTEST_SKIP() << "shared DM folder (../shared/geometry/grand-challenge-dm) is absent"

// The element <TAG name="NAME"> anywhere in the document.
const tinyxml2::XMLElement* find(const tinyxml2::XMLElement* e, const char* tag, const std::string& name) {
    for (const tinyxml2::XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
        if (std::string(c->Name()) == tag && c->Attribute("name", name.c_str())) return c;
        if (const auto* f = find(c, tag, name)) return f;
    }
    return nullptr;
}
const tinyxml2::XMLElement* find(const char* tag, const std::string& name) {
    const auto* e = find(dm()->xml.RootElement(), tag, name);
    EXPECT_NE(e, nullptr) << tag << " " << name;
    return e;
}
double numberIn(const tinyxml2::XMLElement* e, const char* child) {
    return std::stod(e->FirstChildElement(child)->GetText());
}
Vec3 vecIn(const tinyxml2::XMLElement* e, const char* child) {
    std::istringstream in(e->FirstChildElement(child)->GetText());
    Vec3 v;
    in >> v[0] >> v[1] >> v[2];
    return v;
}
// An offset frame element -> its transform in its parent (body-fixed X-Y-Z orientation).
Transform offset(const tinyxml2::XMLElement* f) {
    Rotation R;
    R.setRotationToBodyFixedXYZ(vecIn(f, "orientation"));
    return Transform(R, vecIn(f, "translation"));
}
double coordinateDefault(const std::string& name) { return numberIn(find("Coordinate", name), "default_value"); }
// The knee joint's femoral frame in femur_r, from the XML.
Transform X_femur_F() { return offset(find("CustomJoint", "knee_r")->FirstChildElement("frames")->FirstChildElement()); }

TEST(OsimDm, BundleCountsPerGroupMatchTheFile) {
    REQUIRE_DM();
    const ModelDescription& m = dm()->model;
    std::map<std::string, int> groups;
    for (const auto& b : m.bundles) ++groups[b.group];
    int inFile = 0;
    std::map<std::string, int> prefixes;  // counted here from the XML's names
    const auto* forces = find(dm()->xml.RootElement(), "ForceSet", "forceset")->FirstChildElement("objects");
    for (const auto* f = forces->FirstChildElement("Blankevoort1991Ligament"); f;
         f = f->NextSiblingElement("Blankevoort1991Ligament")) {
        ++inFile;
        std::string n = f->Attribute("name");
        while (!n.empty() && std::isdigit(static_cast<unsigned char>(n.back()))) n.pop_back();
        ++prefixes[n];
    }
    EXPECT_EQ(inFile, 149);
    EXPECT_EQ(static_cast<int>(m.bundles.size()), inFile);
    EXPECT_EQ(groups["patellar_tendon"], 30);
    EXPECT_EQ(groups["MPFL"], 15);
    EXPECT_EQ(groups["LPFL"], 15);
    EXPECT_EQ(groups["patellar_tendon"], prefixes["PT"]);
    EXPECT_EQ(groups["MPFL"], prefixes["mPFL"]);
    EXPECT_EQ(groups["MCLs"], prefixes["MCLs"]);
    EXPECT_EQ(groups["ITB"], 1);
}

TEST(OsimDm, LigamentSlackLengthAndStiffnessAsInTheFile) {
    REQUIRE_DM();
    for (const std::string name : {"PT7", "mPFL3", "MCLs12"}) {
        const auto* e = find("Blankevoort1991Ligament", name);
        const BundleDescription* b = nullptr;
        for (const auto& x : dm()->model.bundles)
            if (x.name == name) b = &x;
        ASSERT_NE(b, nullptr) << name;
        EXPECT_DOUBLE_EQ(*b->slack_length_m, numberIn(e, "slack_length")) << name;
        EXPECT_DOUBLE_EQ(b->stiffness, numberIn(e, "linear_stiffness")) << name;
        EXPECT_DOUBLE_EQ(b->transition_strain, 0.06);
        EXPECT_DOUBLE_EQ(b->damping, 0.003);
    }
}

// A patellar tendon bundle's length in the default pose: the engine's stations placed by its pose description
// (Z-X-Y body-fixed, DESIGN.md section 4) vs the XML's points placed through the XML's frames and coordinates.
TEST(OsimDm, PatellarTendonLengthInTheDefaultPose) {
    REQUIRE_DM();
    const ModelDescription& m = dm()->model;
    const BundleDescription* b = nullptr;
    for (const auto& x : m.bundles)
        if (x.name == "PT5") b = &x;
    ASSERT_NE(b, nullptr);
    auto zxy = [](double z, double x, double y) {
        return Rotation(z, SimTK::ZAxis) * Rotation(x, SimTK::XAxis) * Rotation(y, SimTK::YAxis);
    };
    // Engine side: the reference tibia pose (table row at the reference flexion) and the initial patella pose.
    const TibiaPose* t = &m.tibia_path.rows.front();
    for (const auto& r : m.tibia_path.rows)
        if (std::abs(r.flexion - m.reference_flexion) < std::abs(t->flexion - m.reference_flexion)) t = &r;
    const PatellaPose& p = m.patella_initial;
    const Transform X_FT(zxy(-t->flexion, t->adduction, t->internal_rotation), t->p_FT);
    const Transform X_FP(zxy(-p.flexion, -p.spin, -p.tilt), p.p_FP);
    double engine = 0;
    for (std::size_t i = 1; i < b->path.size(); ++i) {
        auto at = [&](const PathPoint& q) {
            return q.body == BodyId::Femur ? q.station_B : (q.body == BodyId::Tibia ? X_FT : X_FP) * q.station_B;
        };
        engine += (at(b->path[i]) - at(b->path[i - 1])).norm();
    }
    // XML side (tibia at the default knee_flex_r: close to the reference row, checked below).
    const Transform X_FT_xml(zxy(-coordinateDefault("knee_flex_r"), coordinateDefault("knee_add_r"),
                                 coordinateDefault("knee_rot_r")),
                             Vec3(coordinateDefault("knee_tx_r"), coordinateDefault("knee_ty_r"),
                                  coordinateDefault("knee_tz_r")));
    const Transform X_FP_xml(zxy(-coordinateDefault("pf_flex_r"), coordinateDefault("pf_rot_r"),
                                 coordinateDefault("pf_tilt_r")),
                             Vec3(coordinateDefault("pf_tx_r"), coordinateDefault("pf_ty_r"),
                                  coordinateDefault("pf_tz_r")));
    std::vector<Vec3> pts;
    const auto* set = find("Blankevoort1991Ligament", "PT5")->FirstChildElement("GeometryPath")
                          ->FirstChildElement("PathPointSet")->FirstChildElement("objects");
    for (const auto* q = set->FirstChildElement("PathPoint"); q; q = q->NextSiblingElement("PathPoint")) {
        const std::string frame = q->FirstChildElement("socket_parent_frame")->GetText();
        const Vec3 loc = vecIn(q, "location");
        pts.push_back(frame == "/bodyset/tibia_r" ? X_FT_xml * loc : frame == "/bodyset/patella_r" ? X_FP_xml * loc
                                                                                                  : Vec3(NAN));
    }
    double xml = 0;
    for (std::size_t i = 1; i < pts.size(); ++i) xml += (pts[i] - pts[i - 1]).norm();
    EXPECT_NEAR(std::abs(t->flexion - coordinateDefault("knee_flex_r")), 0, 0.6 * SimTK::Pi / 180);
    EXPECT_NEAR(engine, xml, 2e-4) << "PT5 length: engine " << engine << " m, XML " << xml << " m";
    EXPECT_GT(xml, 0.02);
}

TEST(OsimDm, FemoralMeshVertexLandsWhereTheFrameChainPutsIt) {
    REQUIRE_DM();
    const MeshSource& mesh = dm()->model.femoral_component.mesh;
    std::ifstream in(mesh.path, std::ios::binary);
    char header[84 + 50];
    in.read(header, sizeof header);
    float v[3];
    std::memcpy(v, header + 84 + 12, 12);  // first vertex of the first triangle
    const Vec3 v_M(v[0], v[1], v[2]);
    const Transform X_femur_implant = offset(find("PhysicalOffsetFrame", "femur_implant"));
    const Vec3 expected = ~X_femur_F() * (X_femur_implant * v_M);
    EXPECT_LT((mesh.X_BM * (v_M * mesh.unit_to_m) - expected).norm(), 1e-12);
    EXPECT_EQ(mesh.kind, MeshSource::Kind::File);
}

TEST(OsimDm, MuscleParametersAsInTheFile) {
    REQUIRE_DM();
    const auto* e = find("Millard2012EquilibriumMuscle", "vasint_r");
    const MuscleDescription* mu = nullptr;
    for (const auto& x : dm()->model.muscles)
        if (x.name == "vasint_r") mu = &x;
    ASSERT_NE(mu, nullptr);
    EXPECT_DOUBLE_EQ(mu->max_isometric_force, numberIn(e, "max_isometric_force"));
    EXPECT_DOUBLE_EQ(mu->optimal_fiber_length, numberIn(e, "optimal_fiber_length"));
    EXPECT_DOUBLE_EQ(mu->tendon_slack_length, numberIn(e, "tendon_slack_length"));
    EXPECT_DOUBLE_EQ(mu->pennation_angle_at_optimal, numberIn(e, "pennation_angle_at_optimal"));
    ASSERT_EQ(mu->path.size(), 3u);
    EXPECT_EQ(mu->path.back().body, BodyId::Patella);
    for (const auto& x : dm()->model.muscles) EXPECT_NE(x.name, "soleus_r") << "soleus does not cross the knee";
}

TEST(OsimDm, ContactPairParametersAndTriangleCounts) {
    REQUIRE_DM();
    const ModelDescription& m = dm()->model;
    ASSERT_EQ(m.contact_pairs.size(), 2u);
    for (const auto& p : m.contact_pairs) {
        EXPECT_FALSE(p.nonlinear);
        EXPECT_TRUE(p.lumped);
        EXPECT_DOUBLE_EQ(p.max_proximity, numberIn(find("Smith2018ArticularContactForce", p.name), "max_proximity"));
        for (const auto* s : {&p.casting, &p.target}) {
            const auto* e = find("Smith2018ContactMesh", s->name);
            EXPECT_DOUBLE_EQ(s->material.youngs_modulus_pa, numberIn(e, "elastic_modulus"));
            EXPECT_NEAR(s->material.youngs_modulus_pa, 46.3e6, 1);
            EXPECT_NEAR(s->material.poisson_ratio, 0.46, 1e-12);
            EXPECT_NEAR(s->thickness, 0.005, 1e-12);
            std::ifstream in(s->mesh.path, std::ios::binary);
            char h[84];
            in.read(h, 84);
            std::uint32_t n = 0;
            std::memcpy(&n, h + 80, 4);
            EXPECT_EQ(s->triangles, n) << s->name;
        }
        EXPECT_EQ(p.target.body, BodyId::Femur);
    }
}

TEST(OsimDm, PfPairLayerGoesToTheMeshPfModelAndTheSphereStaysTheDefault) {
    REQUIRE_DM();
    const ModelDescription& m = dm()->model;
    EXPECT_EQ(m.pf_contact.model, PfContactModel::Model::Sphere);
    const auto* pf = find("Smith2018ArticularContactForce", "pf_contact");
    // OpenSim's lumped layer: the patella_implant's and femur_implant's thickness summed (5 + 5 mm).
    EXPECT_DOUBLE_EQ(m.pf_contact.layer_thickness,
                     numberIn(find("Smith2018ContactMesh", "patella_implant"), "thickness") +
                         numberIn(find("Smith2018ContactMesh", "femur_implant"), "thickness"));
    EXPECT_NEAR(m.pf_contact.layer_thickness, 0.010, 1e-15);
    EXPECT_DOUBLE_EQ(m.pf_contact.max_proximity, numberIn(pf, "max_proximity"));
    EXPECT_FALSE(m.pf_contact.nonlinear);  // elastic_foundation_formulation linear
    EXPECT_NEAR(m.patellar_button.material.youngs_modulus_pa, 46.3e6, 1);
    EXPECT_NEAR(m.patellar_button.material.poisson_ratio, 0.46, 1e-12);
}

TEST(OsimDm, CoordinateDefaultsAreTheStartingPose) {
    REQUIRE_DM();
    const ModelDescription& m = dm()->model;
    // pf_r's translations are along the femoral frame's axes and rotation1 is -1 x pf_flex_r about Z.
    EXPECT_LT((m.patella_initial.p_FP - Vec3(coordinateDefault("pf_tx_r"), coordinateDefault("pf_ty_r"),
                                             coordinateDefault("pf_tz_r"))).norm(), 1e-12);
    EXPECT_NEAR(m.patella_initial.flexion, coordinateDefault("pf_flex_r"), 1e-9);
    EXPECT_NEAR(m.reference_flexion, coordinateDefault("knee_flex_r"), 1e-9);
    for (const auto& r : m.tibia_path.rows) {
        EXPECT_NEAR(r.adduction, coordinateDefault("knee_add_r"), 1e-9);
        EXPECT_NEAR(r.internal_rotation, coordinateDefault("knee_rot_r"), 1e-9);
    }
    EXPECT_TRUE(m.landmarksOf(BodyId::Patella).count("medial_edge"));
}

TEST(OsimDm, ImportTakesUnderHalfASecond) {
    REQUIRE_DM();
    const auto t0 = std::chrono::steady_clock::now();
    const ModelDescription m = importOsimModel(dm()->osim);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("DM.osim import: %.3f s\n", s);
    EXPECT_EQ(m.bundles.size(), 149u);
    EXPECT_LT(s, 0.5);
}

}  // namespace
}  // namespace trochlea
