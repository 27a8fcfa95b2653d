// A bundle's path: stations fixed in mobilized bodies (origin, via points, insertion) joined by straight segments,
// each of which may wrap over an analytic cylinder fixed in a body (CylinderWrap.h). Ligaments and muscles share it.
// Lengths in m, speeds in m/s, tension in N; stations in their body frames, results expressed in ground (_G).
#pragma once

#include "forces/CylinderWrap.h"

#include <Simbody.h>

#include <functional>
#include <optional>
#include <stdexcept>

#include <utility>
#include <vector>

namespace trochlea {

// Length (m) of the polyline through the given points (any one frame).
double pathLength(const std::vector<SimTK::Vec3>& points);

// A cylinder fixed in a mobilized body W that the segments of a path of any number of points wrap over (centre and
// axis in W's frame, m): every segment whose straight line would pass through the cylinder runs along its geodesic
// instead (tangent - helical arc - tangent, CylinderWrap.h, computed in W's frame); its length is the geodesic's,
// its lengthening speed -(u_A . v_A + u_B . v_B) with the end points' velocities relative to W, and a tension T
// pulls each end point toward its tangent point (T u) while W receives -T u at each tangent point (zero net force
// and moment; the frictionless arc takes no moment about the axis). Used by HillMuscle's wrap_cylinder and by the
// ligaments' `wrap:` (BundleForce).
struct BundleWrap {
    SimTK::MobilizedBodyIndex body;
    WrapCylinder cylinder_W;
};

// A body's transform X_GB and spatial velocity V_GB (angular, linear; null when not needed) in ground, as the
// state's cache holds them (pointers into it, valid while the state is not changed).
struct BodyKinematics_G {
    const SimTK::Transform* X_GB = nullptr;
    const SimTK::SpatialVec* V_GB = nullptr;
};

class BundlePath {
public:
    using Station = std::pair<SimTK::MobilizedBodyIndex, SimTK::Vec3>;  // body, p_BS (m)

    // At least two points; throws InputError otherwise.
    explicit BundlePath(std::vector<Station> points_B);
    // Any number (>= 2) of points whose segments wrap over `wrap` (see BundleWrap). Throws InputError for fewer
    // than two points, a radius not positive or a zero axis.
    BundlePath(std::vector<Station> points_B, const BundleWrap& wrap);

    const std::vector<Station>& stations() const { return points_B_; }
    const std::optional<BundleWrap>& segmentWrap() const { return segment_wrap_; }
    // Each segment's line in ground (Position stage): a WrapPath with positions and directions expressed in G
    // (wraps = false and u_I = -u_O along the chord when it runs straight; length 0 for coincident points).
    std::vector<WrapPath> calcSegments_G(const SimTK::SimbodyMatterSubsystem& matter,
                                         const SimTK::State& state) const;
    // Unit direction (ground) of the pull on the last station: toward the previous point, or toward the tangent
    // point when the last segment wraps; zero if the last two points coincide. Position stage.
    SimTK::Vec3 calcEndDirection_G(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& state) const;
    // True while any segment touches its BundleWrap's cylinder (false without one).
    bool isWrapping(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& state) const;

    // Positions of the path points in ground (state realized to Position).
    std::vector<SimTK::Vec3> calcPoints_G(const SimTK::SimbodyMatterSubsystem& matter,
                                          const SimTK::State& state) const;
    // Summed segment length (Position stage).
    double calcLength(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& state) const;
    // d(length)/dt (Velocity stage): sum over segments of e_i . (v_{i+1} - v_i).
    double calcLengtheningSpeed(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& state) const;
    // Adds the forces of a tension (N, >= 0 pulls) to bodyForces: each segment pulls its two end points toward
    // each other, so a via point receives the resultant of its two segments. Zero-length segments are skipped.
    void applyTension(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& state, double tension,
                      SimTK::Vector_<SimTK::SpatialVec>& bodyForces) const;

    // A path without a wrap, in one pass: its length (m) and, if withSpeed, its lengthening speed (m/s, else 0),
    // then the forces of tension = tensionOf(length, speed) (N) added to bodyForces as applyTension does, with each
    // distinct body's transform and velocity fetched from the state once. Returns the tension. The separate calls
    // fetch them once per station and call (the cost of a force evaluation with many bundles). Throws
    // std::logic_error on a path with a wrap.
    double applyStraightTension(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& state,
                                bool withSpeed, const std::function<double(double, double)>& tensionOf,
                                SimTK::Vector_<SimTK::SpatialVec>& bodyForces) const;
    // The same pass with the bodies' kinematics already fetched (BundleSetForce: once for all bundles):
    // bodies_G[index] holds the transform and, if withSpeed, the velocity of every body the path touches.
    // tensionOf is any callable double(double length_m, double speed_m_per_s). Same arithmetic, same result.
    template <class TensionOf>
    double applyStraightTension(const BodyKinematics_G* bodies_G, bool withSpeed, const TensionOf& tensionOf,
                                SimTK::Vector_<SimTK::SpatialVec>& bodyForces) const;

