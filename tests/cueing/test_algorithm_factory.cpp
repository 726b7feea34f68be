// The algorithm factory: every name it lists makes an algorithm, any other name is refused.

#include "mpcue/cueing/algorithm_factory.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "mpcue/platform/presets.hpp"

namespace mpcue {
namespace {

TEST(AlgorithmFactory, EveryListedNameMakesAnAlgorithmAtRest) {
  const PlatformLimits platform = platform_preset("generic-mid");
  ASSERT_FALSE(algorithm_names().empty());
  for (const std::string& name : algorithm_names()) {
    const auto algorithm =
        make_algorithm(name, WashoutParameters{}, MpcParameters{}, platform, 0.01);
    ASSERT_NE(algorithm, nullptr) << name;
    // At rest with no reference the platform stays at neutral.
    const PlatformCommand c = algorithm->step(CueingReference{});
    for (const AxisState& axis : c.axes) EXPECT_NEAR(axis.position, 0.0, 1e-9) << name;
  }
}

TEST(AlgorithmFactory, AnUnknownNameIsRefusedNamingTheKnownOnes) {
  try {
    (void)make_algorithm("kalman", WashoutParameters{}, MpcParameters{},
                         platform_preset("generic-mid"), 0.01);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'kalman'"), std::string::npos) << what;
    for (const std::string& name : algorithm_names())
      EXPECT_NE(what.find(name), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace mpcue
