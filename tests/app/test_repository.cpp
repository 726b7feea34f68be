// The repository is self-contained: a clone with nothing beside it builds, tests and reads whole.
// No source, test, script or document refers to a folder outside the repository (the project's
// old `shared/` sibling), the recordings and tools the tests use are inside it, and every
// repository path the README and docs name exists.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const fs::path kRoot = MPCUE_SOURCE_DIR;

// What a clone holds of its own (build folders, git's store and npm's packages are not the
// project's text).
const std::vector<std::string> kTopLevel = {
    "src",      "include", "tests",  "bench", "scripts",   "docs",           "fuzz",
    "examples", "tools",   "config", "data",  "README.md", "CMakeLists.txt", ".clang-format"};

// The text files of the tree (a file with a NUL byte is binary; the recordings are data).
std::vector<fs::path> project_text_files() {
  std::vector<fs::path> files;
  const auto consider = [&](const fs::path& p) {
    if (!fs::is_regular_file(p) || p.extension() == ".csv" || p.extension() == ".png") return;
    std::ifstream in(p, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (text.find('\0') == std::string::npos) files.push_back(p);
  };
  for (const std::string& name : kTopLevel) {
    const fs::path top = kRoot / name;
    if (fs::is_directory(top)) {
      // The browser test's npm packages (npm ci, tests/browser/) are not the project's text.
      for (auto it = fs::recursive_directory_iterator(top);
           it != fs::recursive_directory_iterator(); ++it) {
        if (it->is_directory() && it->path().filename() == "node_modules") {
          it.disable_recursion_pending();
          continue;
        }
        consider(it->path());
      }
    } else {
      consider(top);
    }
  }
  return files;
}

std::string in_repository(const fs::path& p) { return fs::relative(p, kRoot).generic_string(); }

TEST(Repository, NothingRefersToAFolderOutsideTheClone) {
  // Written so that this file does not match itself: the parent folder, its compile definition,
  // its sub-folders and its design notes, cited by their old name in capitals (now docs/design.md).
  const std::regex outside(
      R"(\.\./shared|MPCUE_SHARED[_]DIR|shared/(data|tools|reference|seed)\b|DESIGN\.md|\bDESIGN [0-9])");
  const std::vector<fs::path> files = project_text_files();
  ASSERT_GT(files.size(), 50u) << "the source tree was not found at " << kRoot;
  std::ostringstream hits;
  int count = 0;
  for (const fs::path& p : files) {
    std::ifstream in(p);
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      // std::regex is slow: only lines with one of the words are searched.
      const bool candidate = line.find("shared") != line.npos || line.find("SHARED") != line.npos ||
                             line.find("DESIGN") != line.npos;
      if (candidate && std::regex_search(line, outside)) {
        hits << in_repository(p) << ':' << n << ": " << line << '\n';
        ++count;
      }
    }
  }
  EXPECT_EQ(count, 0) << "references to a folder beside the repository (a clone has none):\n"
                      << hits.str();
}

TEST(Repository, TheRecordingAndTheRecorderTheTestsUseAreInside) {
  for (const char* p :
       {"data/torcs_forza_berniw_100hz.csv", "data/README.md", "tools/torcs/record.sh",
        "tools/torcs/race.xml.in", "tools/torcs/torcs_tlm_shim.c", "tools/torcs/README.md"})
    EXPECT_TRUE(fs::is_regular_file(kRoot / p)) << p;
  // The lap is whole: its header and about 100 s at 100 Hz.
  std::ifstream lap(kRoot / "data/torcs_forza_berniw_100hz.csv");
  std::string header, line;
  std::getline(lap, header);
  EXPECT_EQ(header, "t,x,y,z,roll,pitch,yaw,vx,vy,vz,p,q,r,ax,ay,az,pdot,qdot,rdot");
  int rows = 0;
  while (std::getline(lap, line)) ++rows;
  EXPECT_GT(rows, 10000);
  EXPECT_TRUE((fs::status(kRoot / "tools/torcs/record.sh").permissions() & fs::perms::owner_exec) !=
              fs::perms::none);
}

TEST(Repository, EveryRepositoryPathTheDocsNameExists) {
  // A path in backquotes that starts with one of the repository's folders, e.g. `docs/design.md`
  // or `tools/torcs/README.md`; words with placeholders or globs are not paths.
  const std::regex quoted("`([^`\\s]+)`");
  const std::set<std::string> folders = {"data", "docs", "tools", "scripts", "config", "examples"};
  std::vector<fs::path> docs = {kRoot / "README.md", kRoot / "data" / "README.md",
                                kRoot / "tools" / "torcs" / "README.md"};
  for (const auto& e : fs::directory_iterator(kRoot / "docs"))
    if (e.path().extension() == ".md") docs.push_back(e.path());
  std::ostringstream missing;
  int count = 0;
  for (const fs::path& doc : docs) {
    std::ifstream in(doc);
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      for (std::sregex_iterator m(line.begin(), line.end(), quoted), end; m != end; ++m) {
        std::string path = (*m)[1].str();
        const auto slash = path.find('/');
        if (slash == std::string::npos || !folders.count(path.substr(0, slash))) continue;
        if (path.find_first_of("*{}<>$") != std::string::npos || path.find("...") != path.npos)
          continue;
        const auto anchor = path.find('#');
        if (anchor != std::string::npos) path.resize(anchor);
        if (!fs::exists(kRoot / path)) {
          missing << in_repository(doc) << ':' << n << ": " << path << '\n';
          ++count;
        }
      }
    }
  }
  EXPECT_EQ(count, 0) << "paths named in the docs that the repository does not have:\n"
                      << missing.str();
}

}  // namespace
