// SphereMeshContactForce: query in the mesh frame, Hertz and Hunt-Crossley per region or the distributed pressure
// per triangle, equal and opposite forces.
#include "contact/SphereMeshContactForce.h"

#include "contact/HertzLaw.h"
#include "contact/OverlapIntegral.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace trochlea {

using SimTK::Vec3;

DeepOverlap sneddonOverlap(double d, double R) {
    const double gap = std::max(R - d, 1e-6 * R);  // the centre's distance from the vertex
    const double q = (R - 0.1 * d) / gap;
    const double q23 = std::cbrt(q * q);
    const double dq = (gap > 1e-6 * R ? 0.9 * R : -0.1 * gap) / (gap * gap);  // floored: d enters q's numerator only
    DeepOverlap r;
    r.D = d * q23;
    r.slope = q23 + d * (2.0 / 3.0) * q23 / q * dq;
    return r;
}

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

void SphereMeshContactForce::computeInto(const SimTK::State& state, bool withVelocity, PfContactResult& out,
                                         bool withEnergy) const {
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
    if (params_.distributed) {
        computeDistributed(state, withVelocity, withEnergy, X_GM, centre_M, capAxis_M, out);
        return;
    }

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

double SphereMeshContactForce::pressureCoefficient(int t) const {
    if (coefficient_.empty()) coefficient_.assign(scene_->triangleCount(), SimTK::NaN);
    double& c = coefficient_[t];
    if (std::isnan(c)) {
        const double R = params_.radius;
        c = params_.Estar / (SimTK::Pi * std::sqrt(R));  // k / ((4 pi / 3) R) with k = (4/3) E* sqrt(R): a flat
        const MeshScene::Triangle& T = scene_->triangle(t);
        if (params_.use_mesh_curvature && T.area > 0) {
            const SurfaceCurvature k =
                MeshScene::principalCurvatures(scene_->shapeOperatorAt(t, Vec3(1.0 / 3, 1.0 / 3, 1.0 / 3)), T.n);
            const RelativeRadii rr = sphereOnSurfaceRadii(R, k.kappa1, k.kappa2);
            c = hertzEllipticStiffness(params_.Estar, rr.Rx, rr.Ry) / (4 * SimTK::Pi / 3 * std::sqrt(rr.Rx * rr.Ry));
        }
    }
    return c;
}

void SphereMeshContactForce::computeDistributed(const SimTK::State& state, bool withVelocity, bool withEnergy,
                                                const SimTK::Transform& X_GM, const Vec3& centre_M,
                                                const Vec3& capAxis_M, PfContactResult& out) const {
    const MeshScene& scene = *scene_;
    const double R = params_.radius;
    const SimTK::MobilizedBody& meshMB = matter_.getMobilizedBody(meshBody_);
    const SimTK::MobilizedBody& sphereMB = matter_.getMobilizedBody(sphereBody_);
    const SimTK::Transform& X_GB = meshMB.getBodyTransform(state);
    const SimTK::Transform& X_GP = sphereMB.getBodyTransform(state);
    Vec3 vCentre_G(0), w_GB(0), vBo_G(0);  // the centre's velocity; the mesh body's angular and origin velocity
    if (withVelocity) {
        vCentre_G = sphereMB.findStationVelocityInGround(state, params_.p_PS);
        const SimTK::SpatialVec& V_GB = meshMB.getBodyVelocity(state);
        w_GB = V_GB[0];
        vBo_G = V_GB[1];
    }
    const std::size_t nr = regions_M_.size();
    regionForce_G_.assign(nr, Vec3(0));
    regionMoment_G_.assign(nr, Vec3(0));
    regionMagnitude_.assign(nr, 0.0);
    const CapRimFade fade(capCos_);
    const SphereQueryWorkspace& ws = workspace_;
    Vec3 weighted(0), medial_G(0), lateral_G(0);
    double magnitudes = 0;
    for (std::size_t i = 0; i < ws.hits.size(); ++i) {
        const SphereQueryWorkspace::Hit& h = ws.hits[i];
        const MeshScene::Triangle& T = scene.triangle(h.triangle);
        const double dist = std::sqrt(h.distSqr);
        const double f = fade.at(h.point_M, centre_M, capAxis_M, dist);
        if (!(f > 0)) continue;
        // The element's energy is c (2/3) times the integral of D^(3/2), D interpolated from the vertices'
        // deep-overlap measures D_i = D(d_i) of their overlaps d_i = f (R - |v_i - centre|) (sneddonOverlap); its
        // force on the sphere, minus the energy's gradient with respect to the centre, is c f sum_i w_i D'(d_i) u_i
        // with u_i the unit vector from vertex i to the centre and w_i the vertices' moments of sqrt(D). So the field is conservative (while f is 1): no energy is made by motion
        // around a closed path, which the closest point's direction alone did not ensure (on the built-in knee's
        // 1.3 mm triangles it fed the patella's rocking and doubled the integrator's steps).
        const Vec3 r0 = centre_M - T.a, r1 = centre_M - T.b, r2 = centre_M - T.c;
        const double l0 = r0.norm(), l1 = r1.norm(), l2 = r2.norm();
        const double e0 = (R - l0) * f, e1 = (R - l1) * f, e2 = (R - l2) * f;
        if (e0 <= 0 && e1 <= 0 && e2 <= 0) continue;
        // The deep-overlap measure (sneddonOverlap) at the vertices, and its slope in the gradient.
        const DeepOverlap q0 = sneddonOverlap(e0, R), q1 = sneddonOverlap(e1, R), q2 = sneddonOverlap(e2, R);
        const double d0 = q0.D, d1 = q1.D, d2 = q2.D;
        const VertexWeights m = positiveSqrtMoments(T.area, d0, d1, d2);  // m^2.5
        const Vec3 g_M = (l0 > 0 ? m.w[0] * q0.slope / l0 * r0 : Vec3(0)) +
                         (l1 > 0 ? m.w[1] * q1.slope / l1 * r1 : Vec3(0)) +
                         (l2 > 0 ? m.w[2] * q2.slope / l2 * r2 : Vec3(0));
        const double gNorm = g_M.norm();
        if (!(gNorm > 0)) continue;
        const Vec3 n_M = g_M / gNorm;
        const double c = pressureCoefficient(h.triangle);  // Pa / sqrt(m)
        const double elastic = c * f * gNorm;
        if (withEnergy) out.elastic_energy += c * (2.0 / 3.0) * positiveThreeHalvesIntegral(T.area, d0, d1, d2);
        const Vec3 n_G = X_GM.R() * n_M;
        const Vec3 x_G = X_GM * h.point_M;
        double depthRate = 0;
        if (withVelocity) {
            const Vec3 vSurface_G = vBo_G + SimTK::cross(w_GB, x_G - X_GB.p());
            depthRate = -SimTK::dot(vCentre_G - vSurface_G, n_G);
        }
        const double force = huntCrossleyForce(elastic, params_.c_H, depthRate);
        const int slot = ws.regionOfHit[i];
        regionForce_G_[slot] += force * n_G;
        regionMoment_G_[slot] += force * x_G;
        regionMagnitude_[slot] += force;
        out.force_on_sphere_G += force * n_G;
        // The medial/lateral split per element (by the side of the sphere body's XY plane its point lies on), so
        // that it does not jump where regions join or part.
        const double z_P = (~X_GP * x_G)[2];
        const bool lateral = params_.lateral_is_plus_z ? z_P > 0 : z_P < 0;
        (lateral ? lateral_G : medial_G) += force * n_G;
        weighted += force * x_G;
        magnitudes += force;
    }
    for (std::size_t k = 0; k < nr; ++k) {
        const ContactRegion& reg = regions_M_[k];
        PfRegionResult r;
        r.depth = reg.depth;
        r.force_N = regionForce_G_[k].norm();
        r.normal_G = r.force_N > 0 ? regionForce_G_[k] / r.force_N : X_GM.R() * reg.normal_M;
        r.point_G = regionMagnitude_[k] > 0 ? regionMoment_G_[k] / regionMagnitude_[k] : X_GM * reg.point_M;
        const double z_P = (~X_GP * r.point_G)[2];
        r.lateral = params_.lateral_is_plus_z ? z_P > 0 : z_P < 0;
        out.regions.push_back(r);
    }
    out.medial_N = medial_G.norm();
    out.lateral_N = lateral_G.norm();
    out.total_N = out.medial_N + out.lateral_N;
    if (magnitudes > 0) out.centre_of_force_G = weighted / magnitudes;
}

PfContactResult SphereMeshContactForce::evaluate(const SimTK::State& state) const {
    PfContactResult result;
    computeInto(state, true, result);
    return result;
}

void SphereMeshContactForce::calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                                       SimTK::Vector_<SimTK::Vec3>& /*particleForces*/,
                                       SimTK::Vector& /*mobilityForces*/) const {
    computeInto(state, true, scratch_, false);
    const SimTK::MobilizedBody& meshMB = matter_.getMobilizedBody(meshBody_);
    const SimTK::MobilizedBody& sphereMB = matter_.getMobilizedBody(sphereBody_);
    const SimTK::Transform& X_GB = meshMB.getBodyTransform(state);
    const SimTK::Transform& X_GP = sphereMB.getBodyTransform(state);
    if (params_.distributed) {  // every element force passes through the centre: the total acts there
        if (scratch_.regions.empty()) return;
        const Vec3 centre_G = X_GP * params_.p_PS;
        sphereMB.applyForceToBodyPoint(state, params_.p_PS, scratch_.force_on_sphere_G, bodyForces);
        meshMB.applyForceToBodyPoint(state, ~X_GB * centre_G, -scratch_.force_on_sphere_G, bodyForces);
        return;
    }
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
