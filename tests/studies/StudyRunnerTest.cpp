// The study runner and summary on a 3-case study (quadriceps force 40 +- 10 N, sweep 0-30 deg): byte-identical
// tables at 1 and 2 threads, a failing case isolated and reported, an interrupted study resumed to the same files.
#include "studies/StudyFigures.h"
#include "studies/StudyRunner.h"
#include "studies/StudySummary.h"

#include "TestPaths.h"
#include "engine/CsvTable.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace fs = std::filesystem;

namespace trochlea {
namespace {

Study smallStudy() {
    return parseStudy("name: small\nbase_model: default.yaml\n"
                      "activity: {type: sweep, flexion_deg: {from: 0, to: 30, step: 5}}\n"
                      "variations:\n  - ofat: {path: quadriceps.force_N, delta: 10}\n",
                      "small.yaml", test::dataDir() + "/models");
}

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// Every file of the two output folders, byte for byte.
void expectSameFiles(const std::string& a, const std::string& b) {
    int n = 0;
    for (const auto& e : fs::recursive_directory_iterator(a)) {
        if (!e.is_regular_file()) continue;
        const fs::path rel = fs::relative(e.path(), a);
        ASSERT_TRUE(fs::exists(fs::path(b) / rel)) << rel;
        EXPECT_EQ(slurp(e.path()), slurp(fs::path(b) / rel)) << rel;
        ++n;
    }
    for (const auto& e : fs::recursive_directory_iterator(b))
        if (e.is_regular_file()) {
            EXPECT_TRUE(fs::exists(fs::path(a) / fs::relative(e.path(), b))) << e.path();
        }
    // Case tables, cases.csv, summary.csv, 8 curves files; figures: per output curves, radar and bars (24), and
    // the one factor's figures for PF contact force, shift, tilt and spin (4).
    EXPECT_EQ(n, 3 + 1 + 1 + 8 + 24 + 4);
}

StudyRunReport run(const Study& s, const std::string& dir, int jobs, bool resume = false,
                   std::function<void(const StudyCase&)> hook = {}, double time_limit_s = 0) {
    StudyRunOptions o;
    o.jobs = jobs;
    o.out_dir = dir;
    o.resume = resume;
    o.before_case = std::move(hook);
    o.case_time_limit_s = time_limit_s;
    StudyRunReport r = runStudy(s, o);
    writeStudyFigures(s, summarizeStudy(s, dir), dir);
    return r;
}

TEST(StudyRunner, IdenticalFilesAtOneAndTwoThreads) {
    const Study s = smallStudy();
    ASSERT_EQ(s.cases.size(), 3u);
    const std::string a = test::scratchDir("runner_j1"), b = test::scratchDir("runner_j2");
    const StudyRunReport r1 = run(s, a, 1);
    const StudyRunReport r2 = run(s, b, 2);
    EXPECT_EQ(r1.completed, 3);
    EXPECT_EQ(r2.completed, 3);
    expectSameFiles(a, b);

    // The summary against the case tables: peak of the +10 N case and its change against the nominal.
    const CsvTable nominal = readCsvTable(caseCsvPath(a, "nominal"));
    const CsvTable plus = readCsvTable(caseCsvPath(a, "force_N+10"));
    ASSERT_EQ(plus.rows().size(), 7u);
    double p0 = 0, p1 = 0;
    for (const double v : nominal.column("pf_contact_total_N")) p0 = std::max(p0, v);
    for (const double v : plus.column("pf_contact_total_N")) p1 = std::max(p1, v);
    const auto rows = summarizeStudy(s, a);
    ASSERT_EQ(rows.size(), 3u * 8);
    EXPECT_EQ(rows[0].output, "pf_contact_total_N");
    EXPECT_DOUBLE_EQ(rows[0].peak_change_pct, 0);
    EXPECT_DOUBLE_EQ(rows[0].rmse_vs_nominal, 0);
    EXPECT_EQ(rows[16].case_name, "force_N+10");
    EXPECT_DOUBLE_EQ(rows[16].peak.value, p1);
    EXPECT_DOUBLE_EQ(rows[16].peak_change_pct, 100 * (p1 - p0) / p0);
    EXPECT_GT(p1, p0);  // more quadriceps force, more PF force
    EXPECT_GT(rows[16].rmse_vs_nominal, rows[16].mad_vs_nominal * 0.999);  // RMSE >= MAD
    const CsvTable curves = readCsvTable(a + "/curves_pf_contact_total_N.csv");
    EXPECT_EQ(curves.columns(), (std::vector<std::string>{"flexion_deg", "nominal", "force_N-10", "force_N+10"}));
    EXPECT_EQ(curves.column("force_N+10"), plus.column("pf_contact_total_N"));
    // The factor's figure holds the nominal (bold) and both settings of the factor.
    const std::string factor = slurp(a + "/figures/factors/force_N__pf_contact_total_N.svg");
    for (const char* c : {"data-label=\"nominal\" data-highlight=\"true\"", "data-label=\"force_N-10\"",
                          "data-label=\"force_N+10\""})
        EXPECT_NE(factor.find(c), std::string::npos) << c;
}

// A base model with an mpfl_graft section: every case runs with the graft in place of the MPFL (as `trochlea run`
// does), so a study can vary the graft. More pretension at the same fixation angle gives a tenser graft there.
TEST(StudyRunner, CasesRunWithTheModelsMpflGraft) {
    std::ifstream in(test::dataDir() + "/models/default.yaml");
    std::ostringstream text;
    text << in.rdbuf()
         << "mpfl_graft:\n  femoral_point_mm: [-3, 8, -39]\n  attachment: central\n  stiffness_N_per_mm: 20\n"
            "  fixation_flexion_deg: 30\n  pretension_N: 12\n";
    const std::string dir = test::scratchDir("runner_graft");
    {
        std::ofstream out(dir + "/graft.yaml");
        out << text.str();
    }
    const Study s = parseStudy("name: graft\nbase_model: graft.yaml\n"
                               "activity: {type: sweep, flexion_deg: {from: 0, to: 30, step: 10}}\n"
                               "variations:\n  - ofat: {path: mpfl_graft.pretension_N, delta: 10}\n",
                               "graft_study.yaml", dir);
    ASSERT_EQ(s.cases.size(), 3u);
    const std::string out_dir = dir + "/out";
    const StudyRunReport r = run(s, out_dir, 2);
    ASSERT_EQ(r.completed, 3);
    std::vector<double> at30;
    for (const char* name : {"pretension_N-10", "nominal", "pretension_N+10"}) {
        const CsvTable t = readCsvTable(caseCsvPath(out_dir, name));
        for (const std::string& c : t.columns()) EXPECT_TRUE(c.rfind("MPFL_", 0) == std::string::npos || c.rfind("MPFL_graft", 0) == 0) << c;
        ASSERT_EQ(t.rows().size(), 4u);
        at30.push_back(t.column("MPFL_graft_force_N").back());
    }
    EXPECT_GT(at30[0], 0);
    EXPECT_LT(at30[0], at30[1]);
    EXPECT_LT(at30[1], at30[2]);
}

TEST(StudyRunner, FailedCaseIsReportedAndTheOthersFinish) {
    const Study s = smallStudy();
    const std::string dir = test::scratchDir("runner_fail");
    const StudyRunReport r = run(s, dir, 2, false, [](const StudyCase& c) {
        if (c.name == "force_N-10") throw std::runtime_error("injected failure\nsecond line");
    });
    EXPECT_EQ(r.completed, 2);
    EXPECT_EQ(r.failed, 1);
    EXPECT_EQ(r.cases[1].status, CaseStatus::Failed);
    EXPECT_EQ(r.cases[1].failure, "injected failure");
    EXPECT_TRUE(fs::exists(caseCsvPath(dir, "force_N+10")));
    EXPECT_FALSE(fs::exists(caseCsvPath(dir, "force_N-10")));
    EXPECT_NE(slurp(dir + "/cases.csv").find("force_N-10,failed,injected failure,"), std::string::npos);
    EXPECT_NE(slurp(dir + "/summary.csv").find("force_N-10,pf_contact_total_N,failed,nan,nan,nan,nan,nan"),
              std::string::npos);
}

TEST(StudyRunner, CaseOverItsTimeLimitFailsAndTheOthersFinish) {
    const Study s = smallStudy();
    const std::string dir = test::scratchDir("runner_time_limit");
    // The limit counts from the case's start; the hook makes one case take longer than the limit before its
    // activity's first step. The other cases (7 sweep steps, well under a second each) finish.
    const double limit_s = 2.5;
    const StudyRunReport r = run(s, dir, 2, false, [&](const StudyCase& c) {
        if (c.name == "force_N+10") std::this_thread::sleep_for(std::chrono::duration<double>(limit_s + 0.5));
    }, limit_s);
    EXPECT_EQ(r.completed, 2);
    EXPECT_EQ(r.failed, 1);
    EXPECT_EQ(r.cases[2].status, CaseStatus::Failed);
    EXPECT_NE(r.cases[2].failure.find("case time limit 2.5 s exceeded"), std::string::npos) << r.cases[2].failure;
    EXPECT_NE(r.cases[2].failure.find("time limit reached before flexion 0.00 deg"), std::string::npos)
        << r.cases[2].failure;
    EXPECT_TRUE(fs::exists(caseCsvPath(dir, "nominal")));
    EXPECT_TRUE(fs::exists(caseCsvPath(dir, "force_N-10")));
    EXPECT_FALSE(fs::exists(caseCsvPath(dir, "force_N+10")));
    EXPECT_NE(slurp(dir + "/cases.csv").find("force_N+10,failed,case time limit"), std::string::npos);
    // The figures still show the failed case, as having no data.
    EXPECT_NE(slurp(dir + "/figures/curves_pf_contact_total_N.svg").find("force_N+10 (no data)"), std::string::npos);
}

TEST(StudyRunner, InterruptedStudyResumesToTheSameFiles) {
    const Study s = smallStudy();
    const std::string whole = test::scratchDir("runner_whole"), part = test::scratchDir("runner_part");
    run(s, whole, 1);
    // "Killed" after the nominal: the other cases left no table.
    run(s, part, 1, false, [](const StudyCase& c) {
        if (c.name != "nominal") throw std::runtime_error("killed");
    });
    ASSERT_TRUE(fs::exists(caseCsvPath(part, "nominal")));
    const auto nominal_time = fs::last_write_time(caseCsvPath(part, "nominal"));
    const StudyRunReport r = run(s, part, 2, true);
    EXPECT_EQ(r.resumed, 1);
    EXPECT_EQ(r.completed, 2);
    EXPECT_EQ(r.cases[0].status, CaseStatus::Resumed);
    EXPECT_EQ(fs::last_write_time(caseCsvPath(part, "nominal")), nominal_time);  // not rewritten
    expectSameFiles(whole, part);

    // A table that is not complete (cut short) is run again.
    const std::string cut = slurp(caseCsvPath(part, "force_N+10"));
    std::ofstream(caseCsvPath(part, "force_N+10"), std::ios::binary) << cut.substr(0, cut.size() / 2);
    const StudyRunReport again = run(s, part, 1, true);
    EXPECT_EQ(again.resumed, 2);
    EXPECT_EQ(again.completed, 1);
    expectSameFiles(whole, part);
}

}  // namespace
}  // namespace trochlea

