// The PNG line-plot renderer: valid PNG files (read back with libpng), the series drawn in
// their colours, round tick values, and the degenerate inputs (NaN gaps, empty and constant
// series, huge values) drawn without failing.

#include <gtest/gtest.h>

#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <filesystem>
#include <numbers>

#include <png.h>

#include "mpcue/logs/input_error.hpp"
#include "mpcue/logs/vehicle_log.hpp"
#include "mpcue/report/plot.hpp"

namespace mpcue {
namespace {

const std::filesystem::path kOut = std::filesystem::temp_directory_path() / "mpcue_io_plot_test";

// Decodes a PNG file with libpng (independent of the writer's code path); empty on failure.
RgbImage read_png(const std::filesystem::path& path) {
  RgbImage image;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return image;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    std::fclose(f);
    return {};
  }
  png_init_io(png, f);
  png_read_info(png, info);
  if (png_get_color_type(png, info) != PNG_COLOR_TYPE_RGB || png_get_bit_depth(png, info) != 8) {
    png_destroy_read_struct(&png, &info, nullptr);
    std::fclose(f);
    return {};
  }
  image.width = static_cast<int>(png_get_image_width(png, info));
  image.height = static_cast<int>(png_get_image_height(png, info));
  image.pixels.resize(static_cast<std::size_t>(image.width) * image.height * 3);
  for (int y = 0; y < image.height; ++y) {
    png_read_row(png, image.pixels.data() + static_cast<std::size_t>(y) * image.width * 3, nullptr);
  }
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  std::fclose(f);
  return image;
}

std::size_t count_colour(const RgbImage& image, Rgb c) {
  std::size_t n = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) n += image.at(x, y) == c;
  }
  return n;
}

// A figure like the paper's Figs. 5-7 from the recorded TORCS lap (data/): measured signals and two
// made-up "cued" versions per panel, one dashed.
Figure lap_figure() {
  const VehicleLog log =
      read_vehicle_log(std::string(MPCUE_DATA_DIR) + "/torcs_forza_berniw_100hz.csv");
  PlotSeries ay{"vehicle", {}, {}, kPalette[0]}, ay_cue{"MPC cue", {}, {}, kPalette[1]};
  PlotSeries ay_classic{"classical washout", {}, {}, kPalette[2], true};
  PlotSeries r{"vehicle", {}, {}, kPalette[0]}, r_cue{"MPC cue", {}, {}, kPalette[1]};
  PlotSeries y{"sway", {}, {}, kPalette[3]}, y_lim{"limit", {}, {}, kPalette[7], true};
  double hp = 0, prev = 0;
  for (const VehicleSample& s : log.samples) {
    if (s.t < 20 || s.t > 50) continue;
    const double fy = std::clamp(s.specific_force.y(), -30.0, 30.0);
    hp = 0.97 * (hp + fy - prev);
    prev = fy;
    for (auto* p : {&ay, &ay_cue, &ay_classic, &r, &r_cue, &y, &y_lim}) p->x.push_back(s.t);
    ay.y.push_back(fy);
    ay_cue.y.push_back(0.5 * fy);
    ay_classic.y.push_back(0.5 * hp);
    r.y.push_back(s.angular_velocity.z());
    r_cue.y.push_back(0.8 * s.angular_velocity.z());
    y.y.push_back(0.4 * std::sin(0.5 * s.t) * std::exp(-0.02 * (s.t - 20)));
    y_lim.y.push_back(0.5);
  }
  Figure f;
  f.title = "Forza lap, berniw: side-slip MPC vs classical";
  f.panels = {{"Lateral specific force", "time [s]", "f_y [m/s^2]", {ay, ay_cue, ay_classic}},
              {"Yaw rate", "time [s]", "r [rad/s]", {r, r_cue}},
              {"Platform lateral displacement", "time [s]", "y [m]", {y, y_lim}}};
  return f;
}

TEST(Plot, SampleFigureIsAValidPngWithTheSeriesColours) {
  std::filesystem::create_directories(kOut);
  const Figure f = lap_figure();
  const auto path = kOut / "lap_figure.png";
  write_png(f, path);
  const RgbImage image = read_png(path);
  ASSERT_EQ(image.width, 1400);
  ASSERT_EQ(image.height, 56 + 3 * 420);
  // Lines are 2.5 px wide, so each series has fully covered pixels in its exact colour.
  for (const Rgb c : {kPalette[0], kPalette[1], kPalette[2], kPalette[3], kPalette[7]}) {
    EXPECT_GT(count_colour(image, c), 200u) << int(c.r) << "," << int(c.g) << "," << int(c.b);
  }
  EXPECT_EQ(count_colour(image, kPalette[5]), 0u);  // a colour no series uses
  EXPECT_GT(count_colour(image, Rgb{255, 255, 255}), image.pixels.size() / 3 / 2);
}

