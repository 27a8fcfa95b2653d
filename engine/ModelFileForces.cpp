// Model-file sections ligaments and quadriceps: bundle laws, stiffness, slack definition and paths; the quadriceps
// line of action (mm, N, N/mm, N s/mm in the file; m, N, N/m, N s/m out).
#include <map>
#include <sstream>

#include "engine/ModelFileSections.h"
#include "engine/Units.h"

namespace trochlea::modelfile {

namespace {

const NumberRange kPositive = NumberRange::positive();
const NumberRange kNonNegative = NumberRange::nonNegative();

std::string fmtVec(const Vec3& v_mm) {
    std::ostringstream s;
    s << "[" << v_mm[0] << ", " << v_mm[1] << ", " << v_mm[2] << "]";
    return s.str();
}

BodyId bodyFromName(const std::string& name) {
    if (name == "femur") return BodyId::Femur;
    if (name == "tibia") return BodyId::Tibia;
    return BodyId::Patella;
}

}  // namespace

std::vector<PathPoint> parsePath(const YamlValue& path_v) {
    std::vector<PathPoint> path;
    for (const auto& item : path_v.sequence(2)) {
        YamlMap m = item.map();
        PathPoint p;
        p.body = bodyFromName(m.choice("body", {"femur", "tibia", "patella"}));
        p.station_B = m.vec3("point_mm", "mm") * units::kMmToM;
        m.finish();
        if (!path.empty() && path.back().body == p.body && (path.back().station_B - p.station_B).norm() < 1e-12)
            item.fail("point " + fmtVec(p.station_B * units::kMToMm) + " mm on the " + bodyName(p.body) +
                      " repeats the previous point: consecutive points on the same body must be distinct");
        path.push_back(p);
    }
    bool spans = false;
    for (const auto& p : path) spans = spans || p.body != path.front().body;
    if (!spans)
        path_v.fail(std::string("all points are on the ") + bodyName(path.front().body) +
                    ": a path must join at least two bodies");
    return path;
}

namespace {

BundleDescription parseBundle(YamlMap b) {
    BundleDescription d;
    d.name = b.require<std::string>("name");
    d.group = b.require<std::string>("group");
    const std::string law = b.choice("law", {"blankevoort", "spring_damper"});
    if (law == "blankevoort") {
        d.law = BundleDescription::Law::Blankevoort;
        const std::string why =
            "law blankevoort takes stiffness_N (N per unit strain), transition_strain and "
            "damping_Ns";
        b.forbid("stiffness_N_per_mm", why);
        b.forbid("damping_Ns_per_mm", why);
        d.stiffness = b.number("stiffness_N", "N per unit strain", kPositive);
        d.transition_strain = b.number("transition_strain", "", kPositive, 0.06);
        d.damping = b.number("damping_Ns", "N s", kNonNegative, 0.003);
    } else {
        d.law = BundleDescription::Law::SpringDamper;
        const std::string why = "law spring_damper takes stiffness_N_per_mm and damping_Ns_per_mm";
        b.forbid("stiffness_N", why);
        b.forbid("transition_strain", why);
        b.forbid("damping_Ns", why);
        d.stiffness = b.number("stiffness_N_per_mm", "N/mm", kPositive) * 1e3;
        d.damping = b.number("damping_Ns_per_mm", "N s/mm", kNonNegative, 0) * 1e3;
    }
    if (b.exactlyOne({"slack_length_mm", "reference_strain"}) == "slack_length_mm")
        d.slack_length_m = b.number("slack_length_mm", "mm", kPositive) * units::kMmToM;
    else
        d.reference_strain = b.number("reference_strain", "", NumberRange::greaterThan(-1));
    const YamlValue path_v = b.at("path", "a sequence of at least 2 points {body, point_mm}");
    d.path = parsePath(path_v);
    if (auto w = b.optionalMap("wrap")) {
        BundleWrapCylinder c;
        c.body = bodyFromName(w->choice("body", {"femur", "tibia", "patella"}));
        c.centre_B = w->vec3("centre_mm", "mm") * units::kMmToM;
        c.axis_B = unitVector(w->at("axis", "[x, y, z]: a nonzero direction"));
        c.radius = w->number("radius_mm", "mm", kPositive) * units::kMmToM;
        w->finish();
        d.wrap_cylinder = c;
    }
    b.finish();
    return d;
}

}  // namespace

std::vector<BundleDescription> parseLigaments(const std::vector<YamlValue>& items) {
    std::vector<BundleDescription> bundles;
    std::map<std::string, std::string> first_key;  // name -> key of the bundle that used it first
    for (const auto& item : items) {
        YamlMap m = item.map();
        bundles.push_back(parseBundle(m));
        const std::string& name = bundles.back().name;
        const auto [it, inserted] = first_key.emplace(name, item.key());
        if (!inserted)
            m.at("name", "").fail("duplicate ligament name '" + name + "' (first used by " + it->second + ")");
    }
    return bundles;
}

QuadricepsLoad parseQuadriceps(YamlMap q) {
    QuadricepsLoad load;
    load.force_N = q.number("force_N", "N", kNonNegative);
    load.p_P_insertion = q.vec3("insertion_mm", "mm") * units::kMmToM;
    if (q.exactlyOne({"toward_femur_point_mm", "direction"}) == "toward_femur_point_mm") {
        load.line = QuadricepsLoad::Line::TowardFemurPoint;
        load.p_F_origin = q.vec3("toward_femur_point_mm", "mm") * units::kMmToM;
    } else {
        load.line = QuadricepsLoad::Line::FixedDirection;
        load.direction_F = unitVector(q.at("direction", "[x, y, z]: a nonzero direction"));
    }
    if (auto w = q.optionalMap("wrap_cylinder")) {
        load.wrap = true;
        load.wrap_centre_F = w->vec3("centre_mm", "mm") * units::kMmToM;
        load.wrap_axis_F = unitVector(w->at("axis", "[x, y, z]: a nonzero direction"));
        load.wrap_radius = w->number("radius_mm", "mm", kPositive) * units::kMmToM;
        w->finish();
    }
    q.finish();
    return load;
}

}  // namespace trochlea::modelfile
