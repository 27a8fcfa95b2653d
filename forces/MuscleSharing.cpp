// Kebbach's static optimisation for one joint, exact (see MuscleSharing.h).
#include "forces/MuscleSharing.h"

#include "engine/Error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace trochlea {

namespace {

// tau >= 0 and only the D_i > 0 take part: the smallest lambda >= 0 with g(lambda) = tau, given tau <= sum D_i.
double solveLambda(const std::vector<double>& V, const std::vector<double>& D, double tau) {
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < D.size(); ++i)
        if (D[i] > 0) order.push_back(i);
    auto breakpoint = [&](std::size_t i) { return 2 * V[i] / D[i]; };  // lambda at which a_i reaches 1
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return breakpoint(a) < breakpoint(b) || (breakpoint(a) == breakpoint(b) && a < b);
    });
    double slope = 0;      // sum of D_i^2 / (2 V_i) over the unsaturated muscles
    for (std::size_t i : order) slope += D[i] * D[i] / (2 * V[i]);
    double saturated = 0;  // sum of D_i over the saturated muscles
    double lambda = 0;
    for (std::size_t i : order) {
        const double b = breakpoint(i);
        if (saturated + b * slope >= tau) return (tau - saturated) / slope;
        saturated += D[i];
        slope -= D[i] * D[i] / (2 * V[i]);
        lambda = b;
    }
    return lambda;  // tau equals the capacity up to rounding: everyone saturated
}

}  // namespace

MuscleSharingResult shareMoment(const std::vector<double>& V, const std::vector<double>& D, double tau) {
    if (V.size() != D.size())
        throw InputError("muscle sharing: " + std::to_string(V.size()) + " weights but " +
                         std::to_string(D.size()) + " moment capacities");
    for (std::size_t i = 0; i < V.size(); ++i) {
        if (!(std::isfinite(V[i]) && V[i] > 0))
            throw InputError("muscle sharing: weight " + std::to_string(i) + " must be positive and finite");
        if (!std::isfinite(D[i]))
            throw InputError("muscle sharing: moment capacity " + std::to_string(i) + " must be finite");
    }
    if (!std::isfinite(tau)) throw InputError("muscle sharing: the moment needed must be finite");

    // Solve for tau >= 0 on the muscles of tau's sign; mirror for tau < 0.
    const double sign = tau < 0 ? -1.0 : 1.0;
    std::vector<double> Ds(D.size());
    for (std::size_t i = 0; i < D.size(); ++i) Ds[i] = sign * D[i];
    const double target = sign * tau;
    double capacity = 0;
    for (double d : Ds)
        if (d > 0) capacity += d;

    MuscleSharingResult r;
    r.activations.assign(D.size(), 0.0);
    if (target > capacity) {
        r.feasible = false;
        for (std::size_t i = 0; i < D.size(); ++i) r.activations[i] = Ds[i] > 0 ? 1.0 : 0.0;
        r.lambda = sign * std::numeric_limits<double>::infinity();
    } else if (target > 0) {
        const double lambda = solveLambda(V, Ds, target);
        for (std::size_t i = 0; i < D.size(); ++i)
            r.activations[i] = std::clamp(lambda * Ds[i] / (2 * V[i]), 0.0, 1.0);
        r.lambda = sign * lambda;
    }
    for (std::size_t i = 0; i < D.size(); ++i) {
        r.moment += D[i] * r.activations[i];
        r.cost += V[i] * r.activations[i] * r.activations[i];
    }
    if (!r.feasible) r.shortfall = tau - r.moment;
    return r;
}

}  // namespace trochlea
