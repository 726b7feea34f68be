// The results table `mpcue run` prints (report/results_table.hpp).

#include "mpcue/report/results_table.hpp"

#include <gtest/gtest.h>

#include <sstream>

namespace mpcue {
namespace {

TEST(ResultsTable, AVariantIsNamedByAlgorithmAndPreprocessing) {
  EXPECT_EQ(variant_name("mpc", PreprocessingMode::kBaseline), "mpc-baseline");
  EXPECT_EQ(variant_name("washout", PreprocessingMode::kSideSlip), "washout-side-slip");
}

TEST(ResultsTable, WithoutRunsOnlyTheHeaderAndTheLegendArePrinted) {
  std::ostringstream out;
  print_results_table(out, {}, {});
  const std::string text = out.str();
  EXPECT_NE(text.find("f_y rmse"), std::string::npos) << text;
  EXPECT_NE(text.find("viol.: samples outside"), std::string::npos) << text;
  EXPECT_EQ(text.find("solver:"), std::string::npos) << text;
}

}  // namespace
}  // namespace mpcue
