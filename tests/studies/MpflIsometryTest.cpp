// MPFL isometry maps and grafts (issue 7): lengths under a pure rotation about an axis through a fixation point,
// the map's minimum at the analytically isometric point, the plane and attachments from landmarks, determinism,
// pretension at the fixation angle, and a graft against a lateral pull on the built-in knee.
#include "TestPaths.h"

#include "engine/ModelFile.h"
#include "engine/Units.h"
#include "knee/KneeCoordinates.h"
#include "knee/KneeModel.h"
#include "knee/QuasiStaticSweep.h"
#include "studies/MpflGraft.h"
#include "studies/MpflIsometry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

using namespace trochlea;
using SimTK::Rotation;
using SimTK::Transform;
using SimTK::UnitVec3;

namespace {

// The patella rotating rigidly by the flexion angle about the axis w through C (femur frame), 0-120 deg in 1 deg.
PatellaTrack rotationAbout(const Vec3& C, const UnitVec3& w) {
    PatellaTrack t;
    for (int k = 0; k <= 120; ++k) {
        const double a = units::deg(k);
        const Rotation R(a, w);
        t.flexion.push_back(a);
        t.X_FP.push_back(Transform(R, C - R * C));
    }
    return t;
}

FixationPlane planeAt(const Vec3& origin) {
    FixationPlane p;
    p.origin_F = origin;
    p.normal_F = UnitVec3(0, 0, -1);
    p.anterior_F = UnitVec3(1, 0, 0);
    p.proximal_F = UnitVec3(0, 1, 0);
    return p;
}

const std::vector<PatellarAttachment> kAttachments = {
    {"proximal", Vec3(0.002, 0.014, -0.022)}, {"central", Vec3(0.002, 0, -0.022)}, {"distal", Vec3(0.001, -0.014, -0.022)}};

ModelDescription defaultModel() { return loadModelFile(test::dataDir() + "/models/default.yaml"); }

}  // namespace

TEST(MpflIsometry, PureRotationAboutAxisThroughFixationPointKeepsLengthConstant) {
    const Vec3 C(-0.003, 0.008, -0.039);
    const UnitVec3 w(0.2, -0.1, 1.0);  // oblique, not in the plane
    const PatellaTrack track = rotationAbout(C, w);
    IsometryGridSpec grid;
    grid.n = 5;
    grid.spacing_m = 0.002;
    const IsometryMap map = computeIsometryMap(track, planeAt(C), kAttachments, grid);
    for (int a = 0; a < 3; ++a) {
        const IsometryCell& centre = map.cell(a, 2, 2);
        EXPECT_NEAR(centre.p_F[0], C[0], 1e-15);
        // Exact invariance up to rounding: |R (p - C)| = |p - C|.
        EXPECT_LT(centre.range_m, 1e-15) << kAttachments[a].name;
        EXPECT_LT(centre.score_m, 1e-15);
        EXPECT_NEAR(centre.length_at_fixation_m, (kAttachments[a].p_P - C).norm(), 1e-15);
        // A point 2 mm off the axis is not isometric: its length changes by millimetres over 120 deg.
        EXPECT_GT(map.cell(a, 2, 3).range_m, 1e-4);
        EXPECT_EQ(map.best[a], (a * 5 + 2) * 5 + 2);
    }
}

