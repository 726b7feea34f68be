// The progress line of a long `mpcue run` (issue 9): on stderr, refreshed in place, only when
// stderr is a terminal (forced here by MPCUE_PROGRESS=1, since the test reads a pipe), never
// with --quiet, and nothing at all on a pipe by default.
#include <gtest/gtest.h>

#include <string>

#include "cli_runner.hpp"

namespace {

using mpcue::cli_test::Outcome;
using mpcue::cli_test::run_shell;

std::string run_double_s(const std::string& env, const std::string& extra) {
  const std::string out =
      mpcue::cli_test::fresh_dir("mpcue_progress_", extra.empty() ? "plain" : "quiet").string();
  const Outcome o = run_shell(env + std::string(MPCUE_CLI_PATH) +
                              " run --no-plots --scenario double-s --algorithm washout "
                              "--preprocess side-slip "
                              "--out " +
                              out + " " + extra);
  EXPECT_EQ(o.exit_code, 0) << o.output;
  return o.output;
}

TEST(RunProgress, ForcedProgressLineIsRefreshedInPlaceAndCleared) {
  const std::string out = run_double_s("MPCUE_PROGRESS=1 ", "");
  // The double-s is 1001 ticks at 10 ms: the final report says 100 % of 10.0 s.
  EXPECT_NE(out.find("\r  washout-side-slip"), std::string::npos) << out;
  EXPECT_NE(out.find("100 %  10.0 of 10.0 s simulated"), std::string::npos) << out;
  EXPECT_NE(out.find("s elapsed"), std::string::npos) << out;
  // Progress never ends a line of its own: it is overwritten, then blanked before the summary.
  EXPECT_EQ(out.find("elapsed\n"), std::string::npos) << out;
}

TEST(RunProgress, NothingOnAPipeOrWhenQuiet) {
  const std::string piped = run_double_s("", "");
  EXPECT_EQ(piped.find('\r'), std::string::npos) << piped;
  EXPECT_EQ(piped.find("simulated"), std::string::npos) << piped;
  EXPECT_NE(piped.find("washout-side-slip"), std::string::npos) << piped;  // the usual summary
  const std::string quiet = run_double_s("MPCUE_PROGRESS=1 ", "--quiet");
  EXPECT_EQ(quiet.find("simulated"), std::string::npos) << quiet;
  const std::string off = run_double_s("MPCUE_PROGRESS=0 ", "");
  EXPECT_EQ(off.find("simulated"), std::string::npos) << off;
}

}  // namespace
