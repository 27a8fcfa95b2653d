#include "knee/Squat.h"

#include "engine/Error.h"
#include "engine/Units.h"
#include "forces/MuscleSharing.h"
#include "knee/KneeEquilibrium.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>

namespace trochlea {

namespace {

// What the controller asks for at one state (recorded with each sample).
struct ControlRecord {
    double target_rad = 0, command_N = 0, shortfall_N = 0;
    bool feasible = true;
    std::vector<double> activations;  // one per muscle, in the knee's order
};

// The tracking controller as the muscles' activation law: a continuous function of time, flexion and flexion rate
// (and, through the bundles' capacities, of the pose), evaluated wherever the integrator evaluates the forces.
class SquatController : public MuscleActivationLaw {
public:
    SquatController(const KneeModel& knee, const SquatSettings& rig, ExtensionProfile profile,
                    std::vector<double> grid, std::vector<double> staticForce)
        : knee_(knee), kp_(rig.kp_N_per_rad), kd_(rig.kd_Ns_per_rad), profile_(profile), grid_(std::move(grid)),
          static_(std::move(staticForce)) {
        for (const HillMuscle* m : knee.muscles()) {
            weights_.push_back(m->maxIsometricForce() * m->optimalFibreLength());
            onPatella_.push_back(pullsOnPatella(knee, *m));
        }
    }

    // The quadriceps bundles are the muscles ending on the patella; the others (e.g. an imported model's hamstrings
    // or gastrocnemius) stay at activation 0.
    static bool pullsOnPatella(const KneeModel& knee, const HillMuscle& m) {
        return !m.path().stations().empty() && m.path().stations().back().first == knee.patellaIndex();
    }

    double staticForceAt(double flexion) const {  // grid_ ascending
        if (flexion <= grid_.front()) return static_.front();
        if (flexion >= grid_.back()) {  // beyond the table (a static solve failed): its last slope, not below 0
            if (grid_.size() < 2) return static_.back();
            const std::size_t k = grid_.size() - 1;
            const double slope = (static_[k] - static_[k - 1]) / (grid_[k] - grid_[k - 1]);
            return std::max(0.0, static_[k] + slope * (flexion - grid_[k]));
        }
        const auto it = std::upper_bound(grid_.begin(), grid_.end(), flexion);
        const std::size_t i = static_cast<std::size_t>(it - grid_.begin());
        const double w = (flexion - grid_[i - 1]) / (grid_[i] - grid_[i - 1]);
        return (1 - w) * static_[i - 1] + w * static_[i];
    }

    double calcActivation(const SimTK::State& s, const HillMuscle& muscle) const override {
        const std::vector<const HillMuscle*>& ms = knee_.muscles();
        const ControlRecord& r = evaluate(s);
        for (std::size_t i = 0; i < ms.size(); ++i)
            if (ms[i] == &muscle) return r.activations[i];
        return 0;
    }

    // The control at a state (Velocity stage). A pure function of (t, q, u): memoized on exactly those values,
    // since every muscle asks for its activation at each force evaluation.
    const ControlRecord& evaluate(const SimTK::State& s) const {
        if (memo_.valid && memo_.t == s.getTime() && sameVector(memo_.q, s.getQ()) && sameVector(memo_.u, s.getU()))
            return memo_.record;
        memo_.record = compute(s);
        memo_.t = s.getTime();
        memo_.q = s.getQ();
        memo_.u = s.getU();
        memo_.valid = true;
        return memo_.record;
    }

private:
    static bool sameVector(const SimTK::Vector& a, const SimTK::Vector& b) {
        if (a.size() != b.size()) return false;
        for (int i = 0; i < a.size(); ++i)
            if (a[i] != b[i]) return false;
        return true;
    }

