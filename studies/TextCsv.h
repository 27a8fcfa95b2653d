// A CSV of text cells (names, statuses, reasons next to numbers), RFC 4180 quoting where needed, written
// atomically like CsvTable (temp file + rename). Numbers are formatted by the caller.
#pragma once

#include <string>
#include <vector>

namespace trochlea {

// Throws InputError naming `path` when it cannot be written. `comments` become '#' lines before the header.
void writeTextCsv(const std::string& path, const std::vector<std::string>& comments,
                  const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows);

// A number as the shortest text that reads back as the same double (as CsvTable writes), "nan" for NaN.
std::string csvNumber(double v);

}  // namespace trochlea
