#include "studies/StudySummary.h"

#include "engine/CsvTable.h"
#include "engine/Units.h"
#include "knee/QuasiStaticSweep.h"
#include "studies/CurveComparison.h"
#include "studies/StudyRunner.h"
#include "studies/TextCsv.h"

#include <filesystem>
#include <limits>
#include <optional>

namespace fs = std::filesystem;

namespace trochlea {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

std::vector<double> studyFlexionGridDeg(const Study& study) { return study.axis; }

std::vector<OutputSummary> summarizeStudy(const Study& study, const std::string& out_dir) {
    const std::vector<double> grid = studyFlexionGridDeg(study);
    // curves[output][case]: the case's output on the grid (NaN when the case has no complete table).
    std::vector<std::vector<std::vector<double>>> curves(study.outputs.size());
    std::vector<std::vector<Peak>> peaks(study.outputs.size());
    std::vector<bool> complete;
    for (const StudyCase& c : study.cases) {
        const std::string path = caseCsvPath(out_dir, c.name);
        std::optional<CsvTable> table;
        if (caseCsvComplete(path, study, c)) table = readCsvTable(path);
        complete.push_back(table.has_value());
        for (std::size_t o = 0; o < study.outputs.size(); ++o) {
            if (!table) {
                curves[o].push_back(std::vector<double>(grid.size(), kNaN));
                peaks[o].push_back(Peak{kNaN, kNaN});
                continue;
            }
            const Curve curve = curveFromTable(*table, study.axis_column, study.outputs[o], path);
            curves[o].push_back(resample(curve, grid));
            peaks[o].push_back(peakOf(curve));
        }
    }

    std::vector<OutputSummary> rows;
    for (std::size_t i = 0; i < study.cases.size(); ++i)
        for (std::size_t o = 0; o < study.outputs.size(); ++o) {
            OutputSummary s;
            s.case_name = study.cases[i].name;
            s.output = study.outputs[o];
            s.complete = complete[i];
            s.peak = peaks[o][i];
            s.peak_change_pct = percentChange(s.peak.value, peaks[o][0].value);
            const Agreement a = agreement(curves[o][i], curves[o][0]);
            s.rmse_vs_nominal = a.rmse;
            s.mad_vs_nominal = a.mad;
            rows.push_back(s);
        }

    std::vector<std::vector<std::string>> text;
    for (const auto& s : rows)
        text.push_back({s.case_name, s.output, s.complete ? "complete" : "failed", csvNumber(s.peak.value),
                        csvNumber(s.peak.x), csvNumber(s.peak_change_pct), csvNumber(s.rmse_vs_nominal),
                        csvNumber(s.mad_vs_nominal)});
    writeTextCsv((fs::path(out_dir) / "summary.csv").string(),
                 {"study: " + study.name + " (" + study.file + "), activity " + study.activity,
                  "peak: the sample of largest magnitude (sign kept) and its " + study.axis_column + "; values in the output's "
                  "unit (its column suffix: N, mm, deg; boi dimensionless)",
                  "peak_change_pct = 100 (peak - nominal peak) / |nominal peak|; rmse and mad (mean absolute "
                  "difference) vs the nominal curve on the common " + study.axis_column + " grid"},
                 {"case", "output", "status", "peak", "peak_" + study.axis_column, "peak_change_pct", "rmse_vs_nominal",
                  "mad_vs_nominal"},
                 text);

    for (std::size_t o = 0; o < study.outputs.size(); ++o) {
        std::vector<std::string> columns{study.axis_column};
        for (const StudyCase& c : study.cases) columns.push_back(c.name);
        CsvTable t(columns);
        t.addComment("study: " + study.name + " (" + study.file + "): " + study.outputs[o] +
                     " of every case on the common flexion grid (linear interpolation; nan: no result)");
        for (std::size_t g = 0; g < grid.size(); ++g) {
            std::vector<double> row{grid[g]};
            for (std::size_t i = 0; i < study.cases.size(); ++i) row.push_back(curves[o][i][g]);
            t.addRow(row);
        }
        t.write((fs::path(out_dir) / ("curves_" + study.outputs[o] + ".csv")).string());
    }
    return rows;
}

}  // namespace trochlea
