// mpcue schema: reading, writing, round trip, and every promised error message.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>

#include "mpcue/logs/input_error.hpp"
#include "mpcue/logs/vehicle_log.hpp"

namespace mpcue {
namespace {

// Expects parse_vehicle_log to throw InputError with exactly this message.
void expect_error(std::string_view text, const std::string& message) {
  try {
    (void)parse_vehicle_log(text, "log.csv");
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.what(), message) << "for:\n" << text;
  }
}

constexpr const char* kHeader = "t,f_x,f_y,f_z,omega_x,omega_y,omega_z,v_x,v_y\n";

TEST(VehicleLogRead, RequiredColumnsInAnyOrderWithUnknownOnesIgnored) {
  const auto log = parse_vehicle_log(
      "# a comment\n"
      "v_y,v_x,driver,omega_z,omega_y,omega_x,f_z,f_y,f_x,t,gear\n"
      "0.5,20,bob,0.3,0.2,0.1,9.81,2,1,0.01,3\n",
      "log.csv");
  EXPECT_EQ(log.format, VehicleLog::Format::kMpcue);
  ASSERT_EQ(log.samples.size(), 1u);
  const VehicleSample& s = log.samples[0];
  EXPECT_EQ(s.t, 0.01);
  EXPECT_EQ(s.specific_force, Eigen::Vector3d(1, 2, 9.81));
  EXPECT_EQ(s.angular_velocity, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(s.velocity, Eigen::Vector3d(20, 0.5, 0));
  EXPECT_FALSE(s.has_attitude);
  EXPECT_FALSE(s.has_angular_acceleration);
  EXPECT_FALSE(s.paused);
  EXPECT_EQ(log.ignored_columns, (std::vector<std::string>{"driver", "gear"}));
  EXPECT_EQ(log.non_finite_values, 0u);
}

TEST(VehicleLogRead, OptionalColumns) {
  const auto log = parse_vehicle_log(
      "t,f_x,f_y,f_z,omega_x,omega_y,omega_z,v_x,v_y,v_z,alpha_x,alpha_y,alpha_z,roll,pitch,yaw,"
      "paused\n"
      "1,0,0,9.81,0,0,0,10,0,0.5,1,2,3,0.1,0.2,0.3,1\n",
      "log.csv");
  ASSERT_EQ(log.samples.size(), 1u);
  const VehicleSample& s = log.samples[0];
  EXPECT_EQ(s.velocity.z(), 0.5);
  EXPECT_TRUE(s.has_angular_acceleration);
  EXPECT_EQ(s.angular_acceleration, Eigen::Vector3d(1, 2, 3));
  EXPECT_TRUE(s.has_attitude);
  EXPECT_EQ(s.attitude, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_TRUE(s.paused);
}

TEST(VehicleLogRead, PositionAndDistanceColumns) {
  const auto log = parse_vehicle_log(
      "t,f_x,f_y,f_z,omega_x,omega_y,omega_z,v_x,v_y,lap_distance,pos_z,pos_y,pos_x,"
      "distance_travelled\n"
      "1,0,0,9.81,0,0,0,10,0,125.5,3.5,-20.25,612,5000\n"
      "2,0,0,9.81,0,0,0,10,0,nan,nan,-20.25,612,nan\n",
      "log.csv");
  ASSERT_EQ(log.samples.size(), 2u);
  const VehicleSample& s = log.samples[0];
  EXPECT_TRUE(s.has_position);
  EXPECT_EQ(s.position, Eigen::Vector3d(612, -20.25, 3.5));
  EXPECT_TRUE(s.has_lap_distance);
  EXPECT_EQ(s.lap_distance, 125.5);
  EXPECT_TRUE(s.has_distance_travelled);
  EXPECT_EQ(s.distance_travelled, 5000);
  EXPECT_TRUE(log.ignored_columns.empty());
  // A row with a NaN there has none (a present field is always finite); the NaNs are counted,
  // and these columns are not required.
  const VehicleSample& n = log.samples[1];
  EXPECT_FALSE(n.has_position);
  EXPECT_FALSE(n.has_lap_distance);
  EXPECT_FALSE(n.has_distance_travelled);
  EXPECT_EQ(log.non_finite_values, 3u);
  for (const NonFiniteColumn& c : log.non_finite_columns) EXPECT_FALSE(c.required) << c.name;
  EXPECT_NO_THROW(check_channel_coverage(log, "log.csv"));
  // Without the columns: no position.
  EXPECT_FALSE(parse_vehicle_log(std::string(kHeader) + "0,0,0,9.81,0,0,0,1,0\n", "log.csv")
                   .samples[0]
                   .has_position);
}

TEST(VehicleLogRead, CrlfCommentsBlankLinesAndSpaces) {
  const auto log = parse_vehicle_log(
      "\r\n# leading comment\r\n t , f_x,f_y,f_z,omega_x,omega_y,omega_z,v_x,v_y \r\n"
      "0, 1 ,2,3,4,5,6,7,8\r\n  # inside\r\n\r\n+1,-1,2e0,3,4,5,6,7,8\r\n\r\n\n\n",
      "log.csv");
  ASSERT_EQ(log.samples.size(), 2u);
  EXPECT_EQ(log.samples[0].specific_force.x(), 1.0);
  EXPECT_EQ(log.samples[0].velocity.y(), 8.0);
  EXPECT_EQ(log.samples[1].t, 1.0);
  EXPECT_EQ(log.samples[1].specific_force.x(), -1.0);
}

TEST(VehicleLogRead, HeaderOnlyIsAnEmptyLog) {
  const auto log = parse_vehicle_log(kHeader, "log.csv");
  EXPECT_TRUE(log.samples.empty());
}

TEST(VehicleLogRead, NonFiniteValuesAreKeptAndCounted) {
  const auto log = parse_vehicle_log(std::string(kHeader) +
                                         "0,nan,inf,-inf,0,0,0,1,0\n"
                                         "1,0,0,9.81,0,0,NaN,1,0\n",
                                     "log.csv");
  ASSERT_EQ(log.samples.size(), 2u);
  EXPECT_TRUE(std::isnan(log.samples[0].specific_force.x()));
  EXPECT_EQ(log.samples[0].specific_force.y(), std::numeric_limits<double>::infinity());
  EXPECT_EQ(log.samples[0].specific_force.z(), -std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(log.samples[1].angular_velocity.z()));
  EXPECT_EQ(log.non_finite_values, 4u);
}

TEST(VehicleLogRead, NonFiniteValuesAreCountedPerColumnInHeaderOrder) {
  const auto log = parse_vehicle_log(
      "v_y,t,f_x,f_y,f_z,omega_x,omega_y,omega_z,v_x,roll,pitch,yaw\n"
      "0,0,0,nan,9.81,0,0,0,1,0,0,inf\n"
      "nan,1,0,nan,9.81,0,0,0,1,0,0,0\n"
      "0,2,0,0,9.81,0,0,0,1,0,0,0\n",
      "log.csv");
  ASSERT_EQ(log.non_finite_columns.size(), 3u);
  EXPECT_EQ(log.non_finite_columns[0].name, "v_y");
  EXPECT_EQ(log.non_finite_columns[0].count, 1u);
  EXPECT_TRUE(log.non_finite_columns[0].required);
  EXPECT_EQ(log.non_finite_columns[1].name, "f_y");
  EXPECT_EQ(log.non_finite_columns[1].count, 2u);
  EXPECT_EQ(log.non_finite_columns[2].name, "yaw");
  EXPECT_FALSE(log.non_finite_columns[2].required);
  EXPECT_EQ(log.line_numbers, (std::vector<std::size_t>{2, 3, 4}));
  // Two of three f_y missing: more than half of a required channel, refused with its name.
  try {
    check_channel_coverage(log, "log.csv");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "log.csv: required column 'f_y' has 2 non-finite values in 3 rows (more than "
              "half); refusing the log");
  }
}

TEST(VehicleLogRead, ChannelCoverageRefusesOnlyAMostlyMissingRequiredColumn) {
  std::string half = kHeader, all = kHeader, optional = std::string(kHeader, 0, 45) + ",v_z\n";
  for (int i = 0; i < 10; ++i) {
    const std::string t = std::to_string(i);
    half += t + (i % 2 ? ",0,nan,9.81,0,0,0,1,0\n" : ",0,0,9.81,0,0,0,1,0\n");
    all += t + ",0,0,9.81,0,0,0,1,nan\n";
    optional += t + ",0,0,9.81,0,0,0,1,0,nan\n";
  }
  EXPECT_NO_THROW(check_channel_coverage(parse_vehicle_log(half, "log.csv"), "log.csv"));
  EXPECT_NO_THROW(check_channel_coverage(parse_vehicle_log(optional, "log.csv"), "log.csv"));
  try {
    check_channel_coverage(parse_vehicle_log(all, "log.csv"), "log.csv");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "log.csv: required column 'v_y' has 10 non-finite values in 10 rows (more than "
              "half); refusing the log");
  }
}

TEST(VehicleLogRead, SpreadsheetExportsWithAByteOrderMarkOrQuotedHeader) {
  const std::string row = "0.5,1,2,9.81,0,0,0.1,20,0\n";
  const auto bom = parse_vehicle_log("\xEF\xBB\xBF" + std::string(kHeader) + row, "log.csv");
  ASSERT_EQ(bom.samples.size(), 1u);
  EXPECT_EQ(bom.samples[0].t, 0.5);
  const auto quoted = parse_vehicle_log(
      "\xEF\xBB\xBF\"t\",\"f_x\",\"f_y\",\"f_z\",\"omega_x\",\"omega_y\",\"omega_z\","
      "\"v_x\",\"v_y\", \" gear \"\n"
      "\"0.5\",1,2,9.81,0,0,0.1,20,0,\"3\"\n",
      "log.csv");
  ASSERT_EQ(quoted.samples.size(), 1u);
  EXPECT_EQ(quoted.samples[0].t, 0.5);
  EXPECT_EQ(quoted.samples[0].angular_velocity.z(), 0.1);
  EXPECT_EQ(quoted.ignored_columns, (std::vector<std::string>{"gear"}));
}

TEST(VehicleLogErrors, EveryMessageNamesFileLineAndProblem) {
  expect_error("t;f_x;f_y;f_z;omega_x;omega_y;omega_z;v_x;v_y\n0;0;0;9,81;0;0;0;1;0\n",
               "log.csv:1: the header is separated by ';'; mpcue reads ',' separated logs with "
               "'.' decimals (docs/input-format.md)");
  expect_error("# tabs\nt\tf_x\tf_y\tf_z\tomega_x\tomega_y\tomega_z\tv_x\tv_y\n",
               "log.csv:2: the header is separated by tabs; mpcue reads ',' separated logs with "
               "'.' decimals (docs/input-format.md)");
  expect_error("", "log.csv: empty file, expected a header row");
  expect_error("# only a comment\n\n\r\n", "log.csv: empty file, expected a header row");
  expect_error("t,f_x,f_y,f_z,omega_x,omega_y,omega_z,v_y\n0,0,0,0,0,0,0,0\n",
               "log.csv: missing required column 'v_x'");
  expect_error(std::string(kHeader) + "0,0,0,9.81,0,0,0,1,0\n0,0,abc,9.81,0,0,0,1,0\n",
               "log.csv:3: 'abc' is not a number in column f_y");
  expect_error(std::string(kHeader) + "0,0,0,9.81,0,0,0,1\n",
               "log.csv:2: expected 9 fields, got 8");
  expect_error(std::string(kHeader) + "0,0,,9.81,0,0,0,1,0\n",
               "log.csv:2: empty value in column f_y");
  expect_error(std::string(kHeader) + "0,0,1e999,9.81,0,0,0,1,0\n",
               "log.csv:2: '1e999' is out of the range of a double in column f_y");
  expect_error(std::string(kHeader) + "0,0,1.0.0,9.81,0,0,0,1,0\n",
               "log.csv:2: '1.0.0' is not a number in column f_y");
  expect_error(std::string(kHeader) + "0,0,+-1,9.81,0,0,0,1,0\n",
               "log.csv:2: '+-1' is not a number in column f_y");
  expect_error("t,f_x,f_y,f_z,omega_x,omega_y,omega_z,v_x,v_y,paused\n0,0,0,9.81,0,0,0,1,0,2\n",
               "log.csv:2: '2' is not 0 or 1 in column paused");
  expect_error("t,f_x,f_y,f_z,omega_x,omega_y,omega_z,v_x,v_y,t\n",
               "log.csv:1: duplicate column 't'");
  expect_error("t,f_x,f_y,f_z,omega_x,omega_y,omega_z,v_x,v_y,gear,gear\n",
               "log.csv:1: duplicate column 'gear'");
  expect_error("t,f_x,,f_z,omega_x,omega_y,omega_z,v_x,v_y\n",
               "log.csv:1: empty column name (column 3)");
  expect_error("t,f_x,f_y,f_z,omega_x,omega_y,omega_z,v_x,v_y,roll,pitch\n",
               "log.csv: column 'roll' given without 'yaw'");
  expect_error("t,f_x,f_y,f_z,omega_x,omega_y,omega_z,v_x,v_y,pos_x,pos_y\n",
               "log.csv: column 'pos_x' given without 'pos_z'");
  expect_error(
      "t,f_x,f_y,f_z,omega_x,omega_y,omega_z,v_x,v_y,pos_x,pos_y,pos_z\n"
      "0,0,0,9.81,0,0,0,1,0,1,2,3\n0,0,0,9.81,0,0,0,1,0,1,2..5,3\n",
      "log.csv:3: '2..5' is not a number in column pos_y");
  expect_error(
      "t,f_x,f_y,f_z,omega_x,omega_y,omega_z,v_x,v_y,lap_distance\n"
      "0,0,0,9.81,0,0,0,1,0,12m\n",
      "log.csv:2: '12m' is not a number in column lap_distance");
  expect_error("t,f_x,f_y,f_z,omega_x,omega_y,omega_z,v_x,v_y,alpha_z\n",
               "log.csv: column 'alpha_z' given without 'alpha_x'");
  expect_error("\n# c\nt,x,y,z,roll,pitch,yaw,vx,vy,vz,p,q,r,ax,ay,az,pdot,qdot\n",
               "log.csv:3: header looks like TORCS telemetry but is not exactly "
               "'t,x,y,z,roll,pitch,yaw,vx,vy,vz,p,q,r,ax,ay,az,pdot,qdot,rdot'");
  expect_error(
      "t,x,y,z,roll,pitch,yaw,vx,vy,vz,p,q,r,ax,ay,az,pdot,qdot,rdot\n"
      "0,1,2,3,4,5,6,7,8,9,10,11\n",
      "log.csv:2: expected 19 fields, got 12");
  // Garbage bytes are shown printable and cut short, keeping the message on one line.
  expect_error(std::string(kHeader) + "0,0,\x01\x02\nx,9.81,0,0,0,1,0\n",
               "log.csv:2: expected 9 fields, got 3");
  expect_error(std::string(kHeader) + "0,0,\x01" + std::string(100, 'z') + ",9.81,0,0,0,1,0\n",
               "log.csv:2: '?" + std::string(31, 'z') + "...' is not a number in column f_y");
}

TEST(VehicleLogErrors, FilesThatCannotBeReadOrWritten) {
  const std::filesystem::path missing = "/nonexistent-mpcue-dir/log.csv";
  try {
    (void)read_vehicle_log(missing);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "/nonexistent-mpcue-dir/log.csv: cannot read: No such file or directory");
  }
  try {
    write_vehicle_log(missing, {});
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "/nonexistent-mpcue-dir/log.csv: cannot write: directory '/nonexistent-mpcue-dir' "
              "does not exist");
  }
}