    ControlRecord compute(const SimTK::State& s) const {
        ControlRecord r;
        const auto& tibia = knee_.matter().getMobilizedBody(knee_.tibiaIndex());
        const double sign = knee_.tibiaFlexionSign();
        const double flexion = sign * tibia.getOneQ(s, 0), rate = sign * tibia.getOneU(s, 0);
        const double t = s.getTime();
        r.target_rad = profile_.flexion(t);
        // The static force at the actual flexion (not the target's) cancels the load's growth with flexion, whose
        // slope (about 2,500 N/rad at 30 deg and 25,000 N/rad at ten times the load) would otherwise subtract from Kp
        // and, once larger, make the loop diverge: the loop's stiffness is then Kp at any load.
        r.command_N = std::max(0.0, staticForceAt(flexion) + kp_ * (flexion - r.target_rad) +
                                        kd_ * (rate - profile_.rate(t)));
        // Each bundle's active and passive tension at its current length and speed, projected on the quadriceps line.
        const SimTK::Vec3 u_Q = knee_.quadriceps().calcDirection_G(s);
        std::vector<double> capacity;
        double passive = 0;
        for (std::size_t i = 0; i < knee_.muscles().size(); ++i) {
            const HillMuscle* m = knee_.muscles()[i];
            if (!onPatella_[i]) {
                capacity.push_back(0);
                continue;
            }
            // The pull on the patella (insertion last), along the wrapped path.
            const SimTK::Vec3 u = m->path().calcEndDirection_G(knee_.matter(), s);
            const double c = std::max(0.0, SimTK::dot(u, u_Q));
            const double t0 = m->calcTensionAt(s, 0);
            capacity.push_back((m->calcTensionAt(s, 1) - t0) * c);
            passive += t0 * c;
        }
        const double needed = r.command_N - passive;
        r.activations.assign(capacity.size(), 0.0);
        if (needed > 0) {
            const MuscleSharingResult sh = shareMoment(weights_, capacity, needed);
            for (std::size_t i = 0; i < capacity.size(); ++i) r.activations[i] = std::clamp(sh.activations[i], 0.0, 1.0);
            r.feasible = sh.feasible;
            r.shortfall_N = sh.shortfall;
        }
        return r;
    }

