#pragma once
// Helpers of the end-to-end tests that run the real CLI (MPCUE_CLI_PATH): run it (to its end, or
// in the background while the test plays simulator and controller), make a fresh output folder,
// read its metrics.json and trajectory.csv.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace mpcue::cli_test {

namespace fs = std::filesystem;

struct Outcome {
  int exit_code;
  std::string output;  // stdout and stderr
};

/// Runs a shell command to its end; its exit code and output (stdout and stderr).
inline Outcome run_shell(const std::string& command) {
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (pipe && fgets(buf.data(), buf.size(), pipe)) out += buf.data();
  const int status = pipe ? pclose(pipe) : -1;
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

/// Runs `mpcue ARGS` and returns its exit code and output.
inline Outcome run(const std::string& args) {
  return run_shell(std::string(MPCUE_CLI_PATH) + " " + args);
}

/// A shell command (stderr joined to stdout) run to its end on its own thread, so that the test
/// can meanwhile talk to it; its output and exit code once done(). The destructor waits for it.
class BackgroundCommand {
 public:
  explicit BackgroundCommand(const std::string& command)
      : thread_([this, command] {
          const Outcome o = run_shell(command);
          output_ = o.output;
          exit_code_ = o.exit_code;
          done_.store(true);
        }) {}
  ~BackgroundCommand() { thread_.join(); }
  BackgroundCommand(const BackgroundCommand&) = delete;
  BackgroundCommand& operator=(const BackgroundCommand&) = delete;
  [[nodiscard]] bool done() const { return done_.load(); }
  [[nodiscard]] int exit_code() const { return exit_code_; }           ///< valid once done()
  [[nodiscard]] const std::string& output() const { return output_; }  ///< valid once done()

 private:
  std::string output_;
  int exit_code_ = -1;
  std::atomic<bool> done_{false};
  std::thread thread_;  // last: starts once the rest is initialised
};

/// An empty directory for one test's outputs. Its name carries the running test's own name,
/// since ctest runs the tests in parallel and two tests may ask for the same prefix and name.
inline fs::path fresh_dir(const std::string& prefix, const std::string& name) {
  const testing::TestInfo* test = testing::UnitTest::GetInstance()->current_test_info();
  std::string owner = test == nullptr ? std::string("outside_a_test")
                                      : std::string(test->test_suite_name()) + "." + test->name();
  for (char& c : owner) {
    if (c == '/') c = '_';  // parameterised tests are named Suite/Test/Param
  }
  const fs::path d = fs::path(testing::TempDir()) / owner / (prefix + name);
  fs::create_directories(d.parent_path());
  fs::remove_all(d);
  return d;
}

inline nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

/// A CSV file (header line, numbers) as columns by name.
inline std::map<std::string, std::vector<double>> read_csv(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream hs(line);
  for (std::string n; std::getline(hs, n, ',');) names.push_back(n);
  std::map<std::string, std::vector<double>> cols;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::size_t i = 0;
    for (std::string v; std::getline(ls, v, ',') && i < names.size(); ++i)
      cols[names[i]].push_back(std::stod(v));
  }
  return cols;
}

}  // namespace mpcue::cli_test
