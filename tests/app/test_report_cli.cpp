// `mpcue run` draws its figures and report.html through Python (mpcue.report, matplotlib) and,
// without Python or the package, still writes its data, says so in one line and exits 0
// (docs/outputs.md, "How mpcue finds Python"). The figures' content: tests/python/.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <string>

#include "cli_runner.hpp"

namespace mpcue {
namespace {

using namespace cli_test;

std::string bytes(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

// A PNG by its signature and IHDR size (PNG specification, 5.2 and 11.2.2), an SVG by its root.
void expect_png(const fs::path& p) {
  const std::string b = bytes(p);
  ASSERT_GT(b.size(), 33u) << p;
  EXPECT_EQ(b.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << p;
  EXPECT_EQ(b.substr(12, 4), "IHDR") << p;
  const auto be32 = [&](std::size_t i) {
    return (static_cast<unsigned char>(b[i]) << 24) | (static_cast<unsigned char>(b[i + 1]) << 16) |
           (static_cast<unsigned char>(b[i + 2]) << 8) | static_cast<unsigned char>(b[i + 3]);
  };
  EXPECT_GE(be32(16), 400u) << p;  // width, px
  EXPECT_GE(be32(20), 300u) << p;  // height, px
}

void expect_svg(const fs::path& p) {
  const std::string b = bytes(p);
  EXPECT_NE(b.find("<svg"), std::string::npos) << p;
  EXPECT_NE(b.find("</svg>"), std::string::npos) << p;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto i = text.find(what); i != std::string::npos; i = text.find(what, i + 1)) ++n;
  return n;
}

TEST(ReportCli, RunsAreDrawnWithPythonPerRunAndCompared) {
  const fs::path out = fresh_dir("mpcue_report_", "both");
  const Outcome o =
      run("run --scenario double-s --algorithm washout --preprocess both --quiet --out " +
          out.string());
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_EQ(o.output.find("note: no plots"), std::string::npos) << o.output;
  for (const char* variant : {"washout-baseline", "washout-side-slip"}) {
    for (const char* f : {"lateral", "yaw", "displacement"}) {
      expect_png(out / variant / (std::string(f) + ".png"));
      expect_svg(out / variant / (std::string(f) + ".svg"));
    }
    EXPECT_TRUE(fs::exists(out / variant / "report.html"));
    EXPECT_TRUE(fs::exists(out / variant / "config.toml"));
    EXPECT_FALSE(fs::exists(out / variant / "legs.png"));  // not a hexapod
  }
  // One algorithm: its comparison is the primary one, unprefixed.
  for (const char* f : {"lateral", "yaw", "displacement"}) {
    expect_png(out / (std::string(f) + ".png"));
    expect_svg(out / (std::string(f) + ".svg"));
  }
  const std::string html = bytes(out / "report.html");
  EXPECT_NE(html.find("washout-baseline"), std::string::npos);
  EXPECT_NE(html.find("washout-side-slip"), std::string::npos);
}

TEST(ReportCli, HexapodRunsHaveTheLegsFigure) {
  const fs::path out = fresh_dir("mpcue_report_", "hexapod");
  const Outcome o = run(
      "run --scenario double-s --algorithm washout --preprocess side-slip --platform dim-hexapod "
      "--quiet --out " +
      out.string());
  ASSERT_EQ(o.exit_code, 0) << o.output;
  expect_png(out / "legs.png");
  expect_svg(out / "legs.svg");
}

// What a run without plots still writes, and that it wrote no figure.
void expect_data_only(const fs::path& out) {
  for (const char* f : {"trajectory.csv", "metrics.json", "config.toml", "platform.toml"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  for (const char* f : {"lateral.png", "lateral.svg", "report.html"})
    EXPECT_FALSE(fs::exists(out / f)) << f;
}

TEST(ReportCli, WithoutPythonTheRunSaysSoOnceAndKeepsItsExitStatus) {
  const fs::path out = fresh_dir("mpcue_report_", "no_python");
  const Outcome o = run_shell("MPCUE_PYTHON=/nonexistent/python3 " + std::string(MPCUE_CLI_PATH) +
                              " run --scenario double-s --algorithm washout --preprocess "
                              "side-slip --quiet --out " +
                              out.string());
  EXPECT_EQ(o.exit_code, 0) << o.output;
  EXPECT_EQ(count(o.output, "mpcue: note: no plots: "), 1u) << o.output;
  EXPECT_EQ(count(o.output, "\n"), 1u) << o.output;  // one line, nothing else with --quiet
  EXPECT_NE(o.output.find("/nonexistent/python3"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("python3-matplotlib"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("MPCUE_PYTHON"), std::string::npos) << o.output;
  expect_data_only(out);
}

TEST(ReportCli, WithoutMatplotlibTheRunSaysWhatToInstall) {
  // A Python that cannot import matplotlib: Debian's, with an empty module of that name that
  // fails on import, first on its path.
  const fs::path dir = fresh_dir("mpcue_report_", "no_matplotlib");
  fs::create_directories(dir / "shadow" / "matplotlib");
  std::ofstream(dir / "shadow" / "matplotlib" / "__init__.py") << "raise ImportError('absent')\n";
  const fs::path out = dir / "out";
  const Outcome o = run_shell("PYTHONPATH=" + (dir / "shadow").string() +
                              " MPCUE_PYTHON=" + MPCUE_PYTHON + " " + MPCUE_CLI_PATH +
                              " run --scenario double-s --algorithm washout --preprocess "
                              "side-slip --quiet --out " +
                              out.string());
  EXPECT_EQ(o.exit_code, 0) << o.output;
  EXPECT_EQ(count(o.output, "mpcue: note: no plots: "), 1u) << o.output;
  EXPECT_EQ(count(o.output, "\n"), 1u) << o.output;
  EXPECT_NE(o.output.find("matplotlib"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("apt-get install python3-matplotlib"), std::string::npos) << o.output;
  expect_data_only(out);
}

TEST(ReportCli, WithoutTheReportPackageTheRunSaysWhereItLooked) {
  const fs::path out = fresh_dir("mpcue_report_", "no_package");
  const Outcome o =
      run_shell("MPCUE_PYTHONPATH=/nonexistent/mpcue-python " + std::string(MPCUE_CLI_PATH) +
                " run --scenario double-s --algorithm washout --preprocess "
                "side-slip --quiet --out " +
                out.string());
  EXPECT_EQ(o.exit_code, 0) << o.output;
  EXPECT_EQ(count(o.output, "mpcue: note: no plots: "), 1u) << o.output;
  EXPECT_NE(o.output.find("/nonexistent/mpcue-python"), std::string::npos) << o.output;
  expect_data_only(out);
}

TEST(ReportCli, NoPlotsStartsNoPython) {
  // With --no-plots not even a missing interpreter is noticed: Python is not started.
  const fs::path out = fresh_dir("mpcue_report_", "no_plots");
  const Outcome o = run_shell("MPCUE_PYTHON=/nonexistent/python3 " + std::string(MPCUE_CLI_PATH) +
                              " run --no-plots --scenario double-s --algorithm washout "
                              "--preprocess side-slip --quiet --out " +
                              out.string());
  EXPECT_EQ(o.exit_code, 0) << o.output;
  EXPECT_EQ(o.output, "");
  expect_data_only(out);
}

TEST(ReportCli, TheConfigurationWrittenIsTheOneUsed) {
  // config.toml and platform.toml read back as --config and --platform give the same run.
  const fs::path a = fresh_dir("mpcue_report_", "config_a");
  const fs::path b = fresh_dir("mpcue_report_", "config_b");
  ASSERT_EQ(run("run --no-plots --scenario slalom --algorithm washout --preprocess baseline "
                "--platform dim-hexapod --quiet --out " +
                a.string())
                .exit_code,
            0);
  const Outcome o = run("run --no-plots --scenario slalom --algorithm washout --config " +
                        (a / "config.toml").string() + " --platform " +
                        (a / "platform.toml").string() + " --quiet --out " + b.string());
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_EQ(bytes(a / "trajectory.csv"), bytes(b / "trajectory.csv"));
}

}  // namespace
}  // namespace mpcue
