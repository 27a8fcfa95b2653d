#include "studies/TextCsv.h"

#include "engine/Error.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>

namespace trochlea {

namespace {
std::string cell(const std::string& s) {
    if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
    std::string q = "\"";
    for (const char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
    return q + "\"";
}
void writeRow(std::ofstream& out, const std::vector<std::string>& row) {
    for (std::size_t i = 0; i < row.size(); ++i) out << (i ? "," : "") << cell(row[i]);
    out << '\n';
}
}  // namespace

void writeTextCsv(const std::string& path, const std::vector<std::string>& comments,
                  const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows) {
    const std::string tmp = path + ".tmp";
    {
        std::ofstream out(tmp);
        if (!out) throw InputError(path, 0, "", "cannot open for writing");
        for (const auto& c : comments) out << "# " << c << '\n';
        writeRow(out, header);
        for (const auto& r : rows) writeRow(out, r);
        out.flush();
        if (!out) throw InputError(path, 0, "", "write failed");
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) throw InputError(path, 0, "", "cannot rename temporary file");
}

std::string csvNumber(double v) {
    if (std::isnan(v)) return "nan";
    char buf[40];  // the shortest text that reads back as the same double (as engine/CsvTable's cells)
    const auto res = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, res.ptr);
}

}  // namespace trochlea
