// Tests of HillMuscle in small Simbody systems: pennation geometry and force at and away from the optimum,
// Kebbach's f_L f_V = 1 option, the force-velocity curve through a moving body, the activation step responses of
// both activation forms integrated by a Simbody integrator against their closed-form solutions, moment arms on a
// pin joint against the law-of-cosines closed form and against -dl/dtheta with a via point, energy conservation of
// the passive fibre, and input checks.
#include "engine/Error.h"
#include "forces/HillMuscle.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>

namespace trochlea {
namespace {

using namespace SimTK;

MuscleDescription muscle(std::vector<PathPoint> path, double f_max = 1000, double l_opt = 0.1, double l_ts = 0.2,
                         double pennation = 0.3) {
    MuscleDescription m;
    m.name = "test_muscle";
    m.type = "HillMuscle";
    m.path = std::move(path);
    m.max_isometric_force = f_max;
    m.optimal_fiber_length = l_opt;
    m.tendon_slack_length = l_ts;
    m.pennation_angle_at_optimal = pennation;
    return m;
}

// Ground -> a body on a Translation mobilizer; the muscle runs from the ground origin to the body origin.
struct SliderRig {
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    MobilizedBody::Translation body{matter.Ground(), Body::Rigid(SimTK::MassProperties(2.0, Vec3(0), UnitInertia(1)))};
    const HillMuscle* hill = nullptr;
    State state;

