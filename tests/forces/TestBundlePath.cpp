// Tests of BundlePath: summed segment length, the resultant at a via point, and the lengthening speed.
#include "forces/BundlePath.h"

#include <gtest/gtest.h>

namespace trochlea {
namespace {

using namespace SimTK;

struct TwoFreeBodies {
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    MobilizedBody::Free a, b;
    State state;
    TwoFreeBodies() {
        const Body::Rigid body(MassProperties(1.0, Vec3(0), UnitInertia(0.01)));
        a = MobilizedBody::Free(matter.Ground(), body);
        b = MobilizedBody::Free(matter.Ground(), body);
        state = system.realizeTopology();
        a.setQToFitTransform(state, Transform(Rotation(0.4, UnitVec3(1, 2, 3)), Vec3(0.1, -0.2, 0.05)));
        b.setQToFitTransform(state, Transform(Rotation(-0.7, UnitVec3(-1, 0.5, 2)), Vec3(-0.15, 0.3, 0.1)));
        a.setUToFitVelocity(state, SpatialVec(Vec3(0.3, -1.1, 0.5), Vec3(0.2, 0.4, -0.6)));
        b.setUToFitVelocity(state, SpatialVec(Vec3(-0.8, 0.2, 0.9), Vec3(-0.5, 0.1, 0.3)));
        system.realize(state, Stage::Velocity);
    }
};

TEST(BundlePath, ViaPointLengthAndResultant) {
    TwoFreeBodies m;
    const Vec3 p_AO(0.01, 0.02, -0.03), p_GV(0.0, 0.05, 0.02), p_BI(-0.02, 0.01, 0.04);
    const BundlePath path({{m.a.getMobilizedBodyIndex(), p_AO},
                           {GroundIndex, p_GV},
                           {m.b.getMobilizedBodyIndex(), p_BI}});
    const Vec3 O = m.a.getBodyTransform(m.state) * p_AO, V = p_GV, I = m.b.getBodyTransform(m.state) * p_BI;
    EXPECT_NEAR(path.calcLength(m.matter, m.state), (V - O).norm() + (I - V).norm(), 1e-15);
    EXPECT_NEAR(pathLength(path.calcPoints_G(m.matter, m.state)), (V - O).norm() + (I - V).norm(), 1e-15);

    const double T = 123.0;
    Vector_<SpatialVec> forces(m.matter.getNumBodies(), SpatialVec(Vec3(0), Vec3(0)));
    path.applyTension(m.matter, m.state, T, forces);
    const Vec3 u_VO = (O - V).normalize(), u_VI = (I - V).normalize();
    // Ground holds the via point at its origin-free station p_GV: force T (u_VO + u_VI), moment p_GV x force.
    EXPECT_LT((forces[0][1] - T * (u_VO + u_VI)).norm(), 1e-12);
    EXPECT_LT((forces[0][0] - p_GV % (T * (u_VO + u_VI))).norm(), 1e-12);
    // The origin is pulled toward the via point; moment about A's origin.
    const Vec3 r_AO_G = O - m.a.getBodyOriginLocation(m.state);
    EXPECT_LT((forces[m.a.getMobilizedBodyIndex()][1] + T * u_VO).norm(), 1e-12);
    EXPECT_LT((forces[m.a.getMobilizedBodyIndex()][0] - r_AO_G % (-T * u_VO)).norm(), 1e-12);
    EXPECT_LT((forces[m.b.getMobilizedBodyIndex()][1] + T * u_VI).norm(), 1e-12);
    // Internal forces: the three body forces sum to zero.
    EXPECT_LT((forces[0][1] + forces[1][1] + forces[2][1]).norm(), 1e-12);
}

TEST(BundlePath, LengtheningSpeedMatchesDifferencesAndPower) {
    TwoFreeBodies m;
    const BundlePath path({{m.a.getMobilizedBodyIndex(), Vec3(0.01, 0.02, -0.03)},
                           {GroundIndex, Vec3(0.0, 0.05, 0.02)},
                           {m.b.getMobilizedBodyIndex(), Vec3(-0.02, 0.01, 0.04)}});
    const double speed = path.calcLengtheningSpeed(m.matter, m.state);
    // Central difference along qdot, h = 1e-6 s: error ~ l''' h^2 ~ 1e-12 m/s.
    const Vector q0 = m.state.getQ(), qdot = m.state.getQDot();
    const double h = 1e-6;
    State s = m.state;
    s.updQ() = q0 + h * qdot;
    m.system.realize(s, Stage::Position);
    const double l_plus = path.calcLength(m.matter, s);
    s.updQ() = q0 - h * qdot;
    m.system.realize(s, Stage::Position);
    const double l_minus = path.calcLength(m.matter, s);
    EXPECT_NEAR(speed, (l_plus - l_minus) / (2 * h), 1e-8);
    EXPECT_GT(std::abs(speed), 0.1);  // the test pose really moves the path
    // Power of the tension forces equals -T * dl/dt.
    const double T = 50.0;
    Vector_<SpatialVec> forces(m.matter.getNumBodies(), SpatialVec(Vec3(0), Vec3(0)));
    path.applyTension(m.matter, m.state, T, forces);
    double power = 0;
    for (MobilizedBodyIndex i(0); i < m.matter.getNumBodies(); ++i) {
        const SpatialVec& V = m.matter.getMobilizedBody(i).getBodyVelocity(m.state);
        power += ~forces[i][0] * V[0] + ~forces[i][1] * V[1];
    }
    EXPECT_NEAR(power, -T * speed, 1e-10);
}

TEST(BundlePath, NeedsTwoPoints) {
    EXPECT_ANY_THROW(BundlePath({{GroundIndex, Vec3(0)}}));
}

// The one-pass straight path (BundleForce's force evaluation) against the separate calls: the law receives the
// same length and lengthening speed, and the body forces are the same, bit for bit, with a via point on ground, two
// consecutive points on one body (their pair cancels) and a zero-length segment.
TEST(BundlePath, OnePassStraightTensionEqualsTheSeparateCalls) {
    TwoFreeBodies m;
    const MobilizedBodyIndex A = m.a.getMobilizedBodyIndex(), B = m.b.getMobilizedBodyIndex();
    const BundlePath path({{A, Vec3(0.01, 0.02, -0.03)},
                           {A, Vec3(0.03, -0.01, 0.0)},
                           {GroundIndex, Vec3(0.0, 0.05, 0.02)},
                           {GroundIndex, Vec3(0.0, 0.05, 0.02)},
                           {B, Vec3(-0.02, 0.01, 0.04)}});
    const double length = path.calcLength(m.matter, m.state), speed = path.calcLengtheningSpeed(m.matter, m.state);
    for (const bool withSpeed : {false, true}) {
        double seenLength = -1, seenSpeed = -1;
        auto law = [&](double l, double v) {
            seenLength = l;
            seenSpeed = v;
            return 1000 * l + 50 * v;
        };
        Vector_<SpatialVec> onePass(m.matter.getNumBodies(), SpatialVec(Vec3(0), Vec3(0)));
        const double tension = path.applyStraightTension(m.matter, m.state, withSpeed, law, onePass);
        EXPECT_EQ(seenLength, length);
        EXPECT_EQ(seenSpeed, withSpeed ? speed : 0.0);
        EXPECT_EQ(tension, 1000 * length + (withSpeed ? 50 * speed : 0.0));
        Vector_<SpatialVec> separate(m.matter.getNumBodies(), SpatialVec(Vec3(0), Vec3(0)));
        path.applyTension(m.matter, m.state, tension, separate);
        for (int b = 0; b < m.matter.getNumBodies(); ++b) {
            for (int k = 0; k < 2; ++k) {
                for (int i = 0; i < 3; ++i) EXPECT_EQ(onePass[b][k][i], separate[b][k][i]) << b << " " << k << " " << i;
            }
        }
    }
    // Zero tension adds nothing; a wrapping path is refused.
    Vector_<SpatialVec> none(m.matter.getNumBodies(), SpatialVec(Vec3(0), Vec3(0)));
    path.applyStraightTension(m.matter, m.state, true, [](double, double) { return 0.0; }, none);
    for (int b = 0; b < m.matter.getNumBodies(); ++b) EXPECT_EQ(none[b], SpatialVec(Vec3(0), Vec3(0)));
    const BundlePath wrapped({{A, Vec3(0.01, 0.02, -0.03)}, {B, Vec3(-0.02, 0.01, 0.04)}},
                             BundleWrap{GroundIndex, WrapCylinder{Vec3(0), Vec3(0, 0, 1), 0.01}});
    EXPECT_THROW(wrapped.applyStraightTension(m.matter, m.state, true, [](double, double) { return 1.0; }, none),
                 std::logic_error);
}

}  // namespace
}  // namespace trochlea
