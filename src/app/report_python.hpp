#pragma once
// The figures and HTML reports of `mpcue run` and `mpcue workspace` are drawn by the Python
// package mpcue.report (matplotlib, python/mpcue/report/), run as a child process on the files
// the C++ side wrote (docs/outputs.md, "How mpcue finds Python").

#include <optional>
#include <string>
#include <vector>

namespace mpcue::detail {

/// The directory to put on PYTHONPATH so that `import mpcue.report` works, in this order: env
/// MPCUE_PYTHONPATH; <dir of the mpcue executable>/python if it holds mpcue/report/;
/// MPCUE_INSTALLED_PYTHON_DIR (compile definition of installed builds) if it holds it.
/// Empty if none; `looked` then lists where it looked.
[[nodiscard]] std::optional<std::string> report_package_dir(std::vector<std::string>& looked);

/// Runs `$MPCUE_PYTHON -m mpcue.report ARGS` (MPCUE_PYTHON default /usr/bin/python3). Never
/// throws and never changes the caller's exit status: without Python, the package or
/// matplotlib, prints one line "mpcue: note: no plots: ..." (what is missing, how to fix it) on
/// stderr; if the report itself fails, one "mpcue: warning: ..." line. Returns whether it drew.
bool draw_report(const std::vector<std::string>& args);

}  // namespace mpcue::detail
