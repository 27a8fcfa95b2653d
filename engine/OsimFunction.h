// OpenSim functions of one coordinate as used by CustomJoint TransformAxes: Constant, LinearFunction,
// PolynomialFunction, SimmSpline / NaturalCubicSpline (natural cubic spline through the points) and
// MultiplierFunction (a scale times another function). Values in the coordinate's and the axis's SI units.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engine/NaturalCubicSpline.h"
#include "engine/OsimXml.h"

namespace trochlea {

struct OsimFunction {
    enum class Kind { Constant, Linear, Polynomial, Spline, Multiplier, Unsupported };
    Kind kind = Kind::Constant;
    std::string type;                   // the XML element name
    std::vector<double> coefficients;   // Constant: {value}; Linear: {slope, intercept}; Polynomial: highest first
    std::vector<double> x, y;           // Spline: points, x strictly increasing
    NaturalCubicSpline spline;          // Spline: through (x, y), linear beyond the end points
    double scale = 1;                   // Multiplier
    std::shared_ptr<OsimFunction> inner;  // Multiplier

    // Throws InputError (naming `where`) for an Unsupported function.
    double value(double q, const std::string& where) const;
};

// Reads the function element `e` (one of the kinds above); an unknown element gives Kind::Unsupported with its
// type. Malformed numbers are InputErrors at their line.
OsimFunction readOsimFunction(const std::string& file, const osim::Element* e);

}  // namespace trochlea
