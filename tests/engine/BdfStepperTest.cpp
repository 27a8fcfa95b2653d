// BdfStepper against physics and against Simbody's own CPodesIntegrator: a mass on a linear spring follows
// x(t) = x0 cos(omega t) at the requested times; with CPodesIntegrator's settings the solution is the same, bit
// for bit; the stiff-velocity relaxation applies only to coordinates held stiffly; constraints and failing forces
// are reported.
#include "engine/BdfStepper.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <utility>

using namespace trochlea;

namespace {

// A 2 kg block on a slider along x, tied to ground by a linear spring of stiffness k (N/m), rest at x = 0; and, on
// a second slider along y, a 1 kg block with no spring (not held). Both coordinates have qdot = u.
struct SpringBlock {
    SimTK::MultibodySystem system;
    SimTK::SimbodyMatterSubsystem matter{system};
    SimTK::GeneralForceSubsystem forces{system};
    SimTK::MobilizedBody::Slider held, free;
    double k, m = 2;

    explicit SpringBlock(double k_N_per_m) : k(k_N_per_m) {
        held = SimTK::MobilizedBody::Slider(
            matter.Ground(), SimTK::Body::Rigid(SimTK::MassProperties(m, SimTK::Vec3(0), SimTK::Inertia(1))));
        const SimTK::Transform X_y(SimTK::Rotation(SimTK::Pi / 2, SimTK::ZAxis), SimTK::Vec3(0));
        free = SimTK::MobilizedBody::Slider(
            matter.Ground(), X_y, SimTK::Body::Rigid(SimTK::MassProperties(1, SimTK::Vec3(0), SimTK::Inertia(1))),
            X_y);
        SimTK::Force::MobilityLinearSpring(forces, held, SimTK::MobilizerQIndex(0), k, 0);
        system.realizeTopology();
    }
    SimTK::State start(double x0, double v_free) const {
        SimTK::State s = system.getDefaultState();
        held.setOneQ(s, 0, x0);
        free.setOneU(s, 0, v_free);
        return s;
    }
};

// A force that throws once time passes t_fail.
class ThrowAfter : public SimTK::Force::Custom::Implementation {
public:
    explicit ThrowAfter(double t) : t_(t) {}
    void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                   SimTK::Vector&) const override {
        if (s.getTime() > t_) throw std::runtime_error("force model failed on purpose");
    }
    SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

private:
    double t_;
};

// Largest |x - x0 cos(omega t)| (m) and |v + x0 omega sin(omega t)| (m/s) over samples every 0.01 s for 1 s.
std::pair<double, double> cosineError(double accuracy, int* steps = nullptr) {
    SpringBlock b(200);  // omega = 10 rad/s, period 0.63 s
    const double x0 = 0.01, omega = std::sqrt(b.k / b.m);
    BdfOptions o;
    o.accuracy = accuracy;
    BdfStepper bdf(b.system, b.start(x0, 0), o);
    double ex = 0, ev = 0;
    for (int k = 1; k <= 100; ++k) {
        const double t = 0.01 * k;
        EXPECT_EQ(bdf.advanceTo(t), BdfStepper::Status::Reached);
        EXPECT_DOUBLE_EQ(bdf.time(), t);
        ex = std::max(ex, std::abs(b.held.getOneQ(bdf.state(), 0) - x0 * std::cos(omega * t)));
        ev = std::max(ev, std::abs(b.held.getOneU(bdf.state(), 0) + x0 * omega * std::sin(omega * t)));
    }
    if (steps) *steps = bdf.stepsTaken();
    return {ex, ev};
}

}  // namespace

TEST(BdfStepper, SpringMassFollowsTheCosineAtTheRequestedTimes) {
    const double x0 = 0.01, v0 = 0.1;  // amplitudes, m and m/s
    int steps = 0;
    const auto [ex7, ev7] = cosineError(1e-7, &steps);
    const auto [ex5, ev5] = cosineError(1e-5);
    EXPECT_LT(ex7, 2e-4 * x0);
    EXPECT_LT(ev7, 2e-4 * v0);
    EXPECT_LT(ex7, 0.1 * ex5);  // tightening the tolerance 100 times cuts the error at least 10 times
    EXPECT_GT(steps, 50);
}