TEST(MpflIsometry, MinimumAtTheAnalyticallyIsometricPointOffCentre) {
    // The rotation axis pierces the plane 2 spacings anterior and 3 spacings distal of the plane's origin.
    const Vec3 O(-0.003, 0.008, -0.039);
    const double s = 0.0015;
    const UnitVec3 w(0, 0, 1);  // perpendicular to the plane: the isometric point is where it crosses the plane
    const Vec3 C = O + Vec3(2 * s, -3 * s, 0.004);  // on the axis but off the plane: the axis crosses it at C - 4 mm Z
    const PatellaTrack track = rotationAbout(C, w);
    IsometryGridSpec grid;
    grid.n = 9;
    grid.spacing_m = s;
    grid.fixation_flexion = units::deg(45.5);  // between two tracked angles: interpolated pose
    const IsometryMap map = computeIsometryMap(track, planeAt(O), kAttachments, grid);
    for (int a = 0; a < 3; ++a) {
        const IsometryCell& best = map.cells[map.best[a]];
        EXPECT_EQ(best.i, 4 + 2);
        EXPECT_EQ(best.j, 4 - 3);
        EXPECT_LT(best.range_m, 1e-15);
        EXPECT_NEAR((best.p_F - O).norm(), std::sqrt(13.0) * s, 1e-15);
        // Between tracked angles the length is interpolated: still the constant at the isometric point.
        EXPECT_NEAR(best.length_at_fixation_m, best.length_min_m, 1e-15);
        // Along the row through the isometric point the range grows with the distance from the axis.
        for (int i = 6; i + 1 < 9; ++i) EXPECT_LT(map.cell(a, 1, i).range_m, map.cell(a, 1, i + 1).range_m);
        for (int i = 6; i > 0; --i) EXPECT_LT(map.cell(a, 1, i).range_m, map.cell(a, 1, i - 1).range_m);
    }
}

TEST(MpflIsometry, RangeMatchesClosedFormForAPointOffAnAxis) {
    // Axis Z through the origin, patellar point P at radius R in the plane z = zp, candidate Q at radius r in z = 0
    // on the X axis: l^2 = R^2 + r^2 - 2 R r cos(phi + phi0) + zp^2 with phi0 the start angle of P. With P on +X
    // at 0 deg and flexion 0..120 deg, l goes from |R - r| (with z) up to the value at 120 deg.
    const PatellaTrack track = rotationAbout(Vec3(0), UnitVec3(0, 0, 1));
    const double R = 0.03, zp = 0.01, r = 0.004;
    const std::vector<PatellarAttachment> att = {{"p", Vec3(R, 0, zp)}};
    IsometryGridSpec grid;
    grid.n = 1;
    grid.spacing_m = 1;
    grid.fixation_flexion = 0;
    FixationPlane plane = planeAt(Vec3(r, 0, 0));
    const IsometryMap map = computeIsometryMap(track, plane, att, grid);
    const double lmin = std::sqrt((R - r) * (R - r) + zp * zp);
    const double lmax = std::sqrt(R * R + r * r - 2 * R * r * std::cos(units::deg(120)) + zp * zp);
    EXPECT_NEAR(map.cells[0].length_min_m, lmin, 1e-15);
    EXPECT_NEAR(map.cells[0].length_max_m, lmax, 1e-15);
    EXPECT_NEAR(map.cells[0].range_m, lmax - lmin, 1e-15);
}

TEST(MpflIsometry, ParallelAndSerialMapsAreBitIdentical) {
    const PatellaTrack track = rotationAbout(Vec3(0.001, 0.01, -0.035), UnitVec3(0.1, 0.05, 1));
    IsometryGridSpec grid;
    grid.n = 15;
    const auto a = computeIsometryMap(track, planeAt(Vec3(-0.003, 0.008, -0.039)), kAttachments, grid, true);
    const auto b = computeIsometryMap(track, planeAt(Vec3(-0.003, 0.008, -0.039)), kAttachments, grid, false);
    ASSERT_EQ(a.cells.size(), b.cells.size());
    for (std::size_t k = 0; k < a.cells.size(); ++k) {
        EXPECT_EQ(std::memcmp(&a.cells[k].score_m, &b.cells[k].score_m, sizeof(double)), 0);
        EXPECT_EQ(std::memcmp(&a.cells[k].range_m, &b.cells[k].range_m, sizeof(double)), 0);
    }
    EXPECT_EQ(a.best, b.best);
}

