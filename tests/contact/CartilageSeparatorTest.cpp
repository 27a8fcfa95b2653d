// Tests of the cartilage separator: the penalty law's closed form, the ray gap's geometry (the surface point lies on
// the sphere and on the point's normal line), a single point against a plane-like patella in a Simbody system
// (closed-form force at a gap, zero beyond the clearance, damping), the force along the normal with no moment about
// the surface point, and zero net lateral force on a centred patella between mirror-symmetric points.
#include "contact/CartilageSeparator.h"

#include <gtest/gtest.h>

#include <cmath>

namespace trochlea {
namespace {

using SimTK::Vec3;

SeparatorLaw law(double clearance, double k, double e, double c = 0) {
    SeparatorLaw l;
    l.clearance = clearance;
    l.stiffness = k;
    l.exponent = e;
    l.damping = c;
    return l;
}

TEST(SeparatorLaw, ClosedFormTensionFree) {
    const SeparatorLaw l = law(1e-3, 3e7, 2.0, 2.0);
    EXPECT_DOUBLE_EQ(separatorForce(l, 0.4e-3, 0), 3e7 * 0.16e-6);
    EXPECT_DOUBLE_EQ(separatorForce(l, 0.4e-3, 0.1), 3e7 * 0.16e-6 * 1.2);
    EXPECT_EQ(separatorForce(l, 0, 0), 0.0);
    EXPECT_EQ(separatorForce(l, -1e-4, 0), 0.0);
    EXPECT_EQ(separatorForce(l, 0.4e-3, -1.0), 0.0);  // separating fast: damping would pull, the law stays >= 0
    const SeparatorLaw hertzLike = law(1e-3, 1e6, 1.5);
    EXPECT_NEAR(separatorForce(hertzLike, 0.25e-3, 0), 1e6 * std::pow(0.25e-3, 1.5), 1e-15);
}

TEST(SeparatorGap, SurfacePointOnTheSphereAndOnTheNormalLine) {
    const Vec3 p(0.001, -0.002, 0.003);
    const Vec3 n = Vec3(1, 0.3, -0.2).normalize();
    const double R = 0.02;
    // Centres around the point, some off the normal line.
    for (const Vec3& c : {Vec3(0.021, 0.0, 0.004), Vec3(0.02, 0.006, -0.003), Vec3(0.019, -0.01, 0.01)}) {
        double gap;
        Vec3 q;
        ASSERT_TRUE(separatorGap(p, n, c, R, 0.01, gap, q));
        EXPECT_NEAR((q - c).norm(), R, 1e-15);                  // on the sphere
        EXPECT_NEAR(SimTK::cross(q - p, n).norm(), 0, 1e-15);    // on p's normal line
        EXPECT_NEAR(SimTK::dot(q - p, n), gap, 1e-15);           // gap measured along n
        // the nearer of the two intersections: the far one is 2 sqrt(R^2 - rho^2) further along n
        EXPECT_LT(SimTK::dot(q - c, n), 0.0);
    }
    double gap;
    Vec3 q;
    EXPECT_FALSE(separatorGap(p, n, p + 0.03 * n, R, 0.005, gap, q));  // |c - p| >= R + clearance
    const Vec3 side = SimTK::cross(n, Vec3(0, 0, 1)).normalize();
    EXPECT_FALSE(separatorGap(p, n, p + 0.001 * n + 0.0201 * side, R, 0.05, gap, q));  // rho >= R
}

// A body on a slider along ground X carries the patellar sphere (centre at its origin); ground holds the points.
struct SliderRig {
    SimTK::MultibodySystem system;
    SimTK::SimbodyMatterSubsystem matter{system};
    SimTK::GeneralForceSubsystem forces{system};
    SimTK::MobilizedBody::Slider slider;
    const CartilageSeparatorForce* sep = nullptr;

