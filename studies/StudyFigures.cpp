#include "studies/StudyFigures.h"

#include "engine/CsvTable.h"
#include "studies/SvgPlot.h"

#include <filesystem>

namespace fs = std::filesystem;

namespace trochlea {

namespace {

bool endsWith(const std::string& s, const std::string& tail) {
    return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

}  // namespace

std::string outputAxisLabel(const std::string& column) {
    static const std::pair<const char*, const char*> units[] = {{"_N", "N"},     {"_mm", "mm"}, {"_deg", "deg"},
                                                                {"_Nm", "N m"}, {"_s", "s"},   {"_MPa", "MPa"}};
    std::string stem = column, unit = "-";
    for (const auto& [suffix, name] : units)
        if (endsWith(column, suffix)) {
            stem = column.substr(0, column.size() - std::string(suffix).size());
            unit = name;
            break;
        }
    std::string words;
    std::size_t start = 0;
    while (start <= stem.size()) {
        const std::size_t end = std::min(stem.find('_', start), stem.size());
        std::string w = stem.substr(start, end - start);
        if (w == "pf" || w == "tf" || w == "pt" || w == "mpfl" || w == "lpfl" || w == "mcl" || w == "lcl")
            for (char& c : w) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
        if (w == "boi") w = "bisect offset index";
        if (!w.empty()) words += (words.empty() ? "" : " ") + w;
        start = end + 1;
    }
    return words + " (" + unit + ")";
}

std::vector<std::string> writeStudyFigures(const Study& study, const std::vector<OutputSummary>& summary,
                                           const std::string& out_dir) {
    const fs::path dir = fs::path(out_dir) / "figures";
    fs::create_directories(dir);
    std::vector<std::string> written;
    for (const std::string& output : study.outputs) {
        const CsvTable curves = readCsvTable((fs::path(out_dir) / ("curves_" + output + ".csv")).string());
        LinePlot lines;
        lines.title = study.name + ": " + outputAxisLabel(output);
        lines.x_label = "knee flexion (deg)";
        lines.y_label = outputAxisLabel(output);
        const std::vector<double> flexion = curves.column("flexion_deg");
        for (std::size_t i = 0; i < study.cases.size(); ++i)
            lines.series.push_back({study.cases[i].name, flexion, curves.column(study.cases[i].name), i == 0});
        written.push_back((dir / ("curves_" + output + ".svg")).string());
        writeTextFileAtomically(written.back(), renderLinePlotSvg(lines));

        RadarPlot radar;
        radar.title = study.name + ": RMSE vs nominal, " + outputAxisLabel(output);
        radar.value_label = "RMSE of " + outputAxisLabel(output) + " against the nominal curve over the flexion range";
        for (const OutputSummary& s : summary)
            if (s.output == output && s.case_name != study.cases.front().name) {
                radar.spokes.push_back(s.case_name);
                radar.values.push_back(s.rmse_vs_nominal);
            }
        if (radar.spokes.empty()) continue;  // a study of the nominal alone has nothing to compare
        written.push_back((dir / ("radar_rmse_" + output + ".svg")).string());
        writeTextFileAtomically(written.back(), renderRadarPlotSvg(radar));
    }
    return written;
}

}  // namespace trochlea
