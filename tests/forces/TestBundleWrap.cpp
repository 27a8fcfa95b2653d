// A Blankevoort bundle wrapping over a cylinder fixed in a third body (BundlePath with a BundleWrap, as the model file's `wrap:` builds it), in
// small Simbody systems of three bodies on pins about skew axes: the wrapped length against the closed form of a
// geodesic over a cylinder, the end forces along the end segments (tangent to the cylinder), zero net force and
// moment of all the element's body forces, and the generalized forces equal to -T dL/dq (moment arms) with dL/dq
// by central differences of the length; plus the lengthening speed against d/dt of the length.
#include "engine/Error.h"
#include "forces/BundleForce.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

namespace trochlea {
namespace {

using namespace SimTK;

// Three bodies on pins (femur = body A holds the origin, tibia = body B the insertion, patella = body C the
// cylinder), pins about skew axes through offset points, so no symmetry hides an error.
struct WrapRig {
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    MobilizedBody::Pin a, b, c;
    const BundleForce* bundle = nullptr;
    State state;

    WrapRig(const BundleDescription& d, double slack) {
        const Body::Rigid body(SimTK::MassProperties(1.0, Vec3(0), UnitInertia(1e-3)));
        a = MobilizedBody::Pin(matter.Ground(), Transform(Rotation(0.3, XAxis), Vec3(0.01, 0.02, 0)), body,
                               Transform());
        b = MobilizedBody::Pin(matter.Ground(), Transform(Rotation(-0.4, YAxis), Vec3(0.0, -0.03, 0.01)), body,
                               Transform());
        c = MobilizedBody::Pin(matter.Ground(), Transform(Rotation(0.7, XAxis), Vec3(-0.01, 0, 0.005)), body,
                               Transform());
        std::array<MobilizedBodyIndex, 3> ids{a.getMobilizedBodyIndex(), b.getMobilizedBodyIndex(),
                                              c.getMobilizedBodyIndex()};
        auto* impl = new BundleForce(matter, d, slack, ids);
        bundle = impl;
        Force::Custom(forces, impl);
        system.realizeTopology();
        state = system.getDefaultState();
    }
    void setQ(const Vec3& q) {
        a.setOneQ(state, 0, q[0]);
        b.setOneQ(state, 0, q[1]);
        c.setOneQ(state, 0, q[2]);
        system.realize(state, Stage::Position);
    }
};

BundleDescription wrappedBundle() {
    BundleDescription d;
    d.name = "wrapped";
    d.group = "test";
    d.law = BundleDescription::Law::Blankevoort;
    d.stiffness = 2000;
    d.damping = 0;
    d.path = {{BodyId::Femur, Vec3(0.0, 0.05, 0.004)}, {BodyId::Tibia, Vec3(0.006, -0.045, -0.003)}};
    BundleWrapCylinder w;
    w.body = BodyId::Patella;
    w.centre_B = Vec3(0.018, 0.0, 0.0);
    w.axis_B = Vec3(0.1, 0, 1).normalize();
    w.radius = 0.015;
    d.wrap_cylinder = w;
    return d;
}

// The geodesic over a cylinder from I to O: unrolled, a straight line whose planar part is tangent + arc + tangent,
// sqrt(d^2 - r^2) each side and r times the angle between the tangent points (the angle between I and O around the
// axis less acos(r/d_I) + acos(r/d_O)), and whose axial part is the axial separation.
double closedFormLength(const Vec3& p_I, const Vec3& p_O, const Vec3& centre, const Vec3& axis, double r) {
    const Vec3 a = axis / axis.norm();
    const Vec3 s_I = p_I - centre, s_O = p_O - centre;
    const Vec3 q_I = s_I - dot(s_I, a) * a, q_O = s_O - dot(s_O, a) * a;
    const double d_I = q_I.norm(), d_O = q_O.norm();
    const double between = std::acos(std::clamp(dot(q_I, q_O) / (d_I * d_O), -1.0, 1.0));  // the short way
    const double planar =
        std::sqrt(d_I * d_I - r * r) + std::sqrt(d_O * d_O - r * r) + r * (between - std::acos(r / d_I) - std::acos(r / d_O));
    const double axial = dot(s_O - s_I, a);
    return std::sqrt(planar * planar + axial * axial);
}

struct Poses {
    std::vector<Vec3> q{{0, 0, 0}, {0.2, -0.1, 0.15}, {-0.15, 0.25, -0.2}, {0.3, 0.1, 0.3}};
};

TEST(BundleWrap, LengthIsTheClosedFormGeodesicAndSlackChecksStillApply) {
    const BundleDescription d = wrappedBundle();
    WrapRig rig(d, 0.08);
    int wrapped = 0;
    for (const Vec3& q : Poses().q) {
        rig.setQ(q);
        const Vec3 p_I = rig.a.findStationLocationInGround(rig.state, d.path[0].station_B);
        const Vec3 p_O = rig.b.findStationLocationInGround(rig.state, d.path[1].station_B);
        const Transform& X_GC = rig.c.getBodyTransform(rig.state);
        const WrapPath w = rig.bundle->path().calcSegments_G(rig.matter, rig.state).front();
        ASSERT_TRUE(w.wraps) << q;
        ++wrapped;
        const double L = rig.bundle->calcLength(rig.state);
        EXPECT_NEAR(L, closedFormLength(p_I, p_O, X_GC * d.wrap_cylinder->centre_B,
                                        X_GC.R() * d.wrap_cylinder->axis_B, d.wrap_cylinder->radius),
                    1e-12)
            << q;
        EXPECT_GT(L, (p_O - p_I).norm() + 1e-4) << q;  // longer than the straight line it replaces
    }
    EXPECT_EQ(wrapped, 4);
}

TEST(BundleWrap, EndForcesAlongTheTangentSegmentsAndZeroNetForceAndMoment) {
    const BundleDescription d = wrappedBundle();
    WrapRig rig(d, 0.08);
    for (const Vec3& q : Poses().q) {
        rig.setQ(q);
        const double T = rig.bundle->calcTension(rig.state);
        ASSERT_GT(T, 10.0);
        Vector_<SpatialVec> F(rig.matter.getNumBodies(), SpatialVec(Vec3(0), Vec3(0)));
        Vector_<Vec3> particles;
        Vector mobility(rig.state.getNU(), 0.0);
        rig.bundle->calcForce(rig.state, F, particles, mobility);
        const WrapPath w = rig.bundle->path().calcSegments_G(rig.matter, rig.state).front();
        const Vec3 p_I = rig.a.findStationLocationInGround(rig.state, d.path[0].station_B);
        const Vec3 p_O = rig.b.findStationLocationInGround(rig.state, d.path[1].station_B);
        // The end bodies: tension along the segment toward the tangent point, the segment tangent to the
        // cylinder there (perpendicular to the radius).
        const Vec3 fA = F[rig.a.getMobilizedBodyIndex()][1], fB = F[rig.b.getMobilizedBodyIndex()][1];
        EXPECT_NEAR((fA - T * (w.p_TI - p_I).normalize()).norm(), 0, 1e-9 * T) << q;
        EXPECT_NEAR((fB - T * (w.p_TO - p_O).normalize()).norm(), 0, 1e-9 * T) << q;
        const Transform& X_GC = rig.c.getBodyTransform(rig.state);
        const Vec3 axis = X_GC.R() * d.wrap_cylinder->axis_B, centre = X_GC * d.wrap_cylinder->centre_B;
        Vec3 radial = w.p_TI - centre;
        radial -= dot(radial, axis) * axis;
        EXPECT_NEAR(radial.norm(), d.wrap_cylinder->radius, 1e-12);
        EXPECT_NEAR(dot(radial, (w.p_TI - p_I).normalize()), 0, 1e-12) << q;
        // Moment of A's force about its station: the force acts at p_I (body A's origin is at the pin's point).
        const Vec3 oA = rig.a.getBodyOriginLocation(rig.state);
        EXPECT_NEAR((F[rig.a.getMobilizedBodyIndex()][0] - cross(p_I - oA, fA)).norm(), 0, 1e-9 * T);
        // Net of everything the element applies, about ground's origin: zero.
        Vec3 force(0), moment(0);
        for (MobilizedBodyIndex i(0); i < rig.matter.getNumBodies(); ++i) {
            const Vec3 o = rig.matter.getMobilizedBody(i).getBodyOriginLocation(rig.state);
            force += F[i][1];
            moment += F[i][0] + cross(o, F[i][1]);
        }
        EXPECT_LT(force.norm(), 1e-9 * T) << q;
        EXPECT_LT(moment.norm(), 1e-9 * T * 0.05) << q;
        // The cylinder's body gets the cord's pull toward its segments, -T (u_I + u_O), with no moment about
        // the cylinder's axis (frictionless).
        const SpatialVec& Fc = F[rig.c.getMobilizedBodyIndex()];
        EXPECT_NEAR((Fc[1] + T * (w.u_I + w.u_O)).norm(), 0, 1e-9 * T);
        const Vec3 oC = rig.c.getBodyOriginLocation(rig.state);
        const Vec3 momentAboutAxisPoint = Fc[0] + cross(oC - centre, Fc[1]);
        EXPECT_NEAR(dot(momentAboutAxisPoint, axis), 0, 1e-9 * T * 0.05) << q;
    }
}

TEST(BundleWrap, GeneralizedForcesAreMinusTensionTimesDLengthDq) {
    const BundleDescription d = wrappedBundle();
    WrapRig rig(d, 0.08);
    for (const Vec3& q : Poses().q) {
        rig.setQ(q);
        const double T = rig.bundle->calcTension(rig.state);
        rig.system.realize(rig.state, Stage::Dynamics);
        Vector f;
        rig.matter.multiplyBySystemJacobianTranspose(rig.state, rig.system.getRigidBodyForces(rig.state, Stage::Dynamics),
                                                     f);
        for (int i = 0; i < 3; ++i) {
            const double h = 1e-6;
            Vec3 qp = q, qm = q;
            qp[i] += h;
            qm[i] -= h;
            rig.setQ(qp);
            const double Lp = rig.bundle->calcLength(rig.state);
            rig.setQ(qm);
            const double Lm = rig.bundle->calcLength(rig.state);
            const double dLdq = (Lp - Lm) / (2 * h);
            EXPECT_NEAR(f[i], -T * dLdq, 1e-6 * T * 0.05) << "q " << q << " coordinate " << i;
            // The lengthening speed at u = e_i is dL/dq_i (pins: qdot = u).
            rig.setQ(q);
            Vector u(3, 0.0);
            u[i] = 1;
            rig.state.updU() = u;
            rig.system.realize(rig.state, Stage::Velocity);
            EXPECT_NEAR(rig.bundle->calcLengtheningSpeed(rig.state), dLdq, 1e-7) << q << " " << i;
            rig.state.updU() = 0;
        }
        rig.setQ(q);
    }
}

TEST(BundleWrap, StraightWhenTheLineMissesTheCylinder) {
    BundleDescription d = wrappedBundle();
    d.wrap_cylinder->centre_B = Vec3(0.06, 0, 0);  // the straight line passes 4 cm beside it
    WrapRig rig(d, 0.08);
    rig.setQ(Vec3(0.1, 0.1, 0.1));
    const Vec3 p_I = rig.a.findStationLocationInGround(rig.state, d.path[0].station_B);
    const Vec3 p_O = rig.b.findStationLocationInGround(rig.state, d.path[1].station_B);
    EXPECT_FALSE(rig.bundle->path().isWrapping(rig.matter, rig.state));
    EXPECT_NEAR(rig.bundle->calcLength(rig.state), (p_O - p_I).norm(), 1e-15);
}

// A via point: each segment wraps on its own. The first segment (origin to a via point, both on A) misses the
// cylinder and is straight; the second (via point to the insertion) wraps; the length is their sum, and the
// generalized forces still equal -T dL/dq.
TEST(BundleWrap, ThreePointPathWrapsEachSegmentThatCutsTheCylinder) {
    BundleDescription d = wrappedBundle();
    const Vec3 via_A(0.0, 0.035, 0.004);
    d.path.insert(d.path.begin() + 1, PathPoint{BodyId::Femur, via_A});
    WrapRig rig(d, 0.08);
    int checked = 0;
    for (const Vec3& q : Poses().q) {
        rig.setQ(q);
        const std::vector<WrapPath> segments = rig.bundle->path().calcSegments_G(rig.matter, rig.state);
        ASSERT_EQ(segments.size(), 2u);
        ASSERT_FALSE(segments[0].wraps) << q;
        ASSERT_TRUE(segments[1].wraps) << q;
        const Vec3 p_0 = rig.a.findStationLocationInGround(rig.state, d.path[0].station_B);
        const Vec3 p_1 = rig.a.findStationLocationInGround(rig.state, via_A);
        const Vec3 p_2 = rig.b.findStationLocationInGround(rig.state, d.path[2].station_B);
        const Transform& X_GC = rig.c.getBodyTransform(rig.state);
        const double expected = (p_1 - p_0).norm() + closedFormLength(p_1, p_2, X_GC * d.wrap_cylinder->centre_B,
                                                                      X_GC.R() * d.wrap_cylinder->axis_B,
                                                                      d.wrap_cylinder->radius);
        EXPECT_NEAR(rig.bundle->calcLength(rig.state), expected, 1e-12) << q;
        ++checked;
    }
    EXPECT_EQ(checked, 4);
}

}  // namespace
}  // namespace trochlea
