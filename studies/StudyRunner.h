// Runs the cases of a study in parallel (oneTBB, N threads): each case builds its own KneeModel and activity from
// its validated ModelDescription, and writes OUT/cases/<case>.csv atomically when it completes (a failed case
// writes OUT/cases/<case>.failed.csv with the rows up to its failure, or nothing if it threw). Results do not
// depend on N. With resume, a case whose CSV exists and is complete for the same settings is not run again.
// OUT/cases.csv lists every case with its status and reason. Times in seconds.
#pragma once

#include "studies/StudyFile.h"

#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace trochlea {

struct StudyRunOptions {
    int jobs = 1;         // threads
    std::string out_dir;  // created if needed
    bool resume = false;
    // A case still running after this many seconds (model build included) stops between activity steps and is
    // reported failed; the others go on. 0: the study file's case_time_limit_s (itself 0: no limit).
    double case_time_limit_s = 0;
    std::ostream* progress = nullptr;  // one line per finished case (done, failed, elapsed, time left)
    // Called on the worker thread before a case's model is built; an exception it throws fails that case
    // (fault injection for tests).
    std::function<void(const StudyCase&)> before_case;
};

enum class CaseStatus { Completed, Resumed, Failed };

struct CaseOutcome {
    std::string name;
    CaseStatus status = CaseStatus::Failed;
    std::string failure;  // one line, when failed
    double seconds = 0;   // model build + activity (0 when resumed)
};

struct StudyRunReport {
    std::vector<CaseOutcome> cases;  // in the study's order
    int completed = 0, resumed = 0, failed = 0;
    double wall_seconds = 0;
};

StudyRunReport runStudy(const Study& study, const StudyRunOptions& options);

std::string caseCsvPath(const std::string& out_dir, const std::string& case_name);
// True when the file at `path` is a complete result of `c` in `study` (header names the case and its settings,
// status complete, one row per flexion angle).
bool caseCsvComplete(const std::string& path, const Study& study, const StudyCase& c);

}  // namespace trochlea