    const KneeModel& knee_;
    double kp_, kd_;
    ExtensionProfile profile_;
    std::vector<double> grid_, static_, weights_;
    std::vector<bool> onPatella_;
    struct Memo {
        bool valid = false;
        double t = 0;
        SimTK::Vector q, u;
        ControlRecord record;
    };
    mutable Memo memo_;
};

}  // namespace

namespace {
SquatSettings rigOf(const ModelDescription& m) {
    SquatSettings s;
    static_cast<SquatRig&>(s) = m.activity.squat;
    return s;
}
}  // namespace

Squat::Squat(const ModelDescription& m) : Squat(m, rigOf(m)) {}

Squat::Squat(const ModelDescription& m, const SquatSettings& s) : squat_(s) {
    squat_.speed = m.activity.speed;
    if (m.activity.range_given && m.activity.type == name()) {
        squat_.from = m.sweep.flexion_from;
        squat_.to = m.sweep.flexion_to;
    }
    profile_.from = squat_.from;
    profile_.to = squat_.to;
    profile_.speed = squat_.speed;
    settings_.duration_s = profile_.duration();
    settings_.sample_interval_s = m.activity.sample_interval;
    settings_.stop_on_lift_off = m.activity.stop_on_lift_off;
    settings_.integrator = m.activity.integrator_given ? m.activity.integrator : Squat::kDefaultIntegrator;
    settings_.accuracy = m.activity.accuracy;
}

ActivityResult Squat::run(KneeModel& knee) {
    const ModelDescription& d = knee.description();
    if (!knee.tfContact())
        throw InputError(d.source_file, 0, "tf_contact",
                         "the squat needs tibiofemoral contact (a tf_contact section or an OpenSim contact pair)");
    if (std::none_of(knee.muscles().begin(), knee.muscles().end(),
                     [&](const HillMuscle* m) { return SquatController::pullsOnPatella(knee, *m); }))
        throw InputError(d.source_file, 0, "muscles",
                         "the squat needs the quadriceps as muscles ending on the patella (a muscles section)");
    if (!(squat_.body_weight_N > 0 && squat_.share > 0 && std::isfinite(squat_.ankleLoad_N())))
        throw InputError("squat: body weight and share must be positive and finite");

    std::shared_ptr<SquatController> controller;
    const double bw = squat_.body_weight_N;
    KneeRecorderOptions ro;
    ro.muscles = true;
    ro.body_weight_N = bw;
    ro.extra_columns = {"target_flexion_deg", "quadriceps_command_N", "sharing_feasible", "sharing_shortfall_N",
                        "ankle_load_N", "muscle_force_total_N"};
    ro.extra_values = [&controller](const KneeModel& k) {
        const double nan = std::numeric_limits<double>::quiet_NaN();
        double total = 0;
        if (k.musclesEnabled())
            for (const HillMuscle* m : k.muscles()) total += m->calcTension(k.state());
        const double load = k.ankleLoad().getMagnitude(k.state());
        if (!controller) return std::vector<double>{nan, nan, nan, nan, load, total};
        const ControlRecord& r = controller->evaluate(k.state());
        return std::vector<double>{units::toDeg(r.target_rad), r.command_N, r.feasible ? 1.0 : 0.0, r.shortfall_N,
                                   load, total};
    };
    const KneeRecorder recorder(knee, true, ro);
    ActivityResult result;
    result.table = recorder.makeTable(name());
    knee.setGravity(SimTK::Vec3(0));
    knee.enableMuscles(false);
    knee.setAnkleLoad(squat_.ankle_T, squat_.hip_F, squat_.ankleLoad_N());
    char buf[400];
    std::snprintf(buf, sizeof buf, "squat %.1f -> %.1f -> %.1f deg at %.1f deg/s (cosine speed ramps of %.2f s); "
                  "femur fixed, gravity off; ankle load %.1f N (%.2f x body weight %.1f N) at the tibia's (%.0f, %.0f, "
                  "%.0f) mm toward the hip at the femur's (%.0f, %.0f, %.0f) mm", units::toDeg(profile_.from),
                  units::toDeg(profile_.to), units::toDeg(profile_.from), units::toDeg(profile_.speed), profile_.ramp,
                  squat_.ankleLoad_N(), squat_.share, bw, units::toMm(squat_.ankle_T[0]), units::toMm(squat_.ankle_T[1]),
                  units::toMm(squat_.ankle_T[2]), units::toMm(squat_.hip_F[0]), units::toMm(squat_.hip_F[1]),
                  units::toMm(squat_.hip_F[2]));
    result.table.addComment(buf);
    const bool unity = !knee.muscles().empty() &&
                       knee.muscles().front()->options().curves == HillMuscleOptions::Curves::Unity;
    std::snprintf(buf, sizeof buf, "controller (continuous in time, flexion and rate): quadriceps force = static "
                  "force at the flexion + %.0f N/rad x error + %.0f N s/rad x rate error, shared among %zu Hill "
                  "bundles ending on the patella (%s, rigid tendon) by min sum F_max l_opt a^2; integrator %s, "
                  "accuracy %.0e", squat_.kp_N_per_rad,
                  squat_.kd_Ns_per_rad,
                  static_cast<std::size_t>(std::count_if(knee.muscles().begin(), knee.muscles().end(),
                                                         [&](const HillMuscle* m) {
                                                             return SquatController::pullsOnPatella(knee, *m);
                                                         })), unity ? "Kebbach's f_L f_V = 1" : "Thelen 2003",
                  settings_.integrator.c_str(), settings_.accuracy);
    result.table.addComment(buf);
    result.table.addComment("*_BW: force / body weight; muscle *_force_N along the tendon; quadriceps_force_N is the "
                            "single-line quadriceps (0 while the muscles act; the start's static force in row 0 is "
                            "quadriceps_command_N)");

    auto restore = [&] {
        knee.setMuscleActivationLaw(nullptr);
        knee.setAnkleLoad(squat_.ankle_T, squat_.hip_F, 0);
        knee.enableMuscles(false);
        knee.setGravity(d.gravity_F);
    };
    // The static single-line quadriceps force on a 1 deg grid, by continuation from the start.
    const KneeEquilibriumReport start = solveKneeEquilibriumAt(knee, profile_.from, true);
    if (!start.eq.converged) {
        result.table.addRow(recorder.sample(knee, start.eq));
        result.ok = false;
        result.failure = "the starting equilibrium (quadriceps force unknown) at " +
                         std::to_string(units::toDeg(profile_.from)) + " deg did not converge: " + start.eq.message;
        restore();
        return result;
    }
    const SimTK::State startState = knee.state();
    const StaticQuadricepsTable table = solveStaticQuadricepsTable(
        knee, start, profile_.from, profile_.to, units::deg(kTableStepDeg), [this] { return deadlinePassed(); });
    if (!table.stopped.empty()) result.table.addComment("controller: " + table.stopped);
    std::vector<double> grid, force;
    std::string every10 = "static single-line quadriceps force (deg: N):";
    for (std::size_t i = 0; i < table.flexion.size(); ++i) {
        const double a = table.flexion[i], f = table.force[i];
        grid.push_back(a);
        force.push_back(std::max(0.0, f));
        const double deg = units::toDeg(a);
        if (std::abs(deg - 10 * std::round(deg / 10)) < 1e-6) {
            std::snprintf(buf, sizeof buf, " %.0f: %.1f", deg, f);
            every10 += buf;
        }
    }
    result.table.addComment(every10);
    // Hand the load from the single line to the muscles (the controller sets their activations at t = 0).
    knee.setState(startState);
    knee.setQuadricepsForce(0);
    knee.enableMuscles(true);
    controller = std::make_shared<SquatController>(knee, squat_, profile_, grid, force);
    knee.setMuscleActivationLaw(controller);
    // The muscles' resultant does not lie exactly on the single line: re-solve the 11 free coordinates with the
    // muscles pulling (flexion held), so that the run starts at rest in equilibrium and does not set the lightly
    // damped patellar modes ringing (kHz, which the integrator would have to follow).
    knee.state().setTime(0);
    {
        KneeEquilibriumSolver handOver(knee, false);
        const KneeEquilibriumReport r = handOver.solve(knee.tibiaQ(), knee.patellaQ(), 0);
        std::snprintf(buf, sizeof buf, "start with the muscles: equilibrium of the 11 free coordinates %s (residual "
                      "%.2e N, %.2e N m, %d iterations)", r.eq.converged ? "converged" : "NOT converged",
                      r.eq.residual_force_N, r.eq.residual_moment_Nm, r.eq.iterations);
        result.table.addComment(buf);
        if (!r.eq.converged) {  // start from the single line's equilibrium instead (the muscles then settle)
            knee.setState(startState);
            knee.setQuadricepsForce(0);
            knee.enableMuscles(true);
        }
        knee.state().setTime(0);
    }
    DynamicRunSettings settings = settings_;
    settings.time_limit_passed = [this] { return deadlinePassed(); };
    integrateAndRecord(knee, recorder, settings, start.eq, result);
    knee.setMuscleActivationLaw(nullptr);

    const int it = result.table.columnIndex("time_s"), ifl = result.table.columnIndex("flexion_deg");
    const int ifs = result.table.columnIndex("sharing_feasible");
    double worst = 0;
    int infeasible = 0;
    for (const auto& row : result.table.rows()) {
        worst = std::max(worst, std::abs(row[ifl] - units::toDeg(profile_.flexion(row[it]))));
        if (row[ifs] == 0.0) ++infeasible;
    }
    std::snprintf(buf, sizeof buf, "tracking: largest |flexion - target| over the samples %.3f deg; sharing "
                  "infeasible (bundles at full activation, force short) at %d of %zu samples",
                  worst, infeasible, result.table.rows().size());
    result.table.addComment(buf);
    knee.setQuadricepsForce(d.quadriceps.force_N);
    restore();
    return result;
}

}  // namespace trochlea