    explicit SliderRig(const HillMuscleOptions& options, double pennation = 0.3) {
        const std::array<MobilizedBodyIndex, 3> ids{GroundIndex, body.getMobilizedBodyIndex(), MobilizedBodyIndex()};
        auto* impl = new HillMuscle(forces, matter,
                                    muscle({{BodyId::Femur, Vec3(0)}, {BodyId::Tibia, Vec3(0)}}, 1000, 0.1, 0.2,
                                           pennation),
                                    ids, options);
        Force::Custom(forces, impl);
        hill = impl;
        state = system.realizeTopology();
    }
    void place(double length, double speed = 0) {
        body.setQToFitTranslation(state, Vec3(length, 0, 0));
        body.setUToFitLinearVelocity(state, Vec3(speed, 0, 0));
        system.realize(state, Stage::Dynamics);
    }
};

HillMuscleOptions given() {
    HillMuscleOptions o;
    o.activation = HillMuscleOptions::Activation::Given;
    return o;
}

TEST(HillMuscle, AtOptimumTheForceIsAFmaxCosAlpha) {
    SliderRig rig(given());
    const double alpha0 = 0.3, l_opt = 0.1, l_ts = 0.2;
    rig.hill->setActivation(rig.state, 0.6);
    rig.place(l_ts + l_opt * std::cos(alpha0));
    EXPECT_NEAR(rig.hill->calcFibreLength(rig.state), l_opt, 1e-15);
    EXPECT_NEAR(rig.hill->calcPennationAngle(rig.state), alpha0, 1e-12);
    // f_L(1) = 1, f_V(0) = 1, f_PE(1) = 0: the tendon carries a F_max cos(alpha0).
    EXPECT_NEAR(rig.hill->calcTension(rig.state), 0.6 * 1000 * std::cos(alpha0), 1e-10);
    EXPECT_EQ(rig.hill->getActivation(rig.state), 0.6);
    EXPECT_EQ(rig.hill->calcActivationRate(rig.state), 0.0);
}

TEST(HillMuscle, ConstantThicknessPennationAwayFromTheOptimum) {
    SliderRig rig(given());
    const double alpha0 = 0.3, l_opt = 0.1, l_ts = 0.2, h = l_opt * std::sin(alpha0);
    rig.hill->setActivation(rig.state, 0.4);
    for (double l_mt : {0.25, 0.29, 0.33, 0.37}) {
        rig.place(l_mt);
        const double l_m = rig.hill->calcFibreLength(rig.state), alpha = rig.hill->calcPennationAngle(rig.state);
        EXPECT_NEAR(l_m * std::sin(alpha), h, 1e-15) << l_mt;             // constant height
        EXPECT_NEAR(l_m * std::cos(alpha), l_mt - l_ts, 1e-15) << l_mt;    // rigid tendon
        const double l = l_m / l_opt;
        const ThelenCurveParams c;
        const double expected = 1000 * (0.4 * activeForceLength(c, l) + passiveForceLength(c, l)) * std::cos(alpha);
        EXPECT_NEAR(rig.hill->calcTension(rig.state), expected, 1e-10 * expected) << l_mt;
        // The force pulls the body back toward the ground origin along the path.
        Vector f;
        rig.matter.multiplyBySystemJacobianTranspose(rig.state, rig.system.getRigidBodyForces(rig.state, Stage::Dynamics),
                                                     f);
        EXPECT_NEAR(f[0], -expected, 1e-10 * expected);
        EXPECT_NEAR(f[1], 0, 1e-12);
        EXPECT_NEAR(f[2], 0, 1e-12);
    }
    rig.place(0.19);  // shorter than the tendon: slack, no force
    EXPECT_EQ(rig.hill->calcTension(rig.state), 0.0);
    EXPECT_NEAR(rig.hill->calcPennationAngle(rig.state), SimTK::Pi / 2, 1e-12);
}

TEST(HillMuscle, UnityOptionGivesActivationTimesFmax) {
    HillMuscleOptions o = given();
    o.curves = HillMuscleOptions::Curves::Unity;
    SliderRig rig(o);
    for (double a : {0.0, 0.25, 0.7, 1.0})
        for (double l_mt : {0.22, 0.3, 0.4})
            for (double v : {-2.0, 0.0, 0.5}) {
                rig.hill->setActivation(rig.state, a);
                rig.place(l_mt, v);
                EXPECT_EQ(rig.hill->calcTension(rig.state), a * 1000) << a << " " << l_mt << " " << v;
            }
    EXPECT_EQ(rig.hill->calcPotentialEnergy(rig.state), 0.0);
}

TEST(HillMuscle, ForceVelocityThroughAMovingBody) {
    SliderRig rig(given());
    const double l_opt = 0.1, l_ts = 0.2, alpha0 = 0.3, h = l_opt * std::sin(alpha0);
    rig.hill->setActivation(rig.state, 1.0);
    const double l_m = 1.2 * l_opt, along = std::sqrt(l_m * l_m - h * h), cos_a = along / l_m;
    const double l_mt = l_ts + along;
    const ThelenCurveParams c;
    const double passive = 1000 * passiveForceLength(c, 1.2) * cos_a;
    // Shortening at V_max (10 l_opt/s at a = 1) along the fibre: v_MT = -V_max l_opt / cos(alpha).
    rig.place(l_mt, -10 * l_opt / cos_a);
    EXPECT_NEAR(rig.hill->calcFibreVelocity(rig.state), -10 * l_opt, 1e-12);
    EXPECT_NEAR(rig.hill->calcKinematics(rig.state).normalized_fibre_velocity, -1, 1e-12);
    EXPECT_NEAR(rig.hill->calcTension(rig.state), passive, 1e-9);  // f_V(-1) = 0: only the passive force is left
    // Half that speed with a = 0.5: V_max(a) = (0.25 + 0.375) V_max.
    rig.hill->setActivation(rig.state, 0.5);
    rig.place(l_mt, -5 * l_opt / cos_a);
    const double v_norm = -5.0 / (10 * 0.625);
    EXPECT_NEAR(rig.hill->calcKinematics(rig.state).normalized_fibre_velocity, v_norm, 1e-12);
    const double expected = 1000 * (0.5 * activeForceLength(c, 1.2) * forceVelocity(c, v_norm) +
                                    passiveForceLength(c, 1.2)) * cos_a;
    EXPECT_NEAR(rig.hill->calcTension(rig.state), expected, 1e-9);
}

// A muscle between ground and a welded body: nothing moves, the activation is the only state.
struct ActivationRig {
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    MobilizedBody::Weld body{matter.Ground(), Transform(Vec3(0.35, 0, 0)),
                             Body::Rigid(SimTK::MassProperties(1.0, Vec3(0), UnitInertia(1))), Transform()};
    const HillMuscle* hill = nullptr;
    State state;

