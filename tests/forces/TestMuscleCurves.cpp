// Thelen 2003 curves at their defining points, the force-velocity inversion against Thelen's own velocity-from-force
// equations, the passive energy integral against its derivative, and the activation rates' time constants.
#include "forces/MuscleCurves.h"

#include <gtest/gtest.h>

#include <cmath>

namespace trochlea {
namespace {

const ThelenCurveParams kC;

TEST(MuscleCurves, ActiveForceLengthDefiningPoints) {
    EXPECT_EQ(activeForceLength(kC, 1.0), 1.0);
    // Gaussian: e^-1 at l~ = 1 +- sqrt(gamma), symmetric about the optimum.
    EXPECT_NEAR(activeForceLength(kC, 1 + std::sqrt(kC.active_shape)), std::exp(-1.0), 1e-15);
    EXPECT_NEAR(activeForceLength(kC, 1 - std::sqrt(kC.active_shape)), std::exp(-1.0), 1e-15);
    for (double x : {0.1, 0.3, 0.55}) EXPECT_DOUBLE_EQ(activeForceLength(kC, 1 + x), activeForceLength(kC, 1 - x));
    EXPECT_LT(activeForceLength(kC, 1.01), 1.0);
}

TEST(MuscleCurves, PassiveForceLengthDefiningPoints) {
    EXPECT_EQ(passiveForceLength(kC, 1.0), 0.0);
    EXPECT_EQ(passiveForceLength(kC, 0.7), 0.0);
    // eps0 is the strain at which the passive force equals F_max.
    EXPECT_NEAR(passiveForceLength(kC, 1 + kC.passive_strain_at_one), 1.0, 1e-15);
    ThelenCurveParams older = kC;
    older.passive_strain_at_one = 0.5;
    EXPECT_NEAR(passiveForceLength(older, 1.5), 1.0, 1e-15);
    EXPECT_GT(passiveForceLength(kC, 1.2), passiveForceLength(kC, 1.1));
}

TEST(MuscleCurves, PassiveIntegralDifferentiatesToTheCurve) {
    EXPECT_EQ(passiveForceLengthIntegral(kC, 0.9), 0.0);
    EXPECT_EQ(passiveForceLengthIntegral(kC, 1.0), 0.0);
    const double h = 1e-6;
    for (double l : {1.05, 1.2, 1.45, 1.7}) {
        const double dI = (passiveForceLengthIntegral(kC, l + h) - passiveForceLengthIntegral(kC, l - h)) / (2 * h);
        EXPECT_NEAR(dI, passiveForceLength(kC, l), 1e-8 * std::max(1.0, passiveForceLength(kC, l))) << l;
    }
}

TEST(MuscleCurves, ForceVelocityDefiningPoints) {
    EXPECT_EQ(forceVelocity(kC, 0.0), 1.0);
    EXPECT_EQ(forceVelocity(kC, -1.0), 0.0);
    EXPECT_EQ(forceVelocity(kC, -1.5), 0.0);
    EXPECT_NEAR(forceVelocity(kC, 1e9), kC.fv_max_lengthening, 1e-7);
    // Thelen's slopes at isometric: 1 + 1/A_f shortening, twice that lengthening.
    // One-sided second-order differences on each side of v~ = 0.
    const double h = 1e-6;
    auto f = [](double v) { return forceVelocity(kC, v); };
    EXPECT_NEAR((3 * f(0) - 4 * f(-h) + f(-2 * h)) / (2 * h), 1 + 1 / kC.fv_shape, 1e-7);
    EXPECT_NEAR((-3 * f(0) + 4 * f(h) - f(2 * h)) / (2 * h), 2 * (1 + 1 / kC.fv_shape), 1e-7);
}

// Thelen 2003's own form gives the velocity from the force: v~ = (x - 1) / b with x = f_V and
// b = 1 + x / A_f (x <= 1) or (2 + 2/A_f)(f_len - x) / (f_len - 1) (x > 1), all normalised by a f_L.
double thelenVelocityFromForce(const ThelenCurveParams& c, double x) {
    const double b = x <= 1 ? 1 + x / c.fv_shape
                            : (2 + 2 / c.fv_shape) * (c.fv_max_lengthening - x) / (c.fv_max_lengthening - 1);
    return (x - 1) / b;
}

TEST(MuscleCurves, ForceVelocityInvertsThelensEquations) {
    for (double v : {-0.999, -0.8, -0.5, -0.2, -0.01, 0.01, 0.1, 0.5, 2.0, 10.0}) {
        const double x = forceVelocity(kC, v);
        EXPECT_NEAR(thelenVelocityFromForce(kC, x), v, 1e-12 * std::max(1.0, std::abs(v))) << v;
    }
    ThelenCurveParams other = kC;
    other.fv_shape = 0.3;
    other.fv_max_lengthening = 1.4;
    for (double v : {-0.7, -0.1, 0.3, 4.0})
        EXPECT_NEAR(thelenVelocityFromForce(other, forceVelocity(other, v)), v, 1e-12 * std::max(1.0, std::abs(v)));
}

TEST(MuscleCurves, MaxVelocityScale) {
    EXPECT_EQ(maxVelocityScale(1.0), 1.0);
    EXPECT_EQ(maxVelocityScale(0.0), 0.25);
}

TEST(MuscleCurves, ActivationRates) {
    const double ta = 0.010, td = 0.040;
    EXPECT_EQ(activationRate(ActivationForm::Thelen2003, 0.3, 0.3, ta, td), 0.0);
    EXPECT_EQ(activationRate(ActivationForm::Linear, 0.3, 0.3, ta, td), 0.0);
    // Linear: (u - a) / tau with tau_act rising and tau_deact falling.
    EXPECT_DOUBLE_EQ(activationRate(ActivationForm::Linear, 1.0, 0.2, ta, td), 0.8 / ta);
    EXPECT_DOUBLE_EQ(activationRate(ActivationForm::Linear, 0.0, 0.2, ta, td), -0.2 / td);
    // Thelen: tau_act (0.5 + 1.5 a) rising, tau_deact / (0.5 + 1.5 a) falling.
    EXPECT_DOUBLE_EQ(activationRate(ActivationForm::Thelen2003, 1.0, 0.2, ta, td), 0.8 / (ta * 0.8));
    EXPECT_DOUBLE_EQ(activationRate(ActivationForm::Thelen2003, 0.0, 0.2, ta, td), -0.2 * 0.8 / td);
    // Excitation is clamped to [0, 1].
    EXPECT_EQ(activationRate(ActivationForm::Linear, 2.0, 0.5, ta, td),
              activationRate(ActivationForm::Linear, 1.0, 0.5, ta, td));
}

}  // namespace
}  // namespace trochlea
