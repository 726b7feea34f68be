// The umbrella header (include/mpcue/mpcue.hpp) compiles on its own with every public header
// together (no clashing names across stages), and names every public header, so a header added
// later cannot be left out of it (the generated version.hpp included).
#include "mpcue/mpcue.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <string>

namespace {

namespace fs = std::filesystem;

const fs::path kInclude = fs::path(MPCUE_SOURCE_DIR) / "include";
// Headers CMake generates into the build tree (cmake/*.hpp.in), public and installed too.
const fs::path kGeneratedInclude = fs::path(MPCUE_CLI_PATH).parent_path() / "include";

TEST(UmbrellaHeader, NamesEveryPublicHeaderAndOnlyExistingOnes) {
  std::set<std::string> headers;
  for (const auto& entry : fs::recursive_directory_iterator(kInclude / "mpcue")) {
    if (entry.path().extension() == ".hpp")
      headers.insert(fs::relative(entry.path(), kInclude).generic_string());
  }
  headers.erase("mpcue/mpcue.hpp");
  ASSERT_TRUE(fs::exists(kGeneratedInclude / "mpcue" / "version.hpp")) << kGeneratedInclude;
  headers.insert("mpcue/version.hpp");
  ASSERT_GT(headers.size(), 40U);  // the tree was found

  std::ifstream in(kInclude / "mpcue" / "mpcue.hpp");
  ASSERT_TRUE(in) << "include/mpcue/mpcue.hpp is missing";
  const std::regex include_line(R"re(^#include "([^"]+)")re");
  std::set<std::string> named;
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (std::regex_search(line, m, include_line)) named.insert(m[1]);
  }
  for (const std::string& h : headers) EXPECT_TRUE(named.count(h)) << h << " is not in mpcue.hpp";
  for (const std::string& h : named) EXPECT_TRUE(headers.count(h)) << h << " does not exist";
}

TEST(UmbrellaHeader, GivesTheChainFromOneInclude) {
  // A drive, an algorithm and a run from the one header: the value-type API a binding uses.
  const mpcue::RunConfiguration config = mpcue::default_configuration();
  const mpcue::PlatformLimits platform = mpcue::platform_preset("generic-mid");
  const auto washout = mpcue::make_algorithm("washout", config, platform);
  ASSERT_NE(washout, nullptr);
  // No motion in, none out: a vehicle at rest keeps the platform at neutral.
  const mpcue::PlatformCommand command = washout->step(mpcue::CueingReference{});
  for (int a = 0; a < mpcue::kAxes; ++a)
    EXPECT_EQ(command[static_cast<mpcue::Axis>(a)].position, 0.0) << mpcue::kAxisNames[a];
}

}  // namespace
