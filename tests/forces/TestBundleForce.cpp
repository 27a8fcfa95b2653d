// Tests of BundleForce in small Simbody systems: a spring chain's analytic equilibrium under gravity, energy
// conservation of an undamped pendulum on a Blankevoort bundle, a spring-damper hung mass (and its measures taken
// together), and input checks.
#include "engine/Error.h"
#include "BundleTestUtil.h"
#include "forces/BundleForce.h"

#include <gtest/gtest.h>

#include <cmath>

namespace trochlea {
namespace {

using namespace SimTK;

constexpr double kG = 9.81;

using test::bundle;

Body::Rigid pointMass(double m) { return Body::Rigid(SimTK::MassProperties(m, Vec3(0), UnitInertia(1e-4))); }

// Net generalized force at zero velocity (N), from the force subsystems' body and mobility forces.
Vector generalizedForces(const MultibodySystem& system, const State& state) {
    system.realize(state, Stage::Dynamics);
    Vector f;
    system.getMatterSubsystem().multiplyBySystemJacobianTranspose(
        state, system.getRigidBodyForces(state, Stage::Dynamics), f);
    return f + system.getMobilityForces(state, Stage::Dynamics);
}

// Newton-Raphson on the generalized forces with a central-difference Jacobian, on one scratch state (q only).
// Returns the final residual norm.
double solveEquilibrium(const MultibodySystem& system, State& state, int iterations) {
    const int n = state.getNQ();
    state.updU() = 0;
    for (int it = 0; it < iterations; ++it) {
        const Vector f = generalizedForces(system, state);
        if (f.norm() < 1e-11) break;
        Matrix J(n, n);
        const Vector q0 = state.getQ();
        const double h = 1e-7;
        for (int j = 0; j < n; ++j) {
            state.updQ() = q0;
            state.updQ()[j] += h;
            const Vector fp = generalizedForces(system, state);
            state.updQ() = q0;
            state.updQ()[j] -= h;
            const Vector fm = generalizedForces(system, state);
            J(j) = (fp - fm) / (2 * h);
        }
        Vector dq;
        const Vector rhs = -f;
        FactorLU(J).solve(rhs, dq);
        state.updQ() = q0 + dq;
    }
    return generalizedForces(system, state).norm();
}

TEST(BundleForce, SpringChainReachesAnalyticEquilibrium) {
    // Ground -(bundle 1)- m1 -(bundle 2)- m2, point masses on Translation mobilizers, gravity -Y.
    // Tensions: T2 = m2 g = 9.81 N (toe: k eps_t / 2 = 30 N), T1 = (m1 + m2) g = 49.05 N (linear region).
    const double k = 1000, l0 = 0.1, eps_t = 0.06, m1 = 4, m2 = 1;
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    Force::Gravity(forces, matter, -YAxis, kG);
    MobilizedBody::Translation b1(matter.Ground(), pointMass(m1));
    MobilizedBody::Translation b2(matter.Ground(), pointMass(m2));
    const std::array<MobilizedBodyIndex, 3> ids{GroundIndex, b1.getMobilizedBodyIndex(),
                                                b2.getMobilizedBodyIndex()};
    auto* upper = new BundleForce(matter, bundle("upper", BundleDescription::Law::Blankevoort, k, 0.003,
                                                 {{BodyId::Femur, Vec3(0)}, {BodyId::Tibia, Vec3(0)}}), l0, ids);
    auto* lower = new BundleForce(matter, bundle("lower", BundleDescription::Law::Blankevoort, k, 0.003,
                                                 {{BodyId::Tibia, Vec3(0)}, {BodyId::Patella, Vec3(0)}}), l0, ids);
    Force::Custom(forces, upper);
    Force::Custom(forces, lower);
    State state = system.realizeTopology();
    b1.setQToFitTranslation(state, Vec3(0.004, -0.105, -0.003));
    b2.setQToFitTranslation(state, Vec3(-0.002, -0.21, 0.005));

    const double residual = solveEquilibrium(system, state, 20);
    EXPECT_LT(residual, 1e-9);
    const double eps1 = (m1 + m2) * kG / k + eps_t / 2;
    const double eps2 = std::sqrt(2 * eps_t * m2 * kG / k);
    const double y1 = -l0 * (1 + eps1), y2 = y1 - l0 * (1 + eps2);
    // Residual 1e-9 N over the weakest stiffness (lateral, T2 / l ~ 90 N/m) bounds the error by ~1e-11 m.
    EXPECT_LT((b1.getBodyOriginLocation(state) - Vec3(0, y1, 0)).norm(), 1e-9);
    EXPECT_LT((b2.getBodyOriginLocation(state) - Vec3(0, y2, 0)).norm(), 1e-9);
    system.realize(state, Stage::Velocity);
    EXPECT_NEAR(upper->calcStrain(state), eps1, 1e-8);
    EXPECT_NEAR(lower->calcStrain(state), eps2, 1e-8);
    EXPECT_NEAR(upper->calcTension(state), (m1 + m2) * kG, 1e-6);
    EXPECT_NEAR(lower->calcTension(state), m2 * kG, 1e-6);
    EXPECT_EQ(upper->name(), "upper");
    EXPECT_EQ(lower->group(), "test");
}

TEST(BundleForce, UndampedPendulumConservesEnergy) {
    // A free rigid body hung from ground by one Blankevoort bundle (damping 0): it swings, spins and bounces
    // through the toe and linear regions; kinetic + gravity + bundle energy must stay constant.
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    Force::Gravity(forces, matter, -YAxis, kG);
    MobilizedBody::Free body(matter.Ground(),
                             Body::Rigid(SimTK::MassProperties(1.0, Vec3(0), UnitInertia(0.002, 0.003, 0.004))));
    const std::array<MobilizedBodyIndex, 3> ids{GroundIndex, body.getMobilizedBodyIndex(), MobilizedBodyIndex()};
    const std::vector<PathPoint> path{{BodyId::Femur, Vec3(0)}, {BodyId::Tibia, Vec3(0.02, 0.03, 0)}};
    const auto description = bundle("pendulum", BundleDescription::Law::Blankevoort, 500, 0.0, path);
    auto* ligament = new BundleForce(matter, description, 0.2, ids);
    Force::Custom(forces, ligament);
    State state = system.realizeTopology();
    body.setQToFitTransform(state, Transform(Rotation(0.3, ZAxis), Vec3(0.05, -0.25, 0.02)));
    body.setUToFitVelocity(state, SpatialVec(Vec3(0.5, -1.0, 2.0), Vec3(0.3, 0.0, -0.2)));
    system.realize(state, Stage::Velocity);
    ASSERT_GT(ligament->calcStrain(state), 0.06);  // starts in the linear region

    RungeKuttaMersonIntegrator integrator(system);
    integrator.setAccuracy(1e-8);
    TimeStepper stepper(system, integrator);
    stepper.initialize(state);
    const double e0 = system.calcEnergy(integrator.getState());
    double max_drift = 0, min_strain = 1, max_strain = -1;
    for (int i = 1; i <= 200; ++i) {
        stepper.stepTo(0.01 * i);
        const State& s = integrator.getState();
        system.realize(s, Stage::Dynamics);
        max_drift = std::max(max_drift, std::abs(system.calcEnergy(s) - e0));
        min_strain = std::min(min_strain, ligament->calcStrain(s));
        max_strain = std::max(max_strain, ligament->calcStrain(s));
    }
    RecordProperty("max_energy_drift_J", std::to_string(max_drift));
    std::printf("pendulum: E0 = %.6f J, max drift %.3e J, strain range [%.4f, %.4f], %d steps\n", e0, max_drift,
                min_strain, max_strain, integrator.getNumStepsTaken());
    EXPECT_LT(min_strain, 0.06);     // visited the toe region...
    EXPECT_GT(max_strain, 0.06);     // ...and the linear region
    EXPECT_LT(max_drift, 1e-6);      // energy scale ~1 J: relative 1e-6
}

TEST(BundleForce, SpringDamperHangsAtAnalyticLength) {
    // Mass 2 kg on a Translation mobilizer under a 1000 N/m rope with rest length from a 5 N pretension at 0.1 m.
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    Force::Gravity(forces, matter, -YAxis, kG);
    MobilizedBody::Translation mass(matter.Ground(), pointMass(2.0));
    const std::array<MobilizedBodyIndex, 3> ids{GroundIndex, mass.getMobilizedBodyIndex(), MobilizedBodyIndex()};
    const double l0 = restLengthFromPretension(0.1, 1000, 5.0);  // 0.095 m
    auto* rope = new BundleForce(matter, bundle("rope", BundleDescription::Law::SpringDamper, 1000, 5.0,
                                                {{BodyId::Femur, Vec3(0)}, {BodyId::Tibia, Vec3(0)}}), l0, ids);
    Force::Custom(forces, rope);
    State state = system.realizeTopology();
    mass.setQToFitTranslation(state, Vec3(0.003, -0.11, 0.0));
    EXPECT_LT(solveEquilibrium(system, state, 20), 1e-9);
    EXPECT_LT((mass.getBodyOriginLocation(state) - Vec3(0, -(0.095 + 2 * kG / 1000), 0)).norm(), 1e-9);
    // Potential k (l - l0)^2 / 2 at the equilibrium stretch 0.01962 m.
    EXPECT_NEAR(rope->calcPotentialEnergy(state), 0.5 * 1000 * std::pow(2 * kG / 1000, 2), 1e-12);
    // Damping acts on the lengthening speed: 0.1 m/s adds 0.5 N.
    mass.setUToFitLinearVelocity(state, Vec3(0, -0.1, 0));
    system.realize(state, Stage::Velocity);
    EXPECT_NEAR(rope->calcTension(state), 2 * kG + 0.5, 1e-9);
    // calcMeasures gives the same three values from one length and one speed, bit for bit.
    const BundleForce::Measures m = rope->calcMeasures(state);
    EXPECT_EQ(m.length_m, rope->calcLength(state));
    EXPECT_EQ(m.strain, rope->calcStrain(state));
    EXPECT_EQ(m.tension_N, rope->calcTension(state));
    EXPECT_NEAR(m.tension_N, 2 * kG + 0.5, 1e-9);
}

TEST(BundleForce, RejectsBadDescriptions) {
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    const std::array<MobilizedBodyIndex, 3> ids{GroundIndex, GroundIndex, GroundIndex};
    const auto good = bundle("b", BundleDescription::Law::Blankevoort, 100, 0.003,
                             {{BodyId::Femur, Vec3(0)}, {BodyId::Tibia, Vec3(1, 0, 0)}});
    EXPECT_NO_THROW(BundleForce(matter, good, 0.1, ids));
    EXPECT_THROW(BundleForce(matter, good, 0.0, ids), InputError);
    auto one_point = good;
    one_point.path.pop_back();
    EXPECT_THROW(BundleForce(matter, one_point, 0.1, ids), InputError);
    auto negative = good;
    negative.stiffness = -1;
    EXPECT_THROW(BundleForce(matter, negative, 0.1, ids), InputError);
    EXPECT_THROW(BundleForce(matter, good, 0.1, {GroundIndex, MobilizedBodyIndex(), GroundIndex}), InputError);
}

TEST(BundleForce, SlackLengthOfDescription) {
    BundleDescription b;
    b.name = "MPFL_1";
    EXPECT_THROW(slackLengthOf(b, 0.05), InputError);
    b.reference_strain = 0.12;
    EXPECT_NEAR(slackLengthOf(b, 0.056), 0.05, 1e-15);
    b.slack_length_m = 0.042;  // a given slack length wins
    EXPECT_EQ(slackLengthOf(b, 0.056), 0.042);
    b.slack_length_m.reset();
    b.reference_strain = -1.0;
    EXPECT_THROW(slackLengthOf(b, 0.056), InputError);
}

}  // namespace
}  // namespace trochlea
