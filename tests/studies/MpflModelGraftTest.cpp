// The model file's mpfl_graft section in the knee (studies/MpflGraft.h withModelGraft): the MPFL replaced by the
// graft at the named third of the medial edge, and the pretension reproduced at the fixation angle in the deficient
// knee's equilibrium reached along a different continuation path.
#include "TestPaths.h"

#include "engine/Error.h"
#include "engine/ModelFile.h"
#include "engine/Units.h"
#include "knee/KneeCoordinates.h"
#include "knee/KneeModel.h"
#include "studies/MpflGraft.h"
#include "studies/MpflIsometry.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

using namespace trochlea;

namespace {

std::string defaultText() {
    std::ifstream in(test::dataDir() + "/models/default.yaml");
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

const char* kGraft = R"(mpfl_graft:
  femoral_point_mm: [-3, 8, -39]
  attachment: distal
  stiffness_N_per_mm: 20
  fixation_flexion_deg: 30
  pretension_N: 12
)";

TEST(MpflModelGraft, SectionReplacesTheMpflAndReproducesThePretension) {
    const ModelDescription d =
        parseModel(defaultText() + kGraft, "default.yaml", test::dataDir() + "/models");
    ASSERT_TRUE(d.mpfl_graft);
    const ModelDescription g = withModelGraft(d);
    int mpfl = 0, grafts = 0;
    const BundleDescription* graft = nullptr;
    for (const BundleDescription& b : g.bundles) {
        mpfl += b.group == "MPFL";
        if (b.group == "MPFL_graft") ++grafts, graft = &b;
    }
    EXPECT_EQ(mpfl, 0);
    ASSERT_EQ(grafts, 1);
    ASSERT_EQ(graft->path.size(), 2u);
    EXPECT_EQ(graft->law, BundleDescription::Law::SpringDamper);
    EXPECT_DOUBLE_EQ(graft->stiffness, 20000);
    EXPECT_NEAR((graft->path[0].station_B - Vec3(-0.003, 0.008, -0.039)).norm(), 0, 1e-15);
    // distal third of the medial edge: medial_edge - (superior_pole - inferior_pole) / 3 from default.yaml's
    // [2, 0, -22], [8, 21, 0], [6, -21, 0] mm
    EXPECT_NEAR((graft->path[1].station_B - Vec3(2 - 2.0 / 3, -14, -22) * 1e-3).norm(), 0, 1e-15);

    // The deficient knee's equilibrium at 30 deg reached in 3 deg steps (withModelGraft used 1 deg steps).
    SweepActivity sweep;
    sweep.flexion_from = 0;
    sweep.flexion_to = units::deg(30);
    sweep.flexion_step = units::deg(3);
    const PatellaTrack track = trackPatella(d, sweep, TrackingKnee::MpflDeficient);
    ASSERT_NEAR(track.flexion.back(), units::deg(30), 1e-12);
    KneeModel knee(g);
    knee.setTibiaPose(tibiaPoseAt(g.tibia_path, units::deg(30)));
    knee.setPatellaQ(track.q.back());
    knee.system().realize(knee.state(), SimTK::Stage::Velocity);
    double tension = -1;
    for (const BundleForce* b : knee.bundles())
        if (b->group() == "MPFL_graft") tension = b->calcTension(knee.state());
    EXPECT_NEAR(tension, 12.0, 1e-3);  // solver tolerance of two independent continuations
}

TEST(MpflModelGraft, GivenPatellarPointAndNoSection) {
    const ModelDescription plain = parseModel(defaultText(), "default.yaml", test::dataDir() + "/models");
    EXPECT_EQ(withModelGraft(plain).bundles.size(), plain.bundles.size());
    std::string t = defaultText() + kGraft;
    t.replace(t.find("attachment: distal"), 18, "patellar_point_mm: [3, 1, -20]");
    const ModelDescription d = parseModel(t, "default.yaml", test::dataDir() + "/models");
    const GraftSpec g = graftSpecOf(d);
    EXPECT_NEAR((g.p_P_patella - Vec3(0.003, 0.001, -0.020)).norm(), 0, 1e-15);
    EXPECT_NEAR(g.pretension_N, 12, 0);
    EXPECT_THROW(graftSpecOf(plain), InputError);
}

}  // namespace
