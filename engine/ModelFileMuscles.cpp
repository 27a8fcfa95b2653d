// Model-file section muscles: Hill-type muscle parameters and paths (N or cm^2 and N/cm^2, mm, deg in the file;
// N, m, rad out).
#include <map>

#include "engine/ModelFileSections.h"
#include "engine/Units.h"

namespace trochlea::modelfile {

namespace {

MuscleDescription parseMuscle(YamlMap m) {
    MuscleDescription d;
    d.name = m.require<std::string>("name");
    d.type = "HillMuscle";
    if (m.exactlyOne({"max_isometric_force_N", "pcsa_cm2"}) == "max_isometric_force_N") {
        m.forbid("specific_tension_N_per_cm2", "give it with pcsa_cm2, not with max_isometric_force_N");
        d.max_isometric_force = m.number("max_isometric_force_N", "N", NumberRange::positive());
    } else {
        const double pcsa_cm2 = m.number("pcsa_cm2", "cm^2", NumberRange::positive());
        const double sigma = m.number("specific_tension_N_per_cm2", "N/cm^2", NumberRange::positive());
        d.max_isometric_force = pcsa_cm2 * sigma;
    }
    d.optimal_fiber_length = m.number("optimal_fibre_length_mm", "mm", NumberRange::positive()) * units::kMmToM;
    d.tendon_slack_length = m.number("tendon_slack_length_mm", "mm", NumberRange::positive()) * units::kMmToM;
    d.pennation_angle_at_optimal = angleDeg(m, "pennation_deg", NumberRange::inHalfOpen(0, 90), 0);
    d.path = parsePath(m.at("path", "a sequence of at least 2 points {body, point_mm}"));
    m.finish();
    return d;
}

}  // namespace

std::vector<MuscleDescription> parseMuscles(const std::vector<YamlValue>& items) {
    std::vector<MuscleDescription> muscles;
    std::map<std::string, std::string> first_key;  // name -> key of the muscle that used it first
    for (const auto& item : items) {
        YamlMap m = item.map();
        muscles.push_back(parseMuscle(m));
        const std::string& name = muscles.back().name;
        const auto [it, inserted] = first_key.emplace(name, item.key());
        if (!inserted)
            m.at("name", "").fail("duplicate muscle name '" + name + "' (first used by " + it->second + ")");
    }
    return muscles;
}

}  // namespace trochlea::modelfile
