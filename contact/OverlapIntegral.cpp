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

// A value with its derivatives with respect to the three vertex values (forward-mode differentiation of the closed
// form: exact derivatives of the same arithmetic, where central differences would need six evaluations).
struct Dual3 {
    double v = 0, d0 = 0, d1 = 0, d2 = 0;
};
Dual3 operator+(const Dual3& a, const Dual3& b) { return {a.v + b.v, a.d0 + b.d0, a.d1 + b.d1, a.d2 + b.d2}; }
Dual3 operator-(const Dual3& a, const Dual3& b) { return {a.v - b.v, a.d0 - b.d0, a.d1 - b.d1, a.d2 - b.d2}; }
Dual3 operator*(const Dual3& a, const Dual3& b) {
    return {a.v * b.v, a.d0 * b.v + a.v * b.d0, a.d1 * b.v + a.v * b.d1, a.d2 * b.v + a.v * b.d2};
}
Dual3 operator*(double k, const Dual3& a) { return {k * a.v, k * a.d0, k * a.d1, k * a.d2}; }
Dual3 operator/(const Dual3& a, const Dual3& b) {
    const double q = a.v / b.v;
    return {q, (a.d0 - q * b.d0) / b.v, (a.d1 - q * b.d1) / b.v, (a.d2 - q * b.d2) / b.v};
}
Dual3 sqrtOf(const Dual3& a) {
    const double r = std::sqrt(a.v), k = 0.5 / r;
    return {r, k * a.d0, k * a.d1, k * a.d2};
}

// ThreeHalvesPower on Dual3 (the same formulas).
struct ThreeHalvesPowerDual {
    static Dual3 G(const Dual3& u) { return u.v > 0 ? (1 / 8.75) * (u * u * u * sqrtOf(u)) : Dual3{}; }
    static Dual3 G1(const Dual3& u) { return u.v > 0 ? (1 / 2.5) * (u * u * sqrtOf(u)) : Dual3{}; }
    static Dual3 g(const Dual3& u) { return u.v > 0 ? u * sqrtOf(u) : Dual3{}; }
    static Dual3 g1(const Dual3& u) { return u.v > 0 ? 1.5 * sqrtOf(u) : Dual3{}; }
    static Dual3 g2(const Dual3& u) { return u.v > 0 ? 0.75 * (Dual3{1, 0, 0, 0} / sqrtOf(u)) : Dual3{}; }
};

// firstDifference and integral above, on Dual3 (comparisons on the values).
Dual3 firstDifferenceDual(const Dual3& x, const Dual3& y) {
    using P = ThreeHalvesPowerDual;
    if (x.v <= 0) return {};
    const Dual3 h = x - y;
    if (y.v > 0 && h.v < 1e-3 * y.v) {
        const Dual3 m = 0.5 * (x + y);
        return P::G1(m) + (1.0 / 24) * (P::g1(m) * h * h);
    }
    return (P::G(x) - P::G(y)) / h;
}

Dual3 threeHalvesIntegralDual(double area, Dual3 a, Dual3 b, Dual3 c) {
    using P = ThreeHalvesPowerDual;
    if (a.v < b.v) std::swap(a, b);
    if (b.v < c.v) std::swap(b, c);
    if (a.v < b.v) std::swap(a, b);
    if (a.v <= 0) return {};
    const Dual3 span = a - c;
    if (span.v <= 1e-3 * a.v) {
        const Dual3 m = (1.0 / 3) * (a + b + c);
        const Dual3 var = (1.0 / 18) * (a * a + b * b + c * c - a * b - b * c - c * a);
        return area * (P::g(m) + 0.5 * (P::g2(m) * var));
    }
    return (2 * area) * ((firstDifferenceDual(a, b) - firstDifferenceDual(b, c)) / span);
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
    const Dual3 I = threeHalvesIntegralDual(area, {f0, 1, 0, 0}, {f1, 0, 1, 0}, {f2, 0, 0, 1});
    out.w[0] = (2.0 / 3.0) * I.d0;
    out.w[1] = (2.0 / 3.0) * I.d1;
    out.w[2] = (2.0 / 3.0) * I.d2;
    return out;
}

}  // namespace trochlea
