// A ligament bundle or tendon line as a Simbody force element: a Blankevoort or tension-only spring-damper law
// along a BundlePath. SI: lengths m, tension N, energy J; strain dimensionless.
#pragma once

#include "engine/ModelDescription.h"
#include "forces/BlankevoortLaw.h"
#include "forces/BundlePath.h"
#include "forces/SpringDamperLaw.h"

#include <Simbody.h>

#include <array>
#include <string>

namespace trochlea {

// Slack (rest) length (m) of a bundle: its slack_length_m if given, else l_ref / (1 + reference_strain) with
// l_ref the path length in the reference pose (m). Throws InputError if neither is given or the result is bad.
double slackLengthOf(const BundleDescription& bundle, double reference_length);

class BundleForce : public SimTK::Force::Custom::Implementation {
public:
    // bodyIndexById maps int(BodyId) to the mobilized body of that bone. Throws InputError on a bad description
    // (fewer than two path points, non-positive slack length, negative stiffness or damping, eps_t <= 0).
    BundleForce(const SimTK::SimbodyMatterSubsystem& matter, const BundleDescription& bundle,
                double slack_length_m, const std::array<SimTK::MobilizedBodyIndex, 3>& bodyIndexById);

    const std::string& name() const { return name_; }
    const std::string& group() const { return group_; }
    BundleDescription::Law law() const { return law_; }
    double slackLength() const { return slack_length_; }
    const BundlePath& path() const { return path_; }

    double calcLength(const SimTK::State& state) const;             // m, Position stage
    double calcStrain(const SimTK::State& state) const;             // l / l0 - 1, Position stage
    double calcLengtheningSpeed(const SimTK::State& state) const;   // m/s, Velocity stage
    double calcTension(const SimTK::State& state) const;            // N, Velocity stage
    // The three above from one path length (and one lengthening speed when the bundle has damping), for outputs
    // that want all three: the same values as calcLength, calcStrain and calcTension, bit for bit.
    struct Measures {
        double length_m, strain, tension_N;
    };
    Measures calcMeasures(const SimTK::State& state) const;         // Velocity stage
    // The same from the bodies' kinematics already fetched (as applyForce takes them; a wrapped path fetches its
    // own). The same bits.
    Measures calcMeasures(const SimTK::State& state, const BodyKinematics_G* bodies_G) const;

    void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                   SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
    // The spring part only (the damper stores nothing).
    SimTK::Real calcPotentialEnergy(const SimTK::State& state) const override;
    bool dependsOnlyOnPositions() const override { return damping_ == 0; }

    // calcForce with the bodies' kinematics fetched by the caller (BundleSetForce, once for many bundles):
    // bodies_G[index] must hold the transform of every body of a straight path and, when the bundle has damping,
    // its velocity. A wrapped path fetches its own from the state. Adds exactly what calcForce adds.
    void applyForce(const SimTK::State& state, const BodyKinematics_G* bodies_G,
                    SimTK::Vector_<SimTK::SpatialVec>& bodyForces) const;

private:
    double tensionAt(double length, double speed) const;

    const SimTK::SimbodyMatterSubsystem& matter_;
    std::string name_, group_;
    BundleDescription::Law law_;
    BundlePath path_;
    double stiffness_, slack_length_, transition_strain_, damping_;
};

}  // namespace trochlea
