#include "isa/record/telemetry_csv.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "../control/allocation_counter.hpp"
#include "recording_parser.hpp"

namespace isa::record {
namespace {

// The field names of struct Telemetry, in order, read from idl/isa.idl itself.
std::vector<std::string> idl_telemetry_fields() {
  std::ifstream file(std::string(ISA_SOURCE_DIR) + "/idl/isa.idl");
  std::stringstream content;
  content << file.rdbuf();
  const std::string text = content.str();
  const std::size_t begin = text.find("struct Telemetry {");
  const std::size_t end = text.find("};", begin);
  std::vector<std::string> fields;
  if (begin == std::string::npos || end == std::string::npos) return fields;
  const std::string body =
      std::regex_replace(text.substr(begin, end - begin), std::regex("//[^\n]*"), "");
  const std::regex field(R"(\s(\w+);)");
  for (auto it = std::sregex_iterator(body.begin(), body.end(), field);
       it != std::sregex_iterator(); ++it)
    fields.push_back((*it)[1]);
  return fields;
}

// The unit suffix of the IDL field names (design.md: the unit in the name).
const std::map<std::string, std::string> kSuffixOfUnit = {
    {"m", "_m"},   {"m/s", "_m_s"}, {"m/s^2", "_m_s2"}, {"m/s^3", "_m_s3"}, {"N", "_N"},
    {"Pa", "_Pa"}, {"A", "_A"},     {"s", "_s"},        {"ns", "_ns"},      {"-", ""},
    {"id", ""},    {"count", ""},   {"enum", ""},       {"bits", ""}};

TEST(TelemetryCsv, OneColumnPerTelemetryFieldInIdlOrderWithItsUnit) {
  const std::vector<std::string> fields = idl_telemetry_fields();
  ASSERT_EQ(fields.size(), 33u);
  ASSERT_EQ(columns().size(), fields.size());
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const Column& column = columns()[i];
    ASSERT_TRUE(kSuffixOfUnit.contains(column.unit)) << column.name << " [" << column.unit << "]";
    EXPECT_EQ(std::string(column.name) + kSuffixOfUnit.at(column.unit), fields[i])
        << "column " << i;
  }
  const std::string header = header_row();
  EXPECT_EQ(std::count(header.begin(), header.end(), ','), 32);
  EXPECT_TRUE(header.starts_with("actuator_id [id],sequence_number [count],sample_time [ns],"));
  EXPECT_NE(header.find(",chamber_pressure_1 [Pa],"), std::string::npos);
  EXPECT_TRUE(header.ends_with(",limit_flags [bits]\n"));
}

TEST(TelemetryCsv, RowCarriesEveryFieldExactly) {
  RowBuilder builder;
  for (std::uint64_t sequence : {0ull, 1ull, 12345ull, 9'999'999'999ull}) {
    const std::string row(format_row(test::patterned_telemetry(7, sequence), builder));
    ASSERT_TRUE(row.ends_with('\n'));
    const std::vector<double> expected = test::patterned_row(7, sequence);
    std::stringstream cells(row.substr(0, row.size() - 1));
    std::string cell;
    std::size_t i = 0;
    for (; std::getline(cells, cell, ','); ++i) {
      ASSERT_LT(i, expected.size());
      double value = 0;
      std::from_chars(cell.data(), cell.data() + cell.size(), value);
      EXPECT_EQ(value, expected[i]) << "column " << columns()[i].name << " cell '" << cell << "'";
    }
    EXPECT_EQ(i, expected.size());
  }
}

TEST(TelemetryCsv, DoublesAndIntegersRoundTripBitForBit) {
  std::mt19937_64 random(20261214);
  std::uniform_int_distribution<std::uint64_t> bits;
  RowBuilder builder;
  std::vector<double> values = {0.1,
                                -0.0,
                                1e-320,
                                std::numeric_limits<double>::max(),
                                std::numeric_limits<double>::min(),
                                1.0 / 3.0};
  for (int i = 0; i < 20000; ++i) {
    const double value = std::bit_cast<double>(bits(random));
    if (std::isfinite(value)) values.push_back(value);
  }
  for (const double value : values) {
    isa_v2_Telemetry sample{};
    sample.force_N = value;
    sample.sequence_number = std::numeric_limits<std::uint64_t>::max();
    sample.sample_time_ns = std::numeric_limits<std::int64_t>::min();
    const std::string row(format_row(sample, builder));
    std::vector<std::string> cells;
    std::stringstream stream(row);
    for (std::string cell; std::getline(stream, cell, ',');) cells.push_back(cell);
    double parsed = 0;
    std::from_chars(cells[7].data(), cells[7].data() + cells[7].size(), parsed);
    ASSERT_EQ(std::bit_cast<std::uint64_t>(parsed), std::bit_cast<std::uint64_t>(value))
        << cells[7];
    ASSERT_EQ(cells[1], "18446744073709551615");
    ASSERT_EQ(cells[2], "-9223372036854775808");
  }
}

TEST(TelemetryCsv, FormattingARowAllocatesNothing) {
  RowBuilder builder;
  const isa_v2_Telemetry sample = test::patterned_telemetry(1, 424242);
  control::testing::AllocationCounter counter;
  std::size_t bytes = 0;
  for (int i = 0; i < 1000; ++i) bytes += format_row(sample, builder).size();
  EXPECT_EQ(counter.allocations(), 0);
  EXPECT_GT(bytes, 1000u * 33u);
}

}  // namespace
}  // namespace isa::record
