// A ligament bundle or tendon line as a Simbody force element (see BundleForce.h).
#include "forces/BundleForce.h"

#include "engine/Error.h"

#include <cmath>

namespace trochlea {

namespace {

std::vector<BundlePath::Station> stationsOf(const BundleDescription& bundle,
                                            const std::array<SimTK::MobilizedBodyIndex, 3>& bodyIndexById) {
    std::vector<BundlePath::Station> stations;
    for (const PathPoint& point : bundle.path) {
        const SimTK::MobilizedBodyIndex body = bodyIndexById.at(static_cast<int>(point.body));
        if (!body.isValid())
            throw InputError("bundle '" + bundle.name + "': no mobilized body for " + bodyName(point.body));
        stations.emplace_back(body, point.station_B);
    }
    return stations;
}

void check(bool ok, const BundleDescription& bundle, const std::string& what) {
    if (!ok) throw InputError("bundle '" + bundle.name + "': " + what);
}

BundlePath pathOf(const BundleDescription& bundle, const std::array<SimTK::MobilizedBodyIndex, 3>& bodyIndexById) {
    std::vector<BundlePath::Station> stations = stationsOf(bundle, bodyIndexById);
    if (!bundle.wrap_cylinder) return BundlePath(std::move(stations));
    const BundleWrapCylinder& w = *bundle.wrap_cylinder;
    const BundleWrap c{bodyIndexById.at(static_cast<int>(w.body)), WrapCylinder{w.centre_B, w.axis_B, w.radius}};
    if (!c.body.isValid())
        throw InputError("bundle '" + bundle.name + "': no mobilized body for the wrap cylinder's " + bodyName(w.body));
    try {
        return BundlePath(std::move(stations), c);
    } catch (const InputError& e) {
        throw InputError("bundle '" + bundle.name + "': " + e.what());
    }
}

}  // namespace

double slackLengthOf(const BundleDescription& bundle, double reference_length) {
    double l0 = 0;
    if (bundle.slack_length_m) {
        l0 = *bundle.slack_length_m;
    } else if (bundle.reference_strain) {
        try {
            l0 = slackLengthFromReferenceStrain(reference_length, *bundle.reference_strain);
        } catch (const InputError& e) {
            throw InputError("bundle '" + bundle.name + "': " + e.what());
        }
    } else {
        throw InputError("bundle '" + bundle.name + "': needs a slack length or a reference strain");
    }
    check(l0 > 0 && std::isfinite(l0), bundle, "slack length must be positive");
    return l0;
}

BundleForce::BundleForce(const SimTK::SimbodyMatterSubsystem& matter, const BundleDescription& bundle,
                         double slack_length_m, const std::array<SimTK::MobilizedBodyIndex, 3>& bodyIndexById)
    : matter_(matter),
      name_(bundle.name),
      group_(bundle.group),
      law_(bundle.law),
      path_((check(bundle.path.size() >= 2, bundle, "needs at least two path points"),
             pathOf(bundle, bodyIndexById))),
      stiffness_(bundle.stiffness),
      slack_length_(slack_length_m),
      transition_strain_(bundle.transition_strain),
      damping_(bundle.damping) {
    check(slack_length_ > 0 && std::isfinite(slack_length_), bundle, "slack length must be positive");
    check(stiffness_ >= 0 && std::isfinite(stiffness_), bundle, "stiffness must not be negative");
    check(damping_ >= 0 && std::isfinite(damping_), bundle, "damping must not be negative");
    if (law_ == BundleDescription::Law::Blankevoort)
        check(transition_strain_ > 0, bundle, "transition strain must be positive");
}

double BundleForce::tensionAt(double length, double speed) const {
    if (law_ == BundleDescription::Law::Blankevoort)
        return blankevoortForce({stiffness_, slack_length_, transition_strain_, damping_}, length, speed);
    return springDamperForce({stiffness_, slack_length_, damping_}, length, speed);
}

double BundleForce::calcLength(const SimTK::State& state) const { return path_.calcLength(matter_, state); }

double BundleForce::calcStrain(const SimTK::State& state) const { return calcLength(state) / slack_length_ - 1; }

double BundleForce::calcLengtheningSpeed(const SimTK::State& state) const {
    return path_.calcLengtheningSpeed(matter_, state);
}

double BundleForce::calcTension(const SimTK::State& state) const {
    return tensionAt(calcLength(state), damping_ == 0 ? 0.0 : calcLengtheningSpeed(state));
}

BundleForce::Measures BundleForce::calcMeasures(const SimTK::State& state) const {
    const double length = calcLength(state);
    return {length, length / slack_length_ - 1,
            tensionAt(length, damping_ == 0 ? 0.0 : calcLengtheningSpeed(state))};
}

BundleForce::Measures BundleForce::calcMeasures(const SimTK::State& state, const BodyKinematics_G* bodies_G) const {
    if (path_.segmentWrap()) return calcMeasures(state);
    double length = 0, speed = 0;
    path_.measureStraight(bodies_G, damping_ != 0, length, speed);
    return {length, length / slack_length_ - 1, tensionAt(length, damping_ == 0 ? 0.0 : speed)};
}

void BundleForce::calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                            SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const {
    if (!path_.segmentWrap()) {  // one pass, each body's kinematics fetched once
        path_.applyStraightTension(matter_, state, damping_ != 0,
                                   [this](double length, double speed) { return tensionAt(length, speed); },
                                   bodyForces);
        return;
    }
    path_.applyTension(matter_, state, calcTension(state), bodyForces);
}

void BundleForce::applyForce(const SimTK::State& state, const BodyKinematics_G* bodies_G,
                             SimTK::Vector_<SimTK::SpatialVec>& bodyForces) const {
    if (path_.segmentWrap()) {
        path_.applyTension(matter_, state, calcTension(state), bodyForces);
        return;
    }
    path_.applyStraightTension(bodies_G, damping_ != 0,
                               [this](double length, double speed) { return tensionAt(length, speed); },
                               bodyForces);
}

SimTK::Real BundleForce::calcPotentialEnergy(const SimTK::State& state) const {
    const double length = calcLength(state);
    if (law_ == BundleDescription::Law::Blankevoort)
        return blankevoortSpringPotential(length / slack_length_ - 1, stiffness_, slack_length_,
                                          transition_strain_);
    return springDamperPotential({stiffness_, slack_length_, damping_}, length);
}

}  // namespace trochlea
