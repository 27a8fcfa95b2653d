// Simbody force of the elastic foundation contact between two mobilized bodies that each hold a mesh (e.g. the
// tibial insert and the femoral component): per casting triangle the force -n A P at its centre on the casting
// body, the opposite on the target body. SI: m, Pa, N, N m, J; results for recording in ground.
#pragma once

#include "contact/ElasticFoundationContact.h"
#include "contact/MeshScene.h"

#include <Simbody.h>

#include <memory>

namespace trochlea {

// A mesh fixed in a mobilized body: X_BM places the mesh frame M in the body frame B.
struct BodyMesh {
    SimTK::MobilizedBodyIndex body;
    SimTK::Transform X_BM;
    std::shared_ptr<const MeshScene> scene;
};

// Which mesh casts the rays (its triangles carry the pressures).
enum class EfCasting { FewerTriangles, First, Second };

class ElasticFoundationContactForce : public SimTK::Force::Custom::Implementation {
public:
    // The compartment frame F is fixed in body compartmentBody (an invalid index: the target body) at X_BF; a
    // triangle is lateral when its centre has z > 0 in F (z < 0 with lateral_is_plus_z false). FewerTriangles
    // picks `first` on a tie. Throws std::invalid_argument for a null scene, the same body twice, or bad options.
    ElasticFoundationContactForce(const SimTK::SimbodyMatterSubsystem& matter, const BodyMesh& first,
                                  const BodyMesh& second, const ElasticFoundationOptions& options,
                                  EfCasting casting = EfCasting::FewerTriangles,
                                  SimTK::MobilizedBodyIndex compartmentBody = SimTK::MobilizedBodyIndex(),
                                  const SimTK::Transform& X_BF = SimTK::Transform());

    // The contact as calcForce applies it, in ground (state realized to Position at least).
    EfContactResult evaluate(const SimTK::State& state) const;
    // The same without the copy: valid until the next evaluation of this force.
    const EfContactResult& evaluateInPlace(const SimTK::State& state) const;
    // The last evaluation's result (from calcForce, calcPotentialEnergy or evaluate), in ground; no allocation.
    const EfContactResult& lastResult() const { return result_G_; }

    void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                   SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
    // Sum of area * free-edge weight * energy density over the casting triangles. The ray-cast field is conservative only up to the
    // mesh discretization (triangles enter and leave contact, rays follow the casting normals).
    SimTK::Real calcPotentialEnergy(const SimTK::State& state) const override;
    // Without damping the force depends on positions only (Simbody may cache it).
    bool dependsOnlyOnPositions() const override { return options_.hunt_crossley_damping == 0; }

    const BodyMesh& casting() const { return casting_; }
    const BodyMesh& target() const { return target_; }
    bool castingIsFirst() const { return castingIsFirst_; }
    const ElasticFoundationOptions& options() const { return options_; }

private:
    void computeInto(const SimTK::State& state) const;  // fills result_G_

    const SimTK::SimbodyMatterSubsystem& matter_;
    BodyMesh casting_, target_;
    bool castingIsFirst_;
    ElasticFoundationOptions options_;
    SimTK::MobilizedBodyIndex compartmentBody_;
    SimTK::Transform X_BF_;
    // Scratch (one System per thread; not for concurrent use of one force). The workspace keeps the cached ray
    // cast's candidate lists between calls (cheap at nearby poses); the results never depend on what it held.
    mutable MeshOverlapWorkspace workspace_;
    mutable EfContactResult result_G_;
    // The poses result_G_ was computed for (X_TC, X_TF, X_GT): a call at bit-identical poses (as when only the
    // velocities of a state change) keeps result_G_ instead of recomputing it.
    mutable bool haveLast_ = false;
    mutable SimTK::Transform lastX_TC_, lastX_TF_, lastX_GT_;
};

}  // namespace trochlea
