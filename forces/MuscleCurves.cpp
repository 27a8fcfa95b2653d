// Thelen 2003 muscle curves and activation dynamics (see MuscleCurves.h).
#include "forces/MuscleCurves.h"

#include <algorithm>
#include <cmath>

namespace trochlea {

double activeForceLength(const ThelenCurveParams& c, double l) {
    const double d = l - 1;
    return std::exp(-d * d / c.active_shape);
}

double passiveForceLength(const ThelenCurveParams& c, double l) {
    if (!(l > 1)) return 0;
    return std::expm1(c.passive_shape * (l - 1) / c.passive_strain_at_one) / std::expm1(c.passive_shape);
}

double passiveForceLengthIntegral(const ThelenCurveParams& c, double l) {
    if (!(l > 1)) return 0;
    // Integral of (exp(k x / e0) - 1) / (exp(k) - 1) over x in [0, l - 1].
    const double k = c.passive_shape, e0 = c.passive_strain_at_one, x = l - 1;
    return ((e0 / k) * std::expm1(k * x / e0) - x) / std::expm1(k);
}

double forceVelocity(const ThelenCurveParams& c, double v) {
    if (v <= -1) return 0;
    if (v <= 0) return (1 + v) / (1 - v / c.fv_shape);
    const double k = (2 + 2 / c.fv_shape) / (c.fv_max_lengthening - 1);
    return (1 + k * c.fv_max_lengthening * v) / (1 + k * v);
}

double maxVelocityScale(double activation) { return 0.25 + 0.75 * activation; }

double activationRate(ActivationForm form, double u, double a, double tau_act, double tau_deact) {
    u = std::clamp(u, 0.0, 1.0);
    double tau;
    if (form == ActivationForm::Thelen2003) {
        const double s = 0.5 + 1.5 * std::clamp(a, 0.0, 1.0);
        tau = u > a ? tau_act * s : tau_deact / s;
    } else {
        tau = u > a ? tau_act : tau_deact;
    }
    return (u - a) / tau;
}

}  // namespace trochlea
