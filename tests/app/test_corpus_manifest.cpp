// The corpus manifest (data/corpus/corpus.csv, docs/corpus.md) is well formed, its split is
// usable for cross-validation, and it never names a track reserved for the independent check;
// the recording script refuses a manifest that does.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const fs::path kRoot = MPCUE_SOURCE_DIR;
const char* const kHeader = "name,track,robot,index,car,laps,decimation,split";
// Reserved for an independent check: no part of mpcue may be recorded, tuned or tested on them.
const std::set<std::string> kReservedTracks = {"dirt-3", "alpine-1", "e-track-3"};

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  std::string field;
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

struct Drive {
  std::string name, category, track, robot, car, split;
  int index = 0, laps = 0, decimation = 0;
};

std::vector<Drive> read_manifest(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, kHeader);
  std::vector<Drive> drives;
  for (int n = 2; std::getline(in, line); ++n) {
    const std::vector<std::string> f = split_fields(line);
    EXPECT_EQ(f.size(), 8u) << "line " << n << ": " << line;
    if (f.size() != 8u) continue;
    Drive d;
    d.name = f[0];
    const auto slash = f[1].find('/');
    EXPECT_NE(slash, std::string::npos) << "line " << n << ": track is CATEGORY/TRACK";
    d.category = f[1].substr(0, slash);
    d.track = slash == std::string::npos ? f[1] : f[1].substr(slash + 1);
    d.robot = f[2];
    d.index = std::atoi(f[3].c_str());
    d.car = f[4];
    d.laps = std::atoi(f[5].c_str());
    d.decimation = std::atoi(f[6].c_str());
    d.split = f[7];
    drives.push_back(d);
  }
  return drives;
}

TEST(CorpusManifest, IsWellFormed) {
  const std::vector<Drive> drives = read_manifest(kRoot / "data/corpus/corpus.csv");
  ASSERT_GE(drives.size(), 12u);
  const std::regex name_pattern("[a-z0-9-]+_[a-z0-9]+_[0-9]+");
  const std::set<std::string> robots = {"berniw",  "berniw2",  "berniw3", "bt",       "damned",
                                        "inferno", "inferno2", "lliaw",   "olethros", "tita"};
  std::set<std::string> names, tracks, robot_set, cars;
  for (const Drive& d : drives) {
    EXPECT_TRUE(std::regex_match(d.name, name_pattern)) << d.name;
    // The name says what the drive is: TRACK_ROBOT_INDEX.
    EXPECT_EQ(d.name, d.track + "_" + d.robot + "_" + std::to_string(d.index));
    EXPECT_TRUE(names.insert(d.name).second) << d.name << " twice";
    EXPECT_TRUE(d.category == "road" || d.category == "dirt") << d.name;
    EXPECT_TRUE(robots.count(d.robot)) << d.name;
    EXPECT_GE(d.index, 0) << d.name;
    EXPECT_LE(d.index, 10) << d.name;
    EXPECT_FALSE(d.car.empty()) << d.name;
    EXPECT_GE(d.laps, 2) << d.name;
    EXPECT_EQ(d.decimation, 5) << d.name << ": 100 Hz, the rate mpcue runs at";
    EXPECT_TRUE(d.split == "train" || d.split == "validation") << d.name;
    tracks.insert(d.category + "/" + d.track);
    robot_set.insert(d.robot);
    cars.insert(d.car);
  }
  EXPECT_GE(tracks.size(), 10u);
  EXPECT_GE(robot_set.size(), 5u);
  EXPECT_GE(cars.size(), 5u);
}

TEST(CorpusManifest, SplitIsAboutTwoThirdsTrainAndStratifiedByCategory) {
  const std::vector<Drive> drives = read_manifest(kRoot / "data/corpus/corpus.csv");
  std::map<std::string, std::map<std::string, int>> count;  // split -> category -> drives
  std::map<std::string, std::set<std::string>> tracks;      // split -> tracks
  for (const Drive& d : drives) {
    ++count[d.split][d.category];
    tracks[d.split].insert(d.track);
  }
  for (const char* split : {"train", "validation"})
    for (const char* category : {"road", "dirt"})
      EXPECT_GE(count[split][category], 2) << split << " has too few " << category << " drives";
  const double train = count["train"]["road"] + count["train"]["dirt"];
  const double share = train / static_cast<double>(drives.size());
  EXPECT_GT(share, 0.55);
  EXPECT_LT(share, 0.75);
  // A validation drive is on a track the tuning never saw.
  for (const std::string& t : tracks["validation"])
    EXPECT_FALSE(tracks["train"].count(t)) << t << " is in both splits";
}

TEST(CorpusManifest, NamesNoReservedTrack) {
  for (const Drive& d : read_manifest(kRoot / "data/corpus/corpus.csv")) {
    EXPECT_FALSE(kReservedTracks.count(d.track)) << d.name << " is on a reserved track";
    for (const std::string& r : kReservedTracks)
      EXPECT_EQ(d.name.find(r), std::string::npos) << d.name;
  }
}

TEST(CorpusManifest, TheRecorderRefusesAReservedTrack) {
  // A copy of the manifest with one reserved drive appended: the script must stop before
  // recording anything (--list records nothing either way) and say why.
  const fs::path dir = fs::temp_directory_path() / "mpcue_corpus_manifest_test";
  fs::create_directories(dir);
  for (const std::string& track : kReservedTracks) {
    const std::string category = track == "dirt-3" ? "dirt" : "road";
    const fs::path manifest = dir / ("with-" + track + ".csv");
    fs::copy_file(kRoot / "data/corpus/corpus.csv", manifest, fs::copy_options::overwrite_existing);
    std::ofstream(manifest, std::ios::app)
        << track << "_berniw_1," << category << "/" << track << ",berniw,1,car1-stock1,2,5,train\n";
    const fs::path log = dir / ("with-" + track + ".log");
    const std::string command = "bash '" + (kRoot / "scripts/record-corpus.sh").string() +
                                "' --list --manifest '" + manifest.string() + "' --out '" +
                                (dir / "logs").string() + "' >'" + log.string() + "' 2>&1";
    EXPECT_NE(std::system(command.c_str()), 0) << track;
    std::ifstream in(log);
    const std::string said((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(said.find("reserved"), std::string::npos) << said;
    EXPECT_FALSE(fs::exists(dir / "logs")) << "nothing may be recorded";
  }
  // The shipped manifest passes the same checks.
  const std::string ok =
      "bash '" + (kRoot / "scripts/record-corpus.sh").string() + "' --list >/dev/null 2>&1";
  EXPECT_EQ(std::system(ok.c_str()), 0);
  fs::remove_all(dir);
}

}  // namespace
