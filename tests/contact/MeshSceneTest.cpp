// Tests of MeshScene: validation, welding and adjacency, and per-vertex curvature against analytic surfaces.
#include "contact/MeshScene.h"

#include "ContactTestMeshes.h"
#include "engine/Error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace trochlea {
namespace {

using SimTK::Vec3;
constexpr double kPi = 3.14159265358979323846;

TEST(MeshScene, RejectsEmptyMeshAndBadIndices) {
    EXPECT_THROW(MeshScene(TriangleMesh{}), InputError);
    TriangleMesh bad;
    bad.vertices = {Vec3(0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
    bad.triangles = {{0, 1, 3}};
    EXPECT_THROW(MeshScene{bad}, InputError);
}

TEST(MeshScene, WeldsTriangleSoupAndFindsNeighbours) {
    // Three triangles around a fan, given as an unwelded soup (as from STL): 0-1, 1-2 share edges, 0-2 share the
    // hub.
    TriangleMesh soup;
    const Vec3 hub(0), p[4] = {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(-1, 0, 0), Vec3(0, -1, 0)};
    for (int t = 0; t < 3; ++t) {
        const int base = static_cast<int>(soup.vertices.size());
        soup.vertices.insert(soup.vertices.end(), {hub, p[t], p[t + 1]});
        soup.triangles.push_back({base, base + 1, base + 2});
    }
    // A fourth triangle far away, unconnected.
    soup.vertices.insert(soup.vertices.end(), {Vec3(5, 5, 0), Vec3(6, 5, 0), Vec3(5, 6, 0)});
    soup.triangles.push_back({9, 10, 11});
    const MeshScene scene(soup);
    EXPECT_EQ(scene.triangleCount(), 4);
    EXPECT_EQ(scene.weldedVertexCount(), 5 + 3);
    EXPECT_EQ(scene.neighbours(0), (std::vector<int>{1, 2}));
    EXPECT_EQ(scene.neighbours(1), (std::vector<int>{0, 2}));
    EXPECT_TRUE(scene.neighbours(3).empty());
    EXPECT_EQ(scene.boundsMax_M(), Vec3(6, 6, 0));
    EXPECT_EQ(scene.boundsMin_M(), Vec3(-1, -1, 0));
    EXPECT_NEAR(scene.triangle(0).n[2], 1.0, 1e-15);
}

// Analytic curvature at interior vertices (two rings away from the patch border, where the fit is one-sided).
template <class Check>
void forInteriorVertices(const MeshScene& scene, int nu, int nv, Check check) {
    for (int j = 2; j <= nv - 2; ++j) {
        for (int i = 2; i <= nu - 2; ++i) check(j * (nu + 1) + i);
    }
}

TEST(MeshSceneCurvature, SpherePatchIsUmbilicConvex) {
    const double R = 0.03;
    const int nTh = 40, nPh = 60;
    const MeshScene scene(test::spherePatch(R, 0.5, kPi - 0.5, nTh, 0, kPi, nPh));
    double worst = 0;
    forInteriorVertices(scene, nTh, nPh, [&](int v) {
        const Vec3 n = scene.vertexNormal_M(v);
        const Vec3 radial = scene.mesh().vertices[v] / R;
        EXPECT_NEAR(SimTK::dot(n, radial), 1.0, 1e-6);
        // Evaluate through curvatureAt at a vertex: weights (1,0,0) of a triangle starting at v.
        const SimTK::SymMat33& S = scene.vertexShapeOperator_M(v);
        const Vec3 t1 = SimTK::UnitVec3(radial).perp(), t2 = SimTK::cross(radial, t1);
        for (const Vec3& t : {t1, t2, (t1 + t2) / std::sqrt(2.0)}) {
            const double k = SimTK::dot(t, S * t);
            worst = std::max(worst, std::abs(k * R - 1));
        }
    });
    EXPECT_LT(worst, 0.01);  // 1 %: quadric fit of a 2-ring 4.5 deg wide, where the quartic term is ~1e-3
}

// Without fit_curvature the scene has the same triangles and topology and no curvature, and says so when asked.
TEST(MeshSceneCurvature, SceneWithoutCurvatureRefusesCurvatureQueries) {
    MeshSceneOptions options;
    options.fit_curvature = false;
    const TriangleMesh mesh = test::spherePatch(0.03, 0.5, kPi - 0.5, 10, 0, kPi, 12);
    const MeshScene bare(mesh, options), fitted(mesh);
    EXPECT_FALSE(bare.hasCurvature());
    EXPECT_TRUE(fitted.hasCurvature());
    ASSERT_EQ(bare.triangleCount(), fitted.triangleCount());
    for (int t = 0; t < bare.triangleCount(); ++t) {
        EXPECT_EQ(bare.triangle(t).n, fitted.triangle(t).n);
        EXPECT_EQ(bare.neighbours(t), fitted.neighbours(t));
    }
    EXPECT_THROW(bare.shapeOperatorAt(0, Vec3(1.0 / 3)), std::logic_error);
    EXPECT_THROW(bare.curvatureAt(0, Vec3(1.0 / 3), bare.triangle(0).n), std::logic_error);
}

TEST(MeshSceneCurvature, CylinderPatchConvexAroundZeroAlong) {
    const double R = 0.025;
    const int nPh = 90, nZ = 40;
    const MeshScene scene(test::cylinderPatch(R, 0, kPi, nPh, 0.02, nZ));
    forInteriorVertices(scene, nPh, nZ, [&](int v) {
        const Vec3 p = scene.mesh().vertices[v];
        const Vec3 radial(p[0] / R, p[1] / R, 0);
        // Triangle 2*(j*nPh + i) starts at vertex (i, j); use weights (1,0,0).
        const int i = v % (nPh + 1), j = v / (nPh + 1);
        const int t = 2 * (j * nPh + i);
        ASSERT_EQ(scene.mesh().triangles[t][0], v);
        const SurfaceCurvature c = scene.curvatureAt(t, Vec3(1, 0, 0), radial);
        EXPECT_NEAR(c.kappa1 * R, 1.0, 0.01);
        EXPECT_NEAR(c.kappa2 * R, 0.0, 0.01);
        EXPECT_LT(std::abs(c.dir1_M[2]), 0.01);  // kappa1 runs around the cylinder, not along the axis
    });
}

TEST(MeshSceneCurvature, GrooveIsConcaveAcross) {
    const double Rg = 0.03;
    const int nTh = 60, nX = 40;
    const MeshScene scene(test::cylindricalGroove(Rg, 0.3, nTh, 0.01, nX));
    forInteriorVertices(scene, nX, nTh, [&](int v) {
        const int i = v % (nX + 1), j = v / (nX + 1);
        const int t = 2 * (j * nX + i);
        const Vec3 p = scene.mesh().vertices[v];
        const Vec3 toAxis = Vec3(0, -p[1], Rg - p[2]) / Rg;
        const SurfaceCurvature c = scene.curvatureAt(t, Vec3(1, 0, 0), toAxis);
        EXPECT_NEAR(c.kappa1 * Rg, 0.0, 0.01);   // straight along x
        EXPECT_NEAR(c.kappa2 * Rg, -1.0, 0.01);  // concave across
        EXPECT_NEAR(std::abs(c.dir1_M[0]), 1.0, 1e-4);
    });
}

TEST(MeshSceneCurvature, FlatGridIsFlat) {
    const MeshScene scene(test::flatGrid(0.01, 10));
    for (int v = 0; v < scene.weldedVertexCount(); ++v) {
        const SimTK::SymMat33& S = scene.vertexShapeOperator_M(v);
        for (int r = 0; r < 3; ++r) {
            for (int c = 0; c <= r; ++c) EXPECT_NEAR(S(r, c), 0.0, 1e-9);  // lower triangle: S is symmetric
        }
    }
}

}  // namespace
}  // namespace trochlea