    explicit ActivationRig(ActivationForm form, double a0) {
        HillMuscleOptions o;
        o.activation_form = form;
        o.initial_activation = a0;
        const std::array<MobilizedBodyIndex, 3> ids{GroundIndex, body.getMobilizedBodyIndex(), MobilizedBodyIndex()};
        auto* impl = new HillMuscle(forces, matter, muscle({{BodyId::Femur, Vec3(0)}, {BodyId::Tibia, Vec3(0)}}),
                                    ids, o);
        Force::Custom(forces, impl);
        hill = impl;
        state = system.realizeTopology();
    }
    // Integrates with an error-controlled Runge-Kutta-Merson and compares a(t) with `exact` every 2 ms to 0.2 s.
    void expectStepResponse(double u, const std::function<double(double)>& exact, double tol) {
        hill->setExcitation(state, u);
        RungeKuttaMersonIntegrator integrator(system);
        integrator.setAccuracy(1e-10);
        integrator.initialize(state);
        double worst = 0;
        for (int k = 1; k <= 100; ++k) {
            const double t = 0.002 * k;
            while (integrator.getTime() < t) integrator.stepTo(t);
            const double a = hill->getActivation(integrator.getState());
            worst = std::max(worst, std::abs(a - exact(t)));
        }
        EXPECT_LT(worst, tol);
    }
};

// The time a Thelen step takes from a0 to a (closed form of dt = da / adot); the activation at t by bisection.
double thelenRiseTime(double tau_act, double a0, double a) {
    return tau_act * (2 * std::log((1 - a0) / (1 - a)) - 1.5 * (a - a0));
}
double thelenFallTime(double tau_deact, double a0, double a) {
    return 2 * tau_deact * (std::log(a0 / (0.5 + 1.5 * a0)) - std::log(a / (0.5 + 1.5 * a)));
}
double invertMonotone(const std::function<double(double)>& time_of, double t, double lo, double hi) {
    const bool increasing = time_of(hi) > time_of(lo);
    for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (lo + hi);
        if ((time_of(mid) < t) == increasing) lo = mid; else hi = mid;
    }
    return 0.5 * (lo + hi);
}

TEST(HillMuscle, LinearActivationStepIsExponential) {
    const double ta = 0.010, td = 0.040;
    ActivationRig up(ActivationForm::Linear, 0.0);
    up.expectStepResponse(1.0, [&](double t) { return 1 - std::exp(-t / ta); }, 1e-8);
    ActivationRig half(ActivationForm::Linear, 0.1);
    half.expectStepResponse(0.6, [&](double t) { return 0.6 - 0.5 * std::exp(-t / ta); }, 1e-8);
    ActivationRig down(ActivationForm::Linear, 0.9);
    down.expectStepResponse(0.0, [&](double t) { return 0.9 * std::exp(-t / td); }, 1e-8);
}

TEST(HillMuscle, ThelenActivationStepMatchesItsClosedForm) {
    const double ta = 0.010, td = 0.040;
    ActivationRig up(ActivationForm::Thelen2003, 0.05);
    up.expectStepResponse(
        1.0,
        [&](double t) {
            return invertMonotone([&](double a) { return thelenRiseTime(ta, 0.05, a); }, t, 0.05, 1 - 1e-15);
        },
        1e-8);
    ActivationRig down(ActivationForm::Thelen2003, 0.95);
    down.expectStepResponse(
        0.0,
        [&](double t) {
            return invertMonotone([&](double a) { return thelenFallTime(td, 0.95, a); }, t, 1e-12, 0.95);
        },
        1e-8);
}

// A body on a pin about ground Z through the origin; the muscle runs from a ground point to a body point.
struct PinRig {
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    MobilizedBody::Pin body{matter.Ground(), Body::Rigid(SimTK::MassProperties(1.0, Vec3(0), UnitInertia(1)))};
    const HillMuscle* hill = nullptr;
    State state;

