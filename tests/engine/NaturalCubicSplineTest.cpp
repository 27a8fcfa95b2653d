// The natural cubic spline against analytic functions: exact at the points and for straight lines, fourth-order
// convergence for a smooth function whose second derivative vanishes at the ends, continuous slope at the points.
#include "engine/Error.h"
#include "engine/NaturalCubicSpline.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace trochlea;

namespace {
// Largest |spline - sin| over [0, pi] sampled finely, for a spline through n + 1 equally spaced points of sin.
double sinError(int n) {
    std::vector<double> x, y;
    for (int i = 0; i <= n; ++i) {
        x.push_back(M_PI * i / n);
        y.push_back(std::sin(x.back()));
    }
    const NaturalCubicSpline s(x, y);
    double worst = 0;
    for (int k = 0; k <= 2000; ++k) {
        const double t = M_PI * k / 2000;
        worst = std::max(worst, std::abs(s.valueAt(t) - std::sin(t)));
    }
    return worst;
}
}  // namespace

TEST(NaturalCubicSpline, ExactAtThePointsAndForStraightLines) {
    const std::vector<double> x{0, 0.3, 1, 1.7, 3};
    std::vector<double> line, wiggle{1, -2, 5, 0.5, 4};
    for (double v : x) line.push_back(2.5 * v - 1);
    const NaturalCubicSpline l(x, line), w(x, wiggle);
    for (std::size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(w.valueAt(x[i]), wiggle[i], 1e-12);
    for (double t : {-1.0, 0.0, 0.1, 0.65, 2.2, 3.0, 4.5}) {  // inside and beyond the points
        EXPECT_NEAR(l.valueAt(t), 2.5 * t - 1, 1e-12) << t;
        EXPECT_NEAR(l.slopeAt(t), 2.5, 1e-12) << t;
    }
}

// sin has zero second derivative at 0 and pi, so the natural end conditions are exact and the error is O(h^4):
// halving the spacing divides it by about 16.
TEST(NaturalCubicSpline, FourthOrderForSinOverHalfAPeriod) {
    const double e8 = sinError(8), e16 = sinError(16);
    std::printf("max error: 9 points %.3e, 17 points %.3e, ratio %.1f\n", e8, e16, e8 / e16);
    EXPECT_LT(e8, 1e-3);
    EXPECT_GT(e8 / e16, 12.0);
    EXPECT_LT(e8 / e16, 20.0);
}

TEST(NaturalCubicSpline, SlopeContinuousAtThePointsAndLinearBeyond) {
    const std::vector<double> x{0, 1, 2, 4}, y{0, 3, 1, 2};
    const NaturalCubicSpline s(x, y);
    const double h = 1e-6;
    for (double p : {1.0, 2.0}) {
        const double left = (s.valueAt(p) - s.valueAt(p - h)) / h, right = (s.valueAt(p + h) - s.valueAt(p)) / h;
        EXPECT_NEAR(left, right, 1e-4) << p;
        EXPECT_NEAR(s.slopeAt(p), right, 1e-4) << p;
    }
    EXPECT_NEAR(s.valueAt(5) - s.valueAt(4), s.slopeAt(4), 1e-12);
    EXPECT_NEAR(s.valueAt(-1), -s.slopeAt(0), 1e-12);
}

TEST(NaturalCubicSpline, RejectsBadPoints) {
    EXPECT_THROW(NaturalCubicSpline({0, 1}, {0}), InputError);
    EXPECT_THROW(NaturalCubicSpline({0, 1, 1}, {0, 1, 2}), InputError);
    EXPECT_EQ(NaturalCubicSpline().valueAt(3), 0.0);
    EXPECT_EQ(NaturalCubicSpline({2}, {7}).valueAt(-5), 7.0);
}