TEST(MpflIsometry, PlaneAndAttachmentsFromTheLandmarks) {
    const ModelDescription m = defaultModel();
    const FixationPlane p = fixationPlaneOf(m);
    const Vec3 S = m.landmarksOf(BodyId::Femur).at("schoettle_point");
    const Vec3 E = m.landmarksOf(BodyId::Femur).at("medial_epicondyle");
    const Vec3 A = m.landmarksOf(BodyId::Femur).at("adductor_tubercle");
    EXPECT_EQ(p.origin_F, S);
    EXPECT_NEAR(dot(p.normal_F, A - E), 0, 1e-15);   // the ridge lies in the plane
    EXPECT_LT(p.normal_F[2], -0.9);                  // faces medially (right knee: -Z)
    EXPECT_NEAR(dot(p.normal_F, p.anterior_F), 0, 1e-15);
    EXPECT_NEAR(dot(p.normal_F, p.proximal_F), 0, 1e-15);
    EXPECT_NEAR(dot(p.anterior_F, p.proximal_F), 0, 1e-15);
    EXPECT_GT(p.proximal_F[1], 0.9);
    EXPECT_GT(p.anterior_F[0], 0.9);
    const auto att = medialEdgeThirds(m);
    ASSERT_EQ(att.size(), 3u);
    EXPECT_EQ(att[1].p_P, m.landmarksOf(BodyId::Patella).at("medial_edge"));
    EXPECT_NEAR(att[0].p_P[1] - att[2].p_P[1], 2.0 / 3.0 * 0.042, 1e-15);  // poles at +/-21 mm
}

TEST(MpflGraft, RestLengthGivesThePretensionForBothLaws) {
    GraftSpec g;
    g.pretension_N = 10;
    g.stiffness = 20000;
    EXPECT_NEAR(graftRestLength(g, 0.05), 0.05 - 10.0 / 20000, 1e-15);
    g.law = BundleDescription::Law::Blankevoort;
    g.stiffness = 2500;  // toe region ends at k eps_t / 2 = 75 N
    for (const double T : {10.0, 200.0}) {
        g.pretension_N = T;
        const double l0 = graftRestLength(g, 0.05);
        const double eps = 0.05 / l0 - 1;
        const double F = eps < 0.06 ? 2500 * eps * eps / (2 * 0.06) : 2500 * (eps - 0.03);
        EXPECT_NEAR(F, T, 1e-9 * T);
    }
}

// The graft built into the knee carries its pretension at the fixation angle in the tracked pose, through the
// knee's own bundle force (and so the track's X_FP and Bushing coordinates agree with Simbody's).
TEST(MpflGraft, PretensionReproducedAtTheFixationAngleInTheKnee) {
    const ModelDescription m = defaultModel();
    SweepActivity sweep;
    sweep.flexion_from = 0;
    sweep.flexion_to = units::deg(40);
    sweep.flexion_step = units::deg(2);
    const PatellaTrack track = trackPatella(m, sweep, TrackingKnee::MpflDeficient);
    ASSERT_EQ(track.flexion.size(), 21u);
    for (const auto law : {BundleDescription::Law::SpringDamper, BundleDescription::Law::Blankevoort}) {
        GraftSpec g;
        g.law = law;
        g.stiffness = law == BundleDescription::Law::SpringDamper ? 20000 : 2500;
        g.p_F_femur = m.landmarksOf(BodyId::Femur).at("schoettle_point");
        g.p_P_patella = medialEdgeThirds(m)[1].p_P;
        g.fixation_flexion = units::deg(30);
        g.pretension_N = 12;
        ModelDescription withGraft = withoutMpfl(m);
        addGraft(withGraft, g, track);
        KneeModel knee(withGraft);
        knee.setTibiaPose(tibiaPoseAt(withGraft.tibia_path, g.fixation_flexion));
        knee.setPatellaQ(track.q[15]);
        ASSERT_NEAR(track.flexion[15], units::deg(30), 1e-12);
        knee.system().realize(knee.state(), SimTK::Stage::Velocity);
        const BundleForce* graft = nullptr;
        for (const BundleForce* b : knee.bundles())
            if (b->name() == "MPFL_graft") graft = b;
        ASSERT_NE(graft, nullptr);
        EXPECT_NEAR(graft->calcTension(knee.state()), 12.0, 1e-9);
    }
}

