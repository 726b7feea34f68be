#include "csv_text.hpp"

#include <charconv>
#include <system_error>

namespace mpcue::detail {
namespace {

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t");
  return s.substr(first, last - first + 1);
}

// A field in double quotes (a spreadsheet's quoted header) is the text inside them.
std::string_view unquote(std::string_view field) {
  if (field.size() >= 2 && field.front() == '"' && field.back() == '"')
    return trim(field.substr(1, field.size() - 2));
  return field;
}

}  // namespace

bool CsvLineReader::next(CsvLine& line) {
  while (position_ < text_.size()) {
    const auto end = text_.find('\n', position_);
    const auto stop = end == std::string_view::npos ? text_.size() : end;
    std::string_view content = text_.substr(position_, stop - position_);
    position_ = stop == text_.size() ? stop : stop + 1;
    ++line_number_;
    if (!content.empty() && content.back() == '\r') content.remove_suffix(1);
    const std::string_view trimmed = trim(content);
    if (trimmed.empty() || trimmed.front() == '#') continue;
    line = {line_number_, content};
    return true;
  }
  return false;
}

void split_fields(std::string_view line, std::vector<std::string_view>& fields) {
  fields.clear();
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      fields.push_back(unquote(trim(line.substr(start))));
      return;
    }
    fields.push_back(unquote(trim(line.substr(start, comma - start))));
    start = comma + 1;
  }
}

NumberStatus parse_number(std::string_view field, double& value) {
  // from_chars rejects a leading '+'; accept it (other writers emit it), but not "+-1".
  if (!field.empty() && field.front() == '+') {
    field.remove_prefix(1);
    if (!field.empty() && field.front() == '-') return NumberStatus::kNotANumber;
  }
  if (field.empty()) return NumberStatus::kNotANumber;
  const char* const end = field.data() + field.size();
  const auto [ptr, ec] = std::from_chars(field.data(), end, value);
  if (ec == std::errc::result_out_of_range) return NumberStatus::kOutOfRange;
  if (ec != std::errc() || ptr != end) return NumberStatus::kNotANumber;
  return NumberStatus::kOk;
}

std::string quote_for_message(std::string_view field) {
  constexpr std::size_t kMaxShown = 32;
  std::string out = "'";
  for (std::size_t i = 0; i < field.size() && i < kMaxShown; ++i) {
    const auto c = static_cast<unsigned char>(field[i]);
    out += (c >= 32 && c < 127) ? static_cast<char>(c) : '?';
  }
  if (field.size() > kMaxShown) out += "...";
  out += "'";
  return out;
}

}  // namespace mpcue::detail
