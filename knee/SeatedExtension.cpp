#include "knee/SeatedExtension.h"

#include "engine/Error.h"
#include "engine/NaturalCubicSpline.h"
#include "engine/Units.h"
#include "knee/KneeEquilibrium.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

namespace trochlea {

double ExtensionProfile::halfDuration() const { return std::abs(to - from) / speed + ramp; }

namespace {
// Distance (rad) and speed (rad/s) after time t of one half: cosine ramps of length r at both ends of [0, T].
void halfMotion(double t, double T, double v, double r, double& g, double& gdot) {
    const double D = v * (T - r);
    auto ramp = [&](double u, double& x, double& xdot) {
        x = v * (0.5 * u - r / (2 * SimTK::Pi) * std::sin(SimTK::Pi * u / r));
        xdot = v * 0.5 * (1 - std::cos(SimTK::Pi * u / r));
    };
    t = std::clamp(t, 0.0, T);
    if (r <= 0) {
        g = v * t;
        gdot = v;
    } else if (t <= r) {
        ramp(t, g, gdot);
    } else if (t <= T - r) {
        g = v * (0.5 * r + (t - r));
        gdot = v;
    } else {
        ramp(T - t, g, gdot);
        g = D - g;
    }
}
}  // namespace

double ExtensionProfile::flexion(double t) const {
    const double T = halfDuration(), dir = to > from ? 1.0 : -1.0;
    double g, gdot;
    if (t <= T) {
        halfMotion(t, T, speed, ramp, g, gdot);
        return from + dir * g;
    }
    halfMotion(t - T, T, speed, ramp, g, gdot);
    return to - dir * g;
}

double ExtensionProfile::rate(double t) const {
    const double T = halfDuration(), dir = to > from ? 1.0 : -1.0;
    if (t < 0 || t > 2 * T) return 0;
    double g, gdot;
    halfMotion(t <= T ? t : t - T, T, speed, ramp, g, gdot);
    return t <= T ? dir * gdot : -dir * gdot;
}

namespace {

// The tracking controller as the quadriceps' magnitude law (the header gives the law).
class TrackingQuadriceps : public QuadricepsMagnitudeLaw {
public:
    TrackingQuadriceps(const KneeModel& knee, ExtensionProfile profile, const StaticQuadricepsTable& table)
        : quadriceps_(knee.quadriceps()), matter_(knee.matter()), tibia_(knee.tibiaIndex()),
          sign_(knee.tibiaFlexionSign()), profile_(profile), static_(table.flexion, table.force) {
        // The rate term needs the line to lengthen with flexion: r = dL/d(flexion) > 0 at every grid angle and
        // between them (checked at the grid's angles and its interval midpoints).
        if (table.flexion.size() < 2) return;
        NaturalCubicSpline length(table.flexion, table.quadriceps_length);
        for (std::size_t i = 0; i < table.flexion.size(); ++i) {
            const double a = table.flexion[i];
            const double mid = i + 1 < table.flexion.size() ? 0.5 * (a + table.flexion[i + 1]) : a;
            if (!(length.slopeAt(a) > 0 && length.slopeAt(mid) > 0)) return;
        }
        length_ = std::move(length);
    }
    bool hasRateTerm() const { return !length_.empty(); }