std::vector<VehicleSample> awkward_samples(bool with_optional) {
  std::vector<VehicleSample> samples;
  const double awkward[] = {0.1,  1.0 / 3.0,     -2.5e-310, 1.7976931348623157e308,
                            -0.0, 6.02214076e23, 9.81,      1e-5};
  for (int i = 0; i < 40; ++i) {
    VehicleSample s;
    const auto v = [&](int k) { return awkward[(i * 7 + k * 3) % 8] * (1 + i); };
    s.t = 0.01 * i;
    s.specific_force = {v(0), v(1), v(2)};
    s.angular_velocity = {v(3), v(4), v(5)};
    s.velocity = {v(6), v(7), v(8)};
    s.has_angular_acceleration = with_optional;
    s.has_attitude = with_optional;
    s.has_position = with_optional;
    s.has_lap_distance = with_optional;
    s.has_distance_travelled = with_optional;
    if (with_optional) {
      s.angular_acceleration = {v(9), v(10), v(11)};
      s.attitude = {v(12), v(13), v(14)};
      // Finite (a present position is; v() overflows to inf for some i), still awkward.
      const auto w = [&](int k) { return awkward[(i * 7 + k * 3) % 8] * (i % 2 ? -1 : 1); };
      s.position = {w(15), w(16), w(17)};
      s.lap_distance = w(18);
      s.distance_travelled = w(19);
    }
    s.paused = i % 3 == 0;
    samples.push_back(s);
  }
  return samples;
}