    explicit PinRig(std::vector<PathPoint> path) {
        const std::array<MobilizedBodyIndex, 3> ids{GroundIndex, body.getMobilizedBodyIndex(), MobilizedBodyIndex()};
        auto* impl = new HillMuscle(forces, matter, muscle(std::move(path)), ids, given());
        Force::Custom(forces, impl);
        hill = impl;
        state = system.realizeTopology();
    }
    void setAngle(double theta) {
        body.setOneQ(state, 0, theta);
        system.realize(state, Stage::Position);
    }
};

TEST(HillMuscle, MomentArmOnAPinMatchesTheLawOfCosines) {
    // Ground point P at radius a, angle phi_P from the pin; body point Q at radius b, angle psi0 + theta; axial
    // offsets z_P, z_Q. Perpendicular distance from the axis to the line of action: r = a b sin(phi_P - psi) / L,
    // L^2 = a^2 + b^2 - 2 a b cos(phi_P - psi) + (z_P - z_Q)^2; positive r: tension turns the body toward +theta.
    const double a = 0.3, phi_p = 1.2, z_p = 0.02, b = 0.05, psi0 = -0.4, z_q = -0.01;
    const Vec3 p_G(a * std::cos(phi_p), a * std::sin(phi_p), z_p), q_B(b * std::cos(psi0), b * std::sin(psi0), z_q);
    PinRig rig({{BodyId::Femur, p_G}, {BodyId::Tibia, q_B}});
    for (double theta : {-1.0, -0.3, 0.0, 0.5, 1.4, 2.2}) {
        rig.setAngle(theta);
        const double d = phi_p - (psi0 + theta);
        const double L = std::sqrt(a * a + b * b - 2 * a * b * std::cos(d) + (z_p - z_q) * (z_p - z_q));
        const double r = a * b * std::sin(d) / L;
        EXPECT_NEAR(rig.hill->calcMomentArm(rig.state, rig.body.getMobilizedBodyIndex()), r, 1e-15) << theta;
        EXPECT_NEAR(rig.hill->calcMomentArmAboutAxis(rig.state, rig.body.getMobilizedBodyIndex(), Vec3(0),
                                                     Vec3(0, 0, 2)),
                    r, 1e-15)
            << theta;
        EXPECT_NEAR(rig.hill->calcKinematics(rig.state, false).path_length, L, 1e-15);
    }
}

TEST(HillMuscle, MomentArmWithAViaPointIsMinusDLengthDAngle) {
    // Origin and a via point on ground, two points on the body: only the segments that cross bodies pull it.
    PinRig rig({{BodyId::Femur, Vec3(0.05, 0.3, 0.01)}, {BodyId::Femur, Vec3(0.06, 0.08, 0)},
                {BodyId::Tibia, Vec3(0.04, -0.02, 0.005)}, {BodyId::Tibia, Vec3(0.03, -0.07, 0)}});
    const double h = 1e-6;
    for (double theta : {-0.8, 0.0, 0.9}) {
        rig.setAngle(theta + h);
        const double lp = rig.hill->calcKinematics(rig.state, false).path_length;
        rig.setAngle(theta - h);
        const double lm = rig.hill->calcKinematics(rig.state, false).path_length;
        rig.setAngle(theta);
        const double r = rig.hill->calcMomentArm(rig.state, rig.body.getMobilizedBodyIndex());
        EXPECT_NEAR(r, -(lp - lm) / (2 * h), 1e-9) << theta;
        EXPECT_NEAR(rig.hill->calcMomentArmAboutAxis(rig.state, rig.body.getMobilizedBodyIndex(), Vec3(0),
                                                     Vec3(0, 0, 1)),
                    r, 1e-15);
    }
}

TEST(HillMuscle, PassiveFibreConservesEnergy) {
    // A 2 kg body on a slider stretched past the optimum with a = 0: only the passive (conservative) force acts.
    SliderRig rig(given());
    rig.hill->setActivation(rig.state, 0.0);
    rig.place(0.35, 0.0);  // l~ = sqrt(0.15^2 + h^2) / 0.1 > 1.5
    rig.body.setUToFitLinearVelocity(rig.state, Vec3(0.3, 0.1, -0.05));
    rig.system.realize(rig.state, Stage::Dynamics);
    const double e0 = rig.system.calcEnergy(rig.state);
    ASSERT_GT(rig.hill->calcPotentialEnergy(rig.state), 1.0);
    RungeKuttaMersonIntegrator integrator(rig.system);
    integrator.setAccuracy(1e-9);
    integrator.initialize(rig.state);
    double worst = 0, min_length = 1, max_length = 0;
    for (int k = 1; k <= 200; ++k) {
        while (integrator.getTime() < 0.002 * k) integrator.stepTo(0.002 * k);
        const State& s = integrator.getState();
        rig.system.realize(s, Stage::Dynamics);
        worst = std::max(worst, std::abs(rig.system.calcEnergy(s) - e0));
        const double l = rig.hill->calcKinematics(s, false).path_length;
        min_length = std::min(min_length, l);
        max_length = std::max(max_length, l);
    }
    EXPECT_GT(max_length - min_length, 0.02);  // it really oscillates
    EXPECT_LT(worst, 1e-7 * e0);
}

TEST(HillMuscle, RejectsBadInput) {
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    MobilizedBody::Translation body(matter.Ground(), Body::Rigid(SimTK::MassProperties(1, Vec3(0), UnitInertia(1))));
    const std::array<MobilizedBodyIndex, 3> ids{GroundIndex, body.getMobilizedBodyIndex(), MobilizedBodyIndex()};
    const std::vector<PathPoint> path{{BodyId::Femur, Vec3(0)}, {BodyId::Tibia, Vec3(0)}};
    EXPECT_THROW(HillMuscle(forces, matter, muscle(path, 0), ids), InputError);
    EXPECT_THROW(HillMuscle(forces, matter, muscle(path, 1000, -0.1), ids), InputError);
    EXPECT_THROW(HillMuscle(forces, matter, muscle(path, 1000, 0.1, 0), ids), InputError);
    EXPECT_THROW(HillMuscle(forces, matter, muscle(path, 1000, 0.1, 0.2, SimTK::Pi / 2), ids), InputError);
    EXPECT_THROW(HillMuscle(forces, matter, muscle({{BodyId::Femur, Vec3(0)}}), ids), InputError);
    EXPECT_THROW(HillMuscle(forces, matter, muscle({{BodyId::Femur, Vec3(0)}, {BodyId::Patella, Vec3(0)}}), ids),
                 InputError);  // no mobilized body for the patella here
    HillMuscleOptions o;
    o.tau_activation_s = 0;
    EXPECT_THROW(HillMuscle(forces, matter, muscle(path), ids, o), InputError);
    o = {};
    o.initial_activation = 1.5;
    EXPECT_THROW(HillMuscle(forces, matter, muscle(path), ids, o), InputError);

    auto* impl = new HillMuscle(forces, matter, muscle(path), ids);
    Force::Custom(forces, impl);
    State state = system.realizeTopology();
    EXPECT_THROW(impl->setExcitation(state, 1.2), InputError);
    EXPECT_THROW(impl->setActivation(state, -0.1), InputError);
    EXPECT_EQ(impl->name(), "test_muscle");
}

}  // namespace
}  // namespace trochlea
