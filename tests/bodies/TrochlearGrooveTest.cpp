// The groove finder on the built-in femoral component, whose sulcus line is known from its construction
// (femoralSulcusLine: the groove bottom on every sagittal grid row down to the notch entrance).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "bodies/MeshOps.h"
#include "bodies/ParametricFemoralComponent.h"
#include "bodies/TrochlearGroove.h"

namespace trochlea {
namespace {

using SimTK::Vec3;

// The point of the polyline nearest to p.
Vec3 nearestOnPolyline(const Vec3& p, const std::vector<Vec3>& line) {
    double best = std::numeric_limits<double>::infinity();
    Vec3 bestPoint = line.front();
    for (std::size_t i = 1; i < line.size(); ++i) {
        const Vec3 ab = line[i] - line[i - 1];
        const double t = std::clamp(SimTK::dot(p - line[i - 1], ab) / ab.normSqr(), 0.0, 1.0);
        const Vec3 q = line[i - 1] + t * ab;
        if ((q - p).norm() < best) best = (q - p).norm(), bestPoint = q;
    }
    return bestPoint;
}

struct GrooveCase {
    const char* name;
    double sulcus_ml_offset_mm;
    double lateral_facet_mm, medial_facet_mm;
    bool left;
};

class TrochlearGrooveBuiltin : public ::testing::TestWithParam<GrooveCase> {};

// Every found point lies on the generated sulcus line within the resolution of the 3 mm groove bottom on a ~1 mm
// medial-lateral grid: a facet's chord sag there is 1^2 / (8 * 3) = 0.04 mm, as much as the fillet rises within
// 0.5 mm of its bottom, so the bottom is located to 0.5 mm across and 0.05 mm in height. The found line spans
// the generated one from the flange top to the notch entrance (within two sections of 2 deg at <= 45 mm radius).
TEST_P(TrochlearGrooveBuiltin, FoundLineFollowsTheGeneratedSulcus) {
    const GrooveCase c = GetParam();
    FemoralComponentParams p;
    p.sulcus_ml_offset = c.sulcus_ml_offset_mm * 1e-3;
    p.lateral_facet_height = c.lateral_facet_mm * 1e-3;
    p.medial_facet_height = c.medial_facet_mm * 1e-3;
    TriangleMesh mesh = makeFemoralComponent(p);
    std::vector<Vec3> truth = femoralSulcusLine(p);
    if (c.left) {
        mesh = mirroredZ(mesh);
        truth = mirroredZ(truth);
    }
    const std::vector<Vec3> found = findTrochlearSulcus(mesh);
    ASSERT_GE(found.size(), 20u);
    double worstMl = 0, worst3d = 0;
    for (const Vec3& q : found) {
        const Vec3 t = nearestOnPolyline(q, truth);
        worst3d = std::max(worst3d, (q - t).norm());
        worstMl = std::max(worstMl, std::abs(q[2] - t[2]));
    }
    EXPECT_LT(worst3d, 0.5e-3);
    EXPECT_LT(worstMl, 0.5e-3);
    // The groove is found where the generated one lies, not at the component's centre line.
    const Vec3& mid = found[found.size() / 2];
    EXPECT_NEAR(mid[2], (c.left ? -1 : 1) * p.sulcus_ml_offset, 0.5e-3);
    // Span: proximal end near the flange top, distal end near the notch entrance; ordered proximal to distal.
    EXPECT_LT((found.front() - truth.front()).norm(), 3.5e-3);
    EXPECT_LT((found.back() - truth.back()).norm(), 3.5e-3);
    EXPECT_GT(found.front()[1], found.back()[1]);
}

INSTANTIATE_TEST_SUITE_P(, TrochlearGrooveBuiltin,
                         ::testing::Values(GrooveCase{"Default", 0, 7, 5, false},
                                           GrooveCase{"LateralisedSulcus", 4, 7, 5, false},
                                           GrooveCase{"EqualFacets", -3, 6, 6, false},
                                           GrooveCase{"LeftKnee", 2, 7, 5, true}),
                         [](const auto& info) { return std::string(info.param.name); });

// The angular prefilter (each section looks only at the triangles whose polar angles about the axis span it) gives
// the same line, bit for bit, as looking at every triangle: on the built-in component, turned about the axis so
// that its triangles' angles wrap around +-180 deg at different places, and with a triangle added across the axis
// (which every section must look at).
TEST(TrochlearGroove, AngularPrefilterGivesTheSameLineAsEveryTriangle) {
    const TriangleMesh base = makeFemoralComponent(FemoralComponentParams{});
    int compared = 0;
    for (const double turn_deg : {0.0, 50.0, 130.0, 180.0, 235.0, 300.0}) {
        for (const bool acrossAxis : {false, true}) {
            TriangleMesh mesh = base;
            Vec3 lo = mesh.vertices[0], hi = lo;
            for (const Vec3& v : mesh.vertices)
                for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], v[k]), hi[k] = std::max(hi[k], v[k]);
            const Vec3 c = 0.5 * (lo + hi);
            const SimTK::Rotation R(SimTK::convertDegreesToRadians(turn_deg), SimTK::ZAxis);
            for (Vec3& v : mesh.vertices) v = c + R * (v - c);
            if (acrossAxis) {  // inside the bounds, so the axis stays where it was
                const int n = static_cast<int>(mesh.vertices.size());
                mesh.vertices.push_back(c + Vec3(-5e-3, -4e-3, 0));
                mesh.vertices.push_back(c + Vec3(6e-3, -3e-3, 2e-3));
                mesh.vertices.push_back(c + Vec3(0, 7e-3, -2e-3));
                mesh.triangles.push_back({n, n + 1, n + 2});
            }
            TrochlearGrooveOptions everyTriangle;
            everyTriangle.angular_prefilter = false;
            const std::vector<Vec3> fast = findTrochlearSulcus(mesh), slow = findTrochlearSulcus(mesh, everyTriangle);
            ASSERT_EQ(fast.size(), slow.size()) << turn_deg;
            for (std::size_t i = 0; i < fast.size(); ++i)
                for (int k = 0; k < 3; ++k) EXPECT_EQ(fast[i][k], slow[i][k]) << turn_deg << " point " << i;
            if (!slow.empty()) ++compared;
        }
    }
    EXPECT_GE(compared, 6);  // a groove was found (the comparison was not of empty lines) in most of the turns
}

TEST(TrochlearGroove, FlatPlateHasNoGroove) {
    TriangleMesh m;
    m.vertices = {Vec3(0.03, -0.02, -0.03), Vec3(0.03, 0.02, -0.03), Vec3(0.03, 0.02, 0.03),
                  Vec3(0.03, -0.02, 0.03)};
    m.triangles = {{0, 2, 1}, {0, 3, 2}};
    EXPECT_TRUE(findTrochlearSulcus(m).empty());
    EXPECT_TRUE(findTrochlearSulcus(TriangleMesh{}).empty());
}

}  // namespace
}  // namespace trochlea
