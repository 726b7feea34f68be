#pragma once
// The one exception type of the logs stage (the report stage throws it too): a problem with a file
// someone gave us (malformed, missing, unwritable). The message is a single line that names the
// file and, where it applies, the line: "log.csv:17: expected 19 fields, got 12".

#include <stdexcept>
#include <string>

namespace mpcue {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace mpcue
