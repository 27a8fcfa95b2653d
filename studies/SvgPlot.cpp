#include "studies/SvgPlot.h"

#include "engine/Error.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <filesystem>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace trochlea {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Fixed-point text with `digits` decimals; never "-0.00".
std::string num(double v, int digits = 2) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
    std::string s = buf;
    if (s.front() == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
    return s;
}

// Round-trip text for the data-* attributes that state the axis limits.
std::string exact(double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

std::string escape(const std::string& s) {
    std::string out;
    for (const char c : s) {
        switch (c) {
            case '&': out += "&amp;"; break;
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '"': out += "&quot;"; break;
            default: out += c;
        }
    }
    return out;
}

// A palette of distinguishable colours for the non-highlighted series, used in order and repeated.
const char* paletteColour(std::size_t i) {
    static const char* colours[] = {"#1f6fb4", "#e3731c", "#2e9a3a", "#c83232", "#8a5cbf", "#8c564b",
                                    "#d869b8", "#6f6f6f", "#a6a820", "#1bb0c2"};
    return colours[i % (sizeof colours / sizeof colours[0])];
}

struct Interval {
    double lo = 0, hi = 1;
};

// Limits from the finite values; [0, 1] without any; a zero span is widened so the axis has a length.
Interval limitsOf(const std::vector<double>& values) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const double v : values)
        if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    if (!(lo <= hi)) return {0, 1};
    if (lo == hi) {
        const double pad = std::max(1.0, std::abs(lo) * 0.05);
        return {lo - pad, hi + pad};
    }
    return {lo, hi};
}

// Tick positions: multiples of a 1-2-5 step inside the interval, about `target` of them.
std::vector<double> ticks(const Interval& in, int target = 6) {
    const double raw = (in.hi - in.lo) / target;
    const double mag = std::pow(10.0, std::floor(std::log10(raw)));
    double step = mag;
    for (const double m : {1.0, 2.0, 5.0, 10.0})
        if (m * mag >= raw) {
            step = m * mag;
            break;
        }
    std::vector<double> t;
    for (double k = std::ceil(in.lo / step - 1e-9); k * step <= in.hi + 1e-9 * step; k += 1) t.push_back(k * step);
    return t;
}

int tickDigits(const std::vector<double>& t) {
    if (t.size() < 2) return 2;
    const double step = t[1] - t[0];
    return std::clamp(static_cast<int>(std::ceil(-std::log10(step) + 1e-9)), 0, 6);
}

// The plot area in pixels and the map from data to pixels (y grows downward in SVG).
struct Frame {
    double left = 80, top = 50, width = 600, height = 400;
    Interval x, y;
    double px(double v) const { return left + (v - x.lo) / (x.hi - x.lo) * width; }
    double py(double v) const { return top + height - (v - y.lo) / (y.hi - y.lo) * height; }
};

void svgOpen(std::ostringstream& o, double width, double height, const std::string& title) {
    o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << num(width, 0) << "\" height=\"" << num(height, 0)
      << "\" viewBox=\"0 0 " << num(width, 0) << " " << num(height, 0)
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
      << "<rect class=\"background\" x=\"0\" y=\"0\" width=\"" << num(width, 0) << "\" height=\"" << num(height, 0)
      << "\" fill=\"white\"/>\n"
      << "<text class=\"title\" x=\"" << num(width / 2) << "\" y=\"24\" text-anchor=\"middle\" font-size=\"15\">"
      << escape(title) << "</text>\n";
}

