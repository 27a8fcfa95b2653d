// CsvTable: round trip, NaN cells, and errors naming the file and line.
#include "engine/CsvTable.h"
#include "engine/Error.h"

#include "TestPaths.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

using trochlea::CsvTable;
using trochlea::InputError;
using trochlea::readCsvTable;

TEST(CsvTable, RoundTripKeepsEveryBitAndComments) {
    const std::string dir = trochlea::test::scratchDir("csv_roundtrip");
    CsvTable t({"flexion_deg", "force_N"});
    t.addComment("units: deg, N");
    t.addRow({0.1, 1.0 / 3.0});
    t.addRow({120, std::nan("")});
    t.write(dir + "/t.csv");
    EXPECT_FALSE(std::filesystem::exists(dir + "/t.csv.tmp"));
    const CsvTable r = readCsvTable(dir + "/t.csv");
    ASSERT_EQ(r.rows().size(), 2u);
    EXPECT_EQ(r.rows()[0][0], 0.1);
    EXPECT_EQ(r.rows()[0][1], 1.0 / 3.0);
    EXPECT_TRUE(std::isnan(r.rows()[1][1]));
    EXPECT_EQ(r.column("flexion_deg")[1], 120);
    EXPECT_EQ(r.columnIndex("nope"), -1);
}

// Cells are written as the shortest text that reads back as the same double: every bit survives for awkward
// values (a sub-normal, the largest double, negative zero, 1e-300, a sampling time), and 0.03 is "0.03".
TEST(CsvTable, CellsAreTheShortestExactText) {
    const std::string dir = trochlea::test::scratchDir("csv_shortest");
    const std::vector<double> values = {0.03, 7.0100000000000001, 1.0 / 3.0, -0.0, 4.9e-324, 1.7976931348623157e308,
                                        1e-300, -123456.789, 3 * 0.01};
    CsvTable t({"v"});
    for (double v : values) t.addRow({v});
    t.write(dir + "/t.csv");
    const CsvTable r = readCsvTable(dir + "/t.csv");
    ASSERT_EQ(r.rows().size(), values.size());
    for (std::size_t i = 0; i < values.size(); ++i) {
        EXPECT_EQ(std::memcmp(&r.rows()[i][0], &values[i], sizeof(double)), 0) << values[i];
    }
    std::ifstream in(dir + "/t.csv");
    std::string header, first, second;
    std::getline(in, header);
    std::getline(in, first);
    std::getline(in, second);
    EXPECT_EQ(first, "0.03");
    EXPECT_EQ(second, "7.01");
}

TEST(CsvTable, RowOfWrongWidthIsALogicError) {
    CsvTable t({"a", "b"});
    EXPECT_THROW(t.addRow({1}), std::logic_error);
}

TEST(CsvTable, MalformedCellNamesFileAndLine) {
    const std::string dir = trochlea::test::scratchDir("csv_bad");
    {
        std::ofstream f(dir + "/bad.csv");
        f << "# comment\nx,y\n1,2\n3,abc\n";
    }
    try {
        readCsvTable(dir + "/bad.csv");
        FAIL() << "no error";
    } catch (const InputError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("bad.csv:4"), std::string::npos) << m;
        EXPECT_NE(m.find("'abc'"), std::string::npos) << m;
    }
    {
        std::ofstream f(dir + "/short.csv");
        f << "x,y\n1\n";
    }
    EXPECT_THROW(readCsvTable(dir + "/short.csv"), InputError);
    EXPECT_THROW(readCsvTable(dir + "/missing.csv"), InputError);
}
