#include "knee/PassiveFlexion.h"

#include "engine/Error.h"
#include "engine/Units.h"
#include "knee/KneeEquilibrium.h"

#include <cmath>

namespace trochlea {

PassiveFlexion::PassiveFlexion(const ModelDescription& m)
    : from_(0), to_(units::deg(120.0)), speed_(m.activity.speed) {
    if (m.activity.range_given && m.activity.type == name()) {
        from_ = m.sweep.flexion_from;
        to_ = m.sweep.flexion_to;
    }
    settings_.duration_s = std::abs(to_ - from_) / speed_;
    settings_.sample_interval_s = m.activity.sample_interval;
    settings_.stop_on_lift_off = m.activity.stop_on_lift_off;
    settings_.integrator = m.activity.integrator;
    settings_.accuracy = m.activity.accuracy;
}

ActivityResult PassiveFlexion::run(KneeModel& knee) {
    if (!knee.tfContact())
        throw InputError(knee.description().source_file, 0, "tf_contact",
                         "passive flexion needs tibiofemoral contact (a tf_contact section or an OpenSim contact pair)");
    const KneeRecorder recorder(knee, true);
    ActivityResult result;
    result.table = recorder.makeTable(name());
    char buf[200];
    std::snprintf(buf, sizeof buf, "passive flexion %.1f -> %.1f deg at %.1f deg/s, quadriceps %.1f N; integrator "
                  "%s, accuracy %.0e", units::toDeg(from_), units::toDeg(to_), units::toDeg(speed_),
                  knee.quadricepsForce(), settings_.integrator.c_str(), settings_.accuracy);
    result.table.addComment(buf);

    const KneeEquilibriumReport start = solveKneeEquilibriumAt(knee, from_, false);
    if (!start.eq.converged) {
        result.table.addRow(recorder.sample(knee, start.eq));
        result.ok = false;
        result.failure = "the starting equilibrium at " + std::to_string(units::toDeg(from_)) +
                         " deg did not converge: " + start.eq.message;
        return result;
    }
    // q0(t) = s (from + direction speed t), s the flexion sign of the Bushing coordinate.
    const double s = knee.tibiaFlexionSign(), dir = to_ > from_ ? 1.0 : -1.0;
    SimTK::Vector coeff(2);
    coeff[0] = s * dir * speed_;
    coeff[1] = s * from_;
    const SimTK::Function::Linear profile(coeff);
    knee.prescribeTibiaFlexion(&profile);
    DynamicRunSettings settings = settings_;
    settings.time_limit_passed = [this] { return deadlinePassed(); };
    integrateAndRecord(knee, recorder, settings, start.eq, result);
    knee.prescribeTibiaFlexion(nullptr);
    return result;
}

}  // namespace trochlea
