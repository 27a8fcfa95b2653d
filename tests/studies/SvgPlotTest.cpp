// The SVG plots: well-formed XML (tinyxml2), data mapped onto the stated axes (the extremes on the plot area's
// edges, the axis limits stated equal to the data's), NaN and empty series shown as such, the radar's largest
// value on the outer ring, the heat map's cells, colour bar and marked point.
#include "studies/StudyFigures.h"
#include "studies/SvgPlot.h"

#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace trochlea {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPixel = 0.006;  // coordinates are written with 2 decimals

struct Doc {
    tinyxml2::XMLDocument xml;
    explicit Doc(const std::string& text) {
        EXPECT_EQ(xml.Parse(text.c_str()), tinyxml2::XML_SUCCESS) << xml.ErrorStr();
    }
    const tinyxml2::XMLElement* root() const { return xml.RootElement(); }
};

// Every element below `e` (depth first) for which `pred` holds.
void collect(const tinyxml2::XMLElement* e, const std::function<bool(const tinyxml2::XMLElement*)>& pred,
             std::vector<const tinyxml2::XMLElement*>& out) {
    for (const auto* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
        if (pred(c)) out.push_back(c);
        collect(c, pred, out);
    }
}
std::vector<const tinyxml2::XMLElement*> byClass(const Doc& d, const std::string& cls) {
    std::vector<const tinyxml2::XMLElement*> out;
    collect(d.root(), [&](const auto* e) { return e->Attribute("class") && cls == e->Attribute("class"); }, out);
    return out;
}
std::vector<const tinyxml2::XMLElement*> byName(const tinyxml2::XMLElement* e, const std::string& name) {
    std::vector<const tinyxml2::XMLElement*> out;
    collect(e, [&](const auto* c) { return name == c->Name(); }, out);
    return out;
}
std::vector<std::pair<double, double>> points(const tinyxml2::XMLElement* polyline) {
    std::vector<std::pair<double, double>> p;
    std::istringstream in(polyline->Attribute("points"));
    for (std::string xy; in >> xy;) {
        const auto comma = xy.find(',');
        p.push_back({std::stod(xy.substr(0, comma)), std::stod(xy.substr(comma + 1))});
    }
    return p;
}
std::string allText(const Doc& d) {
    std::string s;
    for (const auto* t : byName(d.root(), "text"))
        if (t->GetText()) s += std::string(t->GetText()) + "\n";
    return s;
}

TEST(SvgPlot, LinePlotMapsTheDataExtremesOntoThePlotAreaEdges) {
    LinePlot plot;
    plot.title = "t & <test>";
    plot.x_label = "knee flexion (deg)";
    plot.y_label = "PF contact total (N)";
    PlotSeries a{"nominal", {}, {}, true}, b{"thickness_mm+2", {}, {}, false};
    for (int i = 0; i <= 90; i += 5) {
        a.x.push_back(i), a.y.push_back(100 + 50 * std::sin(i * 0.05));
        b.x.push_back(i + 10), b.y.push_back(-20 + 3 * i);  // x up to 100, y from -20 up to 250
    }
    plot.series = {a, b};
    const std::string svg = renderLinePlotSvg(plot);
    Doc d(svg);
    ASSERT_TRUE(d.root());
    EXPECT_STREQ(d.root()->Name(), "svg");
    EXPECT_NE(allText(d).find("t & <test>"), std::string::npos);  // escaped, and read back

    const auto axes = byClass(d, "axes");
    ASSERT_EQ(axes.size(), 1u);
    EXPECT_DOUBLE_EQ(axes[0]->DoubleAttribute("data-x-min"), 0);
    EXPECT_DOUBLE_EQ(axes[0]->DoubleAttribute("data-x-max"), 100);
    EXPECT_DOUBLE_EQ(axes[0]->DoubleAttribute("data-y-min"), -20);
    EXPECT_DOUBLE_EQ(axes[0]->DoubleAttribute("data-y-max"), 250);
    const auto area = byClass(d, "plot-area");
    ASSERT_EQ(area.size(), 1u);
    const double left = area[0]->DoubleAttribute("x"), top = area[0]->DoubleAttribute("y");
    const double right = left + area[0]->DoubleAttribute("width"), bottom = top + area[0]->DoubleAttribute("height");

    const auto series = byClass(d, "series");
    ASSERT_EQ(series.size(), 2u);
    std::vector<std::pair<double, double>> all;
    for (const auto* g : series)
        for (const auto* pl : byName(g, "polyline"))
            for (const auto& p : points(pl)) all.push_back(p);
    ASSERT_EQ(all.size(), 2 * a.x.size());
    double xmin = 1e9, xmax = -1e9, ymin = 1e9, ymax = -1e9;
    for (const auto& [x, y] : all) xmin = std::min(xmin, x), xmax = std::max(xmax, x), ymin = std::min(ymin, y),
                                   ymax = std::max(ymax, y);
    EXPECT_NEAR(xmin, left, kPixel);
    EXPECT_NEAR(xmax, right, kPixel);
    EXPECT_NEAR(ymin, top, kPixel);     // the largest value at the top edge
    EXPECT_NEAR(ymax, bottom, kPixel);  // the smallest at the bottom edge
    // An interior point lands where the linear map puts it: b at x = 50, y = 100.
    const auto pb = points(byName(series[0], "polyline")[0]);  // b is drawn first (the nominal goes on top)
    EXPECT_STREQ(series[0]->Attribute("data-label"), "thickness_mm+2");
    EXPECT_NEAR(pb[8].first, left + 0.5 * (right - left), kPixel);
    EXPECT_NEAR(pb[8].second, bottom - (100.0 + 20) / 270 * (bottom - top), kPixel);
    EXPECT_STREQ(series[1]->Attribute("data-highlight"), "true");
    EXPECT_TRUE(byClass(d, "no-data-note").empty());
    const std::string text = allText(d);
    EXPECT_NE(text.find("knee flexion (deg)"), std::string::npos);
    EXPECT_NE(text.find("PF contact total (N)"), std::string::npos);
    EXPECT_NE(text.find("thickness_mm+2"), std::string::npos);  // in the legend
}

