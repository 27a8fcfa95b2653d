// A bundle's path of body-fixed stations (see BundlePath.h).
#include "forces/BundlePath.h"

#include "engine/Error.h"

#include <cmath>
#include <stdexcept>

namespace trochlea {

using SimTK::Vec3;

double pathLength(const std::vector<Vec3>& points) {
    double length = 0;
    for (std::size_t i = 1; i < points.size(); ++i) length += (points[i] - points[i - 1]).norm();
    return length;
}

BundlePath::BundlePath(std::vector<Station> points_B) : points_B_(std::move(points_B)) {
    if (points_B_.size() < 2)
        throw InputError("a bundle path needs at least two points, got " + std::to_string(points_B_.size()));
}

bool BundlePath::isWrapping(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& state) const {
    if (!segment_wrap_) return false;
    for (const WrapPath& w : calcSegments_G(matter, state))
        if (w.wraps) return true;
    return false;
}

BundlePath::BundlePath(std::vector<Station> points_B, const BundleWrap& wrap) : BundlePath(std::move(points_B)) {
    if (!(wrap.cylinder_W.radius > 0) || !std::isfinite(wrap.cylinder_W.radius))
        throw InputError("a bundle path's wrap cylinder needs a positive radius");
    if (!(wrap.cylinder_W.axis.norm() > 0)) throw InputError("a bundle path's wrap cylinder axis is zero");
    segment_wrap_ = wrap;
}

std::vector<WrapPath> BundlePath::calcSegments_G(const SimTK::SimbodyMatterSubsystem& matter,
                                                 const SimTK::State& state) const {
    const std::vector<Vec3> p_G = calcPoints_G(matter, state);
    std::vector<WrapPath> segments;
    segments.reserve(p_G.size() - 1);
    const SimTK::Transform X_GW =
        segment_wrap_ ? matter.getMobilizedBody(segment_wrap_->body).getBodyTransform(state) : SimTK::Transform();
    for (std::size_t i = 1; i < p_G.size(); ++i) {
        WrapPath w;
        const Vec3 d = p_G[i] - p_G[i - 1];
        if (!(d.norm() > 0)) {
            segments.push_back(w);
            continue;
        }
        if (!segment_wrap_) {
            w.length = d.norm();
            w.u_I = d / w.length;
            w.u_O = -w.u_I;
            segments.push_back(w);
            continue;
        }
        w = calcCylinderWrap(~X_GW * p_G[i - 1], ~X_GW * p_G[i], segment_wrap_->cylinder_W);
        w.u_I = X_GW.R() * w.u_I;
        w.u_O = X_GW.R() * w.u_O;
        w.p_TI = X_GW * w.p_TI;
        w.p_TO = X_GW * w.p_TO;
        w.p_arc_mid = X_GW * w.p_arc_mid;
        segments.push_back(w);
    }
    return segments;
}

Vec3 BundlePath::calcEndDirection_G(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& state) const {
    if (!segment_wrap_) {
        const std::vector<Vec3> p = calcPoints_G(matter, state);
        const Vec3 d = p[p.size() - 2] - p.back();
        const double n = d.norm();
        return n > 0 ? d / n : Vec3(0);
    }
    return calcSegments_G(matter, state).back().u_O;
}

std::vector<Vec3> BundlePath::calcPoints_G(const SimTK::SimbodyMatterSubsystem& matter,
                                           const SimTK::State& state) const {
    std::vector<Vec3> points_G;
    points_G.reserve(points_B_.size());
    for (const auto& [body, p_BS] : points_B_)
        points_G.push_back(matter.getMobilizedBody(body).findStationLocationInGround(state, p_BS));
    return points_G;
}

double BundlePath::calcLength(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& state) const {
    if (segment_wrap_) {
        double length = 0;
        for (const WrapPath& w : calcSegments_G(matter, state)) length += w.length;
        return length;
    }
    auto location_G = [&](const Station& s) {
        return matter.getMobilizedBody(s.first).findStationLocationInGround(state, s.second);
    };
    double length = 0;
    Vec3 p_prev = location_G(points_B_[0]);
    for (std::size_t i = 1; i < points_B_.size(); ++i) {
        const Vec3 p = location_G(points_B_[i]);
        length += (p - p_prev).norm();
        p_prev = p;
    }
    return length;
}

double BundlePath::calcLengtheningSpeed(const SimTK::SimbodyMatterSubsystem& matter,
                                        const SimTK::State& state) const {
    if (segment_wrap_) {  // -(u_A . v_A + u_B . v_B), velocities relative to the wrap body W
        const std::vector<WrapPath> segments = calcSegments_G(matter, state);
        const auto& body_W = matter.getMobilizedBody(segment_wrap_->body);
        const SimTK::Transform& X_GW = body_W.getBodyTransform(state);
        auto velocityRelativeToW_G = [&](const Station& s) {
            const auto& b = matter.getMobilizedBody(s.first);
            const Vec3 p_G = b.findStationLocationInGround(state, s.second);
            return b.findStationVelocityInGround(state, s.second) -
                   body_W.findStationVelocityInGround(state, ~X_GW * p_G);
        };
        double speed = 0;
        for (std::size_t i = 1; i < points_B_.size(); ++i) {
            const WrapPath& w = segments[i - 1];
            if (!(w.length > 0)) continue;
            speed -= ~w.u_I * velocityRelativeToW_G(points_B_[i - 1]) + ~w.u_O * velocityRelativeToW_G(points_B_[i]);
        }
        return speed;
    }
    double speed = 0;
    const auto& b0 = matter.getMobilizedBody(points_B_[0].first);
    Vec3 p_prev = b0.findStationLocationInGround(state, points_B_[0].second);
    Vec3 v_prev = b0.findStationVelocityInGround(state, points_B_[0].second);
    for (std::size_t i = 1; i < points_B_.size(); ++i) {
        const auto& b = matter.getMobilizedBody(points_B_[i].first);
        const Vec3 p = b.findStationLocationInGround(state, points_B_[i].second);
        const Vec3 v = b.findStationVelocityInGround(state, points_B_[i].second);
        const Vec3 d = p - p_prev;
        const double len = d.norm();
        if (len > 0) speed += ~(d / len) * (v - v_prev);
        p_prev = p;
        v_prev = v;
    }
    return speed;
}

void BundlePath::measureStraight(const BodyKinematics_G* bodies_G, bool withSpeed, double& length_m,
                                 double& speed_m_per_s) const {
    SimTK::Vector_<SimTK::SpatialVec> none;  // a zero tension adds no force
    applyStraightTension(bodies_G, withSpeed,
                         [&](double length, double speed) {
                             length_m = length;
                             speed_m_per_s = speed;
                             return 0.0;
                         },
                         none);
}

void BundlePath::applyTension(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& state,
                              double tension, SimTK::Vector_<SimTK::SpatialVec>& bodyForces) const {
    if (tension == 0) return;
    if (segment_wrap_) {
        const std::vector<WrapPath> segments = calcSegments_G(matter, state);
        const auto& body_W = matter.getMobilizedBody(segment_wrap_->body);
        const SimTK::Transform& X_GW = body_W.getBodyTransform(state);
        for (std::size_t i = 1; i < points_B_.size(); ++i) {
            const WrapPath& w = segments[i - 1];
            if (!(w.length > 0)) continue;
            const auto& [body_a, p_A] = points_B_[i - 1];
            const auto& [body_b, p_B] = points_B_[i];
            if (!w.wraps && body_a == body_b) continue;  // internal to one body: the pair cancels
            if (w.wraps && body_a == body_b && body_a == segment_wrap_->body) continue;
            const Vec3 f_A_G = tension * w.u_I, f_B_G = tension * w.u_O;
            matter.getMobilizedBody(body_a).applyForceToBodyPoint(state, p_A, f_A_G, bodyForces);
            matter.getMobilizedBody(body_b).applyForceToBodyPoint(state, p_B, f_B_G, bodyForces);
            if (!w.wraps) continue;
            body_W.applyForceToBodyPoint(state, ~X_GW * w.p_TI, -f_A_G, bodyForces);
            body_W.applyForceToBodyPoint(state, ~X_GW * w.p_TO, -f_B_G, bodyForces);
        }
        return;
    }
    const std::vector<Vec3> p_G = calcPoints_G(matter, state);
    for (std::size_t i = 1; i < points_B_.size(); ++i) {
        const Vec3 d = p_G[i] - p_G[i - 1];
        const double len = d.norm();
        if (!(len > 0)) continue;
        const Vec3 f_G = (tension / len) * d;  // on the segment's first point, toward the second
        const auto& [body_a, p_A] = points_B_[i - 1];
        const auto& [body_b, p_B] = points_B_[i];
        if (body_a == body_b) continue;  // internal to one body: the pair cancels
        matter.getMobilizedBody(body_a).applyForceToBodyPoint(state, p_A, f_G, bodyForces);
        matter.getMobilizedBody(body_b).applyForceToBodyPoint(state, p_B, -f_G, bodyForces);
    }
}

double BundlePath::applyStraightTension(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& state,
                                        bool withSpeed, const std::function<double(double, double)>& tensionOf,
                                        SimTK::Vector_<SimTK::SpatialVec>& bodyForces) const {
    if (segment_wrap_) throw std::logic_error("BundlePath::applyStraightTension: the path wraps");
    // Each distinct body's kinematics, fetched once (a path touches at most a few bodies).
    struct Body {
        SimTK::MobilizedBodyIndex index;
        BodyKinematics_G kinematics;
    };
    Body bodies[4];
    int nBodies = 0;
    auto kinematicsOf = [&](SimTK::MobilizedBodyIndex index) -> const BodyKinematics_G& {
        for (int k = 0; k < nBodies; ++k) {
            if (bodies[k].index == index) return bodies[k].kinematics;
        }
        const SimTK::MobilizedBody& b = matter.getMobilizedBody(index);
        const Body fetched{index, {&b.getBodyTransform(state), withSpeed ? &b.getBodyVelocity(state) : nullptr}};
        if (nBodies < 4) {
            bodies[nBodies] = fetched;
            return bodies[nBodies++].kinematics;
        }
        bodies[3] = fetched;  // more than four bodies on one path: keep the latest (still correct, fetched again)
        return bodies[3].kinematics;
    };
    return straightPass(kinematicsOf, withSpeed, tensionOf, bodyForces);
}

}  // namespace trochlea