TEST(Plot, SeriesLandWhereTheirValuesSay) {
  // One panel, a horizontal line at y = 1 over an axis that spans [0, 2] (with padding): its
  // pixels lie in one band of rows, at the vertical middle of the plot.
  Figure f;
  f.width = 600;
  f.panel_height = 300;
  f.panels = {{"", "", "", {{"", {0, 1}, {0, 2}, kPalette[9]}, {"", {0, 1}, {1, 1}, kPalette[3]}}}};
  const RgbImage image = render_figure(f);
  int lo = image.height, hi = -1;
  for (int yy = 0; yy < image.height; ++yy) {
    for (int xx = 0; xx < image.width; ++xx) {
      if (image.at(xx, yy) == kPalette[3]) {
        lo = std::min(lo, yy);
        hi = std::max(hi, yy);
      }
    }
  }
  ASSERT_GE(hi, lo);
  EXPECT_LE(hi - lo, 3);  // 2.5 px wide line
  // The diagonal from (0, 0) to (1, 2) crosses y = 1 at the horizontal middle: the two colours
  // meet there.
  int cross_x = -1;
  for (int xx = 0; xx < image.width; ++xx) {
    if (image.at(xx, lo - 4) == kPalette[9] || image.at(xx, hi + 4) == kPalette[9]) {
      cross_x = xx;
      break;
    }
  }
  EXPECT_GT(cross_x, 0);
}

TEST(Plot, DegenerateSeriesAreDrawnWithoutFailing) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  Figure f;
  f.width = 800;
  f.panel_height = 260;
  f.panels = {
      {"NaN gaps", "t", "v", {{"gappy", {0, 1, 2, 3, 4, 5}, {0, 1, nan, 3, inf, 5}, kPalette[0]}}},
      {"empty", "t", "v", {{"nothing", {}, {}, kPalette[1]}}},
      {"no series", "", "", {}},
      {"constant", "t", "v", {{"flat", {0, 1, 2}, {3, 3, 3}, kPalette[2], true}}},
      {"zero", "t", "v", {{"zero", {0, 0}, {0, 0}, kPalette[2]}}},
      {"single point", "t", "v", {{"one", {1}, {1}, kPalette[2]}}},
      {"huge", "t", "v", {{"huge", {0, 1, 2}, {-1.7e308, 1e308, 0}, kPalette[3]}}},
      {"all NaN", "t", "v", {{"nan", {nan, nan}, {nan, nan}, kPalette[4]}}},
      {"tiny", "t", "v", {{"tiny", {0, 1e-12}, {1e-300, 2e-300}, kPalette[5]}}}};
  f.panel_height = 200;
  const RgbImage image = render_figure(f);
  EXPECT_EQ(image.height, 9 * 200);
  EXPECT_GT(count_colour(image, kPalette[0]), 20u);  // the finite pieces of the gappy series
  EXPECT_GT(count_colour(image, kPalette[2]), 20u);  // the constant line is drawn
  std::filesystem::create_directories(kOut);
  write_png(image, kOut / "degenerate.png");
  EXPECT_EQ(read_png(kOut / "degenerate.png").height, image.height);

  Figure bare;  // no panels, no title
  EXPECT_EQ(render_figure(bare).width, 1400);
}

TEST(Plot, BadInputsAreRefused) {
  Figure f;
  f.panels = {{"p", "", "", {{"mismatch", {0, 1, 2}, {0, 1}, kPalette[0]}}}};
  EXPECT_THROW((void)render_figure(f), std::invalid_argument);
  Figure narrow;
  narrow.width = 10;
  EXPECT_THROW((void)render_figure(narrow), std::invalid_argument);
  try {
    write_png(Figure{}, "/nonexistent-mpcue-dir/plot.png");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "/nonexistent-mpcue-dir/plot.png: cannot write: directory '/nonexistent-mpcue-dir' "
              "does not exist");
  }
}

TEST(NiceTicks, RoundStepsCoveringTheRange) {
  EXPECT_EQ(nice_ticks(0, 10, 6), (std::vector<double>{0, 2, 4, 6, 8, 10}));
  EXPECT_NEAR(nice_ticks(-0.3, 0.9, 6)[1] - nice_ticks(-0.3, 0.9, 6)[0], 0.2, 1e-12);
  const auto t = nice_ticks(-23.5, 22.4, 6);
  EXPECT_LE(t.front(), -23.5);
  EXPECT_GE(t.back(), 22.4);
  EXPECT_DOUBLE_EQ(t[1] - t[0], 10.0);
  const auto tiny = nice_ticks(1e-300, 2e-300, 5);
  EXPECT_GE(tiny.size(), 3u);
  EXPECT_THROW((void)nice_ticks(1, 1, 5), std::invalid_argument);
}

}  // namespace
}  // namespace mpcue
