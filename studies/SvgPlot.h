// Plots written as SVG text: curves against x (line plot with legend), a radar chart (one value per spoke), a
// horizontal bar chart and a heat map (a scalar on a 2-D grid with a colour bar and a marked point). Axis limits are the finite data's
// extremes, so the smallest and largest values lie on the plot area's edges. NaN samples break a curve; a series
// with no finite sample is listed in the legend as "(no data)" and the plot says so. Output depends only on the
// input (fixed number formatting, no time stamps): the same data gives the same bytes. Units: whatever the labels
// say; drawing units are SVG pixels.
#pragma once

#include <string>
#include <vector>

namespace trochlea {

struct PlotSeries {
    std::string label;
    std::vector<double> x, y;  // same size; NaN in either breaks the curve there
    bool highlight = false;    // drawn thick and black (e.g. the nominal case)
};

struct LinePlot {
    std::string title, x_label, y_label;  // labels carry units: "flexion (deg)"
    std::vector<PlotSeries> series;
};

struct RadarPlot {
    std::string title, value_label;   // value_label carries the unit: "RMSE of PF contact force (N)"
    std::vector<std::string> spokes;  // one per value
    std::vector<double> values;       // >= 0; NaN marks a spoke without a value (drawn and labelled "n/a")
};

struct BarChart {
    std::string title, value_label;  // value_label carries the unit: "change of the peak vs nominal (%)"
    std::vector<std::string> labels;  // one horizontal bar per label, top to bottom
    std::vector<double> values;       // NaN: no bar, the label says "(n/a)"
};

struct HeatMapPlot {
    std::string title, x_label, y_label, value_label;
    std::vector<double> x, y;    // cell centres, strictly increasing (nx, ny)
    std::vector<double> values;  // ny * nx, row-major (values[j * nx + i] at x[i], y[j]); NaN cells drawn grey
    bool has_mark = false;       // a marked point (e.g. the Schoettle point) at (mark_x, mark_y)
    double mark_x = 0, mark_y = 0;
    std::string mark_label;
};

// Throw std::invalid_argument when sizes disagree (x/y of a series, spokes/values, grid/values).
std::string renderLinePlotSvg(const LinePlot& plot);
std::string renderRadarPlotSvg(const RadarPlot& plot);
std::string renderHeatMapSvg(const HeatMapPlot& plot);
// Bars from 0; the value axis spans [min(0, smallest), max(0, largest)].
std::string renderBarChartSvg(const BarChart& chart);

// Writes text to path.tmp and renames it over path; throws InputError naming the path on failure.
void writeTextFileAtomically(const std::string& path, const std::string& text);

}  // namespace trochlea
