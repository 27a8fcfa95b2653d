#include "engine/OsimFunction.h"

#include <cmath>

#include "engine/Error.h"

namespace trochlea {

double OsimFunction::value(double q, const std::string& where) const {
    switch (kind) {
        case Kind::Constant: return coefficients[0];
        case Kind::Linear: return coefficients[0] * q + coefficients[1];
        case Kind::Polynomial: {
            double v = 0;
            for (double c : coefficients) v = v * q + c;
            return v;
        }
        case Kind::Spline: return spline.valueAt(q);
        case Kind::Multiplier: return scale * inner->value(q, where);
        case Kind::Unsupported: break;
    }
    throw InputError(where + ": function type " + type + " is not supported (supported: Constant, LinearFunction, "
                     "PolynomialFunction, SimmSpline, NaturalCubicSpline, MultiplierFunction)");
}

OsimFunction readOsimFunction(const std::string& file, const osim::Element* e) {
    const osim::XmlReader r(file, e);
    OsimFunction f;
    f.type = e->Name();
    if (f.type == "Constant") {
        f.kind = OsimFunction::Kind::Constant;
        f.coefficients = {r.number("value", "")};
    } else if (f.type == "LinearFunction") {
        f.kind = OsimFunction::Kind::Linear;
        f.coefficients = r.numbers("coefficients", 2);
    } else if (f.type == "PolynomialFunction") {
        f.kind = OsimFunction::Kind::Polynomial;
        f.coefficients = r.numbers("coefficients", 0);
        if (f.coefficients.empty()) r.fail("coefficients", "expected at least one coefficient, got none");
    } else if (f.type == "SimmSpline" || f.type == "NaturalCubicSpline") {
        f.kind = OsimFunction::Kind::Spline;
        f.x = r.numbers("x", 0);
        f.y = r.numbers("y", 0);
        if (f.x.empty() || f.x.size() != f.y.size())
            r.fail("y", "expected as many y values as x values (" + std::to_string(f.x.size()) + "), got " +
                            std::to_string(f.y.size()));
        for (std::size_t i = 1; i < f.x.size(); ++i)
            if (!(f.x[i] > f.x[i - 1])) r.fail("x", "expected strictly increasing x values");
        f.spline = NaturalCubicSpline(f.x, f.y);
    } else if (f.type == "MultiplierFunction") {
        f.kind = OsimFunction::Kind::Multiplier;
        f.scale = r.number("scale", "", 1.0);
        const osim::Element* inner = nullptr;
        if (const osim::Element* holder = r.child("function")) inner = holder->FirstChildElement();
        if (!inner) r.fail("", "expected a <function> holding the multiplied function, found none");
        f.inner = std::make_shared<OsimFunction>(readOsimFunction(file, inner));
    } else {
        f.kind = OsimFunction::Kind::Unsupported;
    }
    return f;
}

}  // namespace trochlea