// Plot area, grid, ticks and axis labels, with the exact limits as data-* attributes.
void drawAxes(std::ostringstream& o, const Frame& f, const std::string& x_label, const std::string& y_label,
              bool y_ticks = true) {
    o << "<g class=\"axes\" data-x-min=\"" << exact(f.x.lo) << "\" data-x-max=\"" << exact(f.x.hi)
      << "\" data-y-min=\"" << exact(f.y.lo) << "\" data-y-max=\"" << exact(f.y.hi) << "\">\n";
    o << "<rect class=\"plot-area\" x=\"" << num(f.left) << "\" y=\"" << num(f.top) << "\" width=\"" << num(f.width)
      << "\" height=\"" << num(f.height) << "\" fill=\"none\" stroke=\"black\"/>\n";
    const auto xt = ticks(f.x);
    const auto yt = y_ticks ? ticks(f.y) : std::vector<double>{};
    const int xd = tickDigits(xt), yd = tickDigits(yt);
    for (const double t : xt) {
        const double x = f.px(t);
        o << "<line x1=\"" << num(x) << "\" y1=\"" << num(f.top) << "\" x2=\"" << num(x) << "\" y2=\""
          << num(f.top + f.height) << "\" stroke=\"#dddddd\"/>\n"
          << "<text x=\"" << num(x) << "\" y=\"" << num(f.top + f.height + 16) << "\" text-anchor=\"middle\">"
          << num(t, xd) << "</text>\n";
    }
    for (const double t : yt) {
        const double y = f.py(t);
        o << "<line x1=\"" << num(f.left) << "\" y1=\"" << num(y) << "\" x2=\"" << num(f.left + f.width)
          << "\" y2=\"" << num(y) << "\" stroke=\"#dddddd\"/>\n"
          << "<text x=\"" << num(f.left - 6) << "\" y=\"" << num(y + 4) << "\" text-anchor=\"end\">" << num(t, yd)
          << "</text>\n";
    }
    o << "<text class=\"x-label\" x=\"" << num(f.left + f.width / 2) << "\" y=\"" << num(f.top + f.height + 38)
      << "\" text-anchor=\"middle\">" << escape(x_label) << "</text>\n";
    const double yx = 22, yy = f.top + f.height / 2;
    o << "<text class=\"y-label\" x=\"" << num(yx) << "\" y=\"" << num(yy) << "\" text-anchor=\"middle\" "
      << "transform=\"rotate(-90 " << num(yx) << " " << num(yy) << ")\">" << escape(y_label) << "</text>\n";
    o << "</g>\n";
}

bool hasFinitePoint(const PlotSeries& s) {
    for (std::size_t i = 0; i < s.x.size(); ++i)
        if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) return true;
    return false;
}

// Viridis-like ramp (own control points) from dark blue (t = 0) to yellow (t = 1).
std::string rampColour(double t) {
    static const double stops[][3] = {{48, 18, 110}, {40, 90, 160}, {30, 150, 140}, {110, 200, 80}, {250, 230, 40}};
    t = std::clamp(t, 0.0, 1.0) * 4;
    const int k = std::min(3, static_cast<int>(t));
    const double u = t - k;
    char buf[16];
    int c[3];
    for (int i = 0; i < 3; ++i) c[i] = static_cast<int>(std::lround(stops[k][i] + u * (stops[k + 1][i] - stops[k][i])));
    std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c[0], c[1], c[2]);
    return buf;
}

// Cell edges around strictly increasing centres (half a spacing beyond the ends; +-0.5 for a single centre).
std::vector<double> cellEdges(const std::vector<double>& c) {
    std::vector<double> e;
    if (c.size() == 1) return {c[0] - 0.5, c[0] + 0.5};
    e.push_back(c[0] - (c[1] - c[0]) / 2);
    for (std::size_t i = 0; i + 1 < c.size(); ++i) e.push_back((c[i] + c[i + 1]) / 2);
    e.push_back(c.back() + (c.back() - c[c.size() - 2]) / 2);
    return e;
}

}  // namespace

