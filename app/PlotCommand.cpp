// trochlea plot: columns of a CSV table drawn against one of its columns, as an SVG line plot (studies/SvgPlot.h).
#include "app/CommandLine.h"
#include "app/Commands.h"

#include "engine/CsvTable.h"
#include "engine/Error.h"
#include "studies/StudyFigures.h"
#include "studies/SvgPlot.h"

#include <boost/program_options.hpp>

#include <algorithm>
#include <filesystem>
#include <iostream>

namespace po = boost::program_options;

namespace trochlea::app {

int plotCommand(const std::vector<std::string>& args) {
    po::options_description opts(
        "usage: trochlea plot TABLE.csv --out FIGURE.svg [--x COL] [--y COL ...] [--highlight COL] [--title T]\n\n"
        "Draws columns of a CSV table (e.g. a run's results.csv or a study's curves_<output>.csv) against one\n"
        "column, as an SVG line plot with a legend; axis labels carry the units of the column names\n"
        "(pf_contact_total_N -> N). Axis limits are the data's extremes; NaN cells break a curve and a column\n"
        "without numbers is listed as \"(no data)\". Exit status: 0 ok, 1 usage, 2 invalid input.\n\n"
        "options");
    std::string file, out, x, title;
    std::vector<std::string> ys, highlight;
    opts.add_options()("help,h", "show this help")(
        "x", po::value<std::string>(&x)->default_value("flexion_deg"), "x column")(
        "y", po::value<std::vector<std::string>>(&ys)->composing(),
        "a y column (repeatable; default: every other column)")(
        "highlight", po::value<std::vector<std::string>>(&highlight)->composing(),
        "a y column drawn bold (repeatable; default: 'nominal' when there is one)")(
        "title", po::value<std::string>(&title), "figure title (default: the file name)")(
        "out", po::value<std::string>(&out), "SVG file to write")(
        "table", po::value<std::string>(&file), "CSV table (positional)");
    po::positional_options_description pos;
    pos.add("table", 1);
    po::variables_map vm;
    if (const auto stop = parseCommandLine("plot", args, opts, pos, vm)) return *stop;
    if (file.empty() || out.empty()) {
        std::cerr << "trochlea plot: TABLE.csv and --out FIGURE.svg are required (see trochlea plot --help)\n";
        return 1;
    }
    try {
        const CsvTable t = readCsvTable(file);
        if (t.columnIndex(x) < 0) throw InputError(file, 0, x, "no such column (the x column)");
        if (ys.empty())
            for (const auto& c : t.columns())
                if (c != x) ys.push_back(c);
        if (!vm.count("highlight") && t.columnIndex("nominal") >= 0) highlight = {"nominal"};
        LinePlot plot;
        plot.title = title.empty() ? std::filesystem::path(file).filename().string() : title;
        plot.x_label = outputAxisLabel(x);
        plot.y_label = ys.size() == 1 ? outputAxisLabel(ys.front()) : "";
        for (const auto& y : ys) {
            if (t.columnIndex(y) < 0) throw InputError(file, 0, y, "no such column");
            const bool bold = std::find(highlight.begin(), highlight.end(), y) != highlight.end();
            plot.series.push_back({y, t.column(x), t.column(y), bold});
        }
        writeTextFileAtomically(out, renderLinePlotSvg(plot));
        std::cout << "plot: " << ys.size() << " column" << (ys.size() == 1 ? "" : "s") << " of " << file
                  << " against " << x << " -> " << out << "\n";
        return 0;
    } catch (const std::exception& e) {
        std::cerr << "trochlea plot: " << e.what() << "\n";
        return 2;
    }
}

}  // namespace trochlea::app
