// Hill bundles wrapping over a cylinder (BundlePath with a BundleWrap, HillMuscle with a wrap_cylinder):
// - on a pin about the cylinder's axis, the length is the closed-form geodesic (two tangents + the helical arc, or
//   the straight chord when the line clears the cylinder), the moment arm is r * planar / L by hand, and both it
//   and the lengthening speed equal -dL/dq and dL/dt by finite differences;
// - the force on the insertion body is T along the line to the hand-computed tangent point (the last segment);
// - in a general 3-D rig with the cylinder on a moving body and a via point, every mobility's moment arm equals
//   -dL/dq by central differences, the lengthening speed equals sum dL/dq_i qdot_i, and the forces on all bodies
//   (the wrap's reaction included) have zero resultant force and moment.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "engine/Error.h"
#include "forces/HillMuscle.h"

namespace trochlea {
namespace {

using namespace SimTK;

MuscleDescription wrappedMuscle(std::vector<PathPoint> path, const FemoralWrapCylinder& cylinder) {
    MuscleDescription m;
    m.name = "wrapped";
    m.type = "HillMuscle";
    m.path = std::move(path);
    m.max_isometric_force = 1000;
    m.optimal_fiber_length = 0.1;
    m.tendon_slack_length = 0.05;
    m.wrap_cylinder = cylinder;
    return m;
}

HillMuscleOptions unityGiven() {
    HillMuscleOptions o;
    o.activation = HillMuscleOptions::Activation::Given;
    o.curves = HillMuscleOptions::Curves::Unity;
    return o;
}

// Ground (the femur) carries the cylinder: axis Z through the origin, radius r. A body on a Pin about ground Z
// (the cylinder's axis) carries the insertion P at radius d_P, angle q; the origin O is fixed in ground at radius
// d_O, angle 90 deg. The axial rise from P to O is dz.
struct PinRig {
    static constexpr double r = 0.03, d_O = 0.15, d_P = 0.05, z_O = 0.01, z_P = -0.02;
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    MobilizedBody::Pin body{matter.Ground(), Body::Rigid(SimTK::MassProperties(1.0, Vec3(0), UnitInertia(1)))};
    const HillMuscle* hill = nullptr;
    State state;

