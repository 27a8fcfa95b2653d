#include "studies/MpflGraft.h"

#include "engine/Error.h"
#include "forces/SpringDamperLaw.h"

#include <cmath>

namespace trochlea {

double graftRestLength(const GraftSpec& g, double length_at_fixation) {
    if (g.law == BundleDescription::Law::SpringDamper)
        return restLengthFromPretension(length_at_fixation, g.stiffness, g.pretension_N);
    if (!(g.stiffness > 0)) throw InputError("graft stiffness: expected > 0");
    if (!(g.pretension_N >= 0)) throw InputError("graft pretension: expected >= 0 N");
    const double eps_t = BundleDescription{}.transition_strain;
    const double T = g.pretension_N, k = g.stiffness;
    const double eps = T < 0.5 * k * eps_t ? std::sqrt(2 * eps_t * T / k) : T / k + 0.5 * eps_t;
    const double l0 = length_at_fixation / (1 + eps);
    if (!(l0 > 0)) throw InputError("graft rest length is not positive");
    return l0;
}

BundleDescription graftBundle(const GraftSpec& g, double rest_length_m) {
    BundleDescription b;
    b.name = g.name;
    b.group = "MPFL_graft";
    b.law = g.law;
    b.path = {PathPoint{BodyId::Femur, g.p_F_femur}, PathPoint{BodyId::Patella, g.p_P_patella}};
    b.stiffness = g.stiffness;
    b.damping = g.damping;
    b.slack_length_m = rest_length_m;
    return b;
}

bool segmentCrossesTriangle(const Vec3& a, const Vec3& b, const Vec3& v0, const Vec3& v1, const Vec3& v2) {
    // Moller-Trumbore on the ray a + t (b - a), t in (0, 1).
    const Vec3 d = b - a, e1 = v1 - v0, e2 = v2 - v0;
    const Vec3 h = cross(d, e2);
    const double det = dot(e1, h);
    const double scale = d.norm() * e1.norm() * e2.norm();
    if (std::abs(det) <= 1e-14 * scale) return false;  // parallel to the triangle's plane
    const double inv = 1.0 / det;
    const Vec3 s = a - v0;
    const double u = inv * dot(s, h);
    if (u < 0 || u > 1) return false;
    const Vec3 q = cross(s, e1);
    const double v = inv * dot(d, q);
    if (v < 0 || u + v > 1) return false;
    const double t = inv * dot(e2, q);
    return t > 0 && t < 1;
}

std::vector<double> graftWrapAngles(const PatellaTrack& track, const TriangleMesh& mesh_M, const SimTK::Transform& X_FM,
                                    const Vec3& p_F_femur, const Vec3& p_P_patella) {
    std::vector<Vec3> v_F;
    v_F.reserve(mesh_M.vertices.size());
    for (const Vec3& v : mesh_M.vertices) v_F.push_back(X_FM * v);
    std::vector<double> angles;
    for (std::size_t k = 0; k < track.X_FP.size(); ++k) {
        const Vec3 b = track.X_FP[k] * p_P_patella;
        for (const auto& t : mesh_M.triangles) {
            if (segmentCrossesTriangle(p_F_femur, b, v_F[t[0]], v_F[t[1]], v_F[t[2]])) {
                angles.push_back(track.flexion[k]);
                break;
            }
        }
    }
    return angles;
}

double addGraft(ModelDescription& model, const GraftSpec& g, const PatellaTrack& track) {
    const double l_fix = trackedLengthAt(track, g.p_F_femur, g.p_P_patella, g.fixation_flexion);
    const double l0 = graftRestLength(g, l_fix);
    model.bundles.push_back(graftBundle(g, l0));
    return l0;
}

GraftSpec graftSpecOf(const ModelDescription& model) {
    if (!model.mpfl_graft) throw InputError(model.source_file, 0, "mpfl_graft", "the model has no mpfl_graft section");
    const MpflGraftDescription& d = *model.mpfl_graft;
    GraftSpec g;
    g.law = d.law;
    g.p_F_femur = d.p_F_femur;
    if (d.p_P_patella) {
        g.p_P_patella = *d.p_P_patella;
    } else {
        bool found = false;
        for (const PatellarAttachment& a : medialEdgeThirds(model))
            if (a.name == d.attachment) {
                g.p_P_patella = a.p_P;
                found = true;
            }
        if (!found) throw InputError(model.source_file, 0, "mpfl_graft.attachment", "unknown attachment " + d.attachment);
    }
    g.fixation_flexion = d.fixation_flexion;
    g.pretension_N = d.pretension_N;
    g.stiffness = d.stiffness;
    g.damping = d.damping;
    return g;
}

ModelDescription withModelGraft(const ModelDescription& model) {
    if (!model.mpfl_graft) return model;
    const GraftSpec g = graftSpecOf(model);
    SweepActivity sweep;
    const double step = SimTK::convertDegreesToRadians(1.0);
    const double fix = g.fixation_flexion;
    // From 0 deg by continuation to the fixation angle (or just around it when it is at or below 0).
    sweep.flexion_from = fix > step ? 0.0 : fix;
    sweep.flexion_to = fix > step ? fix : fix + step;
    sweep.flexion_step = fix > step ? fix / std::ceil(fix / step) : step;
    const PatellaTrack track = trackPatella(model, sweep, TrackingKnee::MpflDeficient);
    ModelDescription out = withoutMpfl(model);
    out.mpfl_graft.reset();
    addGraft(out, g, track);
    return out;
}

}  // namespace trochlea