void expect_same_bits(const VehicleSample& a, const VehicleSample& b) {
  const auto same = [](double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; };
  EXPECT_TRUE(same(a.t, b.t));
  for (int k = 0; k < 3; ++k) {
    EXPECT_TRUE(same(a.specific_force[k], b.specific_force[k]));
    EXPECT_TRUE(same(a.angular_velocity[k], b.angular_velocity[k]));
    EXPECT_TRUE(same(a.velocity[k], b.velocity[k]));
    EXPECT_TRUE(same(a.angular_acceleration[k], b.angular_acceleration[k]));
    EXPECT_TRUE(same(a.attitude[k], b.attitude[k]));
    EXPECT_TRUE(same(a.position[k], b.position[k]));
  }
  EXPECT_TRUE(same(a.lap_distance, b.lap_distance));
  EXPECT_TRUE(same(a.distance_travelled, b.distance_travelled));
  EXPECT_EQ(a.has_position, b.has_position);
  EXPECT_EQ(a.has_lap_distance, b.has_lap_distance);
  EXPECT_EQ(a.has_distance_travelled, b.has_distance_travelled);
  EXPECT_EQ(a.has_angular_acceleration, b.has_angular_acceleration);
  EXPECT_EQ(a.has_attitude, b.has_attitude);
  EXPECT_EQ(a.paused, b.paused);
}

