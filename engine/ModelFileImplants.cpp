// Model-file sections femoral_component, tibial_insert, patellar_button: built-in parameters or a mesh file,
// placement offsets and material (mm, deg, MPa in the file; m, rad, Pa out).
#include <filesystem>
#include <sstream>

#include "engine/ModelFileSections.h"
#include "engine/Units.h"

namespace fs = std::filesystem;

namespace trochlea::modelfile {

namespace {

using units::deg;
using units::mm;

const NumberRange kPositive = NumberRange::positive();
const NumberRange kNonNegative = NumberRange::nonNegative();
const NumberRange kPlacementDeg = NumberRange::inRange(-90, 90);
const NumberRange kDivisions = NumberRange::inRange(4, 4096);

std::string fmt(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
}

// Fails at `key` of `map` unless `ok`; used for checks that relate two parameters.
void require(bool ok, YamlMap& map, const std::string& key, const std::string& message) {
    if (ok) return;
    if (auto v = map.find(key)) v->fail(message);
    map.fail(map.childKey(key) + ": " + message);
}

}  // namespace

std::string existingFile(const YamlValue& file, const Context& ctx, const std::string& what) {
    fs::path p(file.text());
    if (p.is_relative()) p = fs::path(ctx.base_dir) / p;
    std::error_code ec;
    const fs::path abs = fs::absolute(p, ec).lexically_normal();
    if (!fs::exists(abs, ec)) file.fail(what + " '" + abs.string() + "' does not exist");
    if (!fs::is_regular_file(abs, ec)) file.fail("expected a file, but " + what + " '" + abs.string() + "' is not a file");
    return abs.string();
}

namespace {

MeshSource parseMeshSource(YamlMap mesh, const Context& ctx) {
    MeshSource s;
    s.kind = MeshSource::Kind::File;
    s.path = existingFile(mesh.at("file", "a path to a mesh file (STL, OBJ, PLY)"), ctx, "mesh file");
    s.unit_to_m = mesh.choice("unit", {"m", "mm"}) == "m" ? 1.0 : 1e-3;
    const Vec3 origin = mesh.vec3("origin_mm", "mm", Vec3(0)) * units::kMmToM;
    const Vec3 r = mesh.vec3("rotation_deg", "deg", Vec3(0)) * units::kDegToRad;
    const SimTK::Rotation R_BM(SimTK::BodyRotationSequence, r[0], SimTK::XAxis, r[1], SimTK::YAxis, r[2],
                               SimTK::ZAxis);
    s.X_BM = SimTK::Transform(R_BM, origin);
    mesh.finish();
    return s;
}

Material parseMaterial(YamlMap& component, const Material& fallback) {
    auto m = component.optionalMap("material");
    if (!m) return fallback;
    Material out;
    out.youngs_modulus_pa = m->number("youngs_modulus_MPa", "MPa", kPositive) * units::kMpaToPa;
    out.poisson_ratio = m->number("poisson_ratio", "", NumberRange::inHalfOpen(0, 0.5));
    m->finish();
    return out;
}

FemoralComponentParams parseFemoralParams(YamlMap p) {
    FemoralComponentParams d;
    d.posterior_radius = lengthMm(p, "posterior_radius_mm", kPositive, d.posterior_radius);
    d.distal_radius = lengthMm(p, "distal_radius_mm", kPositive, d.distal_radius);
    d.distal_posterior_transition = angleDeg(p, "distal_posterior_transition_deg", NumberRange::inHalfOpen(0, 90),
                                             d.distal_posterior_transition);
    d.posterior_arc_end = angleDeg(p, "posterior_arc_end_deg", NumberRange::inRange(0, 180), d.posterior_arc_end);
    require(d.posterior_arc_end > d.distal_posterior_transition, p, "posterior_arc_end_deg",
            "must be greater than distal_posterior_transition_deg (" +
                fmt(units::toDeg(d.distal_posterior_transition)) + ")");
    d.flange_height = lengthMm(p, "flange_height_mm", kNonNegative, d.flange_height);
    d.width = lengthMm(p, "width_mm", kPositive, d.width);
    d.sulcus_angle = angleDeg(p, "sulcus_angle_deg", NumberRange::inRange(90, 180), d.sulcus_angle);
    d.lateral_facet_height = lengthMm(p, "lateral_facet_height_mm", kNonNegative, d.lateral_facet_height);
    d.medial_facet_height = lengthMm(p, "medial_facet_height_mm", kNonNegative, d.medial_facet_height);
    d.sulcus_ml_offset = lengthMm(p, "sulcus_ml_offset_mm", NumberRange::finite(), d.sulcus_ml_offset);
    d.condyle_ml_offset = lengthMm(p, "condyle_ml_offset_mm", kPositive, d.condyle_ml_offset);
    d.condyle_coronal_radius = lengthMm(p, "condyle_coronal_radius_mm", kPositive, d.condyle_coronal_radius);
    d.notch_width = lengthMm(p, "notch_width_mm", kNonNegative, d.notch_width);
    require(d.notch_width < d.width, p, "notch_width_mm",
            "must be less than width_mm (" + fmt(units::toMm(d.width)) + ")");
    require(std::abs(d.sulcus_ml_offset) < 0.5 * d.width, p, "sulcus_ml_offset_mm",
            "must lie within half of width_mm (" + fmt(0.5 * units::toMm(d.width)) + ")");
    d.sagittal_divisions = p.integer("sagittal_divisions", kDivisions, d.sagittal_divisions);
    d.ml_divisions = p.integer("ml_divisions", kDivisions, d.ml_divisions);
    p.finish();
    return d;
}

TibialInsertParams parseTibialParams(YamlMap p) {
    TibialInsertParams d;
    d.compartment_ml_offset = lengthMm(p, "compartment_ml_offset_mm", kPositive, d.compartment_ml_offset);
    d.sagittal_dish_radius = lengthMm(p, "sagittal_dish_radius_mm", kPositive, d.sagittal_dish_radius);
    d.coronal_dish_radius = lengthMm(p, "coronal_dish_radius_mm", kPositive, d.coronal_dish_radius);
    d.width = lengthMm(p, "width_mm", kPositive, d.width);
    d.depth = lengthMm(p, "depth_mm", kPositive, d.depth);
    require(d.compartment_ml_offset < 0.5 * d.width, p, "compartment_ml_offset_mm",
            "must be less than half of width_mm (" + fmt(0.5 * units::toMm(d.width)) + ")");
    d.divisions = p.integer("divisions", kDivisions, d.divisions);
    p.finish();
    return d;
}

DomeButtonParams parseDomeParams(YamlMap p) {
    DomeButtonParams d;
    d.base_diameter = lengthMm(p, "base_diameter_mm", kPositive, d.base_diameter);
    d.dome_height = lengthMm(p, "dome_height_mm", kPositive, d.dome_height);
    require(d.dome_height <= 0.5 * d.base_diameter, p, "dome_height_mm",
            "must be at most the base radius (" + fmt(0.5 * units::toMm(d.base_diameter)) +
                " mm): the dome is a spherical cap no taller than a hemisphere");
    d.base_thickness = lengthMm(p, "base_thickness_mm", kNonNegative, d.base_thickness);
    d.divisions = p.integer("divisions", kDivisions, d.divisions);
    p.finish();
    return d;
}

// Reads exactly one of `builtin: {params}` or `mesh: {...}` into the part's parameters or mesh source; returns
// true for the built-in part.
template <class Params, class ParseParams>
bool parsePartSource(YamlMap& c, const Context& ctx, std::optional<Params>& builtin, MeshSource& mesh,
                     ParseParams parseParams) {
    if (c.exactlyOne({"builtin", "mesh"}) == "builtin") {
        builtin = parseParams(c.map("builtin"));
        mesh.kind = MeshSource::Kind::Builtin;
        return true;
    }
    mesh = parseMeshSource(c.map("mesh"), ctx);
    return false;
}

}  // namespace

FemoralComponent parseFemoralComponent(YamlMap c, const Context& ctx) {
    FemoralComponent fc;
    if (parsePartSource(c, ctx, fc.builtin, fc.mesh, parseFemoralParams)) {
        c.forbid("trochlear_sulcus_mm",
                 "the built-in component generates its own sulcus line; give "
                 "trochlear_sulcus_mm only with 'mesh'");
    } else if (auto s = c.find("trochlear_sulcus_mm")) {
        for (const auto& item : s->sequence(2)) {
            const Vec3 p = item.vec3("mm") * units::kMmToM;
            if (!fc.trochlear_sulcus_M.empty() && (p - fc.trochlear_sulcus_M.back()).norm() < 1e-12)
                item.fail("repeats the previous sulcus point: consecutive points must be distinct");
            fc.trochlear_sulcus_M.push_back(p);
        }
    }
    fc.placement.varus_valgus = angleDeg(c, "varus_valgus_deg", kPlacementDeg, 0);
    fc.placement.internal_external = angleDeg(c, "internal_external_deg", kPlacementDeg, 0);
    fc.placement.offset = c.vec3("offset_mm", "mm", Vec3(0)) * units::kMmToM;
    fc.material = parseMaterial(c, fc.material);
    c.finish();
    return fc;
}

TibialInsert parseTibialInsert(YamlMap c, const Context& ctx) {
    TibialInsert ti;
    parsePartSource(c, ctx, ti.builtin, ti.mesh, parseTibialParams);
    ti.placement.varus_valgus = angleDeg(c, "varus_valgus_deg", kPlacementDeg, 0);
    ti.placement.posterior_slope = angleDeg(c, "posterior_slope_deg", kPlacementDeg, 0);
    ti.material = parseMaterial(c, ti.material);
    c.finish();
    return ti;
}

PatellarButton parsePatellarButton(YamlMap c, const Context& ctx) {
    PatellarButton pb;
    parsePartSource(c, ctx, pb.builtin, pb.mesh, parseDomeParams);
    pb.p_B_base_centre = c.vec3("base_centre_mm", "mm", Vec3(0)) * units::kMmToM;
    PatellarPlacement& pl = pb.placement;
    pl.thickness = lengthMm(c, "thickness_mm", NumberRange::finite(), 0);
    pl.superior_inferior = lengthMm(c, "superior_inferior_mm", NumberRange::finite(), 0);
    pl.medial_lateral = lengthMm(c, "medial_lateral_mm", NumberRange::finite(), 0);
    pl.tilt = angleDeg(c, "tilt_deg", kPlacementDeg, 0);
    pl.spin = angleDeg(c, "spin_deg", kPlacementDeg, 0);
    pl.flexion = angleDeg(c, "flexion_deg", kPlacementDeg, 0);
    pb.material = parseMaterial(c, pb.material);
    c.finish();
    return pb;
}

void parsePfContactModelKeys(YamlMap& pf, PfContactModel& c) {
    if (auto v = pf.find("model")) {
        const std::string m = v->choice({"sphere", "mesh", "separator"});
        c.model = m == "mesh"        ? PfContactModel::Model::Mesh
                  : m == "separator" ? PfContactModel::Model::Separator
                                     : PfContactModel::Model::Sphere;
    }
    if (c.model == PfContactModel::Model::Sphere) {
        if (auto v = pf.find("pressure")) c.distributed_pressure = v->choice({"per-region", "distributed"}) == "distributed";
    } else {
        pf.forbid("pressure", "applies to model: sphere only (the Hertz sphere-to-mesh PF contact)");
    }
    if (c.model != PfContactModel::Model::Mesh) {
        const std::string why = "applies to model: mesh only (the elastic-foundation PF contact)";
        pf.forbid("layer_thickness_mm", why);
        pf.forbid("max_proximity_mm", why);
        pf.forbid("law", why);
        return;
    }
    c.layer_thickness = lengthMm(pf, "layer_thickness_mm", kPositive, c.layer_thickness);
    c.max_proximity = lengthMm(pf, "max_proximity_mm", kPositive, c.max_proximity);
    if (auto law = pf.find("law")) c.nonlinear = law->choice({"linear", "nonlinear"}) == "nonlinear";
}

}  // namespace trochlea::modelfile