TEST(BdfStepper, WithSimbodysSettingsMatchesCPodesIntegratorBitForBit) {
    SpringBlock b(5000);
    const SimTK::State s0 = b.start(0.02, 0.1);
    BdfStepper bdf(b.system, s0, BdfOptions::simbodyCompatible(1e-4, 2));
    SimTK::CPodesIntegrator integ(b.system, SimTK::CPodes::BDF, SimTK::CPodes::Newton);
    integ.setOrderLimit(2);
    integ.setAccuracy(1e-4);
    integ.setReturnEveryInternalStep(false);
    SimTK::TimeStepper ts(b.system, integ);
    ts.setReportAllSignificantStates(true);
    ts.initialize(s0);
    for (int k = 1; k <= 50; ++k) {
        const double t = 0.01 * k;
        ASSERT_EQ(bdf.advanceTo(t), BdfStepper::Status::Reached);
        while (ts.getTime() < t) ts.stepTo(t);  // (the first call returns the start of the interval)
        for (int i = 0; i < s0.getNY(); ++i) ASSERT_EQ(bdf.state().getY()[i], ts.getState().getY()[i]) << t;
    }
    EXPECT_EQ(bdf.stepsTaken(), integ.getNumStepsTaken());
    // CPodesIntegrator realizes each requested time's state twice more than the integration needs.
    EXPECT_LT(bdf.forceEvaluations(), integ.getNumRealizations());
}

TEST(BdfStepper, RelaxesOnlyTheVelocitiesOfStifflyHeldCoordinates) {
    SpringBlock b(200);  // held coordinate: omega = 10 rad/s
    BdfOptions o;
    o.stiff_velocities = {0, 2, 0.2};  // both sliders; omega T = 2 > 1 for the held one, the free one has omega 0
    BdfStepper bdf(b.system, b.start(0.01, 0.05), o);
    ASSERT_EQ(bdf.stiffCoordinates().size(), 2u);
    EXPECT_NEAR(bdf.stiffCoordinates()[0].omega, 10.0, 1e-4);
    EXPECT_TRUE(bdf.stiffCoordinates()[0].relaxed);
    EXPECT_TRUE(std::isnan(bdf.stiffCoordinates()[1].omega));
    EXPECT_FALSE(bdf.stiffCoordinates()[1].relaxed);
    o.stiff_velocities.relax_time_s = 0.05;  // omega T = 0.5: not held stiffly enough
    BdfStepper loose(b.system, b.start(0.01, 0.05), o);
    EXPECT_FALSE(loose.stiffCoordinates()[0].relaxed);
    // The free block moves at its constant speed whatever the tolerances.
    ASSERT_EQ(bdf.advanceTo(1.0), BdfStepper::Status::Reached);
    EXPECT_NEAR(b.free.getOneQ(bdf.state(), 0), 0.05, 1e-9);
}

TEST(BdfStepper, RefusesEnabledConstraints) {
    SpringBlock b(200);
    SimTK::Constraint::ConstantSpeed(b.free, 0.3);
    b.system.realizeTopology();
    EXPECT_THROW(BdfStepper(b.system, b.system.getDefaultState(), BdfOptions()), std::invalid_argument);
}

TEST(BdfStepper, AFailingForceStopsWithItsMessageAndTheLastGoodState) {
    SpringBlock b(200);
    SimTK::Force::Custom(b.forces, new ThrowAfter(0.25));
    b.system.realizeTopology();
    BdfStepper bdf(b.system, b.start(0.01, 0), BdfOptions());
    BdfStepper::Status st = BdfStepper::Status::Reached;
    testing::internal::CaptureStderr();
    for (int k = 1; k <= 100 && st != BdfStepper::Status::Failed; ++k) st = bdf.advanceTo(0.01 * k);
    EXPECT_EQ(testing::internal::GetCapturedStderr(), "");  // CPodes' messages go into failure(), not stderr
    ASSERT_EQ(st, BdfStepper::Status::Failed);
    EXPECT_NE(bdf.failure().find("CPode"), std::string::npos) << bdf.failure();
    EXPECT_NE(bdf.failure().find("force model failed on purpose"), std::string::npos) << bdf.failure();
    EXPECT_LE(bdf.time(), 0.25 + 1e-12);
    EXPECT_GT(bdf.time(), 0.2);
    EXPECT_EQ(bdf.advanceTo(2.0), BdfStepper::Status::Failed);  // stays failed
}
