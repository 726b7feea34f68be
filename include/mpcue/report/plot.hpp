#pragma once
// Line plots as PNG images, with no dependency beyond libpng: a figure of vertically stacked
// panels (title, axis labels, auto-scaled axes with round tick values and grid lines), each with
// several series (label, colour, solid or dashed) and a legend. Built for the time histories of
// the paper's Figs. 5-7. Offline code: allocates and throws.

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace mpcue {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

/// Ten distinct colours that stay apart for colour-blind readers too (the "Tableau 10" set).
inline constexpr std::array<Rgb, 10> kPalette{{{31, 119, 180},
                                               {255, 127, 14},
                                               {44, 160, 44},
                                               {214, 39, 40},
                                               {148, 103, 189},
                                               {140, 86, 75},
                                               {227, 119, 194},
                                               {127, 127, 127},
                                               {188, 189, 34},
                                               {23, 190, 207}}};

struct PlotSeries {
  std::string label;         ///< shown in the legend; an empty label keeps the series out of it
  std::vector<double> x, y;  ///< same length (else invalid_argument); NaN or inf breaks the line
  Rgb colour = kPalette[0];
  bool dashed = false;
};

struct PlotPanel {
  std::string title, x_label, y_label;
  std::vector<PlotSeries> series;
};

struct Figure {
  std::string title;
  std::vector<PlotPanel> panels;
  int width = 1400;        ///< px
  int panel_height = 420;  ///< px per panel; the figure title adds a band on top
};

/// An 8-bit RGB image, rows top to bottom.
struct RgbImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;  ///< width * height * 3
  [[nodiscard]] Rgb at(int x, int y) const {
    const auto i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                    static_cast<std::size_t>(x)) *
                   3;
    return {pixels[i], pixels[i + 1], pixels[i + 2]};
  }
};

/// Draws the figure. Throws std::invalid_argument for sizes outside 200..20000 px (width) or
/// 120..5000 px (panel height), or a series whose x and y differ in length.
[[nodiscard]] RgbImage render_figure(const Figure& figure);

/// Writes the image as a PNG file. Throws InputError if the file cannot be written.
void write_png(const RgbImage& image, const std::filesystem::path& path);

/// render_figure then write_png.
void write_png(const Figure& figure, const std::filesystem::path& path);

/// Round tick values covering [lo, hi]: steps of 1, 2 or 5 times a power of ten, about `target`
/// of them. Exposed for testing; lo < hi, both finite.
[[nodiscard]] std::vector<double> nice_ticks(double lo, double hi, int target);

}  // namespace mpcue