    double calcMagnitude(const SimTK::State& s) const override {
        const double flexion = sign_ * matter_.getMobilizedBody(tibia_).getOneQ(s, 0);
        const double t = s.getTime(), target = profile_.flexion(t);
        double f = static_.valueAt(target) + SeatedExtension::kProportionalGain_N_per_rad * (flexion - target);
        if (hasRateTerm()) {
            const double r = length_.slopeAt(target);
            f += SeatedExtension::kDerivativeGain_Ns_per_rad / r *
                 (quadriceps_.calcLengtheningSpeed(s) - r * profile_.rate(t));
        }
        return std::max(0.0, f);
    }

private:
    const QuadricepsForce& quadriceps_;
    const SimTK::SimbodyMatterSubsystem& matter_;
    SimTK::MobilizedBodyIndex tibia_;
    double sign_;
    ExtensionProfile profile_;
    NaturalCubicSpline static_, length_;  // N and m against flexion (rad); length_ empty: no rate term
};

}  // namespace

SeatedExtension::SeatedExtension(const ModelDescription& m) {
    profile_.from = units::deg(80.0);
    profile_.to = units::deg(10.0);
    profile_.speed = m.activity.speed;
    if (m.activity.range_given && m.activity.type == name()) {
        profile_.from = m.sweep.flexion_from;
        profile_.to = m.sweep.flexion_to;
    }
    settings_.duration_s = profile_.duration();
    settings_.sample_interval_s = m.activity.sample_interval;
    settings_.stop_on_lift_off = m.activity.stop_on_lift_off;
    settings_.integrator = m.activity.integrator_given ? m.activity.integrator : kDefaultIntegrator;
    settings_.accuracy = m.activity.accuracy_given ? m.activity.accuracy : defaultAccuracy(settings_.integrator);
    settings_.target_flexion = [p = profile_](double t) { return p.flexion(t); };
}

ActivityResult SeatedExtension::run(KneeModel& knee) {
    const ModelDescription& d = knee.description();
    if (!knee.tfContact())
        throw InputError(d.source_file, 0, "tf_contact",
                         "seated extension needs tibiofemoral contact (a tf_contact section or an OpenSim contact pair)");
    const KneeRecorder recorder(knee, true);
    ActivityResult result;
    result.table = recorder.makeTable(name());
    const double g = d.gravity_F.norm();
    knee.setGravity(SimTK::Vec3(-g, 0, 0));
    char buf[300];
    std::snprintf(buf, sizeof buf, "seated extension %.1f -> %.1f -> %.1f deg at %.1f deg/s (cosine speed ramps of "
                  "%.2f s at each end); femur horizontal, "
                  "gravity %.3f m/s^2 along -X of the femur; quadriceps tracking controller Kp %.0f N/rad, Kd %.0f "
                  "N s/rad (rate through the tendon) on the static force; integrator %s, accuracy %.0e",
                  units::toDeg(profile_.from), units::toDeg(profile_.to), units::toDeg(profile_.from),
                  units::toDeg(profile_.speed), profile_.ramp, g, kProportionalGain_N_per_rad, kDerivativeGain_Ns_per_rad,
                  settings_.integrator.c_str(), settings_.accuracy);
    result.table.addComment(buf);

    // The static quadriceps force on the table's grid, by continuation from the turning point `to` back to the
    // start `from`, then the starting equilibrium at `from` from the table's last solution. Where the table stops
    // short, the start is solved by continuation from the model's reference flexion instead. With the table's
    // secant predictor both directions take about 3 Newton iterations per 1 deg step (DM: 1.3 s up, 1.2 s down;
    // built-in: 0.17 s up, 0.28 s down); the start at 10 deg is the cheaper one (DM 0.6 s against 2.6 s at 80).
    double startAt = profile_.to;
    KneeEquilibriumReport start = solveKneeEquilibriumAt(knee, startAt, true);
    StaticQuadricepsTable table;
    if (start.eq.converged) {
        startAt = profile_.from;
        table = solveStaticQuadricepsTable(knee, start, profile_.to, profile_.from, units::deg(kTableStepDeg),
                                           [this] { return deadlinePassed(); });
        if (table.stopped.empty()) {
            KneeEquilibriumSolver solver(knee, true);
            SimTK::Vec6 tq = knee.tibiaQ();
            tq[0] = profile_.from * knee.tibiaFlexionSign();
            start = solver.solve(tq, knee.patellaQ(), knee.quadricepsForce());
        } else {
            start = solveKneeEquilibriumAt(knee, profile_.from, true);
        }
    }
    if (!start.eq.converged) {
        result.table.addRow(recorder.sample(knee, start.eq));
        result.ok = false;
        result.failure = "the starting equilibrium (quadriceps force unknown) at " +
                         std::to_string(units::toDeg(startAt)) + " deg did not converge: " + start.eq.message;
        return result;
    }
    const SimTK::State startState = knee.state();
    if (!table.stopped.empty()) result.table.addComment("controller: " + table.stopped);
    knee.setState(startState);
    const auto law = std::make_shared<TrackingQuadriceps>(knee, profile_, table);
    if (!law->hasRateTerm())
        result.table.addComment("controller: no rate term (the static table has fewer than two rows, or the "
                                "quadriceps line does not lengthen with flexion everywhere on it)");
    knee.setQuadricepsLaw(law);
    DynamicRunSettings settings = settings_;
    settings.time_limit_passed = [this] { return deadlinePassed(); };
    integrateAndRecord(knee, recorder, settings, start.eq, result);
    knee.setQuadricepsLaw(nullptr);

    // Tracking error over the samples written.
    const int it = result.table.columnIndex("time_s"), ifl = result.table.columnIndex("flexion_deg");
    double worst = 0;
    for (const auto& row : result.table.rows())
        worst = std::max(worst, std::abs(row[ifl] - units::toDeg(profile_.flexion(row[it]))));
    std::snprintf(buf, sizeof buf, "tracking: largest |flexion - target| over the samples %.3f deg", worst);
    result.table.addComment(buf);
    knee.setGravity(d.gravity_F);
    return result;
}

}  // namespace trochlea
