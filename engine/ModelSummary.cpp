#include "engine/ModelSummary.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "engine/Units.h"

namespace trochlea {

namespace {

using units::toDeg;
using units::toMm;

std::string num(double v) {
    if (v == 0) v = 0;  // no "-0"
    std::ostringstream s;
    s.precision(6);
    s << v;
    return s.str();
}

std::string vec(const Vec3& v) { return "[" + num(v[0]) + ", " + num(v[1]) + ", " + num(v[2]) + "]"; }
std::string mmOf(double v_m) { return num(toMm(v_m)) + " mm"; }
std::string mmOf(const Vec3& v_m) { return vec(v_m * units::kMToMm) + " mm"; }
std::string degOf(double v_rad) { return num(toDeg(v_rad)) + " deg"; }
std::string mpaOf(double v_pa) { return num(v_pa / units::kMpaToPa) + " MPa"; }

// 1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2
double effectiveModulus(const Material& a, const Material& b) {
    return 1.0 / ((1 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus_pa +
                  (1 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus_pa);
}

void landmarks(std::ostream& out, const std::map<std::string, Vec3>& marks) {
    if (marks.empty()) return;
    out << "    landmarks:";
    for (const auto& [name, p] : marks) out << "\n      " << name << " " << mmOf(p);
    out << "\n";
}

void body(std::ostream& out, const char* name, const MassProperties& m, const std::map<std::string, Vec3>& marks) {
    out << "  " << name << ": free (6 DOF), mass " << num(m.mass_kg) << " kg, centre of mass " << mmOf(m.p_BCom)
        << ", principal inertia " << vec(m.inertia_Bcom_kgm2 / units::kKgMm2ToKgM2) << " kg mm^2\n";
    landmarks(out, marks);
}

void meshSource(std::ostream& out, const MeshSource& mesh) {
    const Vec3 r = mesh.X_BM.R().convertRotationToBodyFixedXYZ();
    out << "mesh file " << mesh.path << " (unit " << (mesh.unit_to_m == 1.0 ? "m" : "mm") << "), placed at "
        << mmOf(mesh.X_BM.p()) << ", rotation X-Y-Z " << vec(r * units::kRadToDeg) << " deg";
}

void material(std::ostream& out, const Material& m) {
    out << "    material: E " << mpaOf(m.youngs_modulus_pa) << ", Poisson ratio " << num(m.poisson_ratio) << "\n";
}

void femoral(std::ostream& out, const FemoralComponent& c) {
    out << "Femoral component: ";
    if (c.builtin) {
        const FemoralComponentParams& p = *c.builtin;
        out << "built-in\n    sagittal: posterior radius " << mmOf(p.posterior_radius) << ", distal radius "
            << mmOf(p.distal_radius) << ", distal-posterior transition " << degOf(p.distal_posterior_transition)
            << ", posterior arc to " << degOf(p.posterior_arc_end) << ", flange height " << mmOf(p.flange_height)
            << "\n    trochlea: width " << mmOf(p.width) << ", sulcus angle " << degOf(p.sulcus_angle)
            << ", facet heights lateral " << mmOf(p.lateral_facet_height) << " / medial "
            << mmOf(p.medial_facet_height) << ", sulcus offset " << mmOf(p.sulcus_ml_offset)
            << "\n    condyles: at +/- " << mmOf(p.condyle_ml_offset) << ", coronal radius "
            << mmOf(p.condyle_coronal_radius) << ", notch " << mmOf(p.notch_width) << "; grid "
            << p.sagittal_divisions << " x " << p.ml_divisions << "\n";
    } else {
        meshSource(out, c.mesh);
        out << "\n    trochlear sulcus: "
            << (c.trochlear_sulcus_M.empty() ? std::string("not given")
                                             : std::to_string(c.trochlear_sulcus_M.size()) + " points")
            << "\n";
    }
    out << "    placement: varus/valgus " << degOf(c.placement.varus_valgus) << ", internal/external "
        << degOf(c.placement.internal_external) << ", offset " << mmOf(c.placement.offset) << "\n";
    material(out, c.material);
}

void tibial(std::ostream& out, const TibialInsert& c) {
    out << "Tibial insert: ";
    if (c.builtin) {
        const TibialInsertParams& p = *c.builtin;
        out << "built-in: compartments at +/- " << mmOf(p.compartment_ml_offset) << ", dish radii sagittal "
            << mmOf(p.sagittal_dish_radius) << " / coronal " << mmOf(p.coronal_dish_radius) << ", width "
            << mmOf(p.width) << ", depth " << mmOf(p.depth) << ", divisions " << p.divisions << "\n";
    } else {
        meshSource(out, c.mesh);
        out << "\n";
    }
    out << "    placement: varus/valgus " << degOf(c.placement.varus_valgus) << ", posterior slope "
        << degOf(c.placement.posterior_slope) << "\n";
    material(out, c.material);
}

void patellar(std::ostream& out, const PatellarButton& c) {
    out << "Patellar button: ";
    if (c.builtin) {
        const DomeButtonParams& p = *c.builtin;
        out << "built-in dome: base diameter " << mmOf(p.base_diameter) << ", dome height " << mmOf(p.dome_height)
            << ", base thickness " << mmOf(p.base_thickness) << ", sphere radius " << mmOf(p.sphereRadius())
            << ", divisions " << p.divisions << "\n";
    } else {
        meshSource(out, c.mesh);
        out << " (sphere fitted to its articular surface)\n";
    }
    const PatellarPlacement& pl = c.placement;
    out << "    placement: base centre " << mmOf(c.p_B_base_centre) << ", thickness " << mmOf(pl.thickness)
        << ", superior/inferior " << mmOf(pl.superior_inferior) << ", medial/lateral " << mmOf(pl.medial_lateral)
        << ", tilt " << degOf(pl.tilt) << ", spin " << degOf(pl.spin) << ", flexion " << degOf(pl.flexion) << "\n";
    material(out, c.material);
}

void tibiaPath(std::ostream& out, const TibiaPath& p) {
    if (p.kind == TibiaPath::Kind::Axis) {
        out << "Tibia path: flexion about femoral Z through " << mmOf(p.p_F_axis) << "; tibial origin at "
            << mmOf(p.p_FT_at_zero) << " at 0 deg\n";
        return;
    }
    out << "Tibia path: table of " << p.rows.size() << " rows, flexion " << num(toDeg(p.rows.front().flexion))
        << " to " << degOf(p.rows.back().flexion) << ", linearly interpolated\n";
}

void quadriceps(std::ostream& out, const QuadricepsLoad& q) {
    out << "Quadriceps: " << num(q.force_N) << " N, inserted at " << mmOf(q.p_P_insertion) << " on the patella, ";
    if (q.line == QuadricepsLoad::Line::TowardFemurPoint)
        out << "pulling toward femoral point " << mmOf(q.p_F_origin) << "\n";
    else
        out << "pulling along fixed direction " << vec(q.direction_F) << " (femur frame)\n";
    if (q.wrap)
        out << "    wraps over a cylinder: centre " << mmOf(q.wrap_centre_F) << ", axis " << vec(q.wrap_axis_F)
            << ", radius " << mmOf(q.wrap_radius) << "\n";
}

std::string pathText(const std::vector<PathPoint>& path) {
    std::string s;
    for (std::size_t i = 0; i < path.size(); ++i)
        s += (i ? " -> " : "") + std::string(bodyName(path[i].body)) + " " + vec(path[i].station_B * 1e3);
    return s + " mm";
}

void bundle(std::ostream& out, const BundleDescription& b) {
    out << "    " << b.name << ": ";
    if (b.law == BundleDescription::Law::Blankevoort)
        out << "Blankevoort, k " << num(b.stiffness) << " N/strain, transition strain " << num(b.transition_strain)
            << ", damping " << num(b.damping) << " N s";
    else
        out << "spring-damper, k " << num(b.stiffness * 1e-3) << " N/mm, damping " << num(b.damping * 1e-3)
            << " N s/mm";
    if (b.slack_length_m)
        out << ", slack length " << mmOf(*b.slack_length_m);
    else if (b.reference_strain)
        out << ", reference strain " << num(*b.reference_strain);
    out << "\n      path: " << pathText(b.path) << "\n";
}

void ligaments(std::ostream& out, const std::vector<BundleDescription>& bundles) {
    out << "Ligaments: " << bundles.size() << (bundles.size() == 1 ? " bundle" : " bundles") << "\n";
    std::vector<std::string> groups;  // in order of first appearance
    for (const auto& b : bundles)
        if (std::find(groups.begin(), groups.end(), b.group) == groups.end()) groups.push_back(b.group);
    for (const auto& g : groups) {
        std::size_t n = 0;
        for (const auto& b : bundles) n += b.group == g;
        out << "  " << g << " (" << n << (n == 1 ? " bundle" : " bundles") << ")\n";
        for (const auto& b : bundles)
            if (b.group == g) bundle(out, b);
    }
}

void importSummary(std::ostream& out, const ModelDescription& m) {
    if (m.import_summary.empty()) return;
    out << "Imported:\n";
    for (const auto& line : m.import_summary) out << "  " << line << "\n";
}

void contactSurface(std::ostream& out, const char* role, const ContactSurfaceDescription& s) {
    out << "    " << role << ": " << s.name << " on the " << bodyName(s.body) << ", " << s.triangles
        << " triangles, E " << mpaOf(s.material.youngs_modulus_pa) << ", Poisson ratio " << num(s.material.poisson_ratio)
        << ", thickness " << mmOf(s.thickness) << "\n      ";
    meshSource(out, s.mesh);
    out << "\n";
}

void contactPairs(std::ostream& out, const std::vector<ContactPairDescription>& pairs) {
    if (pairs.empty()) return;
    out << "Contact pairs in the OpenSim model (elastic foundation; the femur-tibia pair became tf_contact, the PF "
           "pair is replaced by the sphere-to-mesh contact): " << pairs.size() << "\n";
    for (const auto& p : pairs) {
        out << "  " << p.name << ": " << (p.nonlinear ? "nonlinear" : "linear") << ", "
            << (p.lumped ? "lumped" : "not lumped") << ", proximity " << mmOf(p.min_proximity) << " to "
            << mmOf(p.max_proximity) << "\n";
        contactSurface(out, "casting", p.casting);
        contactSurface(out, "target", p.target);
    }
}

void muscles(std::ostream& out, const ModelDescription& m) {
    const std::vector<MuscleDescription>& muscles = m.muscles;
    if (muscles.empty()) return;
    const MuscleLineOfAction& line = m.muscle_line_of_action;
    out << "Muscles (Hill-type, the squat's quadriceps): " << muscles.size() << "; force law "
        << (m.muscle_force_law == ModelDescription::MuscleForceLaw::Thelen2003 ? "Thelen 2003 curves"
                                                                               : "f_L f_V = 1 (F = a F_max)")
        << "; line of action "
        << (line.kind == MuscleLineOfAction::Kind::Qtax          ? "QTAx " + num(units::toDeg(line.qtax)) + " deg"
            : line.kind == MuscleLineOfAction::Kind::TowardPoint ? "toward " + mmOf(line.point_F)
                                                                 : std::string("anatomy"))
        << "\n";
    for (const auto& mu : muscles)
        out << "  " << mu.name << " (" << mu.type << "): F_max " << num(mu.max_isometric_force)
            << " N, optimal fibre " << mmOf(mu.optimal_fiber_length) << ", tendon slack "
            << mmOf(mu.tendon_slack_length) << ", pennation " << degOf(mu.pennation_angle_at_optimal) << ", "
            << mu.path.size() << " path points"
            << (mu.wrap_cylinder ? ", wraps over a cylinder of radius " + mmOf(mu.wrap_cylinder->radius) : "") << "\n";
}

void wrapSurfaces(std::ostream& out, const std::vector<WrapSurfaceDescription>& wraps) {
    if (wraps.empty()) return;
    out << "Wrap surfaces: " << wraps.size() << "\n";
    for (const auto& w : wraps) {
        out << "  " << w.name << " on the " << bodyName(w.body) << ": ";
        if (w.kind == WrapSurfaceDescription::Kind::Ellipsoid)
            out << "ellipsoid, radii " << mmOf(w.radii);
        else
            out << "cylinder, radius " << mmOf(w.radius) << ", length " << mmOf(w.length);
        out << ", at " << mmOf(w.X_BW.p()) << ", quadrant " << w.quadrant << "; used by " << w.used_by.size()
            << (w.used_by.size() == 1 ? " path" : " paths") << "\n";
    }
}

void importNotes(std::ostream& out, const std::vector<std::string>& notes) {
    if (notes.empty()) return;
    out << "Import notes (not understood, left out or changed): " << notes.size() << "\n";
    for (const auto& n : notes) out << "  - " << n << "\n";
}

}  // namespace

std::string summarizeModel(const ModelDescription& m) {
    std::ostringstream out;
    out << "Model: " << m.name << "\n";
    if (!m.source_file.empty()) out << "File: " << m.source_file << "\n";
    importSummary(out, m);
    out << "Side: " << (m.side == Side::Right ? "right" : "left") << "\n";
    out << "Gravity: " << vec(m.gravity_F * units::kMToMm) << " mm/s^2 (femur frame)\n";
    out << "Bodies:\n  femur: fixed to ground\n";
    landmarks(out, m.landmarksOf(BodyId::Femur));
    body(out, "tibia", m.tibia, m.landmarksOf(BodyId::Tibia));
    body(out, "patella", m.patella, m.landmarksOf(BodyId::Patella));
    tibiaPath(out, m.tibia_path);
    const PatellaPose& p = m.patella_initial;
    out << "Reference pose: tibial flexion " << degOf(m.reference_flexion) << "; patella flexion "
        << degOf(p.flexion) << ", spin " << degOf(p.spin) << ", tilt " << degOf(p.tilt) << ", at " << mmOf(p.p_FP)
        << "\n";
    femoral(out, m.femoral_component);
    tibial(out, m.tibial_insert);
    patellar(out, m.patellar_button);
    const double e_star = effectiveModulus(m.femoral_component.material, m.patellar_button.material);
    if (m.pf_contact.model == PfContactModel::Model::Separator) {
        const CartilageSeparatorModel& s = m.pf_contact.separator;
        out << "PF contact: cartilage separator, "
            << (s.source == CartilageSeparatorModel::Points::FemoralComponent
                    ? std::string("points: the femoral component's vertices")
                    : std::to_string(s.points.size()) + " points")
            << ", F = k (clearance - gap)^n per point: clearance " << num(units::toMm(s.clearance)) << " mm, k "
            << num(s.stiffness * std::pow(1e-3, s.exponent)) << " N/mm^n, n " << num(s.exponent) << ", damping "
            << num(s.damping) << " s/m; patellar sphere "
            << (s.sphere_radius ? "radius " + num(units::toMm(*s.sphere_radius)) + " mm at " + mmOf(*s.sphere_centre_P)
                                : std::string("the button's")) << "\n";
    } else if (m.pf_contact.model == PfContactModel::Model::Mesh) {
        const PfContactModel& c = m.pf_contact;
        out << "PF contact: elastic foundation, button mesh (casting) on the femoral component (rigid), the "
            << "button's layer E " << mpaOf(m.patellar_button.material.youngs_modulus_pa) << ", Poisson ratio "
            << num(m.patellar_button.material.poisson_ratio) << ", thickness "
            << (c.layer_thickness > 0 ? mmOf(c.layer_thickness)
                                      : std::string("the button mesh's extent along its cap axis"))
            << ", " << (c.nonlinear ? "nonlinear" : "linear") << " law, depths 0 to " << mmOf(c.max_proximity)
            << ", Hunt-Crossley c_H " << num(c.hunt_crossley_damping) << " s/m\n";
    } else
    out << "PF contact: Hertz sphere-to-mesh ("
        << (m.pf_contact.distributed_pressure ? "distributed pressure" : "one force per contact region")
        << "), E* " << mpaOf(e_star) << " (femoral component vs button), "
        << "Hunt-Crossley c_H " << num(m.pf_contact.hunt_crossley_damping) << " s/m, "
        << (m.pf_contact.use_mesh_curvature ? "with" : "without") << " the femoral surface's curvature\n";
    quadriceps(out, m.quadriceps);
    ligaments(out, m.bundles);
    if (m.mpfl_graft) {
        const MpflGraftDescription& g = *m.mpfl_graft;
        const bool sd = g.law == BundleDescription::Law::SpringDamper;
        out << "MPFL graft (replaces the MPFL in runs): femur " << mmOf(g.p_F_femur) << " to the patella "
            << (g.p_P_patella ? mmOf(*g.p_P_patella) : g.attachment + " third of the medial edge") << ", "
            << (sd ? "spring-damper " + num(g.stiffness * 1e-3) + " N/mm"
                   : "Blankevoort " + num(g.stiffness) + " N per unit strain")
            << ", fixed at " << num(units::toDeg(g.fixation_flexion)) << " deg with " << num(g.pretension_N)
            << " N\n";
    }
    muscles(out, m);
    wrapSurfaces(out, m.wrap_surfaces);
    contactPairs(out, m.contact_pairs);
    if (m.tf_contact) {
        const TfContactModel& tf = *m.tf_contact;
        out << "TF contact: elastic foundation femoral component vs tibial insert, E " << mpaOf(tf.youngs_modulus_pa)
            << ", Poisson ratio " << num(tf.poisson_ratio) << ", layers " << mmOf(tf.femoral_thickness) << " + "
            << mmOf(tf.insert_thickness) << ", proximity " << mmOf(tf.min_proximity) << " to "
            << mmOf(tf.max_proximity) << ", " << (tf.nonlinear ? "nonlinear" : "linear") << ", Hunt-Crossley c_H "
            << num(tf.hunt_crossley_damping) << " s/m\n";
    } else {
        out << "TF contact: none (the tibia can only be prescribed)\n";
    }
    const SweepActivity& s = m.sweep;
    const ActivitySettings& a = m.activity;
    out << "Activity: " << a.type << ", flexion " << num(toDeg(s.flexion_from)) << " to " << degOf(s.flexion_to);
    if (a.type == "sweep")
        out << " in steps of " << degOf(s.flexion_step) << ", tibia " << (a.tibia_free ? "free" : "prescribed");
    else
        out << " at " << num(toDeg(a.speed)) << " deg/s, sampled every " << num(a.sample_interval) << " s, "
            << (a.integrator_given || (a.type != "seated-extension" && a.type != "squat") ? a.integrator
                                                                                          : std::string("bdf2"))
            << " at accuracy "
            << (a.accuracy_given ? num(a.accuracy) : std::string("its default (3e-4 for bdf2 and cpodes, else 1e-3)"));
    out << "\n";
    importNotes(out, m.import_notes);
    return out.str();
}

}  // namespace trochlea