TEST(SvgPlot, NanBreaksACurveAndEmptySeriesAreShownAsNoData) {
    LinePlot plot;
    plot.x_label = "x";
    plot.y_label = "y";
    plot.series = {{"gappy", {0, 1, 2, 3, 4, 5}, {1, 2, kNaN, 4, 5, kNaN}, false},
                   {"failed case", {0, 1, 2}, {kNaN, kNaN, kNaN}, false},
                   {"empty", {}, {}, false}};
    Doc d(renderLinePlotSvg(plot));
    const auto series = byClass(d, "series");
    ASSERT_EQ(series.size(), 3u);
    const auto parts = byName(series[0], "polyline");
    ASSERT_EQ(parts.size(), 2u);  // [0, 1] and [3, 4]
    EXPECT_EQ(points(parts[0]).size(), 2u);
    EXPECT_EQ(points(parts[1]).size(), 2u);
    EXPECT_EQ(series[0]->Attribute("data-no-data"), nullptr);
    for (int k : {1, 2}) {
        EXPECT_STREQ(series[k]->Attribute("data-no-data"), "true");
        EXPECT_TRUE(byName(series[k], "polyline").empty());
    }
    const std::string text = allText(d);
    EXPECT_NE(text.find("failed case (no data)"), std::string::npos);
    EXPECT_NE(text.find("empty (no data)"), std::string::npos);
    const auto note = byClass(d, "no-data-note");
    ASSERT_EQ(note.size(), 1u);
    EXPECT_STREQ(note[0]->GetText(), "no data: failed case, empty");
    // The axes come from the finite samples only.
    const auto axes = byClass(d, "axes");
    EXPECT_DOUBLE_EQ(axes[0]->DoubleAttribute("data-x-max"), 4);
    EXPECT_DOUBLE_EQ(axes[0]->DoubleAttribute("data-y-max"), 5);

    LinePlot none;
    Doc d2(renderLinePlotSvg(none));
    ASSERT_EQ(byClass(d2, "no-data-note").size(), 1u);
    EXPECT_STREQ(byClass(d2, "no-data-note")[0]->GetText(), "no data");

    PlotSeries bad{"bad", {0, 1}, {1}, false};
    EXPECT_THROW(renderLinePlotSvg(LinePlot{"", "", "", {bad}}), std::invalid_argument);
}

