// ElasticFoundationContactForce: bodies' poses -> evaluateElasticFoundation in the target mesh frame -> one
// resultant spatial force per body.
#include "contact/ElasticFoundationContactForce.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace trochlea {

using SimTK::Vec3;

ElasticFoundationContactForce::ElasticFoundationContactForce(const SimTK::SimbodyMatterSubsystem& matter,
                                                             const BodyMesh& first, const BodyMesh& second,
                                                             const ElasticFoundationOptions& options,
                                                             EfCasting casting,
                                                             SimTK::MobilizedBodyIndex compartmentBody,
                                                             const SimTK::Transform& X_BF)
    : matter_(matter), options_(options), X_BF_(X_BF) {
    if (!first.scene || !second.scene) throw std::invalid_argument("ElasticFoundationContactForce: null scene");
    if (first.body == second.body) {
        throw std::invalid_argument("ElasticFoundationContactForce: both meshes on the same body");
    }
    foundationThickness(options_);  // validate
    foundationModulusOf(options_);
    if (!(options_.min_proximity >= 0 && options_.max_proximity > options_.min_proximity)) {
        throw std::invalid_argument("ElasticFoundationContactForce: need 0 <= min_proximity < max_proximity");
    }
    if (!(options_.cache_margin > 0 && options_.far_margin >= options_.cache_margin)) {
        throw std::invalid_argument("ElasticFoundationContactForce: need 0 < cache_margin <= far_margin");
    }
    castingIsFirst_ = casting == EfCasting::First ||
                      (casting == EfCasting::FewerTriangles &&
                       first.scene->triangleCount() <= second.scene->triangleCount());
    casting_ = castingIsFirst_ ? first : second;
    target_ = castingIsFirst_ ? second : first;
    compartmentBody_ = compartmentBody.isValid() ? compartmentBody : target_.body;
}

void ElasticFoundationContactForce::computeInto(const SimTK::State& state) const {
    const SimTK::Transform X_GT =
        matter_.getMobilizedBody(target_.body).getBodyTransform(state) * target_.X_BM;
    const SimTK::Transform X_GC =
        matter_.getMobilizedBody(casting_.body).getBodyTransform(state) * casting_.X_BM;
    const SimTK::Transform X_GF = matter_.getMobilizedBody(compartmentBody_).getBodyTransform(state) * X_BF_;
    const SimTK::Transform X_TG = ~X_GT;
    const SimTK::Transform X_TC = X_TG * X_GC, X_TF = X_TG * X_GF;
    auto same = [](const SimTK::Transform& a, const SimTK::Transform& b) {
        return std::memcmp(&a, &b, sizeof(SimTK::Transform)) == 0;
    };
    if (haveLast_ && same(X_TC, lastX_TC_) && same(X_TF, lastX_TF_) && same(X_GT, lastX_GT_)) return;
    haveLast_ = false;
    evaluateElasticFoundation(*casting_.scene, *target_.scene, X_TC, X_TF, X_GT, options_, workspace_, result_G_);
    lastX_TC_ = X_TC;
    lastX_TF_ = X_TF;
    lastX_GT_ = X_GT;
    haveLast_ = true;
}

EfContactResult ElasticFoundationContactForce::evaluate(const SimTK::State& state) const {
    computeInto(state);
    return result_G_;
}

const EfContactResult& ElasticFoundationContactForce::evaluateInPlace(const SimTK::State& state) const {
    computeInto(state);
    return result_G_;
}

void ElasticFoundationContactForce::calcForce(const SimTK::State& state,
                                              SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                                              SimTK::Vector_<Vec3>& /*particleForces*/,
                                              SimTK::Vector& /*mobilityForces*/) const {
    computeInto(state);
    const EfCompartment& tot = result_G_.total;
    if (tot.triangles == 0) return;
    // Resultants about ground's origin -> spatial forces about each body's origin (moment shifted, in ground).
    const Vec3 oC = matter_.getMobilizedBody(casting_.body).getBodyOriginLocation(state);
    const Vec3 oT = matter_.getMobilizedBody(target_.body).getBodyOriginLocation(state);
    Vec3 force = tot.force, moment = tot.moment;
    if (options_.hunt_crossley_damping > 0) {
        // Hunt-Crossley: each triangle's extra pressure P 1.5 c_H dd/dt, with dd/dt = (v_casting - v_target) . n at
        // the triangle's centre (the normal points from the casting mesh toward the target).
        const SimTK::SpatialVec& VC = matter_.getMobilizedBody(casting_.body).getBodyVelocity(state);
        const SimTK::SpatialVec& VT = matter_.getMobilizedBody(target_.body).getBodyVelocity(state);
        const double k = 1.5 * options_.hunt_crossley_damping;
        for (const EfTriangleContact& t : result_G_.triangles) {
            if (t.pressure <= 0) continue;
            const Vec3 vC = VC[1] + SimTK::cross(VC[0], t.centre - oC);
            const Vec3 vT = VT[1] + SimTK::cross(VT[0], t.centre - oT);
            const double extra = std::max(-1.0, k * SimTK::dot(vC - vT, t.normal)) * t.pressure;
            const Vec3 f = -extra * t.area * t.normal;
            force += f;
            moment += SimTK::cross(t.centre, f);
        }
    }
    bodyForces[casting_.body] += SimTK::SpatialVec(moment - SimTK::cross(oC, force), force);
    bodyForces[target_.body] -= SimTK::SpatialVec(moment - SimTK::cross(oT, force), force);
}

SimTK::Real ElasticFoundationContactForce::calcPotentialEnergy(const SimTK::State& state) const {
    computeInto(state);
    return result_G_.energy;
}

}  // namespace trochlea
