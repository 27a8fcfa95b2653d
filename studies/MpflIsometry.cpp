#include "studies/MpflIsometry.h"

#include "engine/Error.h"
#include "engine/Units.h"
#include "knee/KneeCoordinates.h"
#include "knee/KneeModel.h"
#include "knee/QuasiStaticSweep.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace trochlea {

using SimTK::Transform;
using SimTK::UnitVec3;

ModelDescription withoutMpfl(const ModelDescription& model) {
    ModelDescription d = model;
    d.bundles.erase(std::remove_if(d.bundles.begin(), d.bundles.end(),
                                   [](const BundleDescription& b) { return b.group == "MPFL"; }),
                    d.bundles.end());
    return d;
}

PatellaTrack trackPatella(const ModelDescription& model, const SweepActivity& sweep, TrackingKnee which) {
    KneeModel knee(which == TrackingKnee::MpflDeficient ? withoutMpfl(model) : model);
    QuasiStaticSweep activity(sweep, false);
    const ActivityResult result = activity.run(knee);
    if (!result.ok) throw SolveError("tracking the patella for the isometry map: " + result.failure);
    const CsvTable& t = result.table;
    const auto flex = t.column("flexion_deg");
    const auto pf = t.column("patella_flexion_deg"), spin = t.column("patella_spin_deg"),
               tilt = t.column("patella_tilt_deg"), shift = t.column("patella_shift_mm"),
               ap = t.column("patella_ap_mm"), si = t.column("patella_si_mm");
    const Side side = model.side;
    PatellaTrack track;
    for (std::size_t k = 0; k < flex.size(); ++k) {
        PatellaPose p;
        p.flexion = units::deg(pf[k]);
        p.spin = units::deg(spin[k]);
        p.tilt = units::deg(tilt[k]);
        const double z = side == Side::Right ? shift[k] : -shift[k];
        p.p_FP = Vec3(units::mm(ap[k]), units::mm(si[k]), units::mm(z));
        track.flexion.push_back(units::deg(flex[k]));
        track.q.push_back(patellaPoseToQ(p, side));
        track.X_FP.push_back(bushingTransform(track.q.back()));
    }
    track.table = result.table;
    track.button_centre_P = knee.implants().button_sphere_P.centre;
    return track;
}

double trackedLengthAt(const PatellaTrack& track, const Vec3& p_F, const Vec3& p_P, double flexion) {
    const auto& f = track.flexion;
    if (f.empty() || flexion < f.front() - 1e-9 || flexion > f.back() + 1e-9)
        throw InputError("fixation angle " + std::to_string(units::toDeg(flexion)) +
                         " deg is outside the tracked flexion range");
    auto len = [&](std::size_t k) { return (track.X_FP[k] * p_P - p_F).norm(); };
    const std::size_t hi = std::lower_bound(f.begin(), f.end(), flexion - 1e-9) - f.begin();
    if (hi >= f.size()) return len(f.size() - 1);
    if (std::abs(f[hi] - flexion) <= 1e-9 || hi == 0) return len(hi);
    const double s = (flexion - f[hi - 1]) / (f[hi] - f[hi - 1]);
    return (1 - s) * len(hi - 1) + s * len(hi);
}

std::vector<double> buttonCentreShift(const PatellaTrack& track, Side side) {
    std::vector<double> z;
    for (const Transform& X : track.X_FP) z.push_back(lateralOf(X * track.button_centre_P, side));
    return z;
}

namespace {
const Vec3& landmark(const ModelDescription& m, BodyId body, const std::string& name) {
    const auto& lm = m.landmarksOf(body);
    const auto it = lm.find(name);
    if (it == lm.end())
        throw InputError(m.source_file, 0, std::string("bodies.") + bodyName(body) + ".landmarks." + name,
                         "the MPFL isometry map needs this landmark");
    return it->second;
}
}  // namespace

