#include "mpcue/logs/csv_table.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "mpcue/logs/file_io.hpp"

namespace mpcue {

CsvTable::CsvTable(std::vector<std::string> column_names) : names_(std::move(column_names)) {
  if (names_.empty()) throw std::invalid_argument("CsvTable: needs at least one column");
  for (std::size_t i = 0; i < names_.size(); ++i) {
    const std::string& n = names_[i];
    if (n.empty()) throw std::invalid_argument(fmt::format("CsvTable: column {} has no name", i));
    if (n.find_first_of(",\"\r\n") != std::string::npos) {
      throw std::invalid_argument(
          fmt::format("CsvTable: column name '{}' holds a ',', '\"' or "
                      "line break",
                      n));
    }
    if (std::find(names_.begin(), names_.begin() + static_cast<std::ptrdiff_t>(i), n) !=
        names_.begin() + static_cast<std::ptrdiff_t>(i)) {
      throw std::invalid_argument(fmt::format("CsvTable: duplicate column '{}'", n));
    }
  }
}

void CsvTable::add_row(std::span<const double> values) {
  if (values.size() != names_.size()) {
    throw std::invalid_argument(
        fmt::format("CsvTable::add_row: {} values for {} columns", values.size(), names_.size()));
  }
  values_.insert(values_.end(), values.begin(), values.end());
}

std::string format_csv(const CsvTable& table) {
  std::string out = fmt::format("{}\n", fmt::join(table.column_names(), ","));
  const std::size_t columns = table.column_names().size();
  for (std::size_t r = 0; r < table.row_count(); ++r) {
    for (std::size_t c = 0; c < columns; ++c) {
      if (c) out += ',';
      // %.9g prints non-finite values as nan / inf / -inf, which the readers accept.
      out += fmt::format("{:.9g}", table.at(r, c));
    }
    out += '\n';
  }
  return out;
}

void write_csv(const CsvTable& table, const std::filesystem::path& path) {
  detail::write_file(path, format_csv(table));
}

}  // namespace mpcue