    PinRig() {
        const std::array<MobilizedBodyIndex, 3> ids{GroundIndex, body.getMobilizedBodyIndex(),
                                                    MobilizedBodyIndex()};
        const FemoralWrapCylinder cylinder{Vec3(0), Vec3(0, 0, 1), r};
        auto* impl = new HillMuscle(
            forces, matter,
            wrappedMuscle({{BodyId::Femur, Vec3(0, d_O, z_O)}, {BodyId::Tibia, Vec3(d_P, 0, z_P)}}, cylinder), ids,
            unityGiven());
        Force::Custom(forces, impl);
        hill = impl;
        state = system.realizeTopology();
        hill->setActivation(state, 1);
    }
    void place(double q, double qdot = 0) {
        body.setOneQ(state, 0, q);
        body.setOneU(state, 0, qdot);
        system.realize(state, Stage::Dynamics);
    }
    double length(double q) {
        place(q);
        return hill->path().calcLength(matter, state);
    }
};

// The closed form on the pin rig: planar angle between P and O is dphi = 90 deg - q (in (0, pi) here).
struct PinClosedForm {
    bool wraps;
    double length, moment_arm, planar;
};
PinClosedForm closedForm(double q) {
    const double r = PinRig::r, dO = PinRig::d_O, dP = PinRig::d_P, dz = PinRig::z_O - PinRig::z_P;
    const double dphi = Pi / 2 - q;
    const double arc = dphi - std::acos(r / dO) - std::acos(r / dP);
    PinClosedForm c{};
    if (arc > 0) {
        c.wraps = true;
        c.planar = std::sqrt(dO * dO - r * r) + std::sqrt(dP * dP - r * r) + r * arc;
        c.length = std::sqrt(c.planar * c.planar + dz * dz);
        c.moment_arm = r * c.planar / c.length;  // -dL/dq = (planar / L) r (d arc / d dphi = 1, d dphi / dq = -1)
    } else {
        c.wraps = false;
        const double chord2 = dO * dO + dP * dP - 2 * dO * dP * std::cos(dphi);
        c.length = std::sqrt(chord2 + dz * dz);
        c.moment_arm = dO * dP * std::sin(dphi) / c.length;  // -dL/dq with d dphi / dq = -1
    }
    return c;
}

TEST(MuscleWrap, PinOverTheCylinderHasTheClosedFormGeodesicAndMomentArm) {
    PinRig rig;
    int wrapped = 0;
    for (double q : {0.3, 0.0, -0.5, -0.9, -1.1, -1.4}) {
        const PinClosedForm c = closedForm(q);
        rig.place(q);
        EXPECT_EQ(rig.hill->path().isWrapping(rig.matter, rig.state), c.wraps) << q;
        wrapped += c.wraps;
        EXPECT_NEAR(rig.hill->path().calcLength(rig.matter, rig.state), c.length, 1e-14) << q;
        EXPECT_NEAR(rig.hill->calcMomentArm(rig.state, rig.body.getMobilizedBodyIndex()), c.moment_arm, 1e-13)
            << q;
        const double h = 1e-6;
        const double fd = -(rig.length(q + h) - rig.length(q - h)) / (2 * h);
        EXPECT_NEAR(c.moment_arm, fd, 1e-9) << q;
        // Lengthening speed at qdot = 2 rad/s: dL/dt = -moment arm * qdot.
        rig.place(q, 2.0);
        EXPECT_NEAR(rig.hill->calcKinematics(rig.state).lengthening_speed, -2.0 * c.moment_arm, 1e-13) << q;
    }
    EXPECT_EQ(wrapped, 3);
}

TEST(MuscleWrap, ForceOnTheInsertionRunsToTheTangentPoint) {
    PinRig rig;
    for (double q : {-0.9, -1.4}) {
        rig.place(q);
        const PinClosedForm c = closedForm(q);
        ASSERT_TRUE(c.wraps);
        // Tangent point from P: angle q + acos(r/d_P) (toward O, counterclockwise); the helix rises uniformly with
        // the planar length, so at the tangent point it has risen dz * L_P / planar.
        const double r = PinRig::r, dP = PinRig::d_P;
        const double L_P = std::sqrt(dP * dP - r * r);
        const double theta = q + std::acos(r / dP);
        const Vec3 T(r * std::cos(theta), r * std::sin(theta),
                     PinRig::z_P + (PinRig::z_O - PinRig::z_P) * L_P / c.planar);
        const Vec3 P(dP * std::cos(q), dP * std::sin(q), PinRig::z_P);
        const Vec3 u = (T - P).normalize();
        const Vec3 T_plane(T[0], T[1], 0), P_plane(P[0], P[1], 0);
        EXPECT_NEAR(~(T_plane - P_plane) * T_plane, 0,
                    1e-16);  // tangent: perpendicular to the radius in the plane
        const SpatialVec& F =
            rig.system.getRigidBodyForces(rig.state, Stage::Dynamics)[rig.body.getMobilizedBodyIndex()];
        const double tension = 1000;
        EXPECT_NEAR((F[1] - tension * u).norm(), 0, 1e-10) << q;
        EXPECT_NEAR((F[0] - P % (tension * u)).norm(), 0, 1e-11)
            << q;  // torque about the body origin (on the axis)
        // The path's own end direction is the same line.
        EXPECT_NEAR((rig.hill->path().calcEndDirection_G(rig.matter, rig.state) - u).norm(), 0, 1e-13) << q;
    }
}

// Ground, a body W on a Bushing carrying a cylinder with a tilted axis and a via point, and a body B on a Bushing
// carrying the insertion; the origin is on ground.
struct SpatialRig {
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    MobilizedBody::Bushing wrapBody{matter.Ground(),
                                    Body::Rigid(SimTK::MassProperties(1.0, Vec3(0), UnitInertia(1)))};
    MobilizedBody::Bushing insertBody{matter.Ground(),
                                      Body::Rigid(SimTK::MassProperties(1.0, Vec3(0), UnitInertia(1)))};
    const BundlePath* path = nullptr;
    std::unique_ptr<BundlePath> owned;
    State state;

