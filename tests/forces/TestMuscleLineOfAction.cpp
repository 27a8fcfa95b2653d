// The quadriceps bundles' resultant line of action set three ways (forces/MuscleLineOfAction.h), checked on the
// default model's five bundles as HillMuscles pulling a patella body in a Simbody system: the resultant of the
// forces the muscles apply to the patella (Kebbach's f_L f_V = 1, all at full activation) has the requested QTAx
// within 1e-9 rad and keeps its sagittal component; toward a point, its line from the insertions' centroid passes
// through the point; anatomy leaves the bundles unchanged; re-aiming keeps every bundle's length. Also the model
// file's wrap and line_of_action keys (shared and per-bundle), and their located errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "TestPaths.h"
#include "engine/Error.h"
#include "engine/ModelFile.h"
#include "forces/HillMuscle.h"
#include "forces/MuscleLineOfAction.h"

namespace trochlea {
namespace {

using namespace SimTK;

ModelDescription defaultModel() { return loadModelFile(test::dataDir() + "/models/default.yaml"); }

// The patella at a general pose in the femur (ground) frame: rotated and placed near the trochlea.
Transform patellaPose() {
    const Rotation R(BodyRotationSequence, 0.3, ZAxis, 0.05, XAxis, -0.04, YAxis);
    return Transform(R, Vec3(0.048, 0.010, 0.002));
}

// The muscles as HillMuscles (Unity curves, activation 1) on a Free patella at X_FP; the resultant force and the
// insertions' F_max-weighted centroid in ground, from Simbody's applied forces and station locations.
struct PatellaPull {
    Vec3 force{0}, centroid{0};
    std::vector<double> lengths;
};
PatellaPull pullOnPatella(const std::vector<MuscleDescription>& muscles, const Transform& X_FP) {
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    MobilizedBody::Free patella(matter.Ground(),
                                Body::Rigid(SimTK::MassProperties(0.035, Vec3(0), UnitInertia(1e-4))));
    const std::array<MobilizedBodyIndex, 3> ids{GroundIndex, MobilizedBodyIndex(),
                                                patella.getMobilizedBodyIndex()};
    HillMuscleOptions o;
    o.activation = HillMuscleOptions::Activation::Given;
    o.curves = HillMuscleOptions::Curves::Unity;
    std::vector<const HillMuscle*> hills;
    for (const MuscleDescription& d : muscles) {
        auto* m = new HillMuscle(forces, matter, d, ids, o);
        Force::Custom(forces, m);
        hills.push_back(m);
    }
    State state = system.realizeTopology();
    patella.setQToFitTransform(state, X_FP);
    for (const HillMuscle* m : hills) m->setActivation(state, 1);
    system.realize(state, Stage::Dynamics);
    PatellaPull pull;
    pull.force = system.getRigidBodyForces(state, Stage::Dynamics)[patella.getMobilizedBodyIndex()][1];
    double total = 0;
    for (std::size_t i = 0; i < muscles.size(); ++i) {
        const Vec3 p = patella.findStationLocationInGround(state, muscles[i].path.back().station_B);
        pull.centroid += muscles[i].max_isometric_force * p;
        total += muscles[i].max_isometric_force;
        pull.lengths.push_back(hills[i]->path().calcLength(matter, state));
    }
    pull.centroid /= total;
    return pull;
}

double frontalAngleDeg(const Vec3& f) { return std::atan2(f[2], f[1]) * 180 / Pi; }  // right knee: +Z lateral

TEST(MuscleLineOfAction, QtaxGivesTheResultantThatAngleInTheFrontalPlane) {
    const ModelDescription model = defaultModel();
    const Transform X_FP = patellaPose();
    const PatellaPull anatomy = pullOnPatella(model.muscles, X_FP);
    const Vec3 a = anatomy.force / anatomy.force.norm();
    for (double qtax_deg : {-10.0, 0.0, 7.5, 43.0}) {
        MuscleLineOfAction line;
        line.kind = MuscleLineOfAction::Kind::Qtax;
        line.qtax = qtax_deg * Pi / 180;
        const PatellaPull aimed = pullOnPatella(aimMuscles(model.muscles, line, X_FP, Side::Right), X_FP);
        EXPECT_NEAR(frontalAngleDeg(aimed.force) * Pi / 180, line.qtax, 1e-9) << qtax_deg;
        const Vec3 d = aimed.force / aimed.force.norm();
        EXPECT_NEAR(d[0], a[0], 1e-12) << "sagittal component kept, " << qtax_deg;
        for (std::size_t i = 0; i < anatomy.lengths.size(); ++i)
            EXPECT_NEAR(aimed.lengths[i], anatomy.lengths[i], 1e-13) << model.muscles[i].name;
        // The resultant's magnitude is unchanged too (every pull turns by the same rotation).
        EXPECT_NEAR(aimed.force.norm(), anatomy.force.norm(), 1e-9 * anatomy.force.norm());
    }
}

TEST(MuscleLineOfAction, LeftKneeMeasuresLateralTowardMinusZ) {
    const ModelDescription model = defaultModel();
    MuscleLineOfAction line;
    line.kind = MuscleLineOfAction::Kind::Qtax;
    line.qtax = 20 * Pi / 180;
    const PatellaPull aimed =
        pullOnPatella(aimMuscles(model.muscles, line, patellaPose(), Side::Left), patellaPose());
    EXPECT_NEAR(frontalAngleDeg(aimed.force), -20, 1e-7);
    EXPECT_NEAR(qtaxOf(aimed.force, Side::Left), line.qtax, 1e-9);
}

TEST(MuscleLineOfAction, TowardAPointTheResultantLinePassesThroughIt) {
    const ModelDescription model = defaultModel();
    const Transform X_FP = patellaPose();
    MuscleLineOfAction line;
    line.kind = MuscleLineOfAction::Kind::TowardPoint;
    line.point_F = Vec3(0.060, 0.450, 0.090);  // an ASIS-like point: proximal, lateral
    const PatellaPull aimed = pullOnPatella(aimMuscles(model.muscles, line, X_FP, Side::Right), X_FP);
    const Vec3 to_point = (line.point_F - aimed.centroid).normalize();
    const Vec3 d = aimed.force / aimed.force.norm();
    EXPECT_NEAR((d % to_point).norm(), 0, 1e-9);
    EXPECT_GT(~d * to_point, 0);
}

TEST(MuscleLineOfAction, AnatomyLeavesTheBundlesAlone) {
    const ModelDescription model = defaultModel();
    const std::vector<MuscleDescription> same =
        aimMuscles(model.muscles, MuscleLineOfAction{}, patellaPose(), Side::Right);
    ASSERT_EQ(same.size(), model.muscles.size());
    for (std::size_t i = 0; i < same.size(); ++i)
        for (std::size_t k = 0; k < same[i].path.size(); ++k)
            EXPECT_EQ(same[i].path[k].station_B, model.muscles[i].path[k].station_B);
    // The description's resultant agrees with Simbody's forces.
    const MuscleResultant r = calcMuscleResultant(model.muscles, patellaPose());
    const PatellaPull pull = pullOnPatella(model.muscles, patellaPose());
    EXPECT_EQ(r.bundles, 5);
    EXPECT_NEAR((r.direction_F - pull.force / pull.force.norm()).norm(), 0, 1e-14);
    EXPECT_NEAR((r.centroid_F - pull.centroid).norm(), 0, 1e-15);
}

TEST(MuscleLineOfAction, ImpossibleTargetsAreInputErrors) {
    const ModelDescription model = defaultModel();
    MuscleLineOfAction line;
    line.kind = MuscleLineOfAction::Kind::TowardPoint;
    line.point_F = calcMuscleResultant(model.muscles, patellaPose()).centroid_F;
    EXPECT_THROW(aimMuscles(model.muscles, line, patellaPose(), Side::Right), InputError);
    line.kind = MuscleLineOfAction::Kind::Qtax;
    EXPECT_THROW(aimMuscles({}, line, patellaPose(), Side::Right), InputError);
}

// --- the model file ---

std::string defaultText() {
    std::ifstream in(test::dataDir() + "/models/default.yaml");
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::string replaced(std::string text, const std::string& from, const std::string& to, bool all = false) {
    std::size_t pos = text.find(from);
    EXPECT_NE(pos, std::string::npos) << "test bug: '" << from << "' not in default.yaml";
    while (pos != std::string::npos) {
        text.replace(pos, from.size(), to);
        if (!all) break;
        pos = text.find(from, pos + to.size());
    }
    return text;
}

ModelDescription parse(const std::string& text) {
    return parseModel(text, "default.yaml", test::dataDir() + "/models");
}

std::string errorOf(const std::string& text) {
    try {
        parse(text);
    } catch (const InputError& e) {
        return e.what();
    }
    return "<no error>";
}

int lineOf(const std::string& text, const std::string& what) {
    const auto pos = text.find(what);
    EXPECT_NE(pos, std::string::npos) << what;
    return 1 + static_cast<int>(std::count(text.begin(), text.begin() + pos, '\n'));
}

TEST(MuscleWrapModelFile, DefaultBundlesWrapOverTheQuadricepsCylinder) {
    const ModelDescription m = parse(defaultText());
    ASSERT_EQ(m.muscles.size(), 5u);
    for (const MuscleDescription& d : m.muscles) {
        ASSERT_TRUE(d.wrap_cylinder.has_value()) << d.name;
        EXPECT_EQ(d.wrap_cylinder->centre_F, m.quadriceps.wrap_centre_F);
        EXPECT_EQ(d.wrap_cylinder->axis_F, m.quadriceps.wrap_axis_F);
        EXPECT_EQ(d.wrap_cylinder->radius, m.quadriceps.wrap_radius);
    }
    EXPECT_EQ(m.muscle_line_of_action.kind, MuscleLineOfAction::Kind::Anatomy);
}

TEST(MuscleWrapModelFile, MappingFormWithASharedWrapAndALineOfAction) {
    std::string t = replaced(defaultText(), ", wrap: quadriceps", "", true);
    t = replaced(t, "\nmuscles:\n",
                 "\nmuscles:\n  wrap: {centre_mm: [1, 2, 3], axis: [0, 0, 2], radius_mm: 30}\n"
                 "  line_of_action: {qtax_deg: 43}\n  bundles:\n");
    t = replaced(t, "pennation_deg: 3.62,", "pennation_deg: 3.62, wrap: none,");
    const ModelDescription m = parse(t);
    ASSERT_EQ(m.muscles.size(), 5u);
    for (std::size_t i = 0; i < 5; ++i) {
        if (i == 1) {
            EXPECT_FALSE(m.muscles[i].wrap_cylinder.has_value());
            continue;
        }
        ASSERT_TRUE(m.muscles[i].wrap_cylinder.has_value());
        EXPECT_NEAR((m.muscles[i].wrap_cylinder->centre_F - Vec3(0.001, 0.002, 0.003)).norm(), 0, 1e-18);
        EXPECT_EQ(m.muscles[i].wrap_cylinder->axis_F, Vec3(0, 0, 1));
        EXPECT_DOUBLE_EQ(m.muscles[i].wrap_cylinder->radius, 0.030);
    }
    EXPECT_EQ(m.muscle_line_of_action.kind, MuscleLineOfAction::Kind::Qtax);
    EXPECT_DOUBLE_EQ(m.muscle_line_of_action.qtax, 43 * Pi / 180);

    const std::string asis = replaced(t, "{qtax_deg: 43}", "{toward_point_mm: [60, 450, 90]}");
    const ModelDescription a = parse(asis);
    EXPECT_EQ(a.muscle_line_of_action.kind, MuscleLineOfAction::Kind::TowardPoint);
    EXPECT_NEAR((a.muscle_line_of_action.point_F - Vec3(0.060, 0.450, 0.090)).norm(), 0, 1e-16);
    EXPECT_EQ(parse(replaced(t, "{qtax_deg: 43}", "anatomy")).muscle_line_of_action.kind,
              MuscleLineOfAction::Kind::Anatomy);
}

TEST(MuscleWrapModelFile, LocatedErrors) {
    const std::string base = defaultText();
    // `quadriceps` without a quadriceps wrap cylinder.
    std::string t = replaced(
        base, "  wrap_cylinder:\n    centre_mm: [3.5, 19.7, 0]\n    axis: [0, 0, 1]\n    radius_mm: 34\n", "");
    EXPECT_EQ(errorOf(t),
              "default.yaml:" + std::to_string(lineOf(t, "pennation_deg: 12.43, wrap: quadriceps")) +
                  ": key 'muscles[0].wrap': 'quadriceps' names the quadriceps section's wrap_cylinder, "
                  "which it does not have");
    // A wrap value that is neither a choice nor a cylinder.
    t = replaced(base, "pennation_deg: 3.62, wrap: quadriceps", "pennation_deg: 3.62, wrap: femur");
    std::string e = errorOf(t);
    EXPECT_EQ(e.rfind("default.yaml:" + std::to_string(lineOf(t, "wrap: femur")) + ": key 'muscles[1].wrap'", 0),
              0u)
        << e;
    // A cylinder with a zero radius.
    t = replaced(base, "pennation_deg: 3.62, wrap: quadriceps",
                 "pennation_deg: 3.62, wrap: {centre_mm: [0, 0, 0], axis: [0, 0, 1], radius_mm: 0}");
    e = errorOf(t);
    EXPECT_EQ(
        e.rfind("default.yaml:" + std::to_string(lineOf(t, "radius_mm: 0}")) + ": key 'muscles[1].wrap.radius_mm'",
                0),
        0u)
        << e;
    // line_of_action: both settings, an angle out of range, an unknown word.
    const std::string mapping = replaced(base, "\nmuscles:\n", "\nmuscles:\n  line_of_action: LOA\n  bundles:\n");
    t = replaced(mapping, "LOA", "{qtax_deg: 10, toward_point_mm: [0, 400, 0]}");
    e = errorOf(t);
    EXPECT_EQ(
        e, "default.yaml:" + std::to_string(lineOf(t, "  line_of_action: {")) +
               ": key 'muscles.line_of_action.toward_point_mm': give only one of qtax_deg, toward_point_mm, not "
               "both qtax_deg and toward_point_mm");
    t = replaced(mapping, "LOA", "{qtax_deg: 95}");
    e = errorOf(t);
    EXPECT_EQ(e.rfind("default.yaml:" + std::to_string(lineOf(t, "qtax_deg: 95")) +
                          ": key 'muscles.line_of_action.qtax_deg'",
                      0),
              0u)
        << e;
    t = replaced(mapping, "LOA", "asis");
    e = errorOf(t);
    EXPECT_EQ(e.rfind("default.yaml:" + std::to_string(lineOf(t, "line_of_action: asis")) +
                          ": key 'muscles.line_of_action'",
                      0),
              0u)
        << e;
    // An unknown key in the mapping form; the bundles are required.
    t = replaced(mapping, "LOA", "anatomy\n  wrapping: none");
    e = errorOf(t);
    EXPECT_NE(e.find("muscles.wrapping"), std::string::npos) << e;
    t = base.substr(0, base.find("\nmuscles:") + 1) + "muscles:\n  wrap: quadriceps\n";
    e = errorOf(t);
    EXPECT_NE(e.find("key 'muscles.bundles': missing required key"), std::string::npos) << e;
}

}  // namespace
}  // namespace trochlea
