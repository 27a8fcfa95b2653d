// Model-file section muscles: Hill-type muscle parameters and paths (N or cm^2 and N/cm^2, mm, deg in the file;
// N, m, rad out), their wrap cylinders and the bundles' line of action.
#include <map>
#include <optional>

#include "engine/ModelFileSections.h"
#include "engine/Units.h"

namespace trochlea::modelfile {

namespace {

// A wrap setting: `none`, `quadriceps` (the quadriceps section's wrap_cylinder) or a cylinder mapping
// {centre_mm, axis, radius_mm} in the femur frame.
std::optional<FemoralWrapCylinder> parseWrap(const YamlValue& v, const QuadricepsLoad& quadriceps) {
    if (!v.node().IsMap()) {
        if (v.choice({"none", "quadriceps"}) == "none") return std::nullopt;
        if (!quadriceps.wrap)
            v.fail("'quadriceps' names the quadriceps section's wrap_cylinder, which it does not have");
        return FemoralWrapCylinder{quadriceps.wrap_centre_F, quadriceps.wrap_axis_F, quadriceps.wrap_radius};
    }
    YamlMap w = v.map();
    FemoralWrapCylinder c;
    c.centre_F = w.vec3("centre_mm", "mm") * units::kMmToM;
    c.axis_F = unitVector(w.at("axis", "[x, y, z]: a nonzero direction"));
    c.radius = w.number("radius_mm", "mm", NumberRange::positive()) * units::kMmToM;
    w.finish();
    return c;
}

// line_of_action: `anatomy`, or a mapping with exactly one of qtax_deg and toward_point_mm.
MuscleLineOfAction parseLineOfAction(const YamlValue& v) {
    MuscleLineOfAction line;
    if (!v.node().IsMap()) {
        v.choice({"anatomy"});
        return line;
    }
    YamlMap m = v.map();
    if (m.exactlyOne({"qtax_deg", "toward_point_mm"}) == "qtax_deg") {
        line.kind = MuscleLineOfAction::Kind::Qtax;
        line.qtax = m.number("qtax_deg", "deg", NumberRange::inRange(-89, 89)) * SimTK::Pi / 180;
    } else {
        line.kind = MuscleLineOfAction::Kind::TowardPoint;
        line.point_F = m.vec3("toward_point_mm", "mm") * units::kMmToM;
    }
    m.finish();
    return line;
}

MuscleDescription parseMuscle(YamlMap m, const QuadricepsLoad& quadriceps,
                              const std::optional<FemoralWrapCylinder>& shared_wrap) {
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
    d.wrap_cylinder = shared_wrap;
    if (auto w = m.find("wrap")) d.wrap_cylinder = parseWrap(*w, quadriceps);
    m.finish();
    return d;
}

}  // namespace

std::vector<MuscleDescription> parseMuscles(const std::vector<YamlValue>& items) {
    return parseMuscles(items, QuadricepsLoad{}, std::nullopt);
}

std::vector<MuscleDescription> parseMuscles(const std::vector<YamlValue>& items, const QuadricepsLoad& quadriceps,
                                            const std::optional<FemoralWrapCylinder>& shared_wrap) {
    std::vector<MuscleDescription> muscles;
    std::map<std::string, std::string> first_key;  // name -> key of the muscle that used it first
    for (const auto& item : items) {
        YamlMap m = item.map();
        muscles.push_back(parseMuscle(m, quadriceps, shared_wrap));
        const std::string& name = muscles.back().name;
        const auto [it, inserted] = first_key.emplace(name, item.key());
        if (!inserted)
            m.at("name", "").fail("duplicate muscle name '" + name + "' (first used by " + it->second + ")");
    }
    return muscles;
}

void parseMuscleSection(const YamlValue& section, ModelDescription& model) {
    if (!section.node().IsMap()) {
        model.muscles = parseMuscles(section.sequence(), model.quadriceps, std::nullopt);
        return;
    }
    YamlMap m = section.map();
    std::optional<FemoralWrapCylinder> shared_wrap;
    if (auto w = m.find("wrap")) shared_wrap = parseWrap(*w, model.quadriceps);
    if (auto l = m.find("line_of_action")) model.muscle_line_of_action = parseLineOfAction(*l);
    if (m.find("force_law"))
        model.muscle_force_law = m.choice("force_law", {"unity", "thelen2003"}) == "thelen2003"
                                     ? ModelDescription::MuscleForceLaw::Thelen2003
                                     : ModelDescription::MuscleForceLaw::Unity;
    model.muscles = parseMuscles(m.sequence("bundles"), model.quadriceps, shared_wrap);
    m.finish();
}

}  // namespace trochlea::modelfile