std::string renderLinePlotSvg(const LinePlot& plot) {
    std::vector<double> xs, ys;
    for (const auto& s : plot.series) {
        if (s.x.size() != s.y.size())
            throw std::invalid_argument("series '" + s.label + "': x and y sizes differ");
        for (std::size_t i = 0; i < s.x.size(); ++i)
            if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) xs.push_back(s.x[i]), ys.push_back(s.y[i]);
    }
    Frame f;
    f.x = limitsOf(xs);
    f.y = limitsOf(ys);
    const double legend_row = 16;
    const double height = std::max(520.0, f.top + 20 + legend_row * plot.series.size());
    std::size_t longest = 0;
    for (const auto& s : plot.series) longest = std::max(longest, s.label.size() + 10);
    const double width = std::max(960.0, f.left + f.width + 60 + 7.0 * longest);  // room for the legend text
    std::ostringstream o;
    svgOpen(o, width, height, plot.title);
    drawAxes(o, f, plot.x_label, plot.y_label);

    std::vector<std::string> empty;
    std::size_t colour = 0;
    std::vector<std::string> colours;
    for (const auto& s : plot.series) colours.push_back(s.highlight ? "black" : paletteColour(colour++));
    // Highlighted series last, so they are drawn on top.
    for (const bool top : {false, true}) {
        for (std::size_t k = 0; k < plot.series.size(); ++k) {
            const PlotSeries& s = plot.series[k];
            if (s.highlight != top) continue;
            const bool data = hasFinitePoint(s);
            if (!data) empty.push_back(s.label);
            o << "<g class=\"series\" data-label=\"" << escape(s.label) << "\""
              << (s.highlight ? " data-highlight=\"true\"" : "") << (data ? "" : " data-no-data=\"true\"")
              << " stroke=\"" << colours[k] << "\" stroke-width=\"" << (s.highlight ? "2.5" : "1.2")
              << "\" fill=\"none\">\n";
            std::string points;
            int n_points = 0;
            const auto flush = [&] {
                if (n_points == 1) {  // an isolated sample: a dot, so it stays visible
                    const auto comma = points.find(',');
                    o << "<circle cx=\"" << points.substr(0, comma) << "\" cy=\"" << points.substr(comma + 1)
                      << "\" r=\"2\" fill=\"" << colours[k] << "\"/>\n";
                } else if (n_points > 1) {
                    o << "<polyline points=\"" << points << "\"/>\n";
                }
                points.clear();
                n_points = 0;
            };
            for (std::size_t i = 0; i < s.x.size(); ++i) {
                if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
                    flush();
                    continue;
                }
                points += (n_points ? " " : "") + num(f.px(s.x[i])) + "," + num(f.py(s.y[i]));
                ++n_points;
            }
            flush();
            o << "</g>\n";
        }
    }

    const double lx = f.left + f.width + 20;
    o << "<g class=\"legend\">\n";
    for (std::size_t k = 0; k < plot.series.size(); ++k) {
        const PlotSeries& s = plot.series[k];
        const double y = f.top + 8 + legend_row * k;
        const bool data = hasFinitePoint(s);
        o << "<line x1=\"" << num(lx) << "\" y1=\"" << num(y) << "\" x2=\"" << num(lx + 24) << "\" y2=\"" << num(y)
          << "\" stroke=\"" << colours[k] << "\" stroke-width=\"" << (s.highlight ? "2.5" : "1.2") << "\""
          << (data ? "" : " stroke-dasharray=\"3,3\"") << "/>\n"
          << "<text x=\"" << num(lx + 30) << "\" y=\"" << num(y + 4) << "\"" << (s.highlight ? " font-weight=\"bold\"" : "")
          << ">" << escape(s.label) << (data ? "" : " (no data)") << "</text>\n";
    }
    o << "</g>\n";
    if (!empty.empty() || plot.series.empty()) {
        std::string names;
        for (const auto& n : empty) names += (names.empty() ? "" : ", ") + n;
        o << "<text class=\"no-data-note\" x=\"" << num(f.left + f.width / 2) << "\" y=\"" << num(f.top + 18)
          << "\" text-anchor=\"middle\" fill=\"#c00000\">"
          << escape(plot.series.empty() ? std::string("no data")
                    : names.size() <= 80 ? "no data: " + names
                                         : "no data for " + std::to_string(empty.size()) +
                                               " series (dashed in the legend)")
          << "</text>\n";
    }
    o << "</svg>\n";
    return o.str();
}

