#pragma once
// A table of results (named columns of doubles) written as CSV, for plotting and comparison
// outside mpcue. Set-up/offline code: allocates and throws.

#include <filesystem>
#include <initializer_list>
#include <span>
#include <string>
#include <vector>

namespace mpcue {

class CsvTable {
 public:
  /// Throws std::invalid_argument if there are no columns, a name is empty, repeated, or holds a
  /// character that would break the CSV (',', '"', a line break).
  explicit CsvTable(std::vector<std::string> column_names);

  /// Throws std::invalid_argument unless the row has one value per column.
  void add_row(std::span<const double> values);
  void add_row(std::initializer_list<double> values) {
    add_row(std::span<const double>(values.begin(), values.size()));
  }

  [[nodiscard]] const std::vector<std::string>& column_names() const { return names_; }
  [[nodiscard]] std::size_t row_count() const { return values_.size() / names_.size(); }
  [[nodiscard]] double at(std::size_t row, std::size_t column) const {
    return values_.at(row * names_.size() + column);
  }

 private:
  std::vector<std::string> names_;
  std::vector<double> values_;  // row-major
};

/// The table as CSV text: a header row, then one line per row, each value with 9 significant
/// digits ("%.9g": enough for any float-derived result, readable), NaN as "nan".
[[nodiscard]] std::string format_csv(const CsvTable& table);

/// Writes format_csv(table). Throws InputError naming the path when its directory does not exist
/// or the file cannot be written.
void write_csv(const CsvTable& table, const std::filesystem::path& path);

}  // namespace mpcue
