// Model-file section mpfl_graft: an MPFL reconstruction graft (mm, deg, N, N/mm, N s/mm in the file for the
// spring-damper; N per unit strain and N s for a Blankevoort graft; SI out).
#include "engine/ModelFileSections.h"
#include "engine/Units.h"

namespace trochlea::modelfile {

MpflGraftDescription parseMpflGraft(YamlMap g) {
    MpflGraftDescription d;
    d.p_F_femur = g.vec3("femoral_point_mm", "mm") * units::kMmToM;
    if (g.exactlyOne({"patellar_point_mm", "attachment"}) == "patellar_point_mm")
        d.p_P_patella = g.vec3("patellar_point_mm", "mm") * units::kMmToM;
    else
        d.attachment = g.choice("attachment", {"proximal", "central", "distal"});
    std::string law = "spring_damper";
    if (auto v = g.find("law")) law = v->choice({"spring_damper", "spring-damper", "blankevoort"});
    if (law == "blankevoort") {
        d.law = BundleDescription::Law::Blankevoort;
        g.forbid("stiffness_N_per_mm", "a Blankevoort graft takes stiffness_N (N per unit strain)");
        g.forbid("damping_N_s_per_mm", "a Blankevoort graft takes damping_N_s (N s per unit strain rate)");
        d.stiffness = g.number("stiffness_N", "N per unit strain", NumberRange::positive());
        d.damping = g.number("damping_N_s", "N s", NumberRange::nonNegative(), 0.003);
    } else {
        d.law = BundleDescription::Law::SpringDamper;
        g.forbid("stiffness_N", "a spring-damper graft takes stiffness_N_per_mm");
        g.forbid("damping_N_s", "a spring-damper graft takes damping_N_s_per_mm");
        d.stiffness = g.number("stiffness_N_per_mm", "N/mm", NumberRange::positive(), d.stiffness * 1e-3) * 1e3;
        d.damping = g.number("damping_N_s_per_mm", "N s/mm", NumberRange::nonNegative(), d.damping * 1e-3) * 1e3;
    }
    d.fixation_flexion = angleDeg(g, "fixation_flexion_deg", NumberRange::inRange(-90, 180), d.fixation_flexion);
    d.pretension_N = g.number("pretension_N", "N", NumberRange::nonNegative(), d.pretension_N);
    g.finish();
    return d;
}

}  // namespace trochlea::modelfile