std::string renderRadarPlotSvg(const RadarPlot& plot) {
    if (plot.spokes.size() != plot.values.size())
        throw std::invalid_argument("radar plot: " + std::to_string(plot.spokes.size()) + " spokes but " +
                                    std::to_string(plot.values.size()) + " values");
    double r_max = 0;
    bool any = false;
    for (const double v : plot.values)
        if (std::isfinite(v)) r_max = std::max(r_max, v), any = true;
    if (!(r_max > 0)) r_max = 1;
    const double width = 960, height = 720, cx = 480, cy = 380, radius = 250;
    std::ostringstream o;
    svgOpen(o, width, height, plot.title);
    const std::size_t n = plot.spokes.size();
    const auto angle = [&](std::size_t k) { return kPi / 2 - 2 * kPi * static_cast<double>(k) / std::max<std::size_t>(n, 1); };
    o << "<g class=\"axes\" data-centre-x=\"" << num(cx) << "\" data-centre-y=\"" << num(cy) << "\" data-radius=\""
      << num(radius) << "\" data-r-max=\"" << exact(r_max) << "\">\n";
    for (int ring = 1; ring <= 4; ++ring) {
        const double r = radius * ring / 4;
        const double a = n > 1 ? (angle(0) + angle(1)) / 2 : kPi / 4;  // ring labels between the first two spokes
        o << "<circle cx=\"" << num(cx) << "\" cy=\"" << num(cy) << "\" r=\"" << num(r)
          << "\" fill=\"none\" stroke=\"#cccccc\"/>\n"
          << "<text x=\"" << num(cx + r * std::cos(a) + 3) << "\" y=\"" << num(cy - r * std::sin(a))
          << "\" fill=\"#555555\" font-size=\"10\">"
          << num(r_max * ring / 4, r_max * ring / 4 >= 100 ? 0 : 2) << "</text>\n";
    }
    for (std::size_t k = 0; k < n; ++k) {
        const double ex = cx + radius * std::cos(angle(k)), ey = cy - radius * std::sin(angle(k));
        const double lx = cx + (radius + 14) * std::cos(angle(k)), ly = cy - (radius + 14) * std::sin(angle(k));
        const double c = std::cos(angle(k));
        const char* anchor = c > 0.2 ? "start" : (c < -0.2 ? "end" : "middle");
        const bool missing = !std::isfinite(plot.values[k]);
        o << "<line x1=\"" << num(cx) << "\" y1=\"" << num(cy) << "\" x2=\"" << num(ex) << "\" y2=\"" << num(ey)
          << "\" stroke=\"#999999\"" << (missing ? " stroke-dasharray=\"3,3\"" : "") << "/>\n"
          << "<text class=\"spoke-label\" x=\"" << num(lx) << "\" y=\"" << num(ly + 4) << "\" text-anchor=\"" << anchor
          << "\" font-size=\"11\"" << (missing ? " fill=\"#c00000\"" : "") << ">" << escape(plot.spokes[k])
          << (missing ? " (n/a)" : "") << "</text>\n";
    }
    o << "<text class=\"value-label\" x=\"" << num(cx) << "\" y=\"" << num(height - 16)
      << "\" text-anchor=\"middle\">" << escape(plot.value_label) << "</text>\n";
    o << "</g>\n";
    std::string points;
    o << "<g class=\"values\" stroke=\"#1f6fb4\" fill=\"#1f6fb4\">\n";
    for (std::size_t k = 0; k < n; ++k) {
        const double v = plot.values[k];
        if (!std::isfinite(v)) continue;
        const double r = radius * v / r_max;
        const std::string x = num(cx + r * std::cos(angle(k))), y = num(cy - r * std::sin(angle(k)));
        points += (points.empty() ? "" : " ") + x + "," + y;
        o << "<circle class=\"value\" data-spoke=\"" << escape(plot.spokes[k]) << "\" cx=\"" << x << "\" cy=\"" << y
          << "\" r=\"3\"/>\n";
    }
    if (!points.empty()) o << "<polygon points=\"" << points << "\" fill-opacity=\"0.15\" stroke-width=\"1.5\"/>\n";
    o << "</g>\n";
    if (!any)
        o << "<text class=\"no-data-note\" x=\"" << num(cx) << "\" y=\"" << num(cy) << "\" text-anchor=\"middle\" "
          << "fill=\"#c00000\">no data</text>\n";
    o << "</svg>\n";
    return o.str();
}

