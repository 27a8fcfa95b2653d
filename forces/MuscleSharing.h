// Kebbach et al. 2020's muscle sharing for one joint, solved exactly: minimise sum V_i a_i^2 subject to
// sum D_i a_i = tau and 0 <= a_i <= 1. V_i > 0 weights (Kebbach: muscle volumes, any consistent unit), D_i the moment
// of muscle i at full activation (N m; moment arm times its force at a = 1, any sign), tau the moment needed (N m).
#pragma once

#include <vector>

namespace trochlea {

struct MuscleSharingResult {
    std::vector<double> activations;  // a_i in [0, 1]
    double moment = 0;                // sum D_i a_i reached, N m
    double lambda = 0;                // the KKT multiplier: a_i = clamp(lambda D_i / (2 V_i), 0, 1); +-inf if infeasible
    double cost = 0;                  // sum V_i a_i^2
    bool feasible = true;             // false: |tau| beyond the muscles' capacity in its direction
    double shortfall = 0;             // tau - moment (N m): 0 when feasible, else what the muscles cannot supply
};

// Exact solution from the KKT conditions: g(lambda) = sum D_i clamp(lambda D_i / (2 V_i), 0, 1) is continuous,
// piecewise linear and nondecreasing, with breakpoints 0 and 2 V_i / D_i; the segment holding tau is found by
// walking the sorted breakpoints and solved linearly. Muscles with D_i of the other sign than tau stay at 0. When tau
// lies beyond the capacity (sum of the D_i of its sign), every muscle of that sign is at 1, the rest at 0,
// feasible = false and shortfall says how much is missing. Throws InputError for mismatched sizes, a V_i not
// positive and finite, or a D_i or tau not finite.
MuscleSharingResult shareMoment(const std::vector<double>& weights, const std::vector<double>& capacities,
                                double moment_needed);

}  // namespace trochlea
