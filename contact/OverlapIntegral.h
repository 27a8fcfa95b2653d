// Closed-form integrals over a triangle of a power of the positive part of a field that is linear over it (the
// overlap of a sphere with a mesh triangle, interpolated from its vertices): the pressure integrals of the
// distributed sphere contact. Units are the caller's (area x value^p).
#pragma once

namespace trochlea {

// Integral over a triangle of area A of max(0, f)^p, f linear with the vertex values f0, f1, f2; p > 0. Exact
// (Hermite-Genocchi: 2A times the second divided difference of G(u) = max(0, u)^(p+2) / ((p+1)(p+2)) at the three
// values), with Taylor forms where values nearly coincide so that the result is continuous and accurate to about
// 1e-9 relative for any values. 0 when all values are <= 0; A g(f) when all are equal.
double positivePowerIntegral(double area, double f0, double f1, double f2, double p);
// The same for p = 1/2 and p = 3/2, with square roots instead of pow (agreeing with it to rounding).
double positiveSqrtIntegral(double area, double f0, double f1, double f2);
double positiveThreeHalvesIntegral(double area, double f0, double f1, double f2);

// The barycentric moments w_i = integral of max(0, f)^(1/2) lambda_i dA (lambda_i the barycentric coordinate of
// vertex i), i.e. the derivatives of (2/3) positiveThreeHalvesIntegral with respect to f_i: the weights with which
// the overlap at each vertex enters the energy's gradient. Forward-mode derivatives of the closed form (exact for
// its arithmetic, so they agree with its central differences); w sums to positiveSqrtIntegral.
struct VertexWeights {
    double w[3] = {0, 0, 0};
};
VertexWeights positiveSqrtMoments(double area, double f0, double f1, double f2);

}  // namespace trochlea
