// A natural cubic spline through points (x_i, y_i), x strictly increasing (second derivative zero at both ends),
// continued linearly with its end slopes beyond the points. Units: those of x and y. Used for tabulated functions
// of flexion that an integrator evaluates (continuous first and second derivatives, unlike linear interpolation)
// and for OpenSim's SimmSpline / NaturalCubicSpline functions (OsimFunction.h).
#pragma once

#include <vector>

namespace trochlea {

class NaturalCubicSpline {
public:
    NaturalCubicSpline() = default;  // no points: value 0
    // Throws InputError for mismatched sizes or x not strictly increasing. One point: a constant.
    NaturalCubicSpline(std::vector<double> x, std::vector<double> y);
    double valueAt(double x) const;
    double slopeAt(double x) const;
    bool empty() const { return x_.empty(); }

private:
    std::vector<double> x_, y_, m_;  // m_: second derivatives at the points
};

}  // namespace trochlea
