// A table of named numeric columns with '#' header comment lines, written as CSV atomically (temp file + rename).
// Column names carry their units (`pf_contact_total_N`); numbers are written as the shortest text that reads back as the same double.
#pragma once

#include <string>
#include <vector>

namespace trochlea {

class CsvTable {
public:
    explicit CsvTable(std::vector<std::string> columns);
    void addComment(const std::string& line);       // one header line, without the leading '#'
    void addRow(const std::vector<double>& values);  // must match the column count
    const std::vector<std::string>& columns() const { return columns_; }
    const std::vector<std::vector<double>>& rows() const { return rows_; }
    const std::vector<std::string>& comments() const { return comments_; }  // without the leading '#'
    int columnIndex(const std::string& name) const;  // -1 if absent
    std::vector<double> column(const std::string& name) const;  // throws std::out_of_range if absent
    // Writes to path.tmp then renames over path; throws InputError naming the path on failure.
    void write(const std::string& path) const;

private:
    std::vector<std::string> columns_;
    std::vector<std::string> comments_;
    std::vector<std::vector<double>> rows_;
};

// Reads a CSV written by CsvTable (or any CSV with one header row of names, '#' comments, numeric cells;
// empty or "nan" cells become NaN). Throws InputError naming the file and line on malformed input.
CsvTable readCsvTable(const std::string& path);

}  // namespace trochlea