FixationPlane fixationPlaneOf(const ModelDescription& m) {
    const Vec3 S = landmark(m, BodyId::Femur, "schoettle_point");
    const Vec3 E = landmark(m, BodyId::Femur, "medial_epicondyle");
    const Vec3 A = landmark(m, BodyId::Femur, "adductor_tubercle");
    const Vec3 medial(0, 0, m.side == Side::Right ? -1 : 1);
    const Vec3 ridge = A - E;
    if (ridge.norm() < 1e-6)
        throw InputError(m.source_file, 0, "bodies.femur.landmarks.adductor_tubercle",
                         "coincides with the medial epicondyle: no ridge direction for the fixation plane");
    const UnitVec3 r(ridge);
    const Vec3 n = medial - dot(medial, r) * r;
    if (n.norm() < 1e-3)
        throw InputError(m.source_file, 0, "bodies.femur.landmarks.adductor_tubercle",
                         "the medial ridge runs medial-lateral: no plane tangent to the medial femur");
    FixationPlane p;
    p.origin_F = S;
    p.normal_F = UnitVec3(n);
    const Vec3 Y(0, 1, 0), X(1, 0, 0);
    const Vec3 prox = Y - dot(Y, p.normal_F) * p.normal_F;
    p.proximal_F = UnitVec3(prox);
    const Vec3 ant = X - dot(X, p.normal_F) * p.normal_F - dot(X, p.proximal_F) * p.proximal_F;
    p.anterior_F = UnitVec3(ant);
    return p;
}

std::vector<PatellarAttachment> medialEdgeThirds(const ModelDescription& m) {
    const Vec3 M = landmark(m, BodyId::Patella, "medial_edge");
    const Vec3 Sp = landmark(m, BodyId::Patella, "superior_pole");
    const Vec3 Ip = landmark(m, BodyId::Patella, "inferior_pole");
    const Vec3 third = (Sp - Ip) / 3.0;
    return {{"proximal", M + third}, {"central", M}, {"distal", M - third}};
}

IsometryMap computeIsometryMap(const PatellaTrack& track, const FixationPlane& plane,
                               const std::vector<PatellarAttachment>& attachments, const IsometryGridSpec& grid,
                               bool parallel) {
    if (grid.n < 1) throw InputError("--grid: expected at least 1 point per side");
    if (!(grid.spacing_m > 0)) throw InputError("--spacing: expected a spacing > 0 mm");
    if (track.X_FP.empty()) throw InputError("the patella track is empty");
    trackedLengthAt(track, plane.origin_F, Vec3(0), grid.fixation_flexion);  // throws outside the range

    IsometryMap map;
    map.plane = plane;
    map.attachments = attachments;
    map.grid = grid;
    const int n = grid.n;
    for (int i = 0; i < n; ++i) map.offsets_m.push_back((i - 0.5 * (n - 1)) * grid.spacing_m);

    // Attachment positions in the femur frame per angle, once.
    const std::size_t nA = attachments.size(), nT = track.X_FP.size();
    std::vector<Vec3> p_F_att(nA * nT);
    for (std::size_t a = 0; a < nA; ++a) {
        for (std::size_t k = 0; k < nT; ++k) p_F_att[a * nT + k] = track.X_FP[k] * attachments[a].p_P;
    }

    map.cells.resize(nA * n * n);
    auto computeCell = [&](std::size_t idx) {
        IsometryCell& c = map.cells[idx];
        const std::size_t a = idx / (n * n);
        c.attachment = static_cast<int>(a);
        c.j = static_cast<int>((idx / n) % n);
        c.i = static_cast<int>(idx % n);
        c.anterior_m = map.offsets_m[c.i];
        c.proximal_m = map.offsets_m[c.j];
        c.p_F = plane.pointAt(c.anterior_m, c.proximal_m);
        c.length_at_fixation_m = trackedLengthAt(track, c.p_F, map.attachments[a].p_P, grid.fixation_flexion);
        double lo = INFINITY, hi = -INFINITY, ss = 0;
        const Vec3* q = &p_F_att[a * nT];
        for (std::size_t k = 0; k < nT; ++k) {
            const double l = (q[k] - c.p_F).norm();
            lo = std::min(lo, l);
            hi = std::max(hi, l);
            const double d = l - c.length_at_fixation_m;
            ss += d * d;
        }
        c.length_min_m = lo;
        c.length_max_m = hi;
        c.range_m = hi - lo;
        c.score_m = std::sqrt(ss / nT);
    };
    if (parallel) {
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, map.cells.size(), 16),
                          [&](const tbb::blocked_range<std::size_t>& r) {
                              for (std::size_t idx = r.begin(); idx != r.end(); ++idx) computeCell(idx);
                          });
    } else {
        for (std::size_t idx = 0; idx < map.cells.size(); ++idx) computeCell(idx);
    }

    map.best.assign(nA, -1);
    map.bestOverall = 0;
    for (std::size_t idx = 0; idx < map.cells.size(); ++idx) {
        const int a = map.cells[idx].attachment;
        if (map.best[a] < 0 || map.cells[idx].score_m < map.cells[map.best[a]].score_m) map.best[a] = int(idx);
        if (map.cells[idx].score_m < map.cells[map.bestOverall].score_m) map.bestOverall = int(idx);
    }
    return map;
}

}  // namespace trochlea
