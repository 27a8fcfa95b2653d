// An activity drives the knee through a motion (a quasi-static sweep now; dynamic activities later) and records
// its outputs. New activities add a class in their own file and one line in Activity.cpp's registry.
#pragma once

#include "engine/CsvTable.h"
#include "knee/KneeModel.h"

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace trochlea {

struct ActivityResult {
    CsvTable table{{}};
    bool ok = true;
    std::string failure;  // one line, when !ok; the table holds the rows up to the failure
    // When a dynamic run stopped inside the integrator (its failure, or the time limit): the last state it reached
    // (time, tibia and patella pose in file units, deg and mm), one line, since no row need hold it; empty when
    // the run stopped at a sample, whose row is the state.
    std::string failure_state;
};

class Activity {
public:
    virtual ~Activity() = default;
    virtual std::string name() const = 0;
    virtual ActivityResult run(KneeModel& knee) = 0;
    // The column the samples are ordered by (flexion_deg for the sweep, time_s for dynamic activities) and its
    // values in a complete run, in file units: what a study resamples its cases on.
    virtual std::string axisColumn() const { return "flexion_deg"; }
    virtual std::vector<double> axisValues() const = 0;

    using Clock = std::chrono::steady_clock;
    // A time limit: once `deadline` has passed, run() stops before its next step and returns a failed result
    // saying so (a study case's time limit).
    void setDeadline(Clock::time_point deadline) { deadline_ = deadline; }

protected:
    // Activities call this between steps.
    bool deadlinePassed() const { return deadline_ && Clock::now() > *deadline_; }

private:
    std::optional<Clock::time_point> deadline_;
};

std::vector<std::string> activityNames();
// Throws InputError naming the known activities when `name` is not one of them.
std::unique_ptr<Activity> makeActivity(const std::string& name, const ModelDescription& model);

}  // namespace trochlea
