// Regression against published values (issue 6 part 5): reads ../shared/reference/published_values.csv, runs
// what the Kebbach study reproduces on the built-in knee (button thickness +-2 mm, superior-inferior +-3 mm,
// medial-lateral +-3 mm; quasi-static sweep 0-90 deg every 10 deg instead of Kebbach's squat) and prints, for each
// reported effect, the paper's sign and ours, whether they match, and the ratio of magnitudes (ours / paper).
// Not a tuned pass: it asserts only what physics guarantees (a thicker button raises the peak PF contact force,
// a thinner one lowers it) and that the table accounts for every Kebbach row of the file; the rest is printed.
#include "studies/CurveMetrics.h"
#include "studies/StudyRunner.h"
#include "studies/StudySummary.h"

#include "TestPaths.h"
#include "engine/CsvTable.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace trochlea {
namespace {

struct PublishedRow {
    std::string source, setup, case_name, quantity, value, unit, kind, note;
};

std::vector<std::string> splitCsvLine(const std::string& line) {
    std::vector<std::string> cells{""};
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
        const char c = line[i];
        if (c == '"') {
            if (quoted && i + 1 < line.size() && line[i + 1] == '"') cells.back() += '"', ++i;
            else quoted = !quoted;
        } else if (c == ',' && !quoted) {
            cells.emplace_back();
        } else if (c != '\r') {
            cells.back() += c;
        }
    }
    return cells;
}

std::vector<PublishedRow> readPublished(const std::string& path) {
    std::ifstream in(path);
    std::vector<PublishedRow> rows;
    std::string line;
    std::getline(in, line);  // header
    EXPECT_EQ(line.rfind("source,setup,case,quantity,value,unit,kind,note", 0), 0u) << line;
    while (std::getline(in, line)) {
        if (line.empty()) continue;
        const auto c = splitCsvLine(line);
        EXPECT_EQ(c.size(), 8u) << line;
        if (c.size() != 8) continue;
        rows.push_back({c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]});
    }
    return rows;
}

// Our results: curves of each case on the common flexion grid, per output.
struct Results {
    std::vector<double> flexion_deg;
    std::map<std::string, std::map<std::string, std::vector<double>>> curves;  // [output][case]
    const std::vector<double>& of(const std::string& output, const std::string& c) const {
        return curves.at(output).at(c);
    }
    double peak(const std::string& output, const std::string& c) const {
        return peakOf(makeCurve(flexion_deg, of(output, c), c)).value;
    }
    double at(const std::string& output, const std::string& c, double flexion) const {
        return interpolate(makeCurve(flexion_deg, of(output, c), c), flexion);
    }
    // The change against the nominal of largest magnitude over the flexion range, sign kept.
    double maxChange(const std::string& output, const std::string& c) const {
        const auto& a = of(output, c);
        const auto& n = of(output, "nominal");
        double best = 0;
        for (std::size_t i = 0; i < a.size(); ++i)
            if (std::abs(a[i] - n[i]) > std::abs(best)) best = a[i] - n[i];
        return best;
    }
    double rmse(const std::string& output, const std::string& c) const {
        return agreement(of(output, c), of(output, "nominal")).rmse;
    }
    // RMSE over both cases of a +- factor together (the root of the mean of their squared RMSEs).
    double rmsePair(const std::string& output, const std::string& minus, const std::string& plus) const {
        const double a = rmse(output, minus), b = rmse(output, plus);
        return std::sqrt((a * a + b * b) / 2);
    }
};

double pct(double value, double nominal) { return percentChange(value, nominal); }

// One reported effect: how to get the paper's signed magnitude from its row and ours from our results.
struct Effect {
    std::string case_name, quantity;  // as in the CSV
    std::function<double(const PublishedRow&, const std::map<std::string, double>&)> paper;
    std::function<double(const Results&)> ours;
    std::string unit;
};