TEST(SvgPlot, RadarPutsTheLargestValueOnTheOuterRingAndMarksMissingSpokes) {
    RadarPlot r;
    r.title = "RMSE";
    r.value_label = "RMSE of PF contact total (N)";
    r.spokes = {"thickness", "superior_inferior", "medial_lateral", "tilt"};
    r.values = {440, 199, kNaN, 98};
    Doc d(renderRadarPlotSvg(r));
    const auto axes = byClass(d, "axes");
    ASSERT_EQ(axes.size(), 1u);
    const double cx = axes[0]->DoubleAttribute("data-centre-x"), cy = axes[0]->DoubleAttribute("data-centre-y");
    const double radius = axes[0]->DoubleAttribute("data-radius");
    EXPECT_DOUBLE_EQ(axes[0]->DoubleAttribute("data-r-max"), 440);
    const auto values = byClass(d, "value");
    ASSERT_EQ(values.size(), 3u);  // the NaN spoke has no point
    const double expected_r[] = {radius, radius * 199 / 440, radius * 98 / 440};
    const double expected_angle[] = {90, 0, -180};  // spokes clockwise from the top; the third spoke is skipped
    for (int k = 0; k < 3; ++k) {
        const double dx = values[k]->DoubleAttribute("cx") - cx, dy = cy - values[k]->DoubleAttribute("cy");
        EXPECT_NEAR(std::hypot(dx, dy), expected_r[k], 2 * kPixel) << k;
        EXPECT_NEAR(std::remainder(std::atan2(dy, dx) * 180 / M_PI - expected_angle[k], 360), 0, 0.01) << k;
    }
    EXPECT_NE(allText(d).find("medial_lateral (n/a)"), std::string::npos);
    EXPECT_THROW(renderRadarPlotSvg(RadarPlot{"", "", {"a"}, {1, 2}}), std::invalid_argument);

    RadarPlot empty{"", "", {"a", "b"}, {kNaN, kNaN}};
    EXPECT_EQ(byClass(Doc(renderRadarPlotSvg(empty)), "no-data-note").size(), 1u);
}

TEST(SvgPlot, HeatMapCellsColourBarAndMark) {
    HeatMapPlot h;
    h.title = "graft length change";
    h.x_label = "anterior-posterior (mm)";
    h.y_label = "proximal-distal (mm)";
    h.value_label = "length change (mm)";
    h.x = {-4, -2, 0, 2, 4};
    h.y = {-3, 0, 3};
    for (const double y : h.y)
        for (const double x : h.x) h.values.push_back(x * x + y);  // min -3 at (0, -3), max 19 at (+-4, 3)
    h.values[1 * 5 + 4] = kNaN;
    h.has_mark = true;
    h.mark_x = 2;
    h.mark_y = 0;
    h.mark_label = "Schoettle point";
    Doc d(renderHeatMapSvg(h));
    const auto cells = byClass(d, "cells");
    ASSERT_EQ(cells.size(), 1u);
    const auto rects = byName(cells[0], "rect");
    ASSERT_EQ(rects.size(), 15u);
    EXPECT_DOUBLE_EQ(cells[0]->DoubleAttribute("data-value-min"), -3);
    EXPECT_DOUBLE_EQ(cells[0]->DoubleAttribute("data-value-max"), 19);
    const auto bar = byClass(d, "colour-bar");
    ASSERT_EQ(bar.size(), 1u);
    EXPECT_DOUBLE_EQ(bar[0]->DoubleAttribute("data-value-min"), -3);
    EXPECT_DOUBLE_EQ(bar[0]->DoubleAttribute("data-value-max"), 19);
    // The smallest and largest cells take the ends of the colour ramp: the bar's bottom and top bands' ends.
    const auto bands = byName(bar[0], "rect");
    ASSERT_GE(bands.size(), 64u);
    EXPECT_STREQ(rects[2]->Attribute("fill"), "#30126e");   // (0, -3): the minimum, ramp start
    EXPECT_STREQ(rects[10]->Attribute("fill"), "#fae628");  // (-4, 3): the maximum, ramp end
    EXPECT_STREQ(rects[9]->Attribute("fill"), "#bbbbbb");   // the NaN cell
    EXPECT_EQ(byClass(d, "no-data-note").size(), 1u);
    // Cells tile the plot area, whose limits are the outer cell edges.
    const auto axes = byClass(d, "axes");
    EXPECT_DOUBLE_EQ(axes[0]->DoubleAttribute("data-x-min"), -5);
    EXPECT_DOUBLE_EQ(axes[0]->DoubleAttribute("data-x-max"), 5);
    EXPECT_DOUBLE_EQ(axes[0]->DoubleAttribute("data-y-min"), -4.5);
    EXPECT_DOUBLE_EQ(axes[0]->DoubleAttribute("data-y-max"), 4.5);
    // The mark sits at the centre of the cell at (2, 0).
    const auto mark = byClass(d, "mark");
    ASSERT_EQ(mark.size(), 1u);
    const auto* c = byName(mark[0], "circle")[0];
    const auto* cell = rects[1 * 5 + 3];
    EXPECT_NEAR(c->DoubleAttribute("cx"), cell->DoubleAttribute("x") + cell->DoubleAttribute("width") / 2, 2 * kPixel);
    EXPECT_NEAR(c->DoubleAttribute("cy"), cell->DoubleAttribute("y") + cell->DoubleAttribute("height") / 2,
                2 * kPixel);
    EXPECT_NE(allText(d).find("Schoettle point"), std::string::npos);
    EXPECT_NE(allText(d).find("length change (mm)"), std::string::npos);

    h.values.pop_back();
    EXPECT_THROW(renderHeatMapSvg(h), std::invalid_argument);
}

