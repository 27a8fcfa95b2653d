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

double addGraft(ModelDescription& model, const GraftSpec& g, const PatellaTrack& track) {
    const double l_fix = trackedLengthAt(track, g.p_F_femur, g.p_P_patella, g.fixation_flexion);
    const double l0 = graftRestLength(g, l_fix);
    model.bundles.push_back(graftBundle(g, l0));
    return l0;
}

}  // namespace trochlea