std::string renderHeatMapSvg(const HeatMapPlot& plot) {
    const std::size_t nx = plot.x.size(), ny = plot.y.size();
    if (nx == 0 || ny == 0 || plot.values.size() != nx * ny)
        throw std::invalid_argument("heat map: " + std::to_string(plot.values.size()) + " values for a " +
                                    std::to_string(nx) + " x " + std::to_string(ny) + " grid");
    for (const auto* c : {&plot.x, &plot.y})
        for (std::size_t i = 0; i + 1 < c->size(); ++i)
            if (!((*c)[i] < (*c)[i + 1])) throw std::invalid_argument("heat map: grid not strictly increasing");
    const std::vector<double> ex = cellEdges(plot.x), ey = cellEdges(plot.y);
    Frame f;
    f.width = 560;
    f.x = {ex.front(), ex.back()};
    f.y = {ey.front(), ey.back()};
    const Interval v = limitsOf(plot.values);
    bool any_nan = false;
    std::ostringstream o;
    svgOpen(o, 860, 520, plot.title);
    o << "<g class=\"cells\" data-value-min=\"" << exact(v.lo) << "\" data-value-max=\"" << exact(v.hi)
      << "\" stroke=\"none\">\n";
    for (std::size_t j = 0; j < ny; ++j)
        for (std::size_t i = 0; i < nx; ++i) {
            const double val = plot.values[j * nx + i];
            const bool ok = std::isfinite(val);
            any_nan |= !ok;
            const double x0 = f.px(ex[i]), x1 = f.px(ex[i + 1]), y0 = f.py(ey[j + 1]), y1 = f.py(ey[j]);
            o << "<rect x=\"" << num(x0) << "\" y=\"" << num(y0) << "\" width=\"" << num(x1 - x0) << "\" height=\""
              << num(y1 - y0) << "\" fill=\"" << (ok ? rampColour((val - v.lo) / (v.hi - v.lo)) : "#bbbbbb")
              << "\"/>\n";
        }
    o << "</g>\n";
    drawAxes(o, f, plot.x_label, plot.y_label);
    if (plot.has_mark) {
        const double mx = f.px(plot.mark_x), my = f.py(plot.mark_y);
        o << "<g class=\"mark\" data-x=\"" << exact(plot.mark_x) << "\" data-y=\"" << exact(plot.mark_y)
          << "\" stroke=\"white\" stroke-width=\"2\" fill=\"none\">\n"
          << "<circle cx=\"" << num(mx) << "\" cy=\"" << num(my) << "\" r=\"6\"/>\n"
          << "<circle cx=\"" << num(mx) << "\" cy=\"" << num(my) << "\" r=\"8\" stroke=\"black\" stroke-width=\"1\"/>\n"
          << "<text x=\"" << num(mx + 11) << "\" y=\"" << num(my - 8) << "\" stroke=\"none\" fill=\"black\">"
          << escape(plot.mark_label) << "</text>\n</g>\n";
    }
    // Colour bar: 64 bands from the smallest value (bottom) to the largest (top).
    const double bx = f.left + f.width + 30, bw = 20;
    o << "<g class=\"colour-bar\" data-value-min=\"" << exact(v.lo) << "\" data-value-max=\"" << exact(v.hi)
      << "\">\n";
    for (int k = 0; k < 64; ++k) {
        const double y0 = f.top + f.height * (63 - k) / 64.0;
        o << "<rect x=\"" << num(bx) << "\" y=\"" << num(y0) << "\" width=\"" << num(bw) << "\" height=\""
          << num(f.height / 64.0 + 0.5) << "\" fill=\"" << rampColour((k + 0.5) / 64.0) << "\" stroke=\"none\"/>\n";
    }
    o << "<rect x=\"" << num(bx) << "\" y=\"" << num(f.top) << "\" width=\"" << num(bw) << "\" height=\""
      << num(f.height) << "\" fill=\"none\" stroke=\"black\"/>\n";
    const auto vt = ticks(v);
    const int vd = tickDigits(vt);
    for (const double t : vt) {
        const double y = f.top + f.height - (t - v.lo) / (v.hi - v.lo) * f.height;
        o << "<line x1=\"" << num(bx + bw) << "\" y1=\"" << num(y) << "\" x2=\"" << num(bx + bw + 4) << "\" y2=\""
          << num(y) << "\" stroke=\"black\"/>\n<text x=\"" << num(bx + bw + 7) << "\" y=\"" << num(y + 4) << "\">"
          << num(t, vd) << "</text>\n";
    }
    const double lx = bx + bw + 62, ly = f.top + f.height / 2;
    o << "<text class=\"value-label\" x=\"" << num(lx) << "\" y=\"" << num(ly) << "\" text-anchor=\"middle\" "
      << "transform=\"rotate(-90 " << num(lx) << " " << num(ly) << ")\">" << escape(plot.value_label) << "</text>\n";
    o << "</g>\n";
    if (any_nan)
        o << "<text class=\"no-data-note\" x=\"" << num(f.left) << "\" y=\"" << num(f.top - 8)
          << "\" fill=\"#c00000\">grey cells: no value</text>\n";
    o << "</svg>\n";
    return o.str();
}

