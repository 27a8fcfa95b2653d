#include "knee/Squat.h"

#include "engine/Error.h"
#include "engine/Units.h"
#include "engine/NaturalCubicSpline.h"
#include "forces/MuscleSharing.h"
#include "knee/KneeEquilibrium.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <functional>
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
// While a command is held (the static solves of the feedforward table) it shares that command instead.
class SquatController : public MuscleActivationLaw {
public:
    SquatController(const KneeModel& knee, const SquatSettings& rig, ExtensionProfile profile)
        : knee_(knee), kp_(rig.kp_N_per_rad), kd_(rig.kd_Ns_per_rad), profile_(profile) {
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

    // The static command (N) at each flexion (rad, ascending), interpolated by a natural cubic spline; ends the hold.
    void setFeedforward(const std::vector<double>& flexion, const std::vector<double>& command_N) {
        feedforward_ = NaturalCubicSpline(flexion, command_N);
        held_ = -1;
        memo_.valid = false;
    }
    // Shares command_N (>= 0) whatever the state, until setFeedforward.
    void holdCommand(double command_N) {
        held_ = command_N;
        memo_.valid = false;
    }

    double calcActivation(const SimTK::State& s, const HillMuscle& muscle) const override {
        const std::vector<const HillMuscle*>& ms = knee_.muscles();
        const ControlRecord& r = evaluate(s);
        for (std::size_t i = 0; i < ms.size(); ++i)
            if (ms[i] == &muscle) return r.activations[i];
        return 0;
    }

    // The control at a state (Velocity stage). A pure function of (t, q, u) and the held command: memoized on
    // exactly those values, since every muscle asks for its activation at each force evaluation.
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
        // The static command at the actual flexion (not the target's) cancels the load's growth with flexion, whose
        // slope (about 2,500 N/rad at 30 deg and 25,000 N/rad at ten times the load) would otherwise subtract from Kp
        // and, once larger, make the loop diverge: the loop's stiffness is then Kp at any load.
        const double feedforward = std::max(0.0, feedforward_.valueAt(flexion));
        r.command_N = held_ >= 0 ? held_
                                 : std::max(0.0, feedforward + kp_ * (flexion - r.target_rad) +
                                                     kd_ * (rate - profile_.rate(t)));
        // Each bundle's pull on the patella (insertion last, along the wrapped path) and its active and passive
        // tension at its current length and speed, projected on the bundles' resultant direction (sum F_max,i u_i).
        const std::size_t n = knee_.muscles().size();
        std::vector<SimTK::Vec3> u(n, SimTK::Vec3(0));
        SimTK::Vec3 resultant(0);
        for (std::size_t i = 0; i < n; ++i) {
            if (!onPatella_[i]) continue;
            const HillMuscle* m = knee_.muscles()[i];
            u[i] = m->path().calcEndDirection_G(knee_.matter(), s);
            resultant += m->maxIsometricForce() * u[i];
        }
        const SimTK::Vec3 u_R = resultant.normalize();
        std::vector<double> capacity(n, 0.0);
        double passive = 0;
        for (std::size_t i = 0; i < n; ++i) {
            if (!onPatella_[i]) continue;
            const HillMuscle* m = knee_.muscles()[i];
            const double c = std::max(0.0, SimTK::dot(u[i], u_R));
            const double t0 = m->calcTensionAt(s, 0);
            capacity[i] = (m->calcTensionAt(s, 1) - t0) * c;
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
    NaturalCubicSpline feedforward_;
    double held_ = 0;  // >= 0: the held command (N); < 0: the feedforward and feedback
    std::vector<double> weights_;
    std::vector<bool> onPatella_;
    struct Memo {
        bool valid = false;
        double t = 0;
        SimTK::Vector q, u;
        ControlRecord record;
    };
    mutable Memo memo_;
};

// The start and the feedforward table (Squat.h): the single line's static equilibrium at `from`, then the same
// with the muscles pulling (the controller sharing the unknown command among the bundles, flexion held, 12
// unknowns), so that the run starts at rest in equilibrium and does not set the lightly damped patellar modes ringing
// (kHz, which the integrator would have to follow); the muscles' resultant does not lie on the single line (nor,
// with a QTAx or a point set for the bundles, near it). Then the static command on a grid of step_rad by
// continuation from that start, with the same muscles and sharing as the run, so that the command that holds a
// flexion at rest is the one the controller gives there. Expects the rig set up (load, gravity off, muscles
// disabled); leaves the muscles enabled with the controller as their law and the knee at the last solution.
struct FeedforwardSolve {
    std::string failure;              // non-empty: a start did not converge (`failed` is its report)
    KneeEquilibriumReport failed, start;
    SimTK::State startState;
    std::vector<double> flexion, command_N;  // rad ascending, N
    std::vector<std::string> notes;   // for the table's header
};
FeedforwardSolve solveFeedforward(KneeModel& knee, const std::shared_ptr<SquatController>& controller,
                                  const ExtensionProfile& profile, double step_rad, const std::function<bool()>& stop) {
    FeedforwardSolve out;
    char buf[400];
    const KneeEquilibriumReport single = solveKneeEquilibriumAt(knee, profile.from, true);
    if (!single.eq.converged) {
        out.failed = single;
        out.failure = "the starting equilibrium (quadriceps force unknown) at " +
                      std::to_string(units::toDeg(profile.from)) + " deg did not converge: " + single.eq.message;
        return out;
    }
    knee.setQuadricepsForce(0);
    knee.enableMuscles(true);
    knee.setMuscleActivationLaw(controller);
    knee.state().setTime(0);
    KneeEquilibriumSolver solver(knee, true);
    solver.setUnknownForceApplier([&knee, &controller](double f) {
        controller->holdCommand(f);
        knee.state().invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
    });
    out.start = solver.solve(single.tibia_q, single.eq.q, single.quadriceps_force_N);
    const KneeEquilibriumReport& start = out.start;
    std::snprintf(buf, sizeof buf, "start with the muscles: static equilibrium (12 unknowns: 11 coordinates and the "
                  "command) %s (residual %.2e N, %.2e N m, %d iterations)", start.eq.converged ? "converged" :
                  "NOT converged", start.eq.residual_force_N, start.eq.residual_moment_Nm, start.eq.iterations);
    out.notes.push_back(buf);
    if (!start.eq.converged) {
        out.failed = start;
        out.failure = "the starting equilibrium with the muscles at " + std::to_string(units::toDeg(profile.from)) +
                      " deg did not converge: " + start.eq.message;
        return out;
    }
    out.startState = knee.state();
    // The table's accuracy: also converged when Newton's next correction is below 0.1 N of command (0.01 x_scale;
    // 0.01 mm, 1e-4 rad), where the faceted contact's kinks keep the residual above the tolerance (with the bundles
    // at QTAx 20 deg the solve at 80 deg stalled without it, and the table stopped at 75 deg).
    solver.options().step_tolerance = 1e-2;
    // A failed solve ends the table (beyond: the spline's end slope) without the damped relaxation, which with the
    // muscles took 19-25 s CPU per solve where they saturate (ten times the body weight, 35-40 deg).
    solver.setRelaxOnFailure(false);
    std::vector<double>& grid = out.flexion;
    std::vector<double>& command = out.command_N;
    grid = {profile.from};
    command = {std::max(0.0, start.quadriceps_force_N)};
    const double lo = std::min(profile.from, profile.to), hi = std::max(profile.from, profile.to);
    const int n = std::max(1, static_cast<int>(std::ceil((hi - lo) / step_rad - 1e-9)));
    KneeEquilibriumReport prev = start, before = start;
    for (int i = 1; i <= n; ++i) {
        if (stop && stop()) {
            out.notes.push_back("controller: the static table stopped at the time limit");
            break;
        }
        const double a = profile.from + (profile.to - profile.from) * i / n;
        // Guess: the last two solutions extrapolated linearly (equal steps), the last one at the first step.
        const double w = i >= 2 ? 1.0 : 0.0;
        SimTK::Vec6 tq = prev.tibia_q + w * (prev.tibia_q - before.tibia_q);
        const SimTK::Vec6 pq = prev.eq.q + w * (prev.eq.q - before.eq.q);
        const double fq = std::max(0.0, prev.quadriceps_force_N + w * (prev.quadriceps_force_N -
                                                                       before.quadriceps_force_N));
        tq[0] = a * knee.tibiaFlexionSign();
        const KneeEquilibriumReport rep = solver.solve(tq, pq, fq);
        if (!rep.eq.converged) {
            std::snprintf(buf, sizeof buf, "controller: the static command at %.1f deg did not converge (%s); the "
                          "table stops at %.1f deg (beyond: its end slope)", units::toDeg(a), rep.eq.message.c_str(),
                          units::toDeg(grid.back()));
            out.notes.push_back(buf);
            break;
        }
        knee.system().realize(knee.state(), SimTK::Stage::Velocity);
        if (!controller->evaluate(knee.state()).feasible) {  // the bundles saturate: no static command holds a
            std::snprintf(buf, sizeof buf, "controller: at %.1f deg the static command needs the bundles beyond full "
                          "activation; the table stops at %.1f deg (beyond: its end slope)", units::toDeg(a),
                          units::toDeg(grid.back()));
            out.notes.push_back(buf);
            break;
        }
        grid.push_back(a);
        command.push_back(std::max(0.0, rep.quadriceps_force_N));
        before = prev;
        prev = rep;
    }
    if (grid.size() > 1 && grid[1] < grid[0]) {
        std::reverse(grid.begin(), grid.end());
        std::reverse(command.begin(), command.end());
    }
    std::string every10 = "static command of the muscles, along their resultant (deg: N):";
    for (std::size_t i = 0; i < grid.size(); ++i) {
        const double deg = units::toDeg(grid[i]);
        if (std::abs(deg - 10 * std::round(deg / 10)) < 1e-6) {
            std::snprintf(buf, sizeof buf, " %.0f: %.1f", deg, command[i]);
            every10 += buf;
        }
    }
    out.notes.push_back(every10);
    return out;
}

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
    settings_.accuracy = m.activity.accuracy_given ? m.activity.accuracy : defaultAccuracy(settings_.integrator);
    settings_.target_flexion = [p = profile_](double t) { return p.flexion(t); };
}

Squat::Feedforward Squat::solveFeedforward(KneeModel& knee, double step_deg) const {
    const ModelDescription& d = knee.description();
    knee.setGravity(SimTK::Vec3(0));
    knee.enableMuscles(false);
    knee.setAnkleLoad(squat_.ankle_T, squat_.hip_F, squat_.ankleLoad_N());
    const auto controller = std::make_shared<SquatController>(knee, squat_, profile_);
    const FeedforwardSolve ff = trochlea::solveFeedforward(knee, controller, profile_, units::deg(step_deg), {});
    knee.setMuscleActivationLaw(nullptr);
    knee.setAnkleLoad(squat_.ankle_T, squat_.hip_F, 0);
    knee.enableMuscles(false);
    knee.setGravity(d.gravity_F);
    knee.setQuadricepsForce(d.quadriceps.force_N);
    return Feedforward{ff.flexion, ff.command_N, ff.failure};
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
    char buf[600];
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
    std::snprintf(buf, sizeof buf, "controller (continuous in time, flexion and rate): quadriceps command = static "
                  "command at the flexion (the muscles' static equilibrium on a %.0f deg grid, natural cubic spline) "
                  "+ %.0f N/rad x error + %.0f N s/rad x rate error, shared among %zu Hill bundles ending on the "
                  "patella (%s, rigid tendon; tensions projected on their resultant) by min sum F_max l_opt a^2; "
                  "integrator %s, accuracy %.0e", kTableStepDeg, squat_.kp_N_per_rad,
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
    controller = std::make_shared<SquatController>(knee, squat_, profile_);
    FeedforwardSolve ff = trochlea::solveFeedforward(knee, controller, profile_, units::deg(kTableStepDeg),
                                           [this] { return deadlinePassed(); });
    for (const std::string& note : ff.notes) result.table.addComment(note);
    if (!ff.failure.empty()) {
        result.table.addRow(recorder.sample(knee, ff.failed.eq));
        result.ok = false;
        result.failure = ff.failure;
        restore();
        return result;
    }
    const std::vector<double>& grid = ff.flexion;
    const std::vector<double>& command = ff.command_N;
    const KneeEquilibriumReport& start = ff.start;
    const SimTK::State& startState = ff.startState;
    controller->setFeedforward(grid, command);
    knee.setState(startState);
    knee.state().setTime(0);
    knee.state().invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);  // the realized forces were the held command's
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
