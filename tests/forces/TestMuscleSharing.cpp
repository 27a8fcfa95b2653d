// Kebbach's muscle sharing for one joint against its closed form (no clipping, clipping at a = 1), the infeasible
// case, antagonists, and the KKT optimality conditions on random instances.
#include "engine/Error.h"
#include "forces/MuscleSharing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace trochlea {
namespace {

TEST(MuscleSharing, UnclippedMatchesTheClosedForm) {
    // Without bounds: a_i = lambda D_i / (2 V_i), lambda = tau / sum(D_j^2 / (2 V_j)).
    const std::vector<double> V{3e-4, 5e-4, 2e-4}, D{60, 120, 30};
    const double tau = 50;
    double s = 0;
    for (std::size_t j = 0; j < V.size(); ++j) s += D[j] * D[j] / (2 * V[j]);
    const double lambda = tau / s;
    const MuscleSharingResult r = shareMoment(V, D, tau);
    ASSERT_TRUE(r.feasible);
    EXPECT_EQ(r.shortfall, 0.0);
    EXPECT_NEAR(r.lambda, lambda, 1e-15 * lambda);
    for (std::size_t i = 0; i < V.size(); ++i) {
        EXPECT_NEAR(r.activations[i], lambda * D[i] / (2 * V[i]), 1e-15) << i;
        EXPECT_LT(r.activations[i], 1.0);
    }
    EXPECT_NEAR(r.moment, tau, 1e-12);
}

TEST(MuscleSharing, ClipsAtOneAndSharesTheRest) {
    // Muscle 0 has the largest D/V and saturates; the other two share tau - D_0 by the same formula.
    const std::vector<double> V{1e-4, 5e-4, 4e-4}, D{80, 100, 60};
    const double tau = 180;
    const MuscleSharingResult r = shareMoment(V, D, tau);
    ASSERT_TRUE(r.feasible);
    EXPECT_EQ(r.activations[0], 1.0);
    const double s = D[1] * D[1] / (2 * V[1]) + D[2] * D[2] / (2 * V[2]);
    const double lambda = (tau - D[0]) / s;
    EXPECT_NEAR(r.lambda, lambda, 1e-14 * lambda);
    EXPECT_GE(lambda * D[0] / (2 * V[0]), 1.0);  // the clipped muscle really wants more
    EXPECT_NEAR(r.activations[1], lambda * D[1] / (2 * V[1]), 1e-14);
    EXPECT_NEAR(r.activations[2], lambda * D[2] / (2 * V[2]), 1e-14);
    EXPECT_NEAR(r.moment, tau, 1e-12);
    EXPECT_NEAR(r.cost, V[0] + V[1] * r.activations[1] * r.activations[1] + V[2] * r.activations[2] * r.activations[2],
                1e-18);
}

TEST(MuscleSharing, ExactCapacityIsFeasibleWithEveryoneAtOne) {
    const std::vector<double> V{1e-4, 2e-4}, D{40, 70};
    const MuscleSharingResult r = shareMoment(V, D, 110);
    EXPECT_TRUE(r.feasible);
    EXPECT_EQ(r.activations[0], 1.0);
    EXPECT_EQ(r.activations[1], 1.0);
    EXPECT_EQ(r.moment, 110.0);
}

TEST(MuscleSharing, InfeasibleIsReportedWithTheShortfall) {
    const std::vector<double> V{1e-4, 2e-4, 3e-4}, D{40, 70, -20};
    const MuscleSharingResult r = shareMoment(V, D, 150);
    EXPECT_FALSE(r.feasible);
    EXPECT_EQ(r.activations, (std::vector<double>{1.0, 1.0, 0.0}));  // the best: all agonists full, antagonist off
    EXPECT_EQ(r.moment, 110.0);
    EXPECT_EQ(r.shortfall, 40.0);
    EXPECT_TRUE(std::isinf(r.lambda) && r.lambda > 0);
    const MuscleSharingResult n = shareMoment(V, D, -25);  // the other way only the antagonist can help
    EXPECT_FALSE(n.feasible);
    EXPECT_EQ(n.activations, (std::vector<double>{0.0, 0.0, 1.0}));
    EXPECT_EQ(n.shortfall, -5.0);
}

TEST(MuscleSharing, AntagonistsStayOffAndNegativeMomentsMirror) {
    const std::vector<double> V{2e-4, 3e-4, 1e-4}, D{50, -80, -30};
    const MuscleSharingResult r = shareMoment(V, D, -40);
    ASSERT_TRUE(r.feasible);
    EXPECT_EQ(r.activations[0], 0.0);
    const double s = D[1] * D[1] / (2 * V[1]) + D[2] * D[2] / (2 * V[2]);
    const double lambda = -40 / s;
    EXPECT_NEAR(r.lambda, lambda, 1e-14 * std::abs(lambda));
    EXPECT_NEAR(r.activations[1], lambda * D[1] / (2 * V[1]), 1e-14);
    EXPECT_NEAR(r.activations[2], lambda * D[2] / (2 * V[2]), 1e-14);
    EXPECT_NEAR(r.moment, -40, 1e-12);
    const MuscleSharingResult zero = shareMoment(V, D, 0);
    EXPECT_EQ(zero.activations, (std::vector<double>{0.0, 0.0, 0.0}));
    EXPECT_TRUE(zero.feasible);
}

TEST(MuscleSharing, RandomInstancesSatisfyTheKktConditions) {
    // For this convex problem the KKT conditions are sufficient: with multiplier lambda,
    // 0 < a_i < 1: 2 V_i a_i = lambda D_i;  a_i = 0: lambda D_i <= 0;  a_i = 1: lambda D_i >= 2 V_i.
    std::mt19937 rng(5u);
    std::uniform_real_distribution<double> volume(1e-5, 1e-3), capacity(-50, 200), unit(0, 1);
    int clipped = 0;
    for (int trial = 0; trial < 500; ++trial) {
        const int n = 1 + trial % 7;
        std::vector<double> V(n), D(n);
        double cap = 0;
        for (int i = 0; i < n; ++i) {
            V[i] = volume(rng);
            D[i] = capacity(rng);
            if (D[i] > 0) cap += D[i];
        }
        const double tau = unit(rng) * cap;
        const MuscleSharingResult r = shareMoment(V, D, tau);
        ASSERT_TRUE(r.feasible);
        EXPECT_NEAR(r.moment, tau, 1e-10 * std::max(1.0, cap));
        for (int i = 0; i < n; ++i) {
            const double a = r.activations[i], want = r.lambda * D[i];
            if (a > 0 && a < 1) {
                EXPECT_NEAR(2 * V[i] * a, want, 1e-12 * std::max(1.0, std::abs(want)));
            }
            if (a == 0) {
                EXPECT_LE(want, 1e-12);
            }
            if (a == 1) {
                EXPECT_GE(want, 2 * V[i] * (1 - 1e-12));
                ++clipped;
            }
        }
    }
    EXPECT_GT(clipped, 50);  // the instances exercise clipping
}

TEST(MuscleSharing, RejectsBadInput) {
    EXPECT_THROW(shareMoment({1e-4}, {1, 2}, 1), InputError);
    EXPECT_THROW(shareMoment({0}, {1}, 1), InputError);
    EXPECT_THROW(shareMoment({1e-4}, {NAN}, 1), InputError);
    EXPECT_THROW(shareMoment({1e-4}, {1}, INFINITY), InputError);
}

}  // namespace
}  // namespace trochlea