TEST(PublishedValues, KebbachEffectsSignsAndRatios) {
    const fs::path csv = fs::path(TROCHLEA_SHARED_DIR) / "reference" / "published_values.csv";
    if (!fs::is_regular_file(csv))
        GTEST_SKIP() << "shared reference folder is absent (" << csv.string() << "); published-value table skipped";
    const std::vector<PublishedRow> published = readPublished(csv.string());
    ASSERT_FALSE(published.empty());

    const Study study = parseStudy(
        "name: Kebbach 2020 thickness, SI, ML (regression)\nbase_model: default.yaml\n"
        "activity: {type: sweep, flexion_deg: {from: 0, to: 90, step: 10}}\n"
        "variations:\n"
        "  - ofat: {path: patellar_button.thickness_mm, delta: 2}\n"
        "  - ofat: {path: patellar_button.superior_inferior_mm, delta: 3}\n"
        "  - ofat: {path: patellar_button.medial_lateral_mm, delta: 3}\n",
        "published_values_regression.yaml", test::dataDir() + "/models");
    ASSERT_EQ(study.cases.size(), 7u);
    const std::string dir = test::scratchDir("published_values");
    StudyRunOptions options;
    options.jobs = 2;
    options.out_dir = dir;
    const StudyRunReport report = runStudy(study, options);
    summarizeStudy(study, dir);
    for (const auto& c : report.cases) EXPECT_NE(c.status, CaseStatus::Failed) << c.name << ": " << c.failure;
    ASSERT_EQ(report.failed, 0);

    Results r;
    r.flexion_deg = studyFlexionGridDeg(study);
    for (const char* output : {"pf_contact_total_N", "patella_shift_mm", "patella_tilt_deg"}) {
        const CsvTable t = readCsvTable(dir + "/curves_" + output + ".csv");
        for (const StudyCase& c : study.cases) r.curves[output][c.name] = t.column(c.name);
    }
    const std::string F = "pf_contact_total_N";

    // Paper values by (case, quantity), numeric where they are numbers.
    std::map<std::string, double> paper_values;
    for (const auto& p : published) {
        char* end = nullptr;
        const double v = std::strtod(p.value.c_str(), &end);
        if (p.source == "Kebbach 2020" && end && *end == '\0' && !p.value.empty())
            paper_values[p.case_name + "|" + p.quantity] = v;
    }
    const auto pv = [&](const std::string& c, const std::string& q) { return paper_values.at(c + "|" + q); };
    const std::string peakF = "peak PF contact force", at90 = "PF contact force at 90 deg";

    // Our case names: thickness_mm+-2, superior_inferior_mm+-3 (+ superior), medial_lateral_mm+-3 (+ lateral).
    const std::vector<Effect> effects = {
        {"thickness +2 mm", peakF, [&](auto&, auto&) { return pct(pv("thickness +2 mm", peakF), pv("nominal", peakF)); },
         [&](const Results& x) { return pct(x.peak(F, "thickness_mm+2"), x.peak(F, "nominal")); }, "% peak PF"},
        {"thickness -2 mm", peakF, [&](auto&, auto&) { return pct(pv("thickness -2 mm", peakF), pv("nominal", peakF)); },
         [&](const Results& x) { return pct(x.peak(F, "thickness_mm-2"), x.peak(F, "nominal")); }, "% peak PF"},
        {"thickness", "PF contact force change per mm", [&](const PublishedRow& p, auto&) { return std::stod(p.value); },
         [&](const Results& x) {
             return 100 * (x.peak(F, "thickness_mm+2") - x.peak(F, "thickness_mm-2")) / 4 / std::abs(x.peak(F, "nominal"));
         }, "% peak PF per mm"},
        {"superior 3 mm", peakF, [&](auto&, auto&) { return pct(pv("superior 3 mm", peakF), pv("nominal", peakF)); },
         [&](const Results& x) { return pct(x.peak(F, "superior_inferior_mm+3"), x.peak(F, "nominal")); }, "% peak PF"},
        {"inferior 3 mm", peakF, [&](auto&, auto&) { return pct(pv("inferior 3 mm", peakF), pv("nominal", peakF)); },
         [&](const Results& x) { return pct(x.peak(F, "superior_inferior_mm-3"), x.peak(F, "nominal")); }, "% peak PF"},
        {"medial 3 mm", at90, [&](auto&, auto&) { return pct(pv("medial 3 mm", at90), pv("nominal", at90)); },
         [&](const Results& x) { return pct(x.at(F, "medial_lateral_mm-3", 90), x.at(F, "nominal", 90)); }, "% PF at 90"},
        {"nominal", at90, nullptr, nullptr, ""},  // the reference of the two rows around it
        {"lateral 3 mm", at90, [&](auto&, auto&) { return pct(pv("lateral 3 mm", at90), pv("nominal", at90)); },
         [&](const Results& x) { return pct(x.at(F, "medial_lateral_mm+3", 90), x.at(F, "nominal", 90)); }, "% PF at 90"},
        {"medial 3 mm", "lateral patellar shift (max change)", [&](const PublishedRow& p, auto&) { return std::stod(p.value); },
         [&](const Results& x) { return x.maxChange("patella_shift_mm", "medial_lateral_mm-3"); }, "mm (+ lateral)"},
        {"medial 3 mm", "lateral patellar tilt (max change)", [&](const PublishedRow& p, auto&) { return std::stod(p.value); },
         [&](const Results& x) { return x.maxChange("patella_tilt_deg", "medial_lateral_mm-3"); }, "deg (+ lateral)"},
        {"thickness +-2 mm", "RMSE of PF contact force vs nominal", [&](const PublishedRow& p, auto&) { return std::stod(p.value); },
         [&](const Results& x) { return x.rmsePair(F, "thickness_mm-2", "thickness_mm+2"); }, "N"},
        {"superior-inferior +-3 mm", "RMSE of PF contact force vs nominal",
         [&](const PublishedRow& p, auto&) { return std::stod(p.value); },
         [&](const Results& x) { return x.rmsePair(F, "superior_inferior_mm-3", "superior_inferior_mm+3"); }, "N"},
        {"mediolateral +-3 mm", "RMSE of PF contact force vs nominal",
         [&](const PublishedRow& p, auto&) { return std::stod(p.value); },
         [&](const Results& x) { return x.rmsePair(F, "medial_lateral_mm-3", "medial_lateral_mm+3"); }, "N"},
        {"thickness +2 mm", "lateral patellar tilt", [&](auto&, auto&) { return 1.0; },  // "increases": sign only
         [&](const Results& x) { return x.maxChange("patella_tilt_deg", "thickness_mm+2"); }, "deg (+ lateral)"},
    };
    // Kebbach rows this run does not reproduce, and why.
    const std::map<std::string, std::string> not_reproduced = {
        {"nominal|peak PF contact force", "the reference of the % changes"},
        {"spin/tilt/flexion +-5 deg|effect on PF dynamics", "spin, tilt and flexion cases are not in this run"},
        {"model|patellar length", "model description, not an effect"},
        {"model|patellar tendon length", "model description, not an effect"},
        {"model|TT-TG distance", "model description, not an effect"},
        {"validation|TF contact force RMSE vs in vivo", "TF contact is not modelled on the prescribed tibia"},
    };

    std::ostringstream table;
    char line[512];
    std::snprintf(line, sizeof line, "%-26s %-38s %11s %11s %-17s %5s %5s %6s %s\n", "case", "quantity", "paper",
                  "ours", "unit", "paper", "ours", "match", "|ours|/|paper|");
    table << "\nKebbach 2020 (squat 0-90) vs trochlea (built-in knee, quasi-static sweep 0-90 deg, 40 N quadriceps)\n"
          << line;
    int kebbach_rows = 0, accounted = 0, compared = 0, matches = 0;
    const auto sign = [](double v) { return std::isnan(v) ? "?" : (v > 0 ? "+" : (v < 0 ? "-" : "0")); };
    for (const PublishedRow& p : published) {
        if (p.source != "Kebbach 2020") continue;
        ++kebbach_rows;
        const Effect* e = nullptr;
        for (const auto& cand : effects)
            if (cand.case_name == p.case_name && cand.quantity == p.quantity) e = &cand;
        if (e && e->ours) {
            const double a = e->paper(p, paper_values), b = e->ours(r);
            const bool match = std::string(sign(a)) == sign(b);
            std::snprintf(line, sizeof line, "%-26s %-38s %11.3g %11.3g %-17s %5s %5s %6s %.3g\n",
                          p.case_name.c_str(), p.quantity.c_str(), a, b, e->unit.c_str(), sign(a), sign(b),
                          match ? "yes" : "NO", p.value == "increases" ? NAN : std::abs(b) / std::abs(a));
            table << line;
            ++accounted, ++compared, matches += match;
        } else if (e || not_reproduced.count(p.case_name + "|" + p.quantity)) {
            const std::string why = e ? "the reference of the rows around it"
                                      : not_reproduced.at(p.case_name + "|" + p.quantity);
            std::snprintf(line, sizeof line, "%-26s %-38s %11s   not compared: %s\n", p.case_name.c_str(),
                          p.quantity.c_str(), p.value.c_str(), why.c_str());
            table << line;
            ++accounted;
        } else {
            ADD_FAILURE() << "published Kebbach row not handled by this test: " << p.case_name << " | " << p.quantity;
        }
    }
    table << "signs matching: " << matches << " of " << compared
          << " (ratio for 'increases': sign only). Magnitudes differ by design: a quasi-static sweep with a "
             "constant 40 N quadriceps, not Kebbach's squat at about 3 body weights.\n";
    std::printf("%s", table.str().c_str());
    RecordProperty("published_values_table", table.str());

    // Complete: every Kebbach row is compared or has its reason; every effect found its row.
    EXPECT_EQ(accounted, kebbach_rows);
    for (const auto& e : effects) {
        bool found = false;
        for (const auto& p : published) found |= p.source == "Kebbach 2020" && p.case_name == e.case_name &&
                                                 p.quantity == e.quantity;
        EXPECT_TRUE(found) << "no published row for " << e.case_name << " | " << e.quantity;
    }
    // Physics: a thicker button stretches the extensor mechanism and raises the peak PF force; a thinner one
    // lowers it.
    EXPECT_GT(r.peak(F, "thickness_mm+2"), r.peak(F, "nominal"));
    EXPECT_LT(r.peak(F, "thickness_mm-2"), r.peak(F, "nominal"));
}

}  // namespace
}  // namespace trochlea
