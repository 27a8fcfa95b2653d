#include "app/CommandLine.h"
#include "app/Commands.h"
#include "app/FlexionRange.h"

#include "engine/Error.h"
#include "engine/ModelLoader.h"
#include "engine/Units.h"
#include "knee/Activity.h"
#include "knee/EdgeLoading.h"
#include "knee/KneeModel.h"
#include "studies/MpflGraft.h"

#include <boost/program_options.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <iterator>

namespace po = boost::program_options;

namespace trochlea::app {

namespace {

void printSummary(const CsvTable& t) {
    const char* cols[] = {"flexion_deg",      "patella_flexion_deg", "patella_tilt_deg",  "patella_spin_deg",
                          "patella_shift_mm", "boi",                 "pf_contact_total_N", "pt_quad_ratio"};
    std::printf("%8s %10s %8s %8s %9s %6s %10s %8s\n", "flexion", "pat.flex", "tilt", "spin", "shift", "BOI",
                "PF force", "PT/quad");
    std::printf("%8s %10s %8s %8s %9s %6s %10s %8s\n", "deg", "deg", "deg", "deg", "mm", "-", "N", "-");
    std::vector<int> idx;
    for (const char* c : cols) idx.push_back(t.columnIndex(c));
    for (const auto& row : t.rows()) {
        const double flexion = row[idx[0]];
        const double r15 = std::fmod(flexion + 1e-6, 15.0);
        if (r15 > 2e-6 && &row != &t.rows().back()) continue;
        std::printf("%8.1f %10.2f %8.2f %8.2f %9.2f %6.3f %10.2f %8.3f\n", row[idx[0]], row[idx[1]], row[idx[2]],
                    row[idx[3]], row[idx[4]], row[idx[5]], row[idx[6]], row[idx[7]]);
    }
}

// Command-line overrides of the model's activity settings.
void applyRunOptions(ModelDescription& desc, const std::string& activity, const std::string& flexion,
                     const std::string& tibia, double speed_deg_s, double quadriceps_N,
                     const std::string& integrator, double accuracy) {
    const bool dynamic = activity != "sweep";
    if (activity != desc.activity.type) {  // the file's range is for another activity: this one's defaults
        desc.activity.range_given = false;
        desc.sweep = SweepActivity{};
    }
    desc.activity.type = activity;
    if (!flexion.empty()) {
        desc.sweep = parseFlexionRange(flexion, dynamic);
        desc.activity.range_given = true;
    }
    if (!tibia.empty()) {
        if (tibia != "free" && tibia != "prescribed")
            throw InputError("--tibia '" + tibia + "': expected 'free' or 'prescribed'");
        desc.activity.tibia_free = tibia == "free";
    }
    if (speed_deg_s != 0) {
        if (!(speed_deg_s > 0 && std::isfinite(speed_deg_s)))
            throw InputError("--speed " + std::to_string(speed_deg_s) + ": expected a speed > 0 in deg/s");
        desc.activity.speed = units::deg(speed_deg_s);
    }
    if (quadriceps_N >= 0) desc.quadriceps.force_N = quadriceps_N;
    else if (quadriceps_N != -1) throw InputError("--quadriceps: expected a force >= 0 in N");
    if (!integrator.empty()) {
        static const char* const kIntegrators[] = {"semi-explicit-euler2", "bdf2", "cpodes", "rk-merson"};
        if (std::find(std::begin(kIntegrators), std::end(kIntegrators), integrator) == std::end(kIntegrators))
            throw InputError("--integrator '" + integrator +
                             "': expected semi-explicit-euler2, bdf2, cpodes or rk-merson");
        desc.activity.integrator = integrator;
        desc.activity.integrator_given = true;
    }
    if (accuracy != 0) {  // the model file's range for activity.accuracy
        if (!(accuracy >= 1e-8 && accuracy <= 0.1)) {
            char buf[120];
            std::snprintf(buf, sizeof buf, "--accuracy %g: expected a relative accuracy in [1e-8, 0.1]", accuracy);
            throw InputError(buf);
        }
        desc.activity.accuracy = accuracy;
        desc.activity.accuracy_given = true;
    }
}

}  // namespace

std::string defaultModelPath() { return std::string(TROCHLEA_DATA_DIR) + "/models/default.yaml"; }

int runCommand(const std::vector<std::string>& args) {
    po::options_description opts(
        "usage: trochlea run [MODEL.yaml|MODEL.osim] [--activity NAME] [--flexion FROM:TO[:STEP]] [--tibia free]\n"
        "                    [--speed DEG_PER_S] [--quadriceps N] [--integrator NAME] [--accuracy A] --out DIR\n\n"
        "Runs an activity on a knee model and writes DIR/results.csv (mm, deg, N; the header states the\n"
        "conventions). MODEL defaults to the built-in knee. Exit status: 0 ok, 2 invalid input, 3 solve failed.\n\n"
        "options");
    std::string model, activity, flexion, out, tibia;
    std::string integrator;
    double speed = 0, quadriceps = -1, accuracy = 0;
    opts.add_options()("help,h", "show this help")(
        "activity", po::value<std::string>(&activity),
        "activity to run (default: the model's activity.type): sweep (quasi-static flexion, patella, and with "
        "--tibia free also the tibia, in equilibrium at each angle); passive-flexion (dynamic: tibial flexion "
        "prescribed at constant speed, constant quadriceps force); seated-extension (dynamic: femur horizontal, "
        "tibia-foot under gravity, the quadriceps force tracks flexion FROM -> TO -> FROM); squat (dynamic: knee rig, "
        "ankle load of a share of body weight on the hip-ankle line, the Hill quadriceps bundles' activations track "
        "flexion FROM -> TO -> FROM, default 0 -> 90 -> 0)")(
        "flexion", po::value<std::string>(&flexion),
        "flexion range FROM:TO:STEP in degrees (dynamic activities: FROM:TO; default: the model's "
        "activity.flexion_deg when it is for this activity, else the activity's own)")(
        "tibia", po::value<std::string>(&tibia), "sweep: 'prescribed' (along tibia_path) or 'free' (in equilibrium)")(
        "speed", po::value<double>(&speed), "dynamic activities: flexion speed in deg/s (default 20)")(
        "quadriceps", po::value<double>(&quadriceps), "quadriceps force in N (sweep and passive flexion)")(
        "integrator", po::value<std::string>(&integrator),
        "dynamic activities: semi-explicit-euler2, bdf2, cpodes or rk-merson (default: the model's "
        "activity.integrator, else the activity's own; knee/DynamicRun.h compares them)")(
        "accuracy", po::value<double>(&accuracy),
        "dynamic activities: the integrator's relative accuracy, in [1e-8, 0.1] (default: the model's "
        "activity.accuracy, else 3e-4 for bdf2 and cpodes, 1e-3 for the others)")(
        "out", po::value<std::string>(&out), "output directory (created if needed)")(
        "model", po::value<std::string>(&model), "model file (positional)");
    po::positional_options_description pos;
    pos.add("model", 1);
    po::variables_map vm;
    if (const auto stop = parseCommandLine("run", args, opts, pos, vm)) return *stop;
    if (out.empty()) {
        std::cerr << "trochlea run: --out DIR is required (see trochlea run --help)\n";
        return 1;
    }
    if (model.empty()) model = defaultModelPath();
    try {
        ModelDescription desc = loadAnyModel(model);
        if (activity.empty()) activity = desc.activity.type;
        applyRunOptions(desc, activity, flexion, tibia, speed, quadriceps, integrator, accuracy);
        desc = withModelGraft(desc);  // an mpfl_graft section: MPFL removed, the graft in place (docs/mpfl.md)
        const auto t0 = std::chrono::steady_clock::now();
        KneeModel knee(desc);
        auto act = makeActivity(activity, knee.description());
        const auto t1 = std::chrono::steady_clock::now();
        ActivityResult result = act->run(knee);
        const auto t2 = std::chrono::steady_clock::now();
        std::filesystem::create_directories(out);
        const std::string csv = (std::filesystem::path(out) / "results.csv").string();
        result.table.addComment("model file: " + std::filesystem::absolute(model).string());
        const std::string edge = edgeLoadingWarning(result.table, knee);
        if (!edge.empty()) result.table.addComment(edge);
        if (!result.ok) {  // the reason in the file too; the rows so far follow, the last one the last state sampled
            result.table.addComment("status: failed: " + result.failure + " (the last row is the last sample: its "
                                    "tibia and patella coordinates are the state there)");
            if (!result.failure_state.empty())
                result.table.addComment("state at failure (between samples, in no row): " + result.failure_state);
        }
        result.table.write(csv);
        printSummary(result.table);
        const double build_s = std::chrono::duration<double>(t1 - t0).count();
        const double run_s = std::chrono::duration<double>(t2 - t1).count();
        std::printf("%zu rows written to %s (model build %.3f s, %s %.3f s)\n", result.table.rows().size(),
                    csv.c_str(), build_s, activity.c_str(), run_s);
        if (!edge.empty()) std::cerr << "trochlea run: " << edge << "\n";
        if (!result.ok) {
            std::cerr << "trochlea run: " << result.failure << "\n";
            return 3;
        }
        return 0;
    } catch (const InputError& e) {
        std::cerr << "trochlea run: " << e.what() << "\n";
        return 2;
    } catch (const SolveError& e) {
        std::cerr << "trochlea run: " << e.what() << "\n";
        return 3;
    } catch (const std::exception& e) {
        std::cerr << "trochlea run: " << e.what() << "\n";
        return 3;
    }
}

}  // namespace trochlea::app
