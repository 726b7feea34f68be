#pragma once
// Private raster primitives of the plot renderer: an RGB canvas with crisp rectangles and text,
// and an anti-aliased stroke built as a coverage mask (so a polyline's joints and overlapping
// segments do not darken where segments meet: each pixel takes the largest coverage, once).

#include <string_view>
#include <vector>

#include "mpcue/report/plot.hpp"

namespace mpcue::detail {

struct PixelRect {
  int left = 0, top = 0, right = 0, bottom = 0;  ///< half-open: [left, right) x [top, bottom)
  [[nodiscard]] int width() const { return right - left; }
  [[nodiscard]] int height() const { return bottom - top; }
};

class Canvas {
 public:
  Canvas(int width, int height, Rgb background);

  [[nodiscard]] int width() const { return image_.width; }
  [[nodiscard]] int height() const { return image_.height; }

  /// Mixes `colour` into a pixel with weight alpha in [0, 1]; outside the canvas: nothing.
  void blend(int x, int y, Rgb colour, double alpha);
  void fill(const PixelRect& rect, Rgb colour, double alpha = 1.0);
  /// A one pixel wide outline just inside `rect`.
  void outline(const PixelRect& rect, Rgb colour);

  /// Text with its top-left corner at (x, y), glyph pixels scaled by `scale`. Vertical text reads
  /// bottom to top, (x, y) then being its bottom-left corner.
  void text(std::string_view s, int x, int y, int scale, Rgb colour, bool vertical = false);
  [[nodiscard]] static int text_width(std::string_view s, int scale);
  [[nodiscard]] static int text_height(int scale);

  [[nodiscard]] RgbImage release() { return std::move(image_); }

 private:
  RgbImage image_;
};

/// Anti-aliased strokes of a given width, clipped to a rectangle, composited in one colour.
class Stroke {
 public:
  Stroke(const PixelRect& clip, double width);

  /// A straight piece from (x0, y0) to (x1, y1) in pixel coordinates (pixel centres at +0.5).
  /// Any coordinates are accepted: the piece is clipped before it is rasterised.
  void segment(double x0, double y0, double x1, double y1);
  void composite(Canvas& canvas, Rgb colour) const;

 private:
  PixelRect clip_;
  double half_width_;
  std::vector<float> coverage_;  // clip_-sized, row-major
};

}  // namespace mpcue::detail