TEST(SvgPlot, BarChartBarsStartAtZeroAndSpanTheValueAxis) {
    BarChart b;
    b.title = "peak change";
    b.value_label = "change of the peak (%)";
    b.labels = {"thickness_mm-2", "thickness_mm+2", "failed", "tilt_deg+5"};
    b.values = {-31, 27.4, kNaN, 0.5};
    Doc d(renderBarChartSvg(b));
    const auto axes = byClass(d, "axes");
    ASSERT_EQ(axes.size(), 1u);
    EXPECT_DOUBLE_EQ(axes[0]->DoubleAttribute("data-x-min"), -31);
    EXPECT_DOUBLE_EQ(axes[0]->DoubleAttribute("data-x-max"), 27.4);
    const auto area = byClass(d, "plot-area")[0];
    const double left = area->DoubleAttribute("x"), right = left + area->DoubleAttribute("width");
    const double zero = left + 31 / 58.4 * (right - left);
    const auto bars = byClass(d, "bar");
    ASSERT_EQ(bars.size(), 3u);  // no bar for NaN
    const auto x0 = [](const auto* r) { return r->DoubleAttribute("x"); };
    const auto x1 = [](const auto* r) { return r->DoubleAttribute("x") + r->DoubleAttribute("width"); };
    EXPECT_NEAR(x0(bars[0]), left, kPixel);  // -31: from the left edge to zero
    EXPECT_NEAR(x1(bars[0]), zero, 2 * kPixel);
    EXPECT_NEAR(x0(bars[1]), zero, kPixel);  // 27.4: from zero to the right edge
    EXPECT_NEAR(x1(bars[1]), right, 2 * kPixel);
    EXPECT_NEAR(x1(bars[2]) - x0(bars[2]), 0.5 / 58.4 * (right - left), 2 * kPixel);
    EXPECT_NE(allText(d).find("failed (n/a)"), std::string::npos);
    // All positive values: the axis still starts at 0.
    Doc p(renderBarChartSvg(BarChart{"", "", {"a", "b"}, {2, 5}}));
    EXPECT_DOUBLE_EQ(byClass(p, "axes")[0]->DoubleAttribute("data-x-min"), 0);
    EXPECT_THROW(renderBarChartSvg(BarChart{"", "", {"a"}, {}}), std::invalid_argument);
}

TEST(StudyFigures, AxisLabelsCarryTheOutputUnit) {
    EXPECT_EQ(outputAxisLabel("pf_contact_total_N"), "PF contact total (N)");
    EXPECT_EQ(outputAxisLabel("patella_shift_mm"), "patella shift (mm)");
    EXPECT_EQ(outputAxisLabel("patella_tilt_deg"), "patella tilt (deg)");
    EXPECT_EQ(outputAxisLabel("boi"), "bisect offset index (-)");
    EXPECT_EQ(outputAxisLabel("patellar_tendon_force_N"), "patellar tendon force (N)");
}

}  // namespace
}  // namespace trochlea
