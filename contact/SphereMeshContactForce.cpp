// SphereMeshContactForce: query in the mesh frame, Hertz and Hunt-Crossley per region, equal and opposite forces.
#include "contact/SphereMeshContactForce.h"

#include "contact/HertzLaw.h"

#include <cmath>
#include <stdexcept>

namespace trochlea {

using SimTK::Vec3;

SphereMeshContactForce::SphereMeshContactForce(const SimTK::SimbodyMatterSubsystem& matter,
                                               SimTK::MobilizedBodyIndex meshBody, const SimTK::Transform& X_BM,
                                               std::shared_ptr<const MeshScene> scene,
                                               SimTK::MobilizedBodyIndex sphereBody,
                                               const SphereContactParams& params)
    : matter_(matter), meshBody_(meshBody), sphereBody_(sphereBody), X_BM_(X_BM), scene_(std::move(scene)),
      params_(params) {
    if (!scene_) throw std::invalid_argument("SphereMeshContactForce: null mesh scene");
    if (!(params_.radius > 0)) throw std::invalid_argument("SphereMeshContactForce: radius must be > 0");
    if (!(params_.Estar > 0)) throw std::invalid_argument("SphereMeshContactForce: Estar must be > 0");
    const double axisLen = params_.cap_axis_P.norm();
    if (!(axisLen > 0)) throw std::invalid_argument("SphereMeshContactForce: cap axis must be non-zero");
    params_.cap_axis_P /= axisLen;
    capCos_ = params_.cap_half_angle >= SimTK::Pi ? -1.0 : std::cos(params_.cap_half_angle);
}

void SphereMeshContactForce::computeInto(const SimTK::State& state, bool withVelocity,
                                         PfContactResult& out) const {
    out.regions.clear();
    out.total_N = out.medial_N = out.lateral_N = 0;
    out.force_on_sphere_G = Vec3(0);
    out.centre_of_force_G = Vec3(SimTK::NaN);
    out.elastic_energy = 0;

    const SimTK::MobilizedBody& meshMB = matter_.getMobilizedBody(meshBody_);
    const SimTK::MobilizedBody& sphereMB = matter_.getMobilizedBody(sphereBody_);
    const SimTK::Transform& X_GB = meshMB.getBodyTransform(state);
    const SimTK::Transform& X_GP = sphereMB.getBodyTransform(state);
    const SimTK::Transform X_GM = X_GB * X_BM_;
    const Vec3 centre_G = X_GP * params_.p_PS;
    const Vec3 centre_M = ~X_GM * centre_G;
    const Vec3 capAxis_M = ~X_GM.R() * (X_GP.R() * params_.cap_axis_P);

    findSphereContacts(*scene_, centre_M, params_.radius, capAxis_M, capCos_, workspace_, regions_M_,
                       params_.region_summary);
    if (regions_M_.empty()) return;

    const Vec3 vCentre_G = withVelocity ? sphereMB.findStationVelocityInGround(state, params_.p_PS) : Vec3(0);
    Vec3 weighted(0);
    for (const ContactRegion& reg : regions_M_) {
        PfRegionResult r;
        r.point_G = X_GM * reg.point_M;
        r.normal_G = X_GM.R() * reg.normal_M;
        r.depth = reg.depth;
        double elastic;
        if (params_.use_mesh_curvature) {
            const RelativeRadii rr = sphereOnSurfaceRadii(params_.radius, reg.kappa1, reg.kappa2);
            elastic = hertzEllipticForce(params_.Estar, rr.Rx, rr.Ry, reg.depth);
        } else {
            elastic = hertzSphereForce(params_.Estar, params_.radius, reg.depth);
        }
        // Depth rate: approach of the sphere centre toward the surface point fixed in the mesh body, along n (the
        // sphere's own material point at the contact moves like its centre along n, as p - c is parallel to n).
        double depthRate = 0;
        if (withVelocity) {
            const Vec3 vSurface_G = meshMB.findStationVelocityInGround(state, ~X_GB * r.point_G);
            depthRate = -SimTK::dot(vCentre_G - vSurface_G, r.normal_G);
        }
        r.force_N = huntCrossleyForce(elastic, params_.c_H, depthRate);
        const double z_P = (~X_GP * r.point_G)[2];
        r.lateral = params_.lateral_is_plus_z ? z_P > 0 : z_P < 0;
        out.total_N += r.force_N;
        (r.lateral ? out.lateral_N : out.medial_N) += r.force_N;
        out.force_on_sphere_G += r.force_N * r.normal_G;
        out.elastic_energy += hertzElasticEnergy(elastic, reg.depth);
        weighted += r.force_N * r.point_G;
        out.regions.push_back(r);
    }
    if (out.total_N > 0) out.centre_of_force_G = weighted / out.total_N;
}

PfContactResult SphereMeshContactForce::evaluate(const SimTK::State& state) const {
    PfContactResult result;
    computeInto(state, true, result);
    return result;
}

void SphereMeshContactForce::calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                                       SimTK::Vector_<SimTK::Vec3>& /*particleForces*/,
                                       SimTK::Vector& /*mobilityForces*/) const {
    computeInto(state, true, scratch_);
    const SimTK::MobilizedBody& meshMB = matter_.getMobilizedBody(meshBody_);
    const SimTK::MobilizedBody& sphereMB = matter_.getMobilizedBody(sphereBody_);
    const SimTK::Transform& X_GB = meshMB.getBodyTransform(state);
    const SimTK::Transform& X_GP = sphereMB.getBodyTransform(state);
    for (const PfRegionResult& r : scratch_.regions) {
        const Vec3 f_G = r.force_N * r.normal_G;  // on the sphere, pushing it away from the surface
        sphereMB.applyForceToBodyPoint(state, ~X_GP * r.point_G, f_G, bodyForces);
        meshMB.applyForceToBodyPoint(state, ~X_GB * r.point_G, -f_G, bodyForces);
    }
}

SimTK::Real SphereMeshContactForce::calcPotentialEnergy(const SimTK::State& state) const {
    computeInto(state, false, scratch_);
    return scratch_.elastic_energy;
}

}  // namespace trochlea