std::string renderBarChartSvg(const BarChart& chart) {
    if (chart.labels.size() != chart.values.size())
        throw std::invalid_argument("bar chart: " + std::to_string(chart.labels.size()) + " labels but " +
                                    std::to_string(chart.values.size()) + " values");
    std::vector<double> range = chart.values;
    range.push_back(0);
    std::size_t longest = 0;
    for (const auto& l : chart.labels) longest = std::max(longest, l.size() + 6);
    Frame f;
    f.left = std::max(120.0, 20 + 6.5 * longest);
    f.width = 520;
    const double row = 18;
    f.height = std::max(60.0, row * chart.labels.size());
    f.x = limitsOf(range);
    f.y = {0, std::max<double>(1, chart.labels.size())};
    bool any = false;
    std::ostringstream o;
    svgOpen(o, f.left + f.width + 40, f.top + f.height + 60, chart.title);
    drawAxes(o, f, chart.value_label, "", false);
    const double x0 = f.px(0);
    o << "<line class=\"zero\" x1=\"" << num(x0) << "\" y1=\"" << num(f.top) << "\" x2=\"" << num(x0) << "\" y2=\""
      << num(f.top + f.height) << "\" stroke=\"black\"/>\n";
    o << "<g class=\"bars\">\n";
    for (std::size_t k = 0; k < chart.labels.size(); ++k) {
        const double v = chart.values[k], yc = f.top + row * (k + 0.5);
        const bool ok = std::isfinite(v);
        any |= ok;
        o << "<text class=\"bar-label\" x=\"" << num(f.left - 6) << "\" y=\"" << num(yc + 4)
          << "\" text-anchor=\"end\"" << (ok ? "" : " fill=\"#c00000\"") << ">" << escape(chart.labels[k])
          << (ok ? "" : " (n/a)") << "</text>\n";
        if (!ok) continue;
        const double x1 = f.px(v);
        o << "<rect class=\"bar\" data-label=\"" << escape(chart.labels[k]) << "\" x=\"" << num(std::min(x0, x1))
          << "\" y=\"" << num(yc - row * 0.35) << "\" width=\"" << num(std::abs(x1 - x0)) << "\" height=\""
          << num(row * 0.7) << "\" fill=\"" << (v < 0 ? "#1f6fb4" : "#e3731c") << "\"/>\n";
    }
    o << "</g>\n";
    if (!any)
        o << "<text class=\"no-data-note\" x=\"" << num(f.left + f.width / 2) << "\" y=\"" << num(f.top + 18)
          << "\" text-anchor=\"middle\" fill=\"#c00000\">no data</text>\n";
    o << "</svg>\n";
    return o.str();
}

void writeTextFileAtomically(const std::string& path, const std::string& text) {
    const std::string tmp = path + ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        out << text;
        out.close();
        if (!out) throw InputError(path, 0, "", "cannot write the file");
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) throw InputError(path, 0, "", "cannot write the file: " + ec.message());
}

}  // namespace trochlea
