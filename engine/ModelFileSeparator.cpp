// Model-file section pf_contact.separator: the cartilage separator's law (mm, N/mm^exponent, s/m in the file; m,
// N/m^exponent, s/m out), its patellar sphere and its points (inline [x, y, z, nx, ny, nz] in mm, a CSV file, or
// the femoral component's vertices).
#include <cmath>
#include <fstream>
#include <sstream>

#include "engine/ModelFileSections.h"
#include "engine/Units.h"


namespace trochlea::modelfile {

namespace {

const char* const kColumns[6] = {"x_mm", "y_mm", "z_mm", "nx", "ny", "nz"};

std::string trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t\r");
    if (b == std::string::npos) return "";
    return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

std::vector<std::string> splitCommas(const std::string& line) {
    std::vector<std::string> out;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) out.push_back(trim(cell));
    if (!line.empty() && line.back() == ',') out.push_back("");
    return out;
}

// A point from six numbers (mm, then a direction); `fail` reports with the column index (-1: the row).
template <class Fail>
SeparatorPoint pointFrom(const double v[6], Fail fail) {
    SeparatorPoint p;
    p.p_F = Vec3(v[0], v[1], v[2]) * units::kMmToM;
    const Vec3 n(v[3], v[4], v[5]);
    const double len = n.norm();
    if (!(len > 1e-12)) fail(3, "expected a nonzero normal (nx, ny, nz), got (0, 0, 0)");
    p.n_F = n / len;
    return p;
}

}  // namespace

std::vector<SeparatorPoint> readSeparatorPointsCsv(const std::string& path) {
    std::ifstream in(path);
    if (!in.is_open()) throw InputError(path, 0, "", "cannot open the separator points file for reading");
    std::vector<SeparatorPoint> points;
    std::string line;
    int lineNo = 0;
    bool header = false;
    while (std::getline(in, line)) {
        ++lineNo;
        const std::string t = trim(line);
        if (t.empty() || t[0] == '#') continue;
        const std::vector<std::string> cells = splitCommas(t);
        if (!header) {
            bool ok = cells.size() == 6;
            for (int i = 0; ok && i < 6; ++i) ok = cells[i] == kColumns[i];
            if (!ok)
                throw InputError(path, lineNo, "",
                                 "expected the header x_mm,y_mm,z_mm,nx,ny,nz (a position in mm in the femur frame "
                                 "and an outward normal), got '" + t + "'");
            header = true;
            continue;
        }
        if (cells.size() != 6)
            throw InputError(path, lineNo, "",
                             "expected six values x_mm,y_mm,z_mm,nx,ny,nz, got " + std::to_string(cells.size()));
        double v[6];
        for (int i = 0; i < 6; ++i) {
            char* end = nullptr;
            v[i] = std::strtod(cells[i].c_str(), &end);
            if (cells[i].empty() || *end != '\0' || !std::isfinite(v[i]))
                throw InputError(path, lineNo, kColumns[i], "expected a finite number, got '" + cells[i] + "'");
        }
        points.push_back(pointFrom(v, [&](int col, const std::string& msg) -> void {
            throw InputError(path, lineNo, kColumns[col], msg);
        }));
    }
    if (!header) throw InputError(path, lineNo, "", "no header x_mm,y_mm,z_mm,nx,ny,nz: the file is empty");
    if (points.empty()) throw InputError(path, lineNo, "", "no separator points after the header");
    return points;
}

CartilageSeparatorModel parseSeparator(YamlMap sep, const Context& ctx) {
    CartilageSeparatorModel m;
    m.clearance = lengthMm(sep, "clearance_mm", NumberRange::positive(), m.clearance);
    m.exponent = sep.number("exponent", "", NumberRange::inRange(1, 10), m.exponent);
    const double k_file = sep.number("stiffness_N_per_mm_n", "N/mm^exponent per point", NumberRange::positive());
    m.stiffness = k_file * std::pow(units::kMToMm, m.exponent);  // F = k_file (delta_mm)^n = k_SI (delta_m)^n
    m.damping = sep.number("damping_s_per_m", "s/m", NumberRange::nonNegative(), m.damping);
    if (auto sphere = sep.optionalMap("sphere")) {
        m.sphere_centre_P = sphere->vec3("centre_mm", "mm") * units::kMmToM;
        m.sphere_radius = units::mm(sphere->number("radius_mm", "mm", NumberRange::positive()));
        sphere->finish();
    }
    const std::string source = sep.exactlyOne({"points_mm", "points_file", "points_from"});
    if (source == "points_mm") {
        m.source = CartilageSeparatorModel::Points::Given;
        for (const YamlValue& item : sep.sequence("points_mm", 1)) {
            if (!item.node().IsSequence() || item.node().size() != 6)
                item.fail("expected [x, y, z, nx, ny, nz]: a position in mm (femur frame) and an outward normal, got " +
                          item.found());
            const auto items = item.sequence();
            double v[6];
            for (int i = 0; i < 6; ++i) v[i] = items[i].number(i < 3 ? "mm" : "");
            m.points.push_back(pointFrom(v, [&](int col, const std::string& msg) -> void { items[col].fail(msg); }));
        }
    } else if (source == "points_file") {
        m.source = CartilageSeparatorModel::Points::Given;
        m.points = readSeparatorPointsCsv(
            existingFile(sep.at("points_file", "a CSV file x_mm,y_mm,z_mm,nx,ny,nz"), ctx, "separator points file"));
    } else {
        sep.at("points_from", "").choice({"femoral_component"});
        m.source = CartilageSeparatorModel::Points::FemoralComponent;
    }
    sep.finish();
    return m;
}

}  // namespace trochlea::modelfile
