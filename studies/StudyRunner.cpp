#include "studies/StudyRunner.h"

#include "engine/CsvTable.h"
#include "engine/Error.h"
#include "knee/Activity.h"
#include "knee/EdgeLoading.h"
#include "knee/KneeModel.h"
#include "knee/QuasiStaticSweep.h"
#include "studies/MpflGraft.h"
#include "studies/TextCsv.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>

namespace fs = std::filesystem;

namespace trochlea {

namespace {

using Clock = std::chrono::steady_clock;

std::string firstLine(const std::string& s) { return s.substr(0, s.find('\n')); }

std::vector<std::string> caseComments(const Study& study, const StudyCase& c) {
    return {"study: " + study.name + " (" + study.file + ")", "case: " + c.name, "settings: " + c.describeSettings()};
}

// Builds the case's own knee and activity, runs it and writes its table.
CaseOutcome runCase(const Study& study, const StudyCase& c, const StudyRunOptions& options, double time_limit_s) {
    CaseOutcome out;
    out.name = c.name;
    const std::string csv = caseCsvPath(options.out_dir, c.name);
    const std::string failed_csv = (fs::path(options.out_dir) / "cases" / (c.name + ".failed.csv")).string();
    std::error_code ec;
    fs::remove(csv, ec);
    fs::remove(failed_csv, ec);
    const auto t0 = Clock::now();
    try {
        if (options.before_case) options.before_case(c);
        // A model with an mpfl_graft section runs with the MPFL replaced by the graft, as `trochlea run` does
        // (so a study can vary mpfl_graft.* keys).
        KneeModel knee(c.model.mpfl_graft ? withModelGraft(c.model) : c.model);
        auto activity = makeActivity(study.activity, knee.description());
        if (time_limit_s > 0)
            activity->setDeadline(t0 + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(time_limit_s)));
        ActivityResult result = activity->run(knee);
        const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
        if (!result.ok && time_limit_s > 0 && seconds > time_limit_s) {
            char buf[128];
            std::snprintf(buf, sizeof buf, "case time limit %g s exceeded (%.2f s): ", time_limit_s, seconds);
            result.failure = buf + result.failure;
        }
        for (const auto& line : caseComments(study, c)) result.table.addComment(line);
        const std::string edge = edgeLoadingWarning(result.table, knee);
        if (!edge.empty()) result.table.addComment(edge);
        if (result.ok) {
            result.table.addComment("status: complete");
            result.table.write(csv);
            out.status = CaseStatus::Completed;
        } else {
            out.failure = firstLine(result.failure);
            result.table.addComment("status: failed: " + out.failure);
            if (!result.failure_state.empty())
                result.table.addComment("state at failure (between samples, in no row): " + result.failure_state);
            result.table.write(failed_csv);
        }
    } catch (const std::exception& e) {
        out.failure = firstLine(e.what());
    } catch (...) {
        out.failure = "unknown exception";
    }
    out.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    return out;
}

}  // namespace

std::string caseCsvPath(const std::string& out_dir, const std::string& case_name) {
    return (fs::path(out_dir) / "cases" / (case_name + ".csv")).string();
}

bool caseCsvComplete(const std::string& path, const Study& study, const StudyCase& c) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) return false;
    try {
        const CsvTable t = readCsvTable(path);
        std::vector<std::string> want = caseComments(study, c);
        want.push_back("status: complete");
        std::vector<std::string> have;  // the '#' header lines
        std::ifstream in(path);
        for (std::string line; std::getline(in, line) && !line.empty() && line[0] == '#';)
            have.push_back(line.substr(line.size() > 1 && line[1] == ' ' ? 2 : 1));
        for (const auto& w : want)
            if (std::find(have.begin(), have.end(), w) == have.end()) return false;
        return t.rows().size() == study.axis.size();
    } catch (const std::exception&) {
        return false;
    }
}

StudyRunReport runStudy(const Study& study, const StudyRunOptions& options) {
    if (options.jobs < 1) throw InputError("--jobs must be at least 1, got " + std::to_string(options.jobs));
    const auto t0 = Clock::now();
    fs::create_directories(fs::path(options.out_dir) / "cases");

    StudyRunReport report;
    report.cases.resize(study.cases.size());
    std::vector<std::size_t> todo;
    for (std::size_t i = 0; i < study.cases.size(); ++i) {
        const StudyCase& c = study.cases[i];
        if (options.resume && caseCsvComplete(caseCsvPath(options.out_dir, c.name), study, c)) {
            report.cases[i] = CaseOutcome{c.name, CaseStatus::Resumed, "", 0};
            ++report.resumed;
        } else {
            todo.push_back(i);
        }
    }

    const double time_limit_s = options.case_time_limit_s > 0 ? options.case_time_limit_s : study.case_time_limit_s;
    std::mutex mutex;
    int finished = 0, failed = 0;
    const auto progress = [&](const CaseOutcome& o) {
        std::lock_guard<std::mutex> lock(mutex);
        ++finished;
        if (o.status == CaseStatus::Failed) ++failed;
        if (!options.progress) return;
        const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
        const double left = elapsed / finished * static_cast<double>(todo.size() - finished);
        char buf[256];
        std::snprintf(buf, sizeof buf, "study: %d/%zu cases done (%d failed%s), %.1f s elapsed, about %.1f s left",
                      finished + report.resumed, study.cases.size(), failed,
                      report.resumed ? (", " + std::to_string(report.resumed) + " resumed").c_str() : "",
                      elapsed, left);
        *options.progress << buf;
        if (o.status == CaseStatus::Failed) *options.progress << "; case " << o.name << " failed: " << o.failure;
        *options.progress << "\n" << std::flush;
    };

    tbb::task_arena arena(options.jobs);
    arena.execute([&] {
        tbb::parallel_for(
            tbb::blocked_range<std::size_t>(0, todo.size(), 1),
            [&](const tbb::blocked_range<std::size_t>& r) {
                for (std::size_t k = r.begin(); k != r.end(); ++k) {
                    const std::size_t i = todo[k];
                    report.cases[i] = runCase(study, study.cases[i], options, time_limit_s);
                    progress(report.cases[i]);
                }
            },
            tbb::simple_partitioner());
    });

    std::vector<std::vector<std::string>> rows;
    for (std::size_t i = 0; i < study.cases.size(); ++i) {
        const CaseOutcome& o = report.cases[i];
        if (o.status == CaseStatus::Completed) ++report.completed;
        if (o.status == CaseStatus::Failed) ++report.failed;
        rows.push_back({o.name, o.status == CaseStatus::Failed ? "failed" : "complete", o.failure,
                        study.cases[i].describeSettings()});
    }
    writeTextCsv((fs::path(options.out_dir) / "cases.csv").string(),
                 {"study: " + study.name + " (" + study.file + ")", "base model: " + study.base_model,
                  "activity: " + study.activity}, {"case", "status", "failure", "settings"}, rows);
    report.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    return report;
}

}  // namespace trochlea
