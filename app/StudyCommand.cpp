// trochlea study: runs every case of a study file in parallel and writes the case tables and the summary.
#include "app/CommandLine.h"
#include "app/Commands.h"

#include "engine/Error.h"
#include "studies/StudyFigures.h"
#include "studies/StudyFile.h"
#include "studies/StudyRunner.h"
#include "studies/StudySummary.h"

#include <boost/program_options.hpp>

#include <cstdio>
#include <iostream>

namespace po = boost::program_options;

namespace trochlea::app {

namespace {

void printResults(const Study& study, const StudyRunReport& report, const std::vector<OutputSummary>& rows) {
    const std::size_t n_out = study.outputs.size();
    std::printf("%-52s %9s %8s %9s %9s\n", "case", "peak PF", "at", "change", "RMSE");
    std::printf("%-52s %9s %8s %9s %9s\n", "", "N", study.axis_column == "time_s" ? "s" : "deg", "%", "N");
    for (std::size_t i = 0; i < study.cases.size(); ++i) {
        const OutputSummary* s = nullptr;
        for (std::size_t o = 0; o < n_out; ++o)
            if (rows[i * n_out + o].output == "pf_contact_total_N") s = &rows[i * n_out + o];
        const CaseOutcome& oc = report.cases[i];
        if (oc.status == CaseStatus::Failed) {
            std::printf("%-52s failed: %s\n", oc.name.c_str(), oc.failure.c_str());
        } else if (s) {
            std::printf("%-52s %9.2f %8.1f %+9.2f %9.3f\n", oc.name.c_str(), s->peak.value, s->peak.x,
                        s->peak_change_pct, s->rmse_vs_nominal);
        } else {
            std::printf("%-52s complete\n", oc.name.c_str());
        }
    }
}

}  // namespace

int studyCommand(const std::vector<std::string>& args) {
    po::options_description opts(
        "usage: trochlea study STUDY.yaml --out DIR [--jobs N] [--resume] [--case-time-limit SECONDS]\n\n"
        "Runs every case of a study file (schema in docs/studies.md) on N threads and writes\n"
        "DIR/cases/<case>.csv (each when it completes), DIR/cases.csv (status and reason per case),\n"
        "DIR/summary.csv (peak, where, % change vs nominal, RMSE and MAD vs nominal per case and output) and\n"
        "DIR/curves_<output>.csv (every case on a common flexion grid), and SVG figures in DIR/figures/\n"
        "(per output: every case's curve against flexion, nominal in bold; a radar chart of the RMSE of each\n"
        "case against the nominal). Progress (cases done, failed, time left) goes to stderr. A case running\n"
        "longer than its time limit is reported failed and the others finish. Units: mm, deg, N, s.\n"
        "Exit status: 0 all cases complete, 1 usage, 2 invalid input, 3 some case failed.\n\n"
        "options");
    std::string file, out;
    int jobs = 1;
    double time_limit_s = 0;
    opts.add_options()("help,h", "show this help")("jobs,j", po::value<int>(&jobs)->default_value(1),
                                                   "threads running cases (results do not depend on it)")(
        "out", po::value<std::string>(&out), "output directory (created if needed)")(
        "resume", "do not run again the cases whose table in DIR/cases is complete")(
        "case-time-limit", po::value<double>(&time_limit_s),
        "seconds a case may run before it is stopped and reported failed (default: the study file's "
        "case_time_limit_s, else none)")(
        "study", po::value<std::string>(&file), "study file (positional)");
    po::positional_options_description pos;
    pos.add("study", 1);
    po::variables_map vm;
    if (const auto stop = parseCommandLine("study", args, opts, pos, vm)) return *stop;
    if (file.empty() || out.empty()) {
        std::cerr << "trochlea study: STUDY.yaml and --out DIR are required (see trochlea study --help)\n";
        return 1;
    }
    if (jobs < 1) {
        std::cerr << "trochlea study: --jobs must be at least 1, got " << jobs << "\n";
        return 1;
    }
    if (vm.count("case-time-limit") && !(time_limit_s > 0)) {
        std::cerr << "trochlea study: --case-time-limit must be > 0 seconds, got " << time_limit_s << "\n";
        return 1;
    }
    try {
        const Study study = loadStudyFile(file);
        std::fprintf(stderr, "study '%s': %zu cases, activity %s, %d thread%s\n", study.name.c_str(),
                     study.cases.size(), study.activity.c_str(), jobs, jobs == 1 ? "" : "s");
        StudyRunOptions options;
        options.jobs = jobs;
        options.out_dir = out;
        options.resume = vm.count("resume") > 0;
        options.progress = &std::cerr;
        options.case_time_limit_s = time_limit_s;
        const StudyRunReport report = runStudy(study, options);
        const auto rows = summarizeStudy(study, out);
        const auto figures = writeStudyFigures(study, rows, out);
        printResults(study, report, rows);
        std::printf("%d complete, %d resumed, %d failed in %.2f s\nsummary: %s/summary.csv\nfigures: %s/figures/ "
                    "(%zu SVG files)\n",
                    report.completed, report.resumed, report.failed, report.wall_seconds, out.c_str(), out.c_str(),
                    figures.size());
        return report.failed ? 3 : 0;
    } catch (const InputError& e) {
        std::cerr << "trochlea study: " << e.what() << "\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "trochlea study: " << e.what() << "\n";
        return 3;
    }
}

}  // namespace trochlea::app