    SpatialRig() {
        BundleWrap wrap{wrapBody.getMobilizedBodyIndex(),
                        WrapCylinder{Vec3(0.002, -0.001, 0), Vec3(0.1, -0.05, 1), 0.03}};
        owned = std::make_unique<BundlePath>(
            std::vector<BundlePath::Station>{{GroundIndex, Vec3(0, 0.15, 0.01)},
                                             {wrapBody.getMobilizedBodyIndex(), Vec3(0.05, 0.06, 0)},
                                             {insertBody.getMobilizedBodyIndex(), Vec3(-0.01, -0.06, -0.02)}},
            wrap);
        path = owned.get();
        state = system.realizeTopology();
        const double qW[6] = {0.1, -0.05, 0.2, 0.002, -0.001, 0.003};
        const double qB[6] = {-0.2, 0.15, 0.3, 0.004, 0.002, -0.003};
        for (int i = 0; i < 6; ++i) {
            wrapBody.setOneQ(state, i, qW[i]);
            insertBody.setOneQ(state, i, qB[i]);
        }
        system.realize(state, Stage::Position);
    }
    double lengthWithQ(int index, double delta) {
        State s = state;
        s.updQ()[index] += delta;
        system.realize(s, Stage::Position);
        return path->calcLength(matter, s);
    }
};

TEST(MuscleWrap, SpatialMomentArmsSpeedAndZeroNetLoad) {
    SpatialRig rig;
    ASSERT_TRUE(rig.path->isWrapping(rig.matter, rig.state));
    const std::vector<WrapPath> segments = rig.path->calcSegments_G(rig.matter, rig.state);
    ASSERT_EQ(segments.size(), 2u);
    EXPECT_FALSE(segments[0].wraps);
    EXPECT_TRUE(segments[1].wraps);

    // Generalized force of a unit tension (J^T f) against -dL/dq, for all 12 coordinates (Bushing: qdot = u).
    Vector_<SpatialVec> bodyForces(rig.matter.getNumBodies(), SpatialVec(Vec3(0), Vec3(0)));
    rig.path->applyTension(rig.matter, rig.state, 1.0, bodyForces);
    Vector generalized;
    rig.matter.multiplyBySystemJacobianTranspose(rig.state, bodyForces, generalized);
    ASSERT_EQ(rig.state.getNQ(), 12);
    const double h = 1e-6;
    Vector dLdq(12);
    for (int i = 0; i < 12; ++i) {
        dLdq[i] = (rig.lengthWithQ(i, h) - rig.lengthWithQ(i, -h)) / (2 * h);
        EXPECT_NEAR(generalized[i], -dLdq[i], 1e-9) << "coordinate " << i;
    }
    // Lengthening speed with every body moving (the wrap body too): sum dL/dq_i qdot_i.
    State s = rig.state;
    const double u[12] = {0.7, -0.3, 1.1, 0.05, -0.02, 0.04, -0.6, 0.9, 0.4, -0.03, 0.06, 0.01};
    double expected = 0;
    for (int i = 0; i < 12; ++i) {
        s.updU()[i] = u[i];
        expected += dLdq[i] * u[i];
    }
    rig.system.realize(s, Stage::Velocity);
    EXPECT_NEAR(rig.path->calcLengtheningSpeed(rig.matter, s), expected, 1e-9);

    // Net force and net moment about the ground origin over all bodies (ground included) vanish.
    Vec3 force(0), moment(0);
    for (MobilizedBodyIndex b(0); b < rig.matter.getNumBodies(); ++b) {
        const Vec3 p_GBo = rig.matter.getMobilizedBody(b).getBodyOriginLocation(rig.state);
        force += bodyForces[b][1];
        moment += bodyForces[b][0] + p_GBo % bodyForces[b][1];
    }
    EXPECT_NEAR(force.norm(), 0, 1e-14);
    EXPECT_NEAR(moment.norm(), 0, 1e-15);
    // The wrap body takes a load: the reaction is not silently dropped.
    EXPECT_GT(bodyForces[rig.wrapBody.getMobilizedBodyIndex()][1].norm(), 0.5);
}

TEST(MuscleWrap, BadCylinderIsAnInputError) {
    const std::vector<BundlePath::Station> stations{{GroundIndex, Vec3(0)}, {GroundIndex, Vec3(1, 0, 0)}};
    EXPECT_THROW(BundlePath(stations, BundleWrap{GroundIndex, WrapCylinder{Vec3(0), Vec3(0, 0, 1), 0}}),
                 InputError);
    EXPECT_THROW(BundlePath(stations, BundleWrap{GroundIndex, WrapCylinder{Vec3(0), Vec3(0), 0.01}}), InputError);
}

}  // namespace
}  // namespace trochlea
