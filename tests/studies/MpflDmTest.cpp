// The MPFL isometry map on the Grand Challenge DM knee with the landmarks of data/models/dm_mpfl.yaml (an OpenSim
// mapping file with a landmarks section). Skips, saying so, when the shared DM folder is absent.
#include "TestPaths.h"

#include "engine/ModelLoader.h"
#include "engine/Units.h"
#include "studies/MpflIsometry.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace trochlea;

namespace {

TEST(MpflDm, LandmarksFromTheMappingFileAndTheMapOver0To90) {
    if (test::dmGeometryDir().empty())
        GTEST_SKIP() << "shared DM folder (../shared/geometry/grand-challenge-dm) is absent: DM MPFL map not run";
    const ModelDescription d = loadAnyModel(test::dataDir() + "/models/dm_mpfl.yaml");
    const auto& femur = d.landmarksOf(BodyId::Femur);
    ASSERT_TRUE(femur.count("schoettle_point"));
    EXPECT_NEAR((femur.at("schoettle_point") - Vec3(-5, 5, -44) * 1e-3).norm(), 0, 1e-15);
    // The imported edges are replaced by the file's, the imported landmarks otherwise kept.
    EXPECT_NEAR((d.landmarksOf(BodyId::Patella).at("medial_edge") - Vec3(3, 0, -24) * 1e-3).norm(), 0, 1e-15);
    EXPECT_EQ(d.bundles.size() > 0, true);

    const FixationPlane plane = fixationPlaneOf(d);
    EXPECT_LT(plane.normal_F[2], -0.9);  // faces medially (right knee: -Z)
    const auto thirds = medialEdgeThirds(d);
    ASSERT_EQ(thirds.size(), 3u);
    EXPECT_GT(thirds[0].p_P[1], thirds[1].p_P[1]);
    EXPECT_GT(thirds[1].p_P[1], thirds[2].p_P[1]);

    SweepActivity sweep;
    sweep.flexion_from = 0;
    sweep.flexion_to = units::deg(90);
    sweep.flexion_step = units::deg(5);
    const PatellaTrack track = trackPatella(d, sweep, TrackingKnee::MpflDeficient);
    ASSERT_EQ(track.flexion.size(), 19u);
    IsometryGridSpec grid;
    grid.n = 7;
    grid.spacing_m = 0.003;
    const IsometryMap map = computeIsometryMap(track, plane, thirds, grid);
    ASSERT_EQ(map.cells.size(), 7u * 7u * 3u);
    for (const IsometryCell& c : map.cells) {
        ASSERT_TRUE(std::isfinite(c.score_m));
        EXPECT_GE(c.range_m, 0.0);
        EXPECT_LE(c.score_m, c.range_m + 1e-15);  // an RMS deviation from a value inside [min, max] is <= the range
        // A graft 20-80 mm long: the candidates lie on the medial femur, the attachments on the medial patella.
        EXPECT_GT(c.length_min_m, 0.02);
        EXPECT_LT(c.length_max_m, 0.08);
    }
}

}  // namespace
