// The real-geometry case: the Grand Challenge DM femoral component (read where it lies, in metres, in its own
// femur_implant frame) and the sphere fitted to the DM button's dome. Skips, saying so, without ../shared.
#include "bodies/MeshIO.h"
#include "bodies/SphereFit.h"
#include "contact/HertzLaw.h"
#include "contact/MeshScene.h"
#include "contact/SphereMeshContactForce.h"
#include "contact/SphereMeshQuery.h"

#include "TestPaths.h"

#include <Simbody.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

using namespace trochlea;
using SimTK::Vec3;

namespace {

struct DmContactCase {
    std::shared_ptr<const MeshScene> femoral;
    Sphere button;
    Vec3 p_M;  // a point on the anterior trochlea
    Vec3 n_M;  // its outward vertex normal
};

bool loadDm(DmContactCase& c) {
    const std::string dir = test::dmGeometryDir();
    if (dir.empty()) return false;
    c.femoral = std::make_shared<const MeshScene>(loadMesh(dir + "/femoral_component_contact.stl", 1.0));
    c.button = fitArticularSphere(loadMesh(dir + "/patellar_button_contact.stl", 1.0)).sphere;
    // The most anterior triangle facing anteriorly: on the anterior flange, a convex crest.
    double best = -1e9;
    for (int t = 0; t < c.femoral->triangleCount(); ++t) {
        const auto& T = c.femoral->triangle(t);
        if (T.n[0] < 0.97) continue;
        const Vec3 centroid = (T.a + T.b + T.c) / 3;
        if (centroid[0] > best) {
            best = centroid[0];
            c.p_M = centroid;
            c.n_M = T.n;
        }
    }
    return best > -1e9;
}

TEST(DmContact, SpherePlacedOnTheTrochleaFindsOneRegionAtThatDepth) {
    DmContactCase c;
    if (!loadDm(c)) GTEST_SKIP() << "shared DM geometry folder is absent";
    const double depth = 0.2e-3;
    const Vec3 centre = c.p_M + (c.button.radius - depth) * c.n_M;
    SphereQueryWorkspace ws;
    std::vector<ContactRegion> regions;
    findSphereContacts(*c.femoral, centre, c.button.radius, -c.n_M, -1, ws, regions);
    ASSERT_EQ(regions.size(), 1u);
    // The face of the chosen triangle is at `depth`; a neighbouring face can only be deeper by its faceting
    // (the convex crest bulges outward by at most a few micrometres over 1 mm triangles).
    EXPECT_GE(regions[0].depth, depth - 1e-9);
    EXPECT_LT(regions[0].depth, depth + 0.02e-3);
    EXPECT_LT((regions[0].point_M - c.p_M).norm(), 2e-3);
    EXPECT_GT(SimTK::dot(regions[0].normal_M, c.n_M), 0.99);
}

// The mesh is never moved: the force element queries it in its own frame through X_GM. Placing the mesh body's
// mesh frame anywhere in ground and the sphere correspondingly gives the same contact, transformed.
TEST(DmContact, ForceElementQueriesTheMeshInItsOwnFrame) {
    DmContactCase c;
    if (!loadDm(c)) GTEST_SKIP() << "shared DM geometry folder is absent";
    const double depth = 0.15e-3;
    const Vec3 centre_M = c.p_M + (c.button.radius - depth) * c.n_M;
    SphereQueryWorkspace ws;
    std::vector<ContactRegion> regions;
    findSphereContacts(*c.femoral, centre_M, c.button.radius, -c.n_M, -1, ws, regions,
                       RegionSummary::OverlapWeighted);
    ASSERT_EQ(regions.size(), 1u);
    const double Estar = effectiveModulus(193e9, 0.29, 550e6, 0.46);

    SimTK::MultibodySystem sys;
    SimTK::SimbodyMatterSubsystem matter(sys);
    SimTK::GeneralForceSubsystem forces(sys);
    SimTK::MobilizedBody::Free ball(matter.Ground(), SimTK::Transform(),
                                    SimTK::Body::Rigid(SimTK::MassProperties(0.03, Vec3(0), SimTK::Inertia(1e-6))),
                                    SimTK::Transform());
    const SimTK::Transform X_GM(SimTK::Rotation(SimTK::BodyRotationSequence, 0.3, SimTK::XAxis, -0.5, SimTK::YAxis,
                                                1.1, SimTK::ZAxis),
                                Vec3(0.1, -0.2, 0.05));
    SphereContactParams p;
    p.p_PS = Vec3(0);
    p.radius = c.button.radius;
    p.cap_axis_P = Vec3(-1, 0, 0);
    p.cap_half_angle = SimTK::Pi;  // accept every direction
    p.Estar = Estar;
    p.c_H = 0;
    p.use_mesh_curvature = true;
    p.lateral_is_plus_z = true;
    p.region_summary = RegionSummary::OverlapWeighted;
    auto* impl = new SphereMeshContactForce(matter, matter.Ground().getMobilizedBodyIndex(), X_GM, c.femoral,
                                            ball.getMobilizedBodyIndex(), p);
    SimTK::Force::Custom(forces, impl);
    sys.realizeTopology();
    SimTK::State s = sys.getDefaultState();
    ball.setQToFitTransform(s, SimTK::Transform(X_GM * centre_M));
    sys.realize(s, SimTK::Stage::Velocity);
    const PfContactResult r = impl->evaluate(s);
    ASSERT_EQ(r.regions.size(), 1u);
    EXPECT_NEAR(r.regions[0].depth, regions[0].depth, 1e-12);
    EXPECT_LT((r.regions[0].point_G - X_GM * regions[0].point_M).norm(), 1e-12);
    EXPECT_LT((r.regions[0].normal_G - X_GM.R() * regions[0].normal_M).norm(), 1e-12);
    // The force pushes the sphere away from the component along the normal, with the Hertz magnitude for this
    // depth and the surface curvature found at the point.
    EXPECT_GT(SimTK::dot(r.force_on_sphere_G, X_GM.R() * regions[0].normal_M), 0);
    EXPECT_NEAR(r.force_on_sphere_G.norm(), r.total_N, 1e-9 * r.total_N);
    const RelativeRadii rr = sphereOnSurfaceRadii(c.button.radius, regions[0].kappa1, regions[0].kappa2);
    EXPECT_NEAR(r.total_N, hertzEllipticForce(Estar, rr.Rx, rr.Ry, regions[0].depth), 1e-9 * r.total_N);
}

}  // namespace
