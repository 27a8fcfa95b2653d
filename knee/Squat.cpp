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

// What the controller decided at its last update (recorded with each sample).
struct ControlRecord {
    double target_rad = 0, command_N = 0, shortfall_N = 0;
    bool feasible = true;
};

class SquatController {
public:
    SquatController(const KneeModel& knee, const SquatSettings& rig, ExtensionProfile profile,
                    std::vector<double> grid, std::vector<double> staticForce)
        : knee_(knee), kp_(rig.kp_N_per_rad), kd_(rig.kd_Ns_per_rad), profile_(profile), grid_(std::move(grid)), static_(std::move(staticForce)) {
        for (const HillMuscle* m : knee.muscles()) weights_.push_back(m->maxIsometricForce() * m->optimalFibreLength());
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

    void update(SimTK::State& s) {
        knee_.system().realize(s, SimTK::Stage::Velocity);
        const auto& tibia = knee_.matter().getMobilizedBody(knee_.tibiaIndex());
        const double sign = knee_.tibiaFlexionSign();
        const double flexion = sign * tibia.getOneQ(s, 0), rate = sign * tibia.getOneU(s, 0);
        const double t = s.getTime();
        last_.target_rad = profile_.flexion(t);
        last_.command_N = std::max(0.0, staticForceAt(last_.target_rad) +
                                            kp_ * (flexion - last_.target_rad) +
                                            kd_ * (rate - profile_.rate(t)));
        // Each bundle's active and passive tension at its current length and speed, projected on the quadriceps line.
        const SimTK::Vec3 u_Q = knee_.quadriceps().calcDirection_G(s);
        std::vector<double> capacity;
        double passive = 0;
        for (const HillMuscle* m : knee_.muscles()) {
            const std::vector<SimTK::Vec3> p = m->path().calcPoints_G(knee_.matter(), s);
            SimTK::Vec3 u = p[p.size() - 2] - p.back();  // the pull on the patella (insertion last)
            const double n = u.norm();
            const double c = n > 0 ? std::max(0.0, SimTK::dot(u / n, u_Q)) : 0.0;
            m->setActivation(s, 1);
            const double t1 = m->calcTension(s);
            m->setActivation(s, 0);
            const double t0 = m->calcTension(s);
            capacity.push_back((t1 - t0) * c);
            passive += t0 * c;
        }
        const double needed = last_.command_N - passive;
        std::vector<double> a(capacity.size(), 0.0);
        last_.feasible = true;
        last_.shortfall_N = 0;
        if (needed > 0) {
            const MuscleSharingResult r = shareMoment(weights_, capacity, needed);
            a = r.activations;
            last_.feasible = r.feasible;
            last_.shortfall_N = r.shortfall;
        }
        for (std::size_t i = 0; i < a.size(); ++i) knee_.muscles()[i]->setActivation(s, std::clamp(a[i], 0.0, 1.0));
        if (!last_.feasible) ++infeasible_;
    }

    const ControlRecord& last() const { return last_; }
    int infeasibleUpdates() const { return infeasible_; }

private:
    const KneeModel& knee_;
    double kp_, kd_;
    ExtensionProfile profile_;
    std::vector<double> grid_, static_, weights_;
    ControlRecord last_;
    int infeasible_ = 0;
};

}  // namespace

Squat::Squat(const ModelDescription& m) : Squat(m, SquatSettings{}) {}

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
    settings_.integrator = m.activity.integrator;
    settings_.accuracy = m.activity.accuracy;
    settings_.control_interval_s = squat_.control_interval_s;
}

ActivityResult Squat::run(KneeModel& knee) {
    const ModelDescription& d = knee.description();
    if (!knee.tfContact())
        throw InputError(d.source_file, 0, "tf_contact",
                         "the squat needs tibiofemoral contact (a tf_contact section or an OpenSim contact pair)");
    if (knee.muscles().empty())
        throw InputError(d.source_file, 0, "muscles", "the squat needs the quadriceps as muscles (a muscles section)");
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
        const ControlRecord& r = controller->last();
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
    std::snprintf(buf, sizeof buf, "controller every %.0f ms: quadriceps force = static force + %.0f N/rad x error + "
                  "%.0f N s/rad x rate error, shared among %zu Hill bundles (Thelen 2003, rigid tendon) by min sum "
                  "F_max l_opt a^2; integrator %s, accuracy %.0e", squat_.control_interval_s * 1e3,
                  squat_.kp_N_per_rad, squat_.kd_Ns_per_rad, knee.muscles().size(),
                  settings_.integrator.c_str(), settings_.accuracy);
    result.table.addComment(buf);
    result.table.addComment("*_BW: force / body weight; muscle *_force_N along the tendon; quadriceps_force_N is the "
                            "single-line quadriceps (0 while the muscles act; the start's static force in row 0 is "
                            "quadriceps_command_N)");

    auto restore = [&] {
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
    DynamicRunSettings settings = settings_;
    settings.time_limit_passed = [this] { return deadlinePassed(); };
    settings.control = [controller](SimTK::State& s) { controller->update(s); };
    integrateAndRecord(knee, recorder, settings, start.eq, result);

    const int it = result.table.columnIndex("time_s"), ifl = result.table.columnIndex("flexion_deg");
    double worst = 0;
    for (const auto& row : result.table.rows())
        worst = std::max(worst, std::abs(row[ifl] - units::toDeg(profile_.flexion(row[it]))));
    std::snprintf(buf, sizeof buf, "tracking: largest |flexion - target| over the samples %.3f deg; sharing "
                  "infeasible (bundles at full activation, force short) at %d of the controller's updates",
                  worst, controller->infeasibleUpdates());
    result.table.addComment(buf);
    knee.setQuadricepsForce(d.quadriceps.force_N);
    restore();
    return result;
}

}  // namespace trochlea
