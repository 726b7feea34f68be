// Thousands of random mutations of valid logs: the reader never crashes, never hangs, and
// either parses or throws InputError (run under ASan/UBSan by the sanitizer build).

#include <gtest/gtest.h>

#include <random>
#include <string>

#include "mpcue/logs/input_error.hpp"
#include "mpcue/logs/vehicle_log.hpp"
#include "mpcue/telemetry/torcs.hpp"

namespace mpcue {
namespace {

std::string valid_mpcue_log() {
  std::vector<VehicleSample> samples(20);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    samples[i].t = 0.01 * static_cast<double>(i);
    samples[i].velocity = {20.0 + static_cast<double>(i), 0.5, 0};
    samples[i].has_attitude = true;
    samples[i].attitude = {0.01, -0.02, 1.5};
  }
  return format_vehicle_log(samples) + "# trailing comment\n";
}

std::string valid_torcs_log() {
  return "t,x,y,z,roll,pitch,yaw,vx,vy,vz,p,q,r,ax,ay,az,pdot,qdot,rdot\r\n"
         "0.000,602.86,1167.1,4.1233,0,5.4201e-06,0.033592,0,0,0.057606,0,0.0027101,0,0,0,28.803,"
         "0,1.355,0\r\n"
         "0.008,602.86,1167.1,3.9135,1.6691e-05,0.0067763,0.033661,0.020912,0.0071697,-0.0011963,"
         "0.0035812,-0.0046495,0.0056644,6.4285,0.84903,0.0079848,0.40486,-1.111,10.805\r\n"
         "100.058,768.1,1169,3.9812,-0.00042432,-0.0030186,-0.00016124,66.801,0.035018,0.35316,"
         "-0.00021224,-0.0065797,-0.0066273,-3.4102,-0.45236,0.34498,-0.011877,-0.042296,"
         "-0.034181\r\n";
}

class Mutator {
 public:
  explicit Mutator(std::uint32_t seed) : rng_(seed) {}

  std::string mutate(std::string text) {
    const int rounds = 1 + uniform(0, 3);
    for (int i = 0; i < rounds; ++i) mutate_once(text);
    return text;
  }

 private:
  int uniform(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  std::size_t position(const std::string& s) {
    return s.empty() ? 0 : static_cast<std::size_t>(uniform(0, static_cast<int>(s.size()) - 1));
  }

  void mutate_once(std::string& s) {
    static const char* const kTokens[] = {",",
                                          "\n",
                                          "\r\n",
                                          "#",
                                          "nan",
                                          "-inf",
                                          "1e309",
                                          "1e-400",
                                          "+",
                                          "-",
                                          "1e",
                                          ".",
                                          "0x1p3",
                                          "  ",
                                          "\t",
                                          "99999999999999999999999999999999",
                                          "\0",
                                          "t",
                                          "f_x",
                                          "paused",
                                          "roll",
                                          "v_x",
                                          "2",
                                          "-0",
                                          "1.7976931348623157e308"};
    switch (uniform(0, 9)) {
      case 0:  // truncate
        s.resize(position(s));
        break;
      case 1: {  // random bytes, including NUL and high bytes
        const int n = uniform(1, 8);
        for (int i = 0; i < n && !s.empty(); ++i)
          s[position(s)] = static_cast<char>(uniform(0, 255));
        break;
      }
      case 2: {  // insert a token
        const std::string token = kTokens[uniform(0, std::size(kTokens) - 1)];
        s.insert(position(s), token.empty() ? std::string(1, '\0') : token);
        break;
      }
      case 3: {  // delete a span
        const auto at = position(s);
        s.erase(at, static_cast<std::size_t>(uniform(1, 40)));
        break;
      }
      case 4: {  // swap two fields of a line
        const auto a = s.find(',', position(s));
        const auto b = a == std::string::npos ? a : s.find(',', a + 1);
        const auto c = b == std::string::npos ? b : s.find(',', b + 1);
        if (c != std::string::npos) {
          const std::string first = s.substr(a + 1, b - a - 1);
          const std::string second = s.substr(b + 1, c - b - 1);
          s.replace(a + 1, c - a - 1, second + "," + first);
        }
        break;
      }
      case 5: {  // empty a field
        const auto a = s.find(',', position(s));
        const auto b = a == std::string::npos ? a : s.find_first_of(",\n", a + 1);
        if (b != std::string::npos) s.erase(a + 1, b - a - 1);
        break;
      }
      case 6:  // a very long line
        s.insert(position(s), std::string(static_cast<std::size_t>(uniform(1000, 100000)),
                                          uniform(0, 1) ? '7' : ','));
        break;
      case 7: {  // binary garbage block
        std::string junk(static_cast<std::size_t>(uniform(1, 200)), '\0');
        for (char& c : junk) c = static_cast<char>(uniform(0, 255));
        s.insert(position(s), junk);
        break;
      }
      case 8: {  // duplicate a line
        const auto start = s.rfind('\n', position(s));
        const auto from = start == std::string::npos ? 0 : start + 1;
        const auto end = s.find('\n', from);
        s.insert(from, s.substr(from, end == std::string::npos ? end : end - from + 1));
        break;
      }
      default: {  // replace a number with a huge or odd one
        const auto a = s.find(',', position(s));
        if (a != std::string::npos) s.insert(a + 1, uniform(0, 1) ? "1e308" : "-4.9e-324");
        break;
      }
    }
  }

  std::mt19937 rng_;
};

void fuzz(const std::string& valid, std::uint32_t seed, int iterations) {
  Mutator mutator(seed);
  int parsed = 0, rejected = 0;
  for (int i = 0; i < iterations; ++i) {
    const std::string text = mutator.mutate(valid);
    try {
      const VehicleLog log = parse_vehicle_log(text, "fuzz.csv");
      ++parsed;
      EXPECT_LE(log.samples.size(), text.size());
    } catch (const InputError& e) {
      ++rejected;
      const std::string message = e.what();
      EXPECT_EQ(message.rfind("fuzz.csv", 0), 0u) << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
      EXPECT_LT(message.size(), 300u) << message;
    }
    // Anything else escaping (std::out_of_range, bad_alloc, ...) fails the test.
  }
  // Both outcomes occur, so the mutations are neither all harmless nor all fatal.
  EXPECT_GT(parsed, iterations / 50);
  EXPECT_GT(rejected, iterations / 50);
}

TEST(VehicleLogFuzz, MutatedMpcueLogsParseOrThrowInputError) { fuzz(valid_mpcue_log(), 1, 4000); }

TEST(VehicleLogFuzz, MutatedTorcsLogsParseOrThrowInputError) { fuzz(valid_torcs_log(), 2, 4000); }

TEST(VehicleLogFuzz, PureGarbageIsRejectedCleanly) {
  std::mt19937 rng(3);
  for (int i = 0; i < 1000; ++i) {
    std::string junk(static_cast<std::size_t>(rng() % 2000), '\0');
    for (char& c : junk) c = static_cast<char>(rng());
    try {
      (void)parse_vehicle_log(junk, "junk.bin");
    } catch (const InputError&) {
    }
  }
}

}  // namespace
}  // namespace mpcue
