#include "report_python.hpp"

#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string_view>

extern char** environ;

namespace mpcue::detail {
namespace {

namespace fs = std::filesystem;

// The report's exit status when numpy or matplotlib is missing (it has printed the note).
constexpr int kReportNoPlots = 3;

bool holds_report(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(dir / "mpcue" / "report" / "__main__.py", ec);
}

const char* env_or_empty(const char* name) {
  const char* v = std::getenv(name);
  return v == nullptr ? "" : v;
}

}  // namespace

std::optional<std::string> report_package_dir(std::vector<std::string>& looked) {
  if (const std::string_view forced = env_or_empty("MPCUE_PYTHONPATH"); !forced.empty()) {
    if (holds_report(fs::path(forced))) return std::string(forced);
    looked.push_back(fmt::format("MPCUE_PYTHONPATH={}", forced));
    return std::nullopt;  // an explicit choice is not second-guessed
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path beside = exe.parent_path() / "python";
    if (holds_report(beside)) return beside.string();
    looked.push_back(beside.string());
  }
#ifdef MPCUE_INSTALLED_PYTHON_DIR
  if (holds_report(MPCUE_INSTALLED_PYTHON_DIR)) return std::string(MPCUE_INSTALLED_PYTHON_DIR);
  looked.push_back(MPCUE_INSTALLED_PYTHON_DIR);
#endif
  return std::nullopt;
}

bool draw_report(const std::vector<std::string>& args) {
  const std::string_view chosen = env_or_empty("MPCUE_PYTHON");
  const std::string python = chosen.empty() ? "/usr/bin/python3" : std::string(chosen);
  const std::string fix =
      "apt-get install python3 python3-matplotlib, or set MPCUE_PYTHON to a Python 3 with "
      "matplotlib";
  std::vector<std::string> looked;
  const std::optional<std::string> package = report_package_dir(looked);
  if (!package) {
    std::cerr << fmt::format(
        "mpcue: note: no plots: the mpcue.report Python package is not in {} (set "
        "MPCUE_PYTHONPATH to the directory that holds mpcue/report/)\n",
        fmt::join(looked, ", "));
    return false;
  }
  if (python.find('/') != std::string::npos && access(python.c_str(), X_OK) != 0) {
    std::cerr << fmt::format("mpcue: note: no plots: no Python at {} ({})\n", python, fix);
    return false;
  }
  // The child's environment: ours, with the package's directory first on PYTHONPATH.
  std::vector<std::string> env_text;
  const std::string_view old_path = env_or_empty("PYTHONPATH");
  env_text.push_back(old_path.empty() ? fmt::format("PYTHONPATH={}", *package)
                                      : fmt::format("PYTHONPATH={}:{}", *package, old_path));
  for (char** e = environ; *e != nullptr; ++e)
    if (std::strncmp(*e, "PYTHONPATH=", 11) != 0) env_text.emplace_back(*e);
  std::vector<char*> envp;
  for (std::string& s : env_text) envp.push_back(s.data());
  envp.push_back(nullptr);
  std::vector<std::string> argv_text{python, "-m", "mpcue.report"};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& s : argv_text) argv.push_back(s.data());
  argv.push_back(nullptr);

  std::cout.flush();  // the child's lines come after ours
  pid_t pid = 0;
  const int spawned =
      posix_spawnp(&pid, python.c_str(), nullptr, nullptr, argv.data(), envp.data());
  if (spawned != 0) {
    std::cerr << fmt::format("mpcue: note: no plots: cannot start {}: {} ({})\n", python,
                             std::strerror(spawned), fix);
    return false;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return true;
  if (WIFEXITED(status) && WEXITSTATUS(status) == kReportNoPlots) return false;  // noted
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127) {
    std::cerr << fmt::format("mpcue: note: no plots: cannot run {} ({})\n", python, fix);
    return false;
  }
  std::cerr << fmt::format(
      "mpcue: warning: the plots failed ({} -m mpcue.report {}: {}); the run's CSV and JSON are "
      "written\n",
      python, fmt::join(args, " "),
      WIFEXITED(status) ? fmt::format("exit status {}", WEXITSTATUS(status))
                        : fmt::format("signal {}", WTERMSIG(status)));
  return false;
}

}  // namespace mpcue::detail
