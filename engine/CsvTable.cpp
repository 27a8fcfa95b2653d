#include "engine/CsvTable.h"

#include "engine/Error.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace trochlea {

CsvTable::CsvTable(std::vector<std::string> columns) : columns_(std::move(columns)) {}

void CsvTable::addComment(const std::string& line) { comments_.push_back(line); }

void CsvTable::addRow(const std::vector<double>& values) {
    if (values.size() != columns_.size())
        throw std::logic_error("CsvTable row has " + std::to_string(values.size()) + " values for " +
                               std::to_string(columns_.size()) + " columns");
    rows_.push_back(values);
}

int CsvTable::columnIndex(const std::string& name) const {
    for (std::size_t i = 0; i < columns_.size(); ++i)
        if (columns_[i] == name) return static_cast<int>(i);
    return -1;
}

std::vector<double> CsvTable::column(const std::string& name) const {
    const int c = columnIndex(name);
    if (c < 0) throw std::out_of_range("no column '" + name + "'");
    std::vector<double> v;
    v.reserve(rows_.size());
    for (const auto& r : rows_) v.push_back(r[c]);
    return v;
}

void CsvTable::write(const std::string& path) const {
    const std::string tmp = path + ".tmp";
    {
        std::ofstream out(tmp);
        if (!out) throw InputError(path, 0, "", "cannot open for writing");
        for (const auto& c : comments_) out << "# " << c << '\n';
        for (std::size_t i = 0; i < columns_.size(); ++i) out << (i ? "," : "") << columns_[i];
        out << '\n';
        char buf[40];
        for (const auto& r : rows_) {
            for (std::size_t i = 0; i < r.size(); ++i) {
                if (i) out << ',';
                if (std::isnan(r[i])) {
                    out << "nan";
                } else {
                    // The shortest text that reads back as the same double (round trip exact, as %.17g, but
                    // 0.03 rather than 0.029999999999999999, and faster).
                    const auto res = std::to_chars(buf, buf + sizeof buf, r[i]);
                    out.write(buf, res.ptr - buf);
                }
            }
            out << '\n';
        }
        out.flush();
        if (!out) throw InputError(path, 0, "", "write failed");
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) throw InputError(path, 0, "", "cannot rename temporary file");
}

CsvTable readCsvTable(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw InputError(path, 0, "", "cannot open CSV file");
    std::string line;
    int lineNo = 0;
    std::vector<std::string> names;
    std::vector<std::string> comments;
    while (std::getline(in, line)) {
        ++lineNo;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.empty() || line[0] == '#') {
            if (!line.empty()) comments.push_back(line.substr(line.size() > 1 && line[1] == ' ' ? 2 : 1));
            continue;
        }
        std::stringstream ss(line);
        std::string cell;
        while (std::getline(ss, cell, ',')) names.push_back(cell);
        break;
    }
    if (names.empty()) throw InputError(path, lineNo, "", "no header row of column names");
    CsvTable t(names);
    for (const auto& c : comments) t.addComment(c);
    while (std::getline(in, line)) {
        ++lineNo;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.empty() || line[0] == '#') continue;
        std::vector<double> row;
        std::stringstream ss(line);
        std::string cell;
        while (std::getline(ss, cell, ',')) {
            if (cell.empty() || cell == "nan" || cell == "NaN") {
                row.push_back(std::numeric_limits<double>::quiet_NaN());
                continue;
            }
            std::size_t used = 0;
            double v = 0;
            // from_chars reads every double written (sub-normals included, which stod rejects as out of range);
            // stod still takes what it accepted before (a leading '+' or blanks).
            const auto fc = std::from_chars(cell.data(), cell.data() + cell.size(), v);
            if (fc.ec == std::errc() && fc.ptr == cell.data() + cell.size()) {
                used = cell.size();
            } else {
                try {
                    v = std::stod(cell, &used);
                } catch (const std::exception&) {
                    used = 0;
                }
            }
            if (used != cell.size())
                throw InputError(path, lineNo, "", "column " + std::to_string(row.size() + 1) + ": '" + cell +
                                                       "' is not a number");
            row.push_back(v);
        }
        if (!line.empty() && line.back() == ',') row.push_back(std::numeric_limits<double>::quiet_NaN());
        if (row.size() != names.size())
            throw InputError(path, lineNo, "", "has " + std::to_string(row.size()) + " cells, the header has " +
                                                   std::to_string(names.size()));
        t.addRow(row);
    }
    return t;
}

}  // namespace trochlea