    // A path without a wrap: its length (m) and, if withSpeed, its lengthening speed (m/s, else 0) from the bodies'
    // kinematics already fetched, as applyStraightTension computes them (the same bits as calcLength and
    // calcLengtheningSpeed). Throws std::logic_error on a path with a wrap.
    void measureStraight(const BodyKinematics_G* bodies_G, bool withSpeed, double& length_m,
                         double& speed_m_per_s) const;

private:
    // The one pass of applyStraightTension; kinematicsOf(index) returns the BodyKinematics_G of a body.
    template <class KinematicsOf, class TensionOf>
    double straightPass(const KinematicsOf& kinematicsOf, bool withSpeed, const TensionOf& tensionOf,
                        SimTK::Vector_<SimTK::SpatialVec>& bodyForces) const;

    std::vector<Station> points_B_;
    std::optional<BundleWrap> segment_wrap_;
};

template <class TensionOf>
double BundlePath::applyStraightTension(const BodyKinematics_G* bodies_G, bool withSpeed, const TensionOf& tensionOf,
                                        SimTK::Vector_<SimTK::SpatialVec>& bodyForces) const {
    if (segment_wrap_) throw std::logic_error("BundlePath::applyStraightTension: the path wraps");
    return straightPass([bodies_G](SimTK::MobilizedBodyIndex index) -> const BodyKinematics_G& { return bodies_G[index]; },
                        withSpeed, tensionOf, bodyForces);
}

template <class KinematicsOf, class TensionOf>
double BundlePath::straightPass(const KinematicsOf& kinematicsOf, bool withSpeed, const TensionOf& tensionOf,
                                SimTK::Vector_<SimTK::SpatialVec>& bodyForces) const {
    // Per station: offset from its body origin r_G = R_GB p_B, position p_G and (withSpeed) velocity v_G, in the
    // arithmetic of MobilizedBody::findStationLocationInGround / findStationVelocityInGround.
    struct Point {
        SimTK::MobilizedBodyIndex body;
        SimTK::Vec3 r_G, p_G, v_G;
    };
    constexpr int kInline = 8;
    Point inlinePoints[kInline];
    std::vector<Point> heapPoints;
    const int n = static_cast<int>(points_B_.size());
    Point* pts = inlinePoints;
    if (n > kInline) {
        heapPoints.resize(n);
        pts = heapPoints.data();
    }
    for (int i = 0; i < n; ++i) {
        const auto& [index, p_B] = points_B_[i];
        const BodyKinematics_G& b = kinematicsOf(index);
        Point& pt = pts[i];
        pt.body = index;
        pt.r_G = b.X_GB->R() * p_B;
        pt.p_G = b.X_GB->p() + pt.r_G;
        pt.v_G = withSpeed ? (*b.V_GB)[1] + (*b.V_GB)[0] % pt.r_G : SimTK::Vec3(0);
    }
    // Per segment i (from point i - 1 to i): d = p_i - p_{i-1} and its length, computed once for both passes.
    struct Segment {
        SimTK::Vec3 d;
        double len;
    };
    Segment inlineSegments[kInline];
    std::vector<Segment> heapSegments;
    Segment* seg = inlineSegments;
    if (n > kInline) {
        heapSegments.resize(n);
        seg = heapSegments.data();
    }
    double length = 0, speed = 0;
    for (int i = 1; i < n; ++i) {
        const SimTK::Vec3 d = pts[i].p_G - pts[i - 1].p_G;
        const double len = d.norm();
        seg[i] = {d, len};
        length += len;
        if (withSpeed && len > 0) speed += ~(d / len) * (pts[i].v_G - pts[i - 1].v_G);
    }
    const double tension = tensionOf(length, speed);
    if (tension == 0) return tension;
    for (int i = 1; i < n; ++i) {
        const SimTK::Vec3& d = seg[i].d;
        const double len = seg[i].len;
        if (!(len > 0) || pts[i].body == pts[i - 1].body) continue;  // internal to one body: the pair cancels
        const SimTK::Vec3 f_G = (tension / len) * d;  // on the segment's first point, toward the second
        bodyForces[pts[i - 1].body] += SimTK::SpatialVec(pts[i - 1].r_G % f_G, f_G);
        bodyForces[pts[i].body] -= SimTK::SpatialVec(pts[i].r_G % f_G, f_G);
    }
    return tension;
}

}  // namespace trochlea
