#include "engine/ModelFile.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/Error.h"
#include "engine/ModelFileSections.h"
#include "engine/Units.h"
#include "engine/YamlReader.h"

namespace fs = std::filesystem;

namespace trochlea {

namespace modelfile {

using units::deg;
using units::mm;

double lengthMm(YamlMap& map, const std::string& key, const NumberRange& range, double default_m) {
    const auto v = map.find(key);
    return v ? mm(v->number("mm", range)) : default_m;
}

double angleDeg(YamlMap& map, const std::string& key, const NumberRange& range, double default_rad) {
    const auto v = map.find(key);
    return v ? deg(v->number("deg", range)) : default_rad;
}

Vec3 unitVector(const YamlValue& value) {
    const Vec3 v = value.vec3();
    const double n = v.norm();
    if (!(n > 1e-12)) value.fail("expected a nonzero direction [x, y, z], got " + value.found() + " of length 0");
    return v / n;
}

namespace {

const NumberRange kFlexionDeg = NumberRange::inRange(-90, 180);
const NumberRange kAngleDeg = NumberRange::inRange(-180, 180);

std::string fmt(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
}

std::map<std::string, Vec3> parseLandmarks(YamlMap landmarks) {
    std::map<std::string, Vec3> out;
    for (const auto& [name, value] : landmarks.entries()) {
        if (name.empty()) value.fail("expected a landmark name, got an empty key");
        out[name] = value.vec3("mm") * units::kMmToM;
    }
    return out;
}

MassProperties parseMass(YamlMap& body) {
    MassProperties m;
    m.mass_kg = body.number("mass_kg", "kg", NumberRange::positive());
    m.p_BCom = body.vec3("com_mm", "mm") * units::kMmToM;
    const YamlValue inertia = body.at("inertia_kg_mm2", "[Ixx, Iyy, Izz]: three principal moments in kg mm^2");
    const Vec3 I = inertia.vec3("kg mm^2");
    for (int i = 0; i < 3; ++i)
        if (!(I[i] > 0))
            inertia.fail("expected three positive principal moments in kg mm^2, got " + fmt(I[i]) + " at [" +
                         std::to_string(i) + "]");
    for (int i = 0; i < 3; ++i) {
        const double others = I[(i + 1) % 3] + I[(i + 2) % 3];
        if (I[i] > others * (1 + 1e-12))
            inertia.fail("principal moments [" + fmt(I[0]) + ", " + fmt(I[1]) + ", " + fmt(I[2]) +
                         "] kg mm^2 violate the triangle inequality: each must be at most the sum of the others");
    }
    m.inertia_Bcom_kgm2 = I * units::kKgMm2ToKgM2;
    return m;
}

}  // namespace

void parseLandmarkSection(YamlMap landmarks, ModelDescription& model) {
    for (const BodyId b : {BodyId::Femur, BodyId::Tibia, BodyId::Patella})
        if (auto lm = landmarks.optionalMap(bodyName(b)))
            for (const auto& [name, point] : parseLandmarks(*lm)) model.landmarks[static_cast<int>(b)][name] = point;
    landmarks.finish();
}

void parseBodies(YamlMap bodies, ModelDescription& model) {
    {
        YamlMap tibia = bodies.map("tibia");
        model.tibia = parseMass(tibia);
        if (auto lm = tibia.optionalMap("landmarks"))
            model.landmarks[static_cast<int>(BodyId::Tibia)] = parseLandmarks(*lm);
        tibia.finish();
    }
    {
        YamlMap patella = bodies.map("patella");
        model.patella = parseMass(patella);
        YamlMap lm = patella.map("landmarks");
        auto& marks = model.landmarks[static_cast<int>(BodyId::Patella)];
        marks = parseLandmarks(lm);
        for (const char* required : {"medial_edge", "lateral_edge"})
            if (!marks.count(required))
                throw InputError(lm.file(), lm.line(), lm.childKey(required),
                                 "missing required landmark (expected [x, y, z]: three numbers in mm; the bisect "
                                 "offset index needs the patella's medial_edge and lateral_edge)");
        patella.finish();
    }
    {
        YamlMap femur = bodies.map("femur");
        if (auto lm = femur.optionalMap("landmarks"))
            model.landmarks[static_cast<int>(BodyId::Femur)] = parseLandmarks(*lm);
        femur.forbid("mass_kg", "the femur is fixed to ground and takes only landmarks");
        femur.forbid("com_mm", "the femur is fixed to ground and takes only landmarks");
        femur.forbid("inertia_kg_mm2", "the femur is fixed to ground and takes only landmarks");
        femur.finish();
    }
    bodies.finish();
}

TibiaPath parseTibiaPath(YamlMap path) {
    TibiaPath tp;
    const std::string kind = path.exactlyOne({"axis", "table"});
    if (kind == "axis") {
        tp.kind = TibiaPath::Kind::Axis;
        YamlMap axis = path.map("axis");
        tp.p_F_axis = axis.vec3("point_mm", "mm") * units::kMmToM;
        tp.p_FT_at_zero = axis.vec3("tibia_origin_at_zero_mm", "mm") * units::kMmToM;
        axis.finish();
    } else {
        tp.kind = TibiaPath::Kind::Table;
        YamlMap table = path.map("table");
        const auto rows = table.sequence("rows", 2);
        static const char* const kUnits[6] = {"deg", "deg", "deg", "mm", "mm", "mm"};
        for (std::size_t r = 0; r < rows.size(); ++r) {
            const YamlValue& row = rows[r];
            if (!row.node().IsSequence() || row.node().size() != 6)
                row.fail(
                    "expected [flexion_deg, adduction_deg, internal_rotation_deg, x_mm, y_mm, z_mm]: six "
                    "numbers, got " +
                    row.found());
            const auto items = row.sequence();
            double v[6];
            for (int i = 0; i < 6; ++i)
                v[i] = items[i].number(kUnits[i], i == 0  ? kFlexionDeg
                                                  : i < 3 ? kAngleDeg
                                                          : NumberRange::finite());
            if (r > 0 && !(v[0] > units::toDeg(tp.rows.back().flexion)))
                row.fail("flexion " + fmt(v[0]) + " deg is not greater than the previous row's " +
                         fmt(units::toDeg(tp.rows.back().flexion)) +
                         " deg: rows must be sorted by strictly "
                         "increasing flexion");
            TibiaPose pose;
            pose.flexion = deg(v[0]);
            pose.adduction = deg(v[1]);
            pose.internal_rotation = deg(v[2]);
            pose.p_FT = Vec3(v[3], v[4], v[5]) * units::kMmToM;
            tp.rows.push_back(pose);
        }
        table.finish();
    }
    path.finish();
    return tp;
}

void parseReferencePose(YamlMap pose, ModelDescription& model) {
    model.reference_flexion = deg(pose.number("flexion_deg", "deg", kFlexionDeg));
    YamlMap patella = pose.map("patella");
    model.patella_initial.flexion = angleDeg(patella, "flexion_deg", kFlexionDeg, 0);
    model.patella_initial.spin = angleDeg(patella, "spin_deg", kAngleDeg, 0);
    model.patella_initial.tilt = angleDeg(patella, "tilt_deg", kAngleDeg, 0);
    model.patella_initial.p_FP = patella.vec3("position_mm", "mm") * units::kMmToM;
    patella.finish();
    pose.finish();
}

PfContactModel parsePfContactSection(YamlMap pf, const Context& ctx, PfContactModel c) {
    c.hunt_crossley_damping =
        pf.number("hunt_crossley_damping_s_per_m", "s/m", NumberRange::nonNegative(), c.hunt_crossley_damping);
    if (auto v = pf.find("use_mesh_curvature")) c.use_mesh_curvature = v->boolean();
    parsePfContactModelKeys(pf, c);
    if (c.model == PfContactModel::Model::Separator)
        c.separator = parseSeparator(pf.map("separator"), ctx);
    else
        pf.forbid("separator", "applies only with 'model: separator'");
    pf.finish();
    return c;
}

namespace {

// The activity section: its type, the flexion range (the sweep needs a step; the dynamic activities go from `from`
// to `to`, seated extension and back), and the options of each.
void parseActivity(YamlMap activity, ModelDescription& model) {
    ActivitySettings& a = model.activity;
    a.type = activity.choice("type", {"sweep", "passive-flexion", "seated-extension", "squat"});
    const bool sweep = a.type == "sweep";
    YamlMap f = activity.map("flexion_deg");
    SweepActivity& s = model.sweep;
    const double from = f.number("from", "deg", kFlexionDeg);
    const YamlValue to_v = f.at("to", "a number in deg");
    const double to = to_v.number("deg", kFlexionDeg);
    if (sweep && !(to > from))
        to_v.fail("expected a number greater than from (" + fmt(from) + ") in deg, got " + to_v.found());
    if (!sweep && !(to != from)) to_v.fail("expected a number other than from (" + fmt(from) + ") in deg");
    double step = 1;
    if (sweep || f.has("step")) {
        const YamlValue step_v = f.at("step", "a number > 0 in deg");
        step = step_v.number("deg", NumberRange::positive());
        if (std::abs(to - from) / step > 1e6) step_v.fail("step " + fmt(step) + " deg gives more than a million poses");
    }
    s.flexion_from = deg(from);
    s.flexion_to = deg(to);
    s.flexion_step = deg(step);
    a.range_given = true;
    f.finish();
    if (auto t = activity.find("tibia")) a.tibia_free = t->choice({"prescribed", "free"}) == "free";
    if (a.tibia_free && !model.tf_contact)
        activity.at("tibia", "").fail("a free tibia needs a tf_contact section (tibiofemoral contact)");
    a.speed = deg(activity.number("speed_deg_per_s", "deg/s", NumberRange::positive(), units::toDeg(a.speed)));
    a.sample_interval = activity.number("sample_interval_s", "s", NumberRange::positive(), a.sample_interval);
    if (auto v = activity.find("stop_on_lift_off")) a.stop_on_lift_off = v->boolean();
    if (auto v = activity.find("integrator")) {
        a.integrator = v->choice({"semi-explicit-euler2", "bdf2", "cpodes", "rk-merson"});
        a.integrator_given = true;
    }
    if (activity.find("accuracy")) {
        a.accuracy = activity.number("accuracy", "", NumberRange::inRange(1e-8, 0.1), a.accuracy);
        a.accuracy_given = true;
    }
    if (auto sq = activity.optionalMap("squat")) {
        SquatRig& r = a.squat;
        const double g = SquatRig::kStandardGravity;
        r.body_weight_N = g * sq->number("body_weight_kg", "kg", NumberRange::positive(), r.body_weight_N / g);
        if (auto v = sq->find("share")) {
            r.share = v->number("", NumberRange::positive());
            if (r.share > 1) v->fail("expected a number in (0, 1] (the fraction of body weight on this leg), got " +
                                     v->found());
        }
        r.ankle_T = sq->vec3("ankle_mm", "mm", r.ankle_T * units::kMToMm) * units::kMmToM;
        r.hip_F = sq->vec3("hip_mm", "mm", r.hip_F * units::kMToMm) * units::kMmToM;
        r.kp_N_per_rad = units::toDeg(1.0) *  // N/deg in the file
                         sq->number("kp_N_per_deg", "N/deg", NumberRange::positive(), units::deg(r.kp_N_per_rad));
        r.kd_Ns_per_rad = units::toDeg(1.0) *
                          sq->number("kd_N_s_per_deg", "N s/deg", NumberRange::nonNegative(), units::deg(r.kd_Ns_per_rad));
        sq->finish();
    }
    activity.finish();
}

TfContactModel parseTfContact(YamlMap tf) {
    TfContactModel c;
    c.youngs_modulus_pa =
        tf.number("youngs_modulus_MPa", "MPa", NumberRange::positive(), c.youngs_modulus_pa * 1e-6) * 1e6;
    c.poisson_ratio = tf.number("poisson_ratio", "", NumberRange::inHalfOpen(0, 0.5), c.poisson_ratio);
    c.femoral_thickness = lengthMm(tf, "femoral_thickness_mm", NumberRange::positive(), c.femoral_thickness);
    c.insert_thickness = lengthMm(tf, "insert_thickness_mm", NumberRange::positive(), c.insert_thickness);
    c.min_proximity = lengthMm(tf, "min_proximity_mm", NumberRange::nonNegative(), c.min_proximity);
    c.max_proximity = lengthMm(tf, "max_proximity_mm", NumberRange::positive(), c.max_proximity);
    if (!(c.max_proximity > c.min_proximity)) {
        const std::string msg = "expected max_proximity_mm (" + fmt(units::toMm(c.max_proximity)) +
                                " mm) greater than min_proximity_mm (" + fmt(units::toMm(c.min_proximity)) + " mm)";
        if (auto v = tf.find("max_proximity_mm")) v->fail(msg);
        throw InputError(tf.file(), tf.line(), tf.key(), msg);
    }
    if (auto law = tf.find("law")) c.nonlinear = law->choice({"linear", "nonlinear"}) == "nonlinear";
    c.hunt_crossley_damping =
        tf.number("hunt_crossley_damping_s_per_m", "s/m", NumberRange::nonNegative(), c.hunt_crossley_damping);
    tf.finish();
    return c;
}

// A table path must cover every flexion the model asks of it.
void checkTableCoversFlexion(const TibiaPath& path, const YamlValue& where, double flexion_rad) {
    if (path.kind != TibiaPath::Kind::Table) return;
    const double lo = path.rows.front().flexion, hi = path.rows.back().flexion;
    if (flexion_rad < lo - 1e-12 || flexion_rad > hi + 1e-12)
        where.fail("flexion " + fmt(units::toDeg(flexion_rad)) + " deg lies outside the tibia_path table (" +
                   fmt(units::toDeg(lo)) + " to " + fmt(units::toDeg(hi)) + " deg)");
}

ModelDescription parseDocument(const YAML::Node& root, const std::string& source_name, const Context& ctx) {
    YamlMap top = YamlMap::document(root, source_name);
    ModelDescription model;
    model.source_file = source_name;
    model.name = top.require<std::string>("name");
    model.side = top.choice("side", {"right", "left"}) == "left" ? Side::Left : Side::Right;
    model.gravity_F = top.vec3("gravity_mm_per_s2", "mm/s^2", Vec3(0, -9810, 0)) * units::kMmToM;
    parseBodies(top.map("bodies"), model);
    model.tibia_path = parseTibiaPath(top.map("tibia_path"));
    parseReferencePose(top.map("reference_pose"), model);
    model.femoral_component = parseFemoralComponent(top.map("femoral_component"), ctx);
    model.tibial_insert = parseTibialInsert(top.map("tibial_insert"), ctx);
    model.patellar_button = parsePatellarButton(top.map("patellar_button"), ctx);
    if (auto pf = top.optionalMap("pf_contact")) model.pf_contact = parsePfContactSection(*pf, ctx, {});
    model.quadriceps = parseQuadriceps(top.map("quadriceps"));
    model.bundles = parseLigaments(top.sequence("ligaments"));
    if (auto tf = top.optionalMap("tf_contact")) model.tf_contact = parseTfContact(*tf);
    if (auto muscles = top.find("muscles")) parseMuscleSection(*muscles, model);
    parseActivity(top.map("activity"), model);
    if (auto g = top.optionalMap("mpfl_graft")) model.mpfl_graft = parseMpflGraft(*g);
    top.finish();

    // Cross-section checks.
    YamlMap pose = top.map("reference_pose");
    checkTableCoversFlexion(model.tibia_path, pose.at("flexion_deg", ""), model.reference_flexion);
    YamlMap flex = top.map("activity").map("flexion_deg");
    checkTableCoversFlexion(model.tibia_path, flex.at("from", ""), model.sweep.flexion_from);
    checkTableCoversFlexion(model.tibia_path, flex.at("to", ""), model.sweep.flexion_to);
    return model;
}

}  // namespace
}  // namespace modelfile

ModelDescription parseModel(const std::string& yaml_text, const std::string& source_name,
                            const std::string& base_dir) {
    const YAML::Node root = parseYamlText(yaml_text, source_name);
    try {
        return modelfile::parseDocument(root, source_name, modelfile::Context{base_dir});
    } catch (const YAML::Exception& e) {  // safety net: the reader never asks yaml-cpp to convert
        const int line = e.mark.is_null() || e.mark.line < 0 ? 0 : e.mark.line + 1;
        throw InputError(source_name, line, "", "YAML error: " + e.msg);
    }
}

ModelDescription loadModelFile(const std::string& path) {
    std::error_code ec;
    if (!fs::exists(path, ec)) throw InputError(path, 0, "", "model file does not exist");
    if (fs::is_directory(path, ec)) throw InputError(path, 0, "", "expected a model file, got a directory");
    std::ifstream in(path, std::ios::binary);
    if (!in.is_open()) throw InputError(path, 0, "", "cannot open the model file for reading");
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw InputError(path, 0, "", "cannot read the model file");
    fs::path dir = fs::path(path).parent_path();
    if (dir.empty()) dir = ".";
    return parseModel(text.str(), path, fs::absolute(dir, ec).lexically_normal().string());
}

}  // namespace trochlea