TEST(VehicleLogRoundTrip, WriteThenReadGivesTheSameBits) {
  const auto dir = std::filesystem::temp_directory_path() / "mpcue_io_roundtrip";
  std::filesystem::create_directories(dir);
  for (const bool with_optional : {false, true}) {
    const auto samples = awkward_samples(with_optional);
    const auto path = dir / (with_optional ? "full.csv" : "minimal.csv");
    write_vehicle_log(path, samples);
    const VehicleLog log = read_vehicle_log(path);
    EXPECT_EQ(log.format, VehicleLog::Format::kMpcue);
    EXPECT_TRUE(log.ignored_columns.empty());
    ASSERT_EQ(log.samples.size(), samples.size());
    for (std::size_t i = 0; i < samples.size(); ++i) expect_same_bits(log.samples[i], samples[i]);
  }
  std::filesystem::remove_all(dir);
}

TEST(VehicleLogRoundTrip, NonFiniteValuesSurvive) {
  VehicleSample s;
  s.specific_force = {std::nan(""), std::numeric_limits<double>::infinity(),
                      -std::numeric_limits<double>::infinity()};
  const std::vector<VehicleSample> samples{s};
  const VehicleLog log = parse_vehicle_log(format_vehicle_log(samples), "mem");
  ASSERT_EQ(log.samples.size(), 1u);
  EXPECT_TRUE(std::isnan(log.samples[0].specific_force.x()));
  EXPECT_EQ(log.samples[0].specific_force.y(), s.specific_force.y());
  EXPECT_EQ(log.samples[0].specific_force.z(), s.specific_force.z());
  EXPECT_EQ(log.non_finite_values, 3u);
}

TEST(VehicleLogRoundTrip, EmptyLogRoundTrips) {
  EXPECT_TRUE(parse_vehicle_log(format_vehicle_log({}), "mem").samples.empty());
}

TEST(VehicleLogWrite, MixedOptionalGroupsAreRefused) {
  auto samples = awkward_samples(false);
  samples[3].has_attitude = true;
  EXPECT_THROW((void)format_vehicle_log(samples), std::invalid_argument);
}

}  // namespace
}  // namespace mpcue