    SliderRig(std::vector<SeparatorPoint> points, double R, const SeparatorLaw& l) {
        SimTK::Body::Rigid body(SimTK::MassProperties(1, Vec3(0), SimTK::UnitInertia(1e-4)));
        slider = SimTK::MobilizedBody::Slider(matter.Ground(), SimTK::Transform(), body, SimTK::Transform());
        sep = new CartilageSeparatorForce(matter, SimTK::GroundIndex, std::move(points), slider.getMobilizedBodyIndex(),
                                          Vec3(0), R, l, true);
        SimTK::Force::Custom(forces, const_cast<CartilageSeparatorForce*>(sep));
        system.realizeTopology();
    }
    // Force on the slider body along X (N), from Simbody's applied body forces.
    double forceX(SimTK::State& s) {
        system.realize(s, SimTK::Stage::Dynamics);
        return system.getRigidBodyForces(s, SimTK::Stage::Dynamics)[slider.getMobilizedBodyIndex()][1][0];
    }
};

TEST(CartilageSeparatorForce, SinglePointOnPlaneLikePatellaGivesClosedFormForce) {
    const double R = 10.0;  // a 10 m sphere: plane-like over the clearance
    const double cl = 1e-3, k = 2e7, e = 2.0;
    SliderRig rig({{Vec3(0), Vec3(1, 0, 0)}}, R, law(cl, k, e));
    SimTK::State s = rig.system.getDefaultState();
    for (const double gap : {0.0, 0.2e-3, 0.5e-3, 0.9e-3}) {
        rig.slider.setQ(s, R + gap);
        EXPECT_NEAR(rig.forceX(s), k * std::pow(cl - gap, e), 1e-9 * k * cl * cl) << "gap " << gap;
    }
    for (const double gap : {1.0e-3, 1.2e-3, 5e-3}) {
        rig.slider.setQ(s, R + gap);
        EXPECT_EQ(rig.forceX(s), 0.0) << "gap " << gap;
        EXPECT_TRUE(rig.sep->evaluate(s).regions.empty());
    }
    rig.slider.setQ(s, R - 0.3e-3);  // the sphere past the point: delta > clearance, still pushing
    EXPECT_NEAR(rig.forceX(s), k * std::pow(cl + 0.3e-3, e), 1e-9 * k * cl * cl);
}

TEST(CartilageSeparatorForce, DampingActsOnTheApproachRate) {
    const double R = 10.0, cl = 1e-3, k = 2e7, e = 1.5, c = 3.0;
    SliderRig rig({{Vec3(0), Vec3(1, 0, 0)}}, R, law(cl, k, e, c));
    SimTK::State s = rig.system.getDefaultState();
    rig.slider.setQ(s, R + 0.4e-3);
    rig.slider.setU(s, -0.05);  // approaching at 50 mm/s: delta rate +0.05 m/s
    const double elastic = k * std::pow(0.6e-3, e);
    EXPECT_NEAR(rig.forceX(s), elastic * (1 + c * 0.05), 1e-9 * elastic);
    rig.slider.setU(s, 0.05);
    EXPECT_NEAR(rig.forceX(s), elastic * (1 - c * 0.05), 1e-9 * elastic);
}

// A free patella (sphere centre off its origin), one point with a tilted normal: the resultant on the patella is
// F n, and its moment about the surface point q is zero (the force acts at q along n).
TEST(CartilageSeparatorForce, ForceIsAlongTheNormal) {
    SimTK::MultibodySystem system;
    SimTK::SimbodyMatterSubsystem matter(system);
    SimTK::GeneralForceSubsystem forces(system);
    SimTK::Body::Rigid body(SimTK::MassProperties(1, Vec3(0), SimTK::UnitInertia(1e-4)));
    SimTK::MobilizedBody::Free patella(matter.Ground(), SimTK::Transform(), body, SimTK::Transform());
    const Vec3 n = Vec3(1, 0.4, -0.3).normalize();
    const Vec3 p(0.002, 0.001, -0.004);
    const Vec3 p_PC(-0.01, 0.003, 0.002);
    const double R = 0.025, cl = 1e-3, k = 5e6, e = 2;
    auto* sep = new CartilageSeparatorForce(matter, SimTK::GroundIndex, {{p, n}}, patella.getMobilizedBodyIndex(),
                                            p_PC, R, law(cl, k, e), true);
    SimTK::Force::Custom(forces, sep);
    system.realizeTopology();
    SimTK::State s = system.getDefaultState();
    // Patella rotated; its sphere centre 0.6 mm inside the clearance along n and 4 mm off the normal line.
    const SimTK::Rotation R_GP(SimTK::BodyRotationSequence, 0.3, SimTK::XAxis, -0.2, SimTK::YAxis, 0.5, SimTK::ZAxis);
    const Vec3 side = SimTK::cross(n, Vec3(0, 0, 1)).normalize();
    const double rho = 0.004;
    const Vec3 c_G = p + (0.4e-3 + std::sqrt(R * R - rho * rho)) * n + rho * side;
    patella.setQToFitTransform(s, SimTK::Transform(R_GP, c_G - R_GP * p_PC));
    system.realize(s, SimTK::Stage::Dynamics);
    const SimTK::SpatialVec F = system.getRigidBodyForces(s, SimTK::Stage::Dynamics)[patella.getMobilizedBodyIndex()];
    const double expected = k * std::pow(cl - 0.4e-3, e);
    EXPECT_NEAR(F[1].norm(), expected, 1e-9 * expected);
    EXPECT_NEAR(SimTK::cross(F[1], n).norm(), 0, 1e-12 * expected);
    EXPECT_GT(SimTK::dot(F[1], n), 0);
    const PfContactResult r = sep->evaluate(s);
    ASSERT_EQ(r.regions.size(), 1u);
    // Simbody reports the moment about the body origin (at X_GP.p()); about q it must vanish.
    const Vec3 origin_G = patella.getBodyOriginLocation(s);
    const Vec3 momentAboutQ = F[0] - SimTK::cross(r.regions[0].point_G - origin_G, F[1]);
    EXPECT_NEAR(momentAboutQ.norm(), 0, 1e-12 * expected);
}

// A V-groove of points mirror-symmetric about z = 0 (facet normals (cos a, 0, +/- sin a)): a sphere centred on the
// groove feels no net lateral force; moved laterally it is pushed back medially.
TEST(CartilageSeparatorForce, SymmetricPointsGiveZeroLateralForceOnACentredPatella) {
    std::vector<SeparatorPoint> pts;
    const double a = 0.35;  // facet inclination, rad
    for (int side : {-1, 1})
        for (int i = 1; i <= 20; ++i)
            for (int j = -10; j <= 10; ++j) {
                const double s = 0.0008 * i;  // along the facet, away from the sulcus
                pts.push_back({Vec3(s * std::sin(a), 0.0008 * j, side * s * std::cos(a)),
                               Vec3(std::cos(a), 0, -side * std::sin(a))});
            }
    SimTK::MultibodySystem system;
    SimTK::SimbodyMatterSubsystem matter(system);
    SimTK::GeneralForceSubsystem forces(system);
    SimTK::Body::Rigid body(SimTK::MassProperties(1, Vec3(0), SimTK::UnitInertia(1e-4)));
    SimTK::MobilizedBody::Translation patella(matter.Ground(), SimTK::Transform(), body, SimTK::Transform());
    const double R = 0.02;
    auto* sep = new CartilageSeparatorForce(matter, SimTK::GroundIndex, pts, patella.getMobilizedBodyIndex(), Vec3(0),
                                            R, law(1e-3, 1e7, 2), true);
    SimTK::Force::Custom(forces, sep);
    system.realizeTopology();
    SimTK::State s = system.getDefaultState();
    // Resting on both facets: the sphere touching the facet planes at distance R/sin... centre on the x axis.
    const double xTouch = R / std::cos(a);  // centre distance from the groove's apex line when tangent to both facets
    patella.setQ(s, Vec3(xTouch + 0.5e-3, 0, 0));
    system.realize(s, SimTK::Stage::Dynamics);
    const Vec3 f = system.getRigidBodyForces(s, SimTK::Stage::Dynamics)[patella.getMobilizedBodyIndex()][1];
    ASSERT_GT(f[0], 0);
    EXPECT_LT(std::abs(f[2]), 1e-12 * f[0]);
    const PfContactResult r = sep->evaluate(s);
    EXPECT_NEAR(r.medial_N, r.lateral_N, 1e-12 * r.total_N);
    patella.setQ(s, Vec3(xTouch + 0.5e-3, 0, 0.5e-3));  // shifted laterally
    system.realize(s, SimTK::Stage::Dynamics);
    EXPECT_LT(system.getRigidBodyForces(s, SimTK::Stage::Dynamics)[patella.getMobilizedBodyIndex()][1][2], 0);
}

// The grid culling visits every point that acts: on a curved sheet of 40,401 points, at sphere positions over it,
// the evaluation equals the brute-force sum over all points of the law along each normal.
TEST(CartilageSeparatorForce, GridCullingMatchesBruteForce) {
    std::vector<SeparatorPoint> pts;
    const double Rs = 0.03;  // sheet x = (y^2 + z^2) / (2 Rs), normal toward +x
    for (int j = -100; j <= 100; ++j)
        for (int i = -100; i <= 100; ++i) {
            const double y = 0.0004 * j, z = 0.0004 * i;
            pts.push_back({Vec3((y * y + z * z) / (2 * Rs), y, z), Vec3(1, -y / Rs, -z / Rs).normalize()});
        }
    SimTK::MultibodySystem system;
    SimTK::SimbodyMatterSubsystem matter(system);
    SimTK::GeneralForceSubsystem forces(system);
    SimTK::Body::Rigid body(SimTK::MassProperties(1, Vec3(0), SimTK::UnitInertia(1e-4)));
    SimTK::MobilizedBody::Translation patella(matter.Ground(), SimTK::Transform(), body, SimTK::Transform());
    const double R = 0.02;
    const SeparatorLaw l = law(1e-3, 1e7, 1.7);
    auto* sep = new CartilageSeparatorForce(matter, SimTK::GroundIndex, pts, patella.getMobilizedBodyIndex(), Vec3(0),
                                            R, l, true);
    SimTK::Force::Custom(forces, sep);
    system.realizeTopology();
    SimTK::State s = system.getDefaultState();
    int acting = 0;
    for (const Vec3& c : {Vec3(0.0205, 0, 0), Vec3(0.021, 0.011, -0.007), Vec3(0.0235, -0.02, 0.019),
                         Vec3(0.019, 0.03, 0.03), Vec3(0.5, 0, 0)}) {
        patella.setQ(s, c);
        system.realize(s, SimTK::Stage::Velocity);
        Vec3 brute(0);
        int n = 0;
        for (const SeparatorPoint& sp : pts) {
            double gap;
            Vec3 q;
            if (!separatorGap(sp.p_F, sp.n_F, c, R, l.clearance, gap, q) || !(l.clearance - gap > 0)) continue;
            brute += separatorForce(l, l.clearance - gap, 0) * sp.n_F;
            ++n;
        }
        const PfContactResult r = sep->evaluate(s);
        EXPECT_EQ(int(r.regions.size()), n);
        EXPECT_NEAR((r.force_on_sphere_G - brute).norm(), 0, 1e-12 * (brute.norm() + 1e-30));
        acting += n;
    }
    EXPECT_GT(acting, 100);  // the positions do reach the sheet
}

TEST(SeparatorPointsFromMesh, VertexNormalsOfAFlatGridFaceItsOutwardSide) {
    TriangleMesh m;
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) m.vertices.push_back(Vec3(0.001 * i, 0.001 * j, 0));
    for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 2; ++i) {
            const int v = j * 3 + i;
            m.triangles.push_back({v, v + 1, v + 4});
            m.triangles.push_back({v, v + 4, v + 3});
        }
    m.vertices.push_back(Vec3(1, 1, 1));  // unused: dropped
    const SimTK::Transform X_FM(SimTK::Rotation(SimTK::Pi / 2, SimTK::YAxis), Vec3(0.01, 0, 0));  // mesh z -> +X
    const auto pts = separatorPointsFromMesh(m, X_FM);
    ASSERT_EQ(pts.size(), 9u);
    for (const auto& sp : pts) {
        EXPECT_NEAR((sp.n_F - Vec3(1, 0, 0)).norm(), 0, 1e-15);
        EXPECT_NEAR(sp.p_F[0], 0.01, 1e-15);
    }
}

}  // namespace
}  // namespace trochlea
