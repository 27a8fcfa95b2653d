#include "studies/StudyFigures.h"

#include "engine/CsvTable.h"
#include "studies/SvgPlot.h"

#include <algorithm>
#include <filesystem>

namespace fs = std::filesystem;

namespace trochlea {

namespace {

bool endsWith(const std::string& s, const std::string& tail) {
    return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// The outputs the papers show per factor (PF contact force, shift, tilt, spin).
bool isFactorFigureOutput(const std::string& output) {
    return output == "pf_contact_total_N" || output == "patella_shift_mm" || output == "patella_tilt_deg" ||
           output == "patella_spin_deg";
}

// A label without its setting: "thickness_mm+2" -> "thickness_mm", "pfcl_prestrain=0.1" -> "pfcl_prestrain".
std::string labelStem(const std::string& label) {
    const std::size_t cut = label.find_first_of("+-=", 1);
    return cut == std::string::npos ? label : label.substr(0, cut);
}

// Non-nominal cases grouped by the parameters they set (in study order); the key names the factor(s):
// "thickness_mm", "thickness_mm+2__tilt_deg" (a coupled factor keeps the held setting).
std::vector<std::pair<std::string, std::vector<std::size_t>>> factorGroups(const Study& study) {
    std::vector<std::pair<std::string, std::vector<std::size_t>>> groups;
    std::vector<std::string> keys;
    for (std::size_t i = 1; i < study.cases.size(); ++i) {
        const auto& settings = study.cases[i].settings;
        std::string key, name;
        std::string last_label;
        for (std::size_t k = 0; k < settings.size(); ++k) {
            const auto& st = settings[k];
            key += st.path + ";";
            if (st.label == last_label) continue;  // a named case or linked factor: one label for several paths
            last_label = st.label;
            // All but the last setting are held (couplings); the last one varies.
            const bool varies = k + 1 == settings.size() || settings[k + 1].label == st.label;
            name += (name.empty() ? "" : "__") + (varies ? labelStem(st.label) : st.label);
            if (!varies) key += st.label + ";";
        }
        // Named cases (their label is the bare case name) share one figure.
        const bool named_case = settings.front().label == study.cases[i].name &&
                                labelStem(settings.front().label) == settings.front().label;
        if (named_case) key = "named cases", name = "named_cases";
        const auto it = std::find(keys.begin(), keys.end(), key);
        if (it == keys.end()) {
            keys.push_back(key);
            groups.push_back({name, {i}});
        } else {
            groups[it - keys.begin()].second.push_back(i);
        }
    }
    return groups;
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
        const std::string x_label = study.axis_column == "time_s" ? "time (s)" : "knee flexion (deg)";
        lines.x_label = x_label;
        lines.y_label = outputAxisLabel(output);
        const std::vector<double> flexion = curves.column(study.axis_column);
        for (std::size_t i = 0; i < study.cases.size(); ++i)
            lines.series.push_back({study.cases[i].name, flexion, curves.column(study.cases[i].name), i == 0});
        written.push_back((dir / ("curves_" + output + ".svg")).string());
        writeTextFileAtomically(written.back(), renderLinePlotSvg(lines));

        // The cases other than the nominal, with their RMSE and peak change against it, in the study's order.
        std::vector<std::string> compared;
        std::vector<double> rmse, peak_change_pct;
        for (const OutputSummary& s : summary)
            if (s.output == output && s.case_name != study.cases.front().name) {
                compared.push_back(s.case_name);
                rmse.push_back(s.rmse_vs_nominal);
                peak_change_pct.push_back(s.peak_change_pct);
            }
        if (compared.empty()) continue;  // a study of the nominal alone has nothing to compare

        RadarPlot radar;
        radar.title = study.name + ": RMSE vs nominal, " + outputAxisLabel(output);
        radar.value_label = "RMSE of " + outputAxisLabel(output) + " against the nominal curve over the flexion range";
        radar.spokes = compared;
        radar.values = rmse;
        written.push_back((dir / ("radar_rmse_" + output + ".svg")).string());
        writeTextFileAtomically(written.back(), renderRadarPlotSvg(radar));

        BarChart bars;
        bars.title = study.name + ": peak change vs nominal, " + outputAxisLabel(output);
        bars.value_label = "change of the peak of " + outputAxisLabel(output) + " against the nominal (%)";
        bars.labels = compared;
        bars.values = peak_change_pct;
        written.push_back((dir / ("bars_peak_change_" + output + ".svg")).string());
        writeTextFileAtomically(written.back(), renderBarChartSvg(bars));

        // Per factor, as in the papers' figures: the nominal and the cases that set the same parameters.
        if (!isFactorFigureOutput(output)) continue;
        for (const auto& [factor, members] : factorGroups(study)) {
            LinePlot plot;
            plot.title = study.name + ": " + factor;
            plot.x_label = x_label;
            plot.y_label = outputAxisLabel(output);
            plot.series.push_back({study.cases.front().name, flexion, curves.column(study.cases.front().name), true});
            for (const std::size_t i : members)
                plot.series.push_back({study.cases[i].name, flexion, curves.column(study.cases[i].name), false});
            fs::create_directories(dir / "factors");
            written.push_back((dir / "factors" / (factor + "__" + output + ".svg")).string());
            writeTextFileAtomically(written.back(), renderLinePlotSvg(plot));
        }
    }
    return written;
}

}  // namespace trochlea
