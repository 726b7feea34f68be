#pragma once
// Private helpers of the logs stage for reading CSV text: lines, fields, numbers.
// Deliberately small: ',' separates fields, spaces and tabs around a field are ignored, a field
// in double quotes is the text inside them (no escaped quotes, no ',' inside: mpcue's files never
// need them), '#' starts a comment line, blank lines are skipped.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace mpcue::detail {

struct CsvLine {
  std::size_t number = 0;    ///< 1-based line number in the file, for error messages
  std::string_view content;  ///< without the line ending (LF or CRLF)
};

/// Yields the lines that carry data: not blank, not comments.
class CsvLineReader {
 public:
  explicit CsvLineReader(std::string_view text) : text_(text) {}
  bool next(CsvLine& line);

 private:
  std::string_view text_;
  std::size_t position_ = 0;
  std::size_t line_number_ = 0;
};

/// Splits on ',', trims spaces and tabs from each field and removes enclosing double quotes.
void split_fields(std::string_view line, std::vector<std::string_view>& fields);

enum class NumberStatus { kOk, kNotANumber, kOutOfRange };
/// Parses a whole field as a double ("nan", "inf", "-inf" and a leading '+' accepted).
NumberStatus parse_number(std::string_view field, double& value);

/// A field quoted for an error message: printable, at most a few dozen characters.
std::string quote_for_message(std::string_view field);

}  // namespace mpcue::detail