// A lateral quadriceps pull (its line toward a point 60 mm lateral, 100 N) on the built-in knee, 0-60 deg: with a
// graft at the Schoettle point fixed at 30 deg with 20 N, the button (its sphere centre: the dome's translation) lies
// medial of where it lies without an MPFL wherever the graft is taut, and never lateral of it. The patellar origin
// is not used: the graft also tilts the dome medially about its centre, which moves the origin, 13 mm posterior of
// the centre, laterally (measured up to +0.7 mm at 24-34 deg; docs/mpfl.md).
TEST(MpflGraft, GraftReducesLateralShiftUnderALateralPull) {
    ModelDescription m = defaultModel();
    m.quadriceps.p_F_origin[2] += 0.060;
    m.quadriceps.force_N = 100;
    SweepActivity sweep;
    sweep.flexion_from = 0;
    sweep.flexion_to = units::deg(60);
    sweep.flexion_step = units::deg(2);
    const PatellaTrack deficient = trackPatella(m, sweep, TrackingKnee::MpflDeficient);
    GraftSpec g;
    g.p_F_femur = m.landmarksOf(BodyId::Femur).at("schoettle_point");
    g.p_P_patella = medialEdgeThirds(m)[1].p_P;
    g.fixation_flexion = units::deg(30);
    g.pretension_N = 20;
    ModelDescription withGraft = withoutMpfl(m);
    addGraft(withGraft, g, deficient);
    const PatellaTrack grafted = trackPatella(withGraft, sweep, TrackingKnee::Native);
    const auto c0 = buttonCentreShift(deficient, m.side);
    const auto c1 = buttonCentreShift(grafted, m.side);
    const auto f = grafted.table.column("MPFL_graft_force_N");
    ASSERT_EQ(c0.size(), c1.size());
    int taut = 0;
    double largestReduction = 0;
    for (std::size_t k = 0; k < c0.size(); ++k) {
        EXPECT_LE(c1[k], c0[k] + 1e-9) << "at " << k * 2 << " deg";
        if (f[k] > 1.0) {
            ++taut;
            EXPECT_LT(c1[k], c0[k]) << "at " << k * 2 << " deg, graft force " << f[k] << " N";
        } else if (f[k] == 0) {
            EXPECT_NEAR(c1[k], c0[k], 1e-9);  // a slack graft changes nothing
        }
        largestReduction = std::max(largestReduction, c0[k] - c1[k]);
    }
    EXPECT_GT(taut, 3);
    EXPECT_GT(largestReduction, 0.001);  // the pull displaces the deficient button by ~5 mm in extension
}

TEST(MpflGraft, WrapDetectedWhereTheStraightLineCrossesASurface) {
    // A rectangle (two triangles) in the plane x = 0.01 of the femur frame, |y| < 5.25 mm, |z| < 5 mm; the patella moves
    // along +Y by 1 mm per degree from y = -20 mm (track of pure translations) with its attachment at x = 0.02:
    // the line from the femoral point (0, 0, 0) crosses the rectangle while the attachment's |y| < 10.5 mm
    // (the crossing at x = 0.01 is at half the attachment's y), i.e. at 10..30 deg.
    PatellaTrack track;
    for (int k = 0; k <= 40; ++k) {
        track.flexion.push_back(units::deg(k));
        track.X_FP.push_back(Transform(Rotation(), Vec3(0, -0.020 + 0.001 * k, 0)));
    }
    TriangleMesh sq;
    sq.vertices = {Vec3(0.01, -0.00525, -0.005), Vec3(0.01, 0.00525, -0.005), Vec3(0.01, 0.00525, 0.005),
                   Vec3(0.01, -0.00525, 0.005)};
    sq.triangles = {{0, 1, 2}, {0, 2, 3}};
    const auto a = graftWrapAngles(track, sq, Transform(), Vec3(0), Vec3(0.02, 0, 0.001));
    ASSERT_EQ(a.size(), 21u);
    EXPECT_NEAR(units::toDeg(a.front()), 10, 1e-9);
    EXPECT_NEAR(units::toDeg(a.back()), 30, 1e-9);
    // A segment ending before the square does not cross it.
    EXPECT_FALSE(segmentCrossesTriangle(Vec3(0), Vec3(0.009, 0, 0), sq.vertices[0], sq.vertices[1], sq.vertices[2]));
}
