// positivePowerIntegral: divided differences of G(u) = u+^(p+2) / ((p+1)(p+2)), with Taylor forms for near ties;
// the half-integer powers of the distributed sphere contact with square roots instead of pow.
#include "contact/OverlapIntegral.h"

#include <algorithm>
#include <cmath>

namespace trochlea {
namespace {

// G and its derivatives for a general power p: G' = u+^(p+1) / (p+1), G'' = g = u+^p, G''' = p u+^(p-1).
struct GeneralPower {
    double p;
    double G(double u) const { return u > 0 ? std::pow(u, p + 2) / ((p + 1) * (p + 2)) : 0.0; }
    double G1(double u) const { return u > 0 ? std::pow(u, p + 1) / (p + 1) : 0.0; }
    double g(double u) const { return u > 0 ? std::pow(u, p) : 0.0; }
    double g1(double u) const { return u > 0 ? p * std::pow(u, p - 1) : 0.0; }
    double g2(double u) const { return u > 0 ? p * (p - 1) * std::pow(u, p - 2) : 0.0; }
};
// The same for p = 1/2 and p = 3/2.
struct SqrtPower {
    static double G(double u) { return u > 0 ? u * u * std::sqrt(u) / 3.75 : 0.0; }
    static double G1(double u) { return u > 0 ? u * std::sqrt(u) / 1.5 : 0.0; }
    static double g(double u) { return u > 0 ? std::sqrt(u) : 0.0; }
    static double g1(double u) { return u > 0 ? 0.5 / std::sqrt(u) : 0.0; }
    static double g2(double u) { return u > 0 ? -0.25 / (u * std::sqrt(u)) : 0.0; }
};
struct ThreeHalvesPower {
    static double G(double u) { return u > 0 ? u * u * u * std::sqrt(u) / 8.75 : 0.0; }
    static double G1(double u) { return u > 0 ? u * u * std::sqrt(u) / 2.5 : 0.0; }
    static double g(double u) { return u > 0 ? u * std::sqrt(u) : 0.0; }
    static double g1(double u) { return u > 0 ? 1.5 * std::sqrt(u) : 0.0; }
    static double g2(double u) { return u > 0 ? 0.75 / std::sqrt(u) : 0.0; }
};

// First divided difference G[x, y], x >= y. Where both values are positive and close (h = x - y below 1e-3 y)
// the difference quotient would cancel: G'(m) + g'(m) h^2 / 24 about the midpoint m instead (relative error
// O((h/m)^4) < 1e-12). Elsewhere the quotient itself, whose rounding error is below about 1e3 eps of the result
// (and exact when y <= 0, where G(y) = 0).
template <class Power>
double firstDifference(const Power& P, double x, double y) {
    if (x <= 0) return 0.0;
    const double h = x - y;
    if (y > 0 && h < 1e-3 * y) {
        const double m = 0.5 * (x + y);
        return P.G1(m) + P.g1(m) * h * h / 24;
    }
    return (P.G(x) - P.G(y)) / h;
}

template <class Power>
double integral(double area, double f0, double f1, double f2, const Power& P) {
    double a = f0, b = f1, c = f2;  // sorted: a >= b >= c
    if (a < b) std::swap(a, b);
    if (b < c) std::swap(b, c);
    if (a < b) std::swap(a, b);
    if (a <= 0) return 0.0;
    const double span = a - c;
    if (span <= 1e-3 * a) {
        // All values positive and within 0.1 % of each other: the mean of g over the triangle to fourth order,
        // g(m) + g''(m) Var / 2, with m the mean of f and Var its variance over the triangle.
        const double m = (a + b + c) / 3;
        const double var = (a * a + b * b + c * c - a * b - b * c - c * a) / 18;
        return area * (P.g(m) + 0.5 * P.g2(m) * var);
    }
    // 2A G[a, b, c] = 2A (G[a, b] - G[b, c]) / (a - c).
    return 2 * area * (firstDifference(P, a, b) - firstDifference(P, b, c)) / span;
}

}  // namespace

double positivePowerIntegral(double area, double f0, double f1, double f2, double p) {
    return integral(area, f0, f1, f2, GeneralPower{p});
}

double positiveSqrtIntegral(double area, double f0, double f1, double f2) {
    return integral(area, f0, f1, f2, SqrtPower{});
}

double positiveThreeHalvesIntegral(double area, double f0, double f1, double f2) {
    return integral(area, f0, f1, f2, ThreeHalvesPower{});
}

VertexWeights positiveSqrtMoments(double area, double f0, double f1, double f2) {
    VertexWeights out;
    if (f0 <= 0 && f1 <= 0 && f2 <= 0) return out;
    const double h = 1e-6 * std::max({std::abs(f0), std::abs(f1), std::abs(f2)});
    double f[3] = {f0, f1, f2};
    for (int i = 0; i < 3; ++i) {
        const double keep = f[i];
        f[i] = keep + h;
        const double up = positiveThreeHalvesIntegral(area, f[0], f[1], f[2]);
        f[i] = keep - h;
        const double down = positiveThreeHalvesIntegral(area, f[0], f[1], f[2]);
        f[i] = keep;
        out.w[i] = (2.0 / 3.0) * (up - down) / (2 * h);
    }
    return out;
}

}  // namespace trochlea
