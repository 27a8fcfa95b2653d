// Tests of the quadriceps load: straight and wrapped lines of action against hand geometry, the magnitude as a
// discrete state variable, and the femoral reaction (momentum balance when the femur is a free body).
#include "engine/Error.h"
#include "forces/CylinderWrap.h"
#include "forces/QuadricepsForce.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace trochlea {
namespace {

using namespace SimTK;

// Femur and patella as free bodies (femur optionally welded to ground), the quadriceps load between them.
struct QuadricepsRig {
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    MobilizedBody femur, patella;
    const QuadricepsForce* quad = nullptr;
    State state;

    QuadricepsRig(const QuadricepsLoad& load, bool femur_is_ground, const Transform& X_GF, const Transform& X_GP) {
        const Body::Rigid body(SimTK::MassProperties(1.0, Vec3(0), UnitInertia(0.01)));
        femur = femur_is_ground ? MobilizedBody(matter.updGround()) : MobilizedBody::Free(matter.Ground(), body);
        patella = MobilizedBody::Free(matter.Ground(), body);
        auto* impl =
            new QuadricepsForce(matter, load, femur.getMobilizedBodyIndex(), patella.getMobilizedBodyIndex());
        quad = impl;
        Force::Custom(forces, impl);
        state = system.realizeTopology();
        if (!femur_is_ground) MobilizedBody::Free::downcast(femur).setQToFitTransform(state, X_GF);
        MobilizedBody::Free::downcast(patella).setQToFitTransform(state, X_GP);
        system.realize(state, Stage::Dynamics);
    }
    const SpatialVec& bodyForce(const MobilizedBody& b) const {
        return system.getRigidBodyForces(state, Stage::Dynamics)[b.getMobilizedBodyIndex()];
    }
};

QuadricepsLoad towardPoint(const Vec3& p_P_insertion, const Vec3& p_F_origin) {
    QuadricepsLoad load;
    load.force_N = 40;
    load.p_P_insertion = p_P_insertion;
    load.line = QuadricepsLoad::Line::TowardFemurPoint;
    load.p_F_origin = p_F_origin;
    return load;
}

QuadricepsLoad withWrap(QuadricepsLoad load, const Vec3& centre, const Vec3& axis, double radius) {
    load.wrap = true;
    load.wrap_centre_F = centre;
    load.wrap_axis_F = axis;
    load.wrap_radius = radius;
    return load;
}

TEST(QuadricepsForce, StraightLineTowardFemoralPoint) {
    const auto load = towardPoint(Vec3(0.008, 0.021, 0.0), Vec3(0.02, 0.25, 0.0));
    const Transform X_GP(Rotation(0.5, ZAxis), Vec3(0.04, -0.01, 0.003));
    QuadricepsRig rig(load, true, Transform(), X_GP);
    const Vec3 I_G = X_GP * load.p_P_insertion;
    const Vec3 u = (load.p_F_origin - I_G).normalize();
    EXPECT_LT((rig.quad->calcDirection_G(rig.state) - u).norm(), 1e-14);
    EXPECT_FALSE(rig.quad->isWrapping(rig.state));
    EXPECT_DOUBLE_EQ(rig.quad->getMagnitude(rig.state), 40.0);
    // On the patella: 40 N along u at the insertion (moment about the patellar origin r x F).
    EXPECT_LT((rig.bodyForce(rig.patella)[1] - 40.0 * u).norm(), 1e-12);
    EXPECT_LT((rig.bodyForce(rig.patella)[0] - (I_G - X_GP.p()) % (40.0 * u)).norm(), 1e-12);
    EXPECT_EQ(rig.quad->calcPotentialEnergy(rig.state), 0.0);
}

TEST(QuadricepsForce, MagnitudeChangesThroughTheState) {
    const auto load = towardPoint(Vec3(0.008, 0.021, 0.0), Vec3(0.02, 0.25, 0.0));
    QuadricepsRig rig(load, true, Transform(), Transform(Vec3(0.04, -0.01, 0.0)));
    const Vec3 u = rig.quad->calcDirection_G(rig.state);
    rig.quad->setMagnitude(rig.state, 250.0);
    EXPECT_EQ(rig.state.getSystemStage(), Stage::Velocity);  // Dynamics invalidated
    EXPECT_DOUBLE_EQ(rig.quad->getMagnitude(rig.state), 250.0);
    rig.system.realize(rig.state, Stage::Dynamics);
    EXPECT_LT((rig.bodyForce(rig.patella)[1] - 250.0 * u).norm(), 1e-11);
    rig.quad->setMagnitude(rig.state, 0.0);
    rig.system.realize(rig.state, Stage::Dynamics);
    EXPECT_EQ(rig.bodyForce(rig.patella)[1].norm(), 0.0);
    EXPECT_THROW(rig.quad->setMagnitude(rig.state, -1.0), InputError);
    EXPECT_THROW(rig.quad->setMagnitude(rig.state, NAN), InputError);
    // A copy of the state carries its own magnitude.
    State copy = rig.state;
    rig.quad->setMagnitude(copy, 10.0);
    EXPECT_DOUBLE_EQ(rig.quad->getMagnitude(rig.state), 0.0);
    EXPECT_DOUBLE_EQ(rig.quad->getMagnitude(copy), 10.0);
}

TEST(QuadricepsForce, WrapTangentFromBelowTheAxis) {
    // Insertion on the line through the axis at d = 0.05 m below it, r = 0.03 m; the origin far above and a
    // little anterior (+X), so the tendon wraps over the anterior side: the line leaves the insertion at
    // asin(r/d) = 36.87 deg anterior of the direction to the axis.
    const double r = 0.03, d = 0.05;
    const auto load = withWrap(towardPoint(Vec3(0, -d, 0), Vec3(0.01, 0.25, 0)), Vec3(0), Vec3(0, 0, 1), r);
    QuadricepsRig rig(load, true, Transform(), Transform());
    const double beta = std::asin(r / d);
    EXPECT_TRUE(rig.quad->isWrapping(rig.state));
    EXPECT_LT((rig.quad->calcDirection_G(rig.state) - Vec3(std::sin(beta), std::cos(beta), 0)).norm(), 1e-14);

    // Origin a little posterior: the shorter way is over the posterior side.
    const WrapPath back = calcCylinderWrap(Vec3(0, -d, 0), Vec3(-0.01, 0.25, 0), {Vec3(0), Vec3(0, 0, 2), r});
    EXPECT_TRUE(back.wraps);
    EXPECT_LT((back.u_I - Vec3(-std::sin(beta), std::cos(beta), 0)).norm(), 1e-14);
    // Planar length: two tangents sqrt(d^2 - r^2) + sqrt(D^2 - r^2) and the arc between the tangent points.
    const Vec3 O(-0.01, 0.25, 0);
    const double D = O.norm();
    const double arc = Pi - std::acos(r / d) - std::acos(r / D) - std::atan2(0.01, 0.25);
    EXPECT_NEAR(back.length, std::sqrt(d * d - r * r) + std::sqrt(D * D - r * r) + r * arc, 1e-14);
}

TEST(QuadricepsForce, WrapSideKeepsThePathOnOneSideOfTheCylinder) {
    // Insertion below the axis, origin a little posterior: unconstrained, the shorter way is posterior (-x); with
    // side +x the path goes anterior, the longer way, tangent at asin(r/d) anterior of the axis direction, with
    // the arc from the insertion's tangent point over +x to the origin's.
    const double r = 0.03, d = 0.05;
    const Vec3 I(0, -d, 0), O(-0.01, 0.25, 0);
    WrapCylinder cylinder{Vec3(0), Vec3(0, 0, 1), r};
    const double beta = std::asin(r / d);
    EXPECT_LT(calcCylinderWrap(I, O, cylinder).u_I[0], 0);
    cylinder.side = Vec3(1, 0, 0);
    const WrapPath front = calcCylinderWrap(I, O, cylinder);
    ASSERT_TRUE(front.wraps);
    EXPECT_LT((front.u_I - Vec3(std::sin(beta), std::cos(beta), 0)).norm(), 1e-14);
    EXPECT_GT(front.p_arc_mid[0], 0);
    const double D = O.norm();
    const double arc = Pi - std::acos(r / d) - std::acos(r / D) + std::atan2(0.01, 0.25);  // the long way
    EXPECT_NEAR(front.length, std::sqrt(d * d - r * r) + std::sqrt(D * D - r * r) + r * arc, 1e-14);
    // Side -x with the origin anterior: the posterior way although it is longer; mirror image of the above.
    cylinder.side = Vec3(-1, 0, 0);
    const WrapPath back = calcCylinderWrap(I, Vec3(0.01, 0.25, 0), cylinder);
    EXPECT_LT((back.u_I - Vec3(-std::sin(beta), std::cos(beta), 0)).norm(), 1e-14);
    EXPECT_NEAR(back.length, front.length, 1e-14);
    // Across the axis the direction is continuous with a side (it jumps without one).
    cylinder.side = Vec3(1, 0, 0);
    const Vec3 u_a = calcCylinderWrap(I, Vec3(-1e-6, 0.25, 0), cylinder).u_I;
    const Vec3 u_b = calcCylinderWrap(I, Vec3(1e-6, 0.25, 0), cylinder).u_I;
    EXPECT_LT((u_a - u_b).norm(), 1e-4);
}

TEST(QuadricepsForce, NoWrapWhenTheLineMissesTheCylinderOrStartsInside) {
    const double r = 0.03;
    const WrapCylinder cylinder{Vec3(0), Vec3(0, 0, 1), r};
    const WrapPath beside = calcCylinderWrap(Vec3(0.031, -0.05, 0), Vec3(0.031, 0.25, 0.01), cylinder);
    EXPECT_FALSE(beside.wraps);
    EXPECT_LT((beside.u_I - Vec3(0, 0.3, 0.01).normalize()).norm(), 1e-14);
    EXPECT_FALSE(calcCylinderWrap(Vec3(0, -0.02, 0), Vec3(0.01, 0.25, 0), cylinder).wraps);   // insertion inside
    EXPECT_TRUE(calcCylinderWrap(Vec3(0, -0.031, 0), Vec3(0.01, 0.25, 0), cylinder).wraps);
}

// Minimizes f on [a, b] by golden-section search (f unimodal).
double goldenMin(const std::function<double(double)>& f, double a, double b) {
    const double g = (std::sqrt(5.0) - 1) / 2;
    double c = b - g * (b - a), e = a + g * (b - a);
    for (int i = 0; i < 100; ++i) {
        if (f(c) < f(e)) b = e; else a = c;
        c = b - g * (b - a);
        e = a + g * (b - a);
    }
    return 0.5 * (a + b);
}

TEST(QuadricepsForce, WrapAxialComponentIsTheGeodesic) {
    // With the insertion and origin at different heights along the axis, the shortest path over the cylinder
    // through the planar tangent points: minimize the 3D length over the axial heights z1, z2 of the tangent
    // points (straight - helix - straight) by nested golden sections and compare direction and length.
    const double r = 0.03, d = 0.05;
    const Vec3 I(0, -d, -0.01), O(0.01, 0.25, 0.04);
    const WrapPath path = calcCylinderWrap(I, O, {Vec3(0), Vec3(0, 0, 1), r});
    ASSERT_TRUE(path.wraps);
    const double D = std::hypot(O[0], O[1]);
    const double theta1 = -Pi / 2 + std::acos(r / d);
    const double theta2 = std::atan2(O[1], O[0]) - std::acos(r / D);
    const Vec3 T1(r * std::cos(theta1), r * std::sin(theta1), 0);
    const Vec3 T2(r * std::cos(theta2), r * std::sin(theta2), 0);
    auto length = [&](double z1, double z2) {
        return (T1 + Vec3(0, 0, z1) - I).norm() + std::hypot(r * (theta2 - theta1), z2 - z1) +
               (O - T2 - Vec3(0, 0, z2)).norm();
    };
    auto best_z2 = [&](double z1) { return goldenMin([&](double z2) { return length(z1, z2); }, -0.1, 0.1); };
    const double z1 = goldenMin([&](double z) { return length(z, best_z2(z)); }, -0.1, 0.1);
    const Vec3 u_expected = (T1 + Vec3(0, 0, z1) - I).normalize();
    // The length is flat to second order at the minimum, so the searches locate z1 only to ~sqrt(1e-16) relative
    // (measured direction difference 8e-8); a wrong axial slope would differ by > 1e-2. The formula's length
    // must not exceed the searched minimum.
    EXPECT_LT((path.u_I - u_expected).norm(), 1e-6);
    EXPECT_LT(path.length, length(z1, best_z2(z1)) + 1e-15);
    EXPECT_NEAR(path.length, length(z1, best_z2(z1)), 1e-12);
    EXPECT_GT(std::abs(path.u_I[2]), 0.05);  // a real axial component
}

TEST(QuadricepsForce, FreeFemurReactionBalancesTheLoad) {
    // The femur is a free body at a general pose; the load is internal: net force and net moment on
    // femur + patella vanish, wrapping or not. The direction follows the femur frame.
    const auto straight = towardPoint(Vec3(0.008, 0.021, 0.0), Vec3(0.02, 0.25, 0.01));
    const auto wrapped = withWrap(towardPoint(Vec3(0.0, 0.0, 0.0), Vec3(0.01, 0.25, 0.02)), Vec3(0.0, 0.05, 0),
                                  Vec3(0.1, 0, 1), 0.03);
    const Transform X_GF(Rotation(0.3, UnitVec3(1, 1, 0)), Vec3(0.1, 0.2, -0.05));
    for (const QuadricepsLoad& load : {straight, wrapped}) {
        const Transform X_GP = X_GF * Transform(Rotation(-0.4, ZAxis), Vec3(0.0, 0.0, 0.0));
        QuadricepsRig rig(load, false, X_GF, X_GP);
        EXPECT_EQ(rig.quad->isWrapping(rig.state), load.wrap);
        Vec3 force(0), moment(0);
        for (const MobilizedBody* b : {&rig.femur, &rig.patella}) {
            const SpatialVec& F = rig.bodyForce(*b);
            force += F[1];
            moment += F[0] + b->getBodyOriginLocation(rig.state) % F[1];
        }
        EXPECT_LT(force.norm(), 1e-12);
        EXPECT_LT(moment.norm(), 1e-12);
        if (!load.wrap) {
            const Vec3 u = (X_GF * load.p_F_origin - X_GP * load.p_P_insertion).normalize();
            EXPECT_LT((rig.quad->calcDirection_G(rig.state) - u).norm(), 1e-14);
        }
        EXPECT_NEAR(rig.bodyForce(rig.patella)[1].norm(), 40.0, 1e-12);
    }
}

TEST(QuadricepsForce, FixedDirectionRotatesWithTheFemurAndHasNoReaction) {
    QuadricepsLoad load = towardPoint(Vec3(0.008, 0.021, 0.0), Vec3(0));
    load.line = QuadricepsLoad::Line::FixedDirection;
    load.direction_F = Vec3(0, 2, 0);  // normalized by the constructor
    const Transform X_GF(Rotation(0.2, XAxis), Vec3(0.1, 0.0, 0.0));
    QuadricepsRig rig(load, false, X_GF, Transform());
    EXPECT_LT((rig.quad->calcDirection_G(rig.state) - X_GF.R() * Vec3(0, 1, 0)).norm(), 1e-14);
    EXPECT_LT((rig.bodyForce(rig.patella)[1] - 40.0 * (X_GF.R() * Vec3(0, 1, 0))).norm(), 1e-12);
    EXPECT_EQ(rig.bodyForce(rig.femur)[1].norm(), 0.0);
}

// The lengthening speed is the time derivative of the path length (straight, wrapped, fixed direction), with
// both bodies moving: against a central difference of calcPathLength along the state's qdot.
TEST(QuadricepsForce, LengtheningSpeedIsTheRateOfThePathLength) {
    QuadricepsLoad fixed = towardPoint(Vec3(0.008, 0.021, 0.0), Vec3(0.02, 0.25, 0.0));
    fixed.line = QuadricepsLoad::Line::FixedDirection;
    fixed.direction_F = Vec3(0.1, 1.0, 0.05);
    const QuadricepsLoad loads[] = {
        towardPoint(Vec3(0.008, 0.021, 0.0), Vec3(0.02, 0.25, 0.0)),
        withWrap(towardPoint(Vec3(0, -0.05, 0), Vec3(0.01, 0.25, 0)), Vec3(0), Vec3(0, 0, 1), 0.03),
        fixed};
    for (int k = 0; k < 3; ++k) {
        const Transform X_GF(Rotation(0.1, XAxis), Vec3(0.001, 0.002, -0.001));
        const Transform X_GP = k == 1 ? X_GF * Transform(Rotation(0.05, ZAxis), Vec3(0.002, 0.0, 0.001))
                                      : Transform(Rotation(-0.3, ZAxis), Vec3(0.045, 0.0, 0.004));
        QuadricepsRig rig(loads[k], false, X_GF, X_GP);
        State& s = rig.state;
        for (int i = 0; i < s.getNU(); ++i) s.updU()[i] = 0.05 * std::sin(1.0 + 1.7 * i);  // rad/s and m/s
        rig.system.realize(s, Stage::Velocity);
        if (k == 1) {
            ASSERT_TRUE(rig.quad->isWrapping(s));
        }
        const double speed = rig.quad->calcLengtheningSpeed(s);
        const Vector q0 = s.getQ(), qdot = s.getQDot();
        const double h = 1e-6;
        State sp = s, sm = s;
        sp.updQ() = q0 + h * qdot;
        sm.updQ() = q0 - h * qdot;
        rig.system.realize(sp, Stage::Position);
        rig.system.realize(sm, Stage::Position);
        const double fd = (rig.quad->calcPathLength(sp) - rig.quad->calcPathLength(sm)) / (2 * h);
        EXPECT_GT(std::abs(speed), 1e-3) << k;  // the motion does change the length
        EXPECT_NEAR(speed, fd, 1e-8) << "load " << k;
    }
}

TEST(QuadricepsForce, RejectsBadLoads) {
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    QuadricepsLoad zero_direction;
    zero_direction.line = QuadricepsLoad::Line::FixedDirection;
    zero_direction.direction_F = Vec3(0);
    EXPECT_THROW(QuadricepsForce(matter, zero_direction, GroundIndex, GroundIndex), InputError);
    const auto no_radius = withWrap(towardPoint(Vec3(0), Vec3(0, 1, 0)), Vec3(0), Vec3(0, 0, 1), 0.0);
    EXPECT_THROW(QuadricepsForce(matter, no_radius, GroundIndex, GroundIndex), InputError);
}

}  // namespace
}  // namespace trochlea
