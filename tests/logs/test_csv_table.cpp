// The results table writer: header, 9 significant digits, non-finite values, clear errors.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "mpcue/logs/csv_table.hpp"
#include "mpcue/logs/input_error.hpp"

namespace mpcue {
namespace {

TEST(CsvTable, FormatsHeaderAndRowsWithNineDigits) {
  CsvTable table({"t", "f_y", "note"});
  table.add_row({0.0, 1.0 / 3.0, -2.5e-7});
  table.add_row({0.01, std::nan(""), -INFINITY});
  EXPECT_EQ(format_csv(table), "t,f_y,note\n0,0.333333333,-2.5e-07\n0.01,nan,-inf\n");
}

TEST(CsvTable, NineDigitsReadBackWithinFloatPrecision) {
  CsvTable table({"x"});
  const double x = 12345.678901234;
  table.add_row({x});
  std::istringstream in(format_csv(table));
  std::string header, value;
  std::getline(in, header);
  std::getline(in, value);
  EXPECT_NEAR(std::stod(value), x, 1e-9 * x);
}

TEST(CsvTable, RefusesBadShapesAndNames) {
  EXPECT_THROW(CsvTable({}), std::invalid_argument);
  EXPECT_THROW(CsvTable({"a", ""}), std::invalid_argument);
  EXPECT_THROW(CsvTable({"a", "a"}), std::invalid_argument);
  EXPECT_THROW(CsvTable({"a,b"}), std::invalid_argument);
  CsvTable table({"a", "b"});
  EXPECT_THROW(table.add_row({1.0}), std::invalid_argument);
  EXPECT_EQ(table.row_count(), 0u);
}

TEST(CsvTable, WritesFilesAndNamesTheMissingDirectory) {
  CsvTable table({"a"});
  table.add_row({1.5});
  const auto dir = std::filesystem::temp_directory_path() / "mpcue_io_csv_table";
  std::filesystem::create_directories(dir);
  write_csv(table, dir / "out.csv");
  std::ifstream in(dir / "out.csv");
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), "a\n1.5\n");
  std::filesystem::remove_all(dir);
  try {
    write_csv(table, "/nonexistent-mpcue-dir/sub/out.csv");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "/nonexistent-mpcue-dir/sub/out.csv: cannot write: directory "
              "'/nonexistent-mpcue-dir/sub' does not exist");
  }
  // A directory that exists but is not writable: the system's reason is given.
  if (std::filesystem::exists("/proc/1")) {
    EXPECT_THROW(write_csv(table, "/proc/1/out.csv"), InputError);
  }
}

}  // namespace
}  // namespace mpcue
