// Geodesic of a taut line over an infinite cylinder (see CylinderWrap.h).
#include "forces/CylinderWrap.h"

#include <algorithm>
#include <cmath>

namespace trochlea {

using SimTK::Vec2;
using SimTK::Vec3;

namespace {

double wrapAngle(double angle) {  // into [0, 2 pi)
    const double two_pi = 2 * SimTK::Pi;
    angle = std::fmod(angle, two_pi);
    return angle < 0 ? angle + two_pi : angle;
}

}  // namespace

WrapPath calcCylinderWrap(const Vec3& p_I, const Vec3& p_O, const WrapCylinder& cylinder) {
    WrapPath path;
    const Vec3 d_IO = p_O - p_I;
    path.length = d_IO.norm();
    path.u_I = d_IO / path.length;
    path.u_O = -path.u_I;

    const double r = cylinder.radius;
    const SimTK::UnitVec3 unit_axis(cylinder.axis);
    const Vec3 a = unit_axis.asVec3();
    const Vec3 e1 = unit_axis.perp().asVec3();
    const Vec3 e2 = a % e1;
    // In-plane (e1, e2) and axial coordinates relative to the centre.
    const Vec3 s_I = p_I - cylinder.centre, s_O = p_O - cylinder.centre;
    const Vec2 q_I(~s_I * e1, ~s_I * e2), q_O(~s_O * e1, ~s_O * e2);
    const double z_I = ~s_I * a, z_O = ~s_O * a;
    const double d_I = q_I.norm(), d_O = q_O.norm();
    if (!(r > 0) || d_I <= r || d_O <= r) return path;

    // Does the projected segment pass inside the circle?
    const Vec2 dq = q_O - q_I;
    const double dq2 = ~dq * dq;
    const double t = dq2 > 0 ? std::clamp(-(~q_I * dq) / dq2, 0.0, 1.0) : 0.0;
    if ((q_I + t * dq).norm() >= r) return path;

    // Tangent points: for counterclockwise travel (s = +1) the line leaves I at theta_I = phi_I + alpha_I and
    // reaches O from theta_O = phi_O - alpha_O, alpha = acos(r/d); clockwise mirrors the signs.
    const double phi_I = std::atan2(q_I[1], q_I[0]), phi_O = std::atan2(q_O[1], q_O[0]);
    const double alpha_I = std::acos(r / d_I), alpha_O = std::acos(r / d_O);
    const double arc_ccw = wrapAngle((phi_O - alpha_O) - (phi_I + alpha_I));
    const double arc_cw = wrapAngle((phi_I - alpha_I) - (phi_O + alpha_O));
    double s = arc_ccw <= arc_cw ? 1.0 : -1.0;
    if (cylinder.side.normSqr() > 0) {  // the way whose arc midpoint lies farther along `side`
        const Vec2 side(~cylinder.side * e1, ~cylinder.side * e2);
        auto along = [&](double theta) { return std::cos(theta) * side[0] + std::sin(theta) * side[1]; };
        const double mid_ccw = phi_I + alpha_I + 0.5 * arc_ccw, mid_cw = phi_I - alpha_I - 0.5 * arc_cw;
        s = along(mid_ccw) >= along(mid_cw) ? 1.0 : -1.0;
    }
    const double arc = s > 0 ? arc_ccw : arc_cw;
    const double theta_I = phi_I + s * alpha_I, theta_O = phi_O - s * alpha_O;

    const double L_I = std::sqrt(d_I * d_I - r * r), L_O = std::sqrt(d_O * d_O - r * r);
    const double planar = L_I + r * arc + L_O;
    const double slope = (z_O - z_I) / planar;  // axial rise per planar length, the same along the whole path

    auto onCircle = [&](double theta, double z) {
        return cylinder.centre + r * (std::cos(theta) * e1 + std::sin(theta) * e2) + z * a;
    };
    path.wraps = true;
    path.p_TI = onCircle(theta_I, z_I + slope * L_I);
    path.p_TO = onCircle(theta_O, z_O - slope * L_O);
    path.p_arc_mid = onCircle(theta_I + s * 0.5 * arc, z_I + slope * (L_I + 0.5 * r * arc));
    path.u_I = (path.p_TI - p_I).normalize();
    path.u_O = (path.p_TO - p_O).normalize();
    path.length = std::sqrt(planar * planar + (z_O - z_I) * (z_O - z_I));
    return path;
}

}  // namespace trochlea
