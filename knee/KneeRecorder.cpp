#include "knee/KneeRecorder.h"

#include "engine/Units.h"
#include "forces/BundleSetForce.h"
#include "knee/BisectOffset.h"
#include "knee/KneeCoordinates.h"
#include "trochlea_git_hash.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace trochlea {

using namespace units;
using SimTK::Vec3;

namespace {
const char* kPatellarTendonGroup = "patellar_tendon";
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

KneeRecorder::KneeRecorder(const KneeModel& knee, bool dynamic, bool tfContact)
    : KneeRecorder(knee, dynamic, KneeRecorderOptions{}, tfContact) {}

KneeRecorder::KneeRecorder(const KneeModel& knee, bool dynamic, KneeRecorderOptions options, bool tfContact)
    : dynamic_(dynamic), tf_(tfContact && knee.tfContact()), pfMesh_(knee.pfMeshContact() != nullptr), rim_(knee.implants().button_cap_half_angle),
      options_(std::move(options)) {
    if (dynamic_) columns_.push_back("time_s");
    const std::vector<std::string> base = {"flexion_deg",
                "tibia_adduction_deg",
                "tibia_internal_rotation_deg",
                "tibia_x_mm",
                "tibia_y_mm",
                "tibia_z_mm",
                "patella_flexion_deg",
                "patella_spin_deg",
                "patella_tilt_deg",
                "patella_shift_mm",
                "patella_ap_mm",
                "patella_si_mm",
                "boi",
                "pf_contact_total_N",
                "pf_contact_medial_N",
                "pf_contact_lateral_N",
                "pf_contact_regions",
                "pf_contact_x_mm",
                "pf_contact_y_mm",
                "pf_contact_z_mm",
                "pf_contact_max_depth_mm",
                "pf_contact_rim_angle_deg",
                "quadriceps_force_N",
                "quadriceps_wrapping",
                "patellar_tendon_force_N",
                "pt_quad_ratio"};
    columns_.insert(columns_.end(), base.begin(), base.end());
    if (pfMesh_)
        for (const char* c : {"pf_contact_area_mm2", "pf_max_pressure_MPa"}) columns_.push_back(c);
    if (tf_)
        for (const char* c : {"tf_contact_total_N", "tf_contact_medial_N", "tf_contact_lateral_N",
                              "tf_medial_cop_x_mm", "tf_medial_cop_z_mm", "tf_lateral_cop_x_mm", "tf_lateral_cop_z_mm",
                              "tf_contact_area_mm2", "tf_max_pressure_MPa"})
            columns_.push_back(c);
    for (const BundleForce* b : knee.bundles()) {
        columns_.push_back(b->name() + "_length_mm");
        columns_.push_back(b->name() + "_strain");
        columns_.push_back(b->name() + "_force_N");
    }
    for (const char* c : {"eq_residual_force_N", "eq_residual_moment_Nmm", "eq_iterations", "eq_converged"})
        columns_.push_back(c);
    if (options_.muscles)
        for (const HillMuscle* m : knee.muscles())
            for (const char* c : {"_activation", "_fibre_length_mm", "_force_N", "_moment_arm_mm"})
                columns_.push_back(m->name() + c);
    if (options_.body_weight_N > 0) {
        columns_.push_back("pf_contact_total_BW");
        if (tf_) columns_.push_back("tf_contact_total_BW");
    }
    columns_.insert(columns_.end(), options_.extra_columns.begin(), options_.extra_columns.end());
}

CsvTable KneeRecorder::makeTable(const std::string& activity) const {
    CsvTable t(columns_);
    t.addComment(std::string("trochlea ") + TROCHLEA_VERSION + " (git " + TROCHLEA_GIT_HASH + "), activity " +
                 activity);
    t.addComment("units: lengths mm, angles deg, forces N, moments N mm; strain and BOI dimensionless");
    t.addComment("frames: femur frame = ground, X anterior, Y superior, Z lateral (right knee; a left knee mirrors Z)");
    t.addComment("tibia: Grood-Suntay flexion (+ flexion), adduction (+ varus), internal rotation (+ internal); "
                 "tibia_x/y/z = tibial origin in the femur frame");
    t.addComment("patella: body-fixed Z-X-Y relative to the femur: flexion (+ flexion), spin (+ lateral: distal pole "
                 "moves laterally), tilt (+ lateral: lateral facet moves posteriorly); shift = medial-lateral "
                 "position of the patellar origin (+ lateral), ap = X, si = Y, in the femur frame");
    t.addComment("boi: fraction of the patellar width (medial_edge..lateral_edge landmarks) lateral to the sulcus "
                 "point nearest the contact; 0.5 centred");
    t.addComment("pf_contact_x/y/z: centre of the PF contact force in the femur frame; medial/lateral by the side of "
                 "the patellar XY plane each contact region lies on");
    t.addComment("pt_quad_ratio = patellar_tendon_force_N / quadriceps_force_N");
    t.addComment("pf_contact_rim_angle_deg: largest angle of a contact point from the button's axis, seen from its "
                 "sphere centre; the button's rim is at " + std::to_string(toDeg(rim_)) +
                 " deg (beyond it: edge loading, modelled as the sphere continued)");
    if (pfMesh_)
        t.addComment("pf_contact (model: mesh): elastic-foundation load (sum of pressure x area, elastic part) of the "
                     "button mesh on the femoral component; medial/lateral by the side of the patellar XY plane "
                     "each triangle lies on; pf_contact_regions: loaded compartments; pf_contact_x/y/z: centre of "
                     "pressure; max_depth: deepest ray");
    if (tf_)
        t.addComment("tf_contact: elastic-foundation load (sum of pressure x area) on the tibial insert, medial and "
                     "lateral by the sign of z in the tibia frame; tf_*_cop_x/z: centres of pressure in the tibia "
                     "frame");
    if (dynamic_)
        t.addComment("time_s: simulated time from the starting equilibrium; eq_* columns: the starting "
                     "equilibrium's solve, in the first row (time 0) only");
    t.addComment("NaN: not applicable in that row (a centre of pressure or rim angle without contact, pt_quad_ratio "
                 "without quadriceps force, eq_* columns of rows that are not an equilibrium solve)");
    if (options_.muscles)
        t.addComment("<muscle>_moment_arm_mm: moment about the knee's flexion axis (femoral Z through the tibial "
                     "path's axis point) of the bundle's pull on the patella per unit tension (r x f), extension "
                     "positive; <muscle>_force_N along the tendon");
    return t;
}

std::vector<double> KneeRecorder::sample(KneeModel& knee, const EquilibriumReport& eq) const {
    const ModelDescription& d = knee.description();
    knee.system().realize(knee.state(), SimTK::Stage::Dynamics);
    const SimTK::State& s = knee.state();
    std::vector<double> row;
    row.reserve(columns_.size());
    if (dynamic_) row.push_back(s.getTime());

    const TibiaPose tp = knee.tibiaPose();
    // Flexion is the prescribed input: written rounded to 1e-9 deg so that 30 deg does not read 29.999999999999996.
    row.insert(row.end(), {std::round(toDeg(tp.flexion) * 1e9) / 1e9, toDeg(tp.adduction), toDeg(tp.internal_rotation), toMm(tp.p_FT[0]),
                           toMm(tp.p_FT[1]), toMm(tp.p_FT[2])});
    const PatellaPose pp = knee.patellaPose();
    row.insert(row.end(), {toDeg(pp.flexion), toDeg(pp.spin), toDeg(pp.tilt), toMm(lateralOf(pp.p_FP, d.side)),
                           toMm(pp.p_FP[0]), toMm(pp.p_FP[1])});

    const PfContactResult pf = knee.evaluatePfContact(s);
    const SimTK::Transform& X_FP = knee.matter().getMobilizedBody(knee.patellaIndex()).getBodyTransform(s);
    const auto& lm = d.landmarksOf(BodyId::Patella);
    const Vec3 level = pf.regions.empty() ? X_FP * knee.implants().button_sphere_P.centre : pf.centre_of_force_G;
    const double boi = bisectOffsetIndex(X_FP * lm.at("medial_edge"), X_FP * lm.at("lateral_edge"),
                                         knee.implants().sulcus_F, level, d.side);
    row.push_back(boi);

    double maxDepth = 0;
    for (const auto& r : pf.regions) maxDepth = std::max(maxDepth, r.depth);
    const bool any = !pf.regions.empty();
    // Largest angle of a contact point from the button's cap axis, seen from the sphere centre.
    double rim = any ? 0.0 : kNaN;
    const Vec3 c_G = X_FP * knee.implants().button_sphere_P.centre;
    const Vec3 axis_G = X_FP.R() * knee.implants().button_cap_axis_P;
    for (const auto& r : pf.regions) {
        const Vec3 d = r.point_G - c_G;
        if (d.norm() > 0) rim = std::max(rim, std::acos(std::clamp(SimTK::dot(d, axis_G) / d.norm(), -1.0, 1.0)));
    }
    row.insert(row.end(), {pf.total_N, pf.medial_N, pf.lateral_N, double(pf.regions.size()),
                           any ? toMm(pf.centre_of_force_G[0]) : kNaN, any ? toMm(pf.centre_of_force_G[1]) : kNaN,
                           any ? toMm(pf.centre_of_force_G[2]) : kNaN, toMm(maxDepth), any ? toDeg(rim) : kNaN});

    const double fq = knee.quadricepsForce();
    // Every bundle's measures, taken once: the tendon's force here, the bundle columns below.
    const std::vector<BundleForce::Measures> bundles = measureBundles(knee.matter(), s, knee.bundles());
    double fpt = 0;  // patellarTendonForce's sum, in the same order
    for (std::size_t i = 0; i < bundles.size(); ++i)
        if (knee.bundles()[i]->group() == kPatellarTendonGroup) fpt += bundles[i].tension_N;
    row.insert(row.end(), {fq, knee.quadriceps().isWrapping(s) ? 1.0 : 0.0, fpt, fq > 0 ? fpt / fq : kNaN});
    if (pfMesh_) {  // the PF evaluation above left its result in the force
        const EfContactResult& last = knee.pfMeshContact()->lastResult();
        row.insert(row.end(), {last.total.area * 1e6, last.total.max_pressure * 1e-6});
    }

    if (tf_) {
        const EfContactResult& tf = knee.tfContact()->evaluateInPlace(s);
        const SimTK::Transform& X_FT = knee.matter().getMobilizedBody(knee.tibiaIndex()).getBodyTransform(s);
        auto cop = [&](const EfCompartment& c, int axis) {
            return c.load_N > 0 ? toMm((~X_FT * c.centre_of_pressure)[axis]) : kNaN;
        };
        row.insert(row.end(), {tf.total.load_N, tf.medial.load_N, tf.lateral.load_N, cop(tf.medial, 0),
                               cop(tf.medial, 2), cop(tf.lateral, 0), cop(tf.lateral, 2), tf.total.area * 1e6,
                               tf.total.max_pressure * 1e-6});
    }
    for (const BundleForce::Measures& m : bundles) row.insert(row.end(), {toMm(m.length_m), m.strain, m.tension_N});

    if (eq.iterations < 0) row.insert(row.end(), {kNaN, kNaN, kNaN, kNaN});  // no equilibrium at this row
    else
        row.insert(row.end(), {eq.residual_force_N, eq.residual_moment_Nm * 1e3, double(eq.iterations),
                               eq.converged ? 1.0 : 0.0});
    if (options_.muscles) {
        const bool on = knee.musclesEnabled();
        const Vec3 extension_G = -knee.tibiaFlexionSign() * Vec3(0, 0, 1);  // femur = ground
        for (const HillMuscle* m : knee.muscles())
            row.insert(row.end(), {m->getActivation(s), toMm(m->calcFibreLength(s)), on ? m->calcTension(s) : 0.0,
                                   toMm(m->calcMomentArmAboutAxis(s, knee.patellaIndex(), d.tibia_path.p_F_axis,
                                                                  extension_G))});
    }
    if (options_.body_weight_N > 0) {
        row.push_back(pf.total_N / options_.body_weight_N);
        if (tf_) row.push_back(knee.tfContact()->evaluate(s).total.load_N / options_.body_weight_N);
    }
    if (options_.extra_values) {
        const std::vector<double> extra = options_.extra_values(knee);
        row.insert(row.end(), extra.begin(), extra.end());
    }
    return row;
}

double KneeRecorder::value(const std::vector<double>& row, const std::string& column) const {
    for (std::size_t i = 0; i < columns_.size() && i < row.size(); ++i)
        if (columns_[i] == column) return row[i];
    return kNaN;
}

}  // namespace trochlea