namespace trochlea {
namespace {

// A study of a dynamic activity (passive flexion 0 -> 10 deg at 20 deg/s, quadriceps 40 +- 10 N): its cases are
// resampled on the sample times, all complete, byte-identical at 1 and 2 threads, and a larger quadriceps force
// presses the patella harder at every sample after the start.
TEST(StudyRunner, DynamicActivityStudyOnTheSampleTimes) {
    const Study s = parseStudy("name: dynamic\nbase_model: default.yaml\n"
                               "activity: {type: passive-flexion, flexion_deg: {from: 0, to: 10}, speed_deg_per_s: 20, "
                               "sample_interval_s: 0.05}\n"
                               "variations:\n  - ofat: {path: quadriceps.force_N, delta: 10}\n",
                               "dynamic.yaml", test::dataDir() + "/models");
    ASSERT_EQ(s.axis_column, "time_s");
    ASSERT_EQ(s.axis.size(), 11u);  // 0.5 s every 0.05 s
    const std::string a = test::scratchDir("runner_dyn_j1"), b = test::scratchDir("runner_dyn_j2");
    const StudyRunReport r1 = run(s, a, 1);
    ASSERT_EQ(r1.completed, 3);
    const StudyRunReport r2 = run(s, b, 2);
    ASSERT_EQ(r2.completed, 3);
    for (const auto& e : fs::recursive_directory_iterator(a))
        if (e.is_regular_file()) {
            EXPECT_EQ(slurp(e.path()), slurp(fs::path(b) / fs::relative(e.path(), a)));
        }
    const CsvTable curves = readCsvTable(a + "/curves_pf_contact_total_N.csv");
    const auto t = curves.column("time_s");
    ASSERT_EQ(t.size(), 11u);
    const auto lo = curves.column(s.cases[1].name), hi = curves.column(s.cases[2].name);
    for (std::size_t i = 1; i < t.size(); ++i) EXPECT_GT(hi[i], lo[i]) << "t " << t[i];
}

}  // namespace
}  // namespace trochlea
