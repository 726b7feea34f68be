#include "canvas.hpp"

#include <algorithm>
#include <cmath>

#include "bitmap_font.hpp"

namespace mpcue::detail {

Canvas::Canvas(int width, int height, Rgb background) {
  image_.width = width;
  image_.height = height;
  image_.pixels.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3);
  for (std::size_t i = 0; i < image_.pixels.size(); i += 3) {
    image_.pixels[i] = background.r;
    image_.pixels[i + 1] = background.g;
    image_.pixels[i + 2] = background.b;
  }
}

void Canvas::blend(int x, int y, Rgb colour, double alpha) {
  if (x < 0 || y < 0 || x >= image_.width || y >= image_.height || !(alpha > 0.0)) return;
  alpha = std::min(alpha, 1.0);
  const auto i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(image_.width) +
                  static_cast<std::size_t>(x)) *
                 3;
  const auto mix = [alpha](std::uint8_t old, std::uint8_t c) {
    return static_cast<std::uint8_t>(std::lround(old + alpha * (c - old)));
  };
  image_.pixels[i] = mix(image_.pixels[i], colour.r);
  image_.pixels[i + 1] = mix(image_.pixels[i + 1], colour.g);
  image_.pixels[i + 2] = mix(image_.pixels[i + 2], colour.b);
}

void Canvas::fill(const PixelRect& rect, Rgb colour, double alpha) {
  for (int y = std::max(rect.top, 0); y < std::min(rect.bottom, image_.height); ++y) {
    for (int x = std::max(rect.left, 0); x < std::min(rect.right, image_.width); ++x) {
      blend(x, y, colour, alpha);
    }
  }
}

void Canvas::outline(const PixelRect& r, Rgb colour) {
  fill({r.left, r.top, r.right, r.top + 1}, colour);
  fill({r.left, r.bottom - 1, r.right, r.bottom}, colour);
  fill({r.left, r.top, r.left + 1, r.bottom}, colour);
  fill({r.right - 1, r.top, r.right, r.bottom}, colour);
}

void Canvas::text(std::string_view s, int x, int y, int scale, Rgb colour, bool vertical) {
  for (std::size_t k = 0; k < s.size(); ++k) {
    const std::uint8_t* rows = glyph_rows(s[k]);
    const int advance = static_cast<int>(k) * kCellWidth * scale;
    for (int row = 0; row < kGlyphHeight; ++row) {
      for (int col = 0; col < kGlyphWidth; ++col) {
        if (!(rows[row] & (1u << (kGlyphWidth - 1 - col)))) continue;
        // Horizontal: column right, row down. Vertical (turned a quarter left): column up,
        // row right.
        const int px = vertical ? x + row * scale : x + advance + col * scale;
        const int py = vertical ? y - advance - (col + 1) * scale : y + row * scale;
        fill({px, py, px + scale, py + scale}, colour);
      }
    }
  }
}

int Canvas::text_width(std::string_view s, int scale) {
  return s.empty() ? 0 : (static_cast<int>(s.size()) * kCellWidth - 1) * scale;
}

int Canvas::text_height(int scale) { return kGlyphHeight * scale; }

Stroke::Stroke(const PixelRect& clip, double width)
    : clip_(clip),
      half_width_(width / 2),
      coverage_(static_cast<std::size_t>(std::max(clip.width(), 0)) *
                    static_cast<std::size_t>(std::max(clip.height(), 0)),
                0.0f) {}

namespace {

// Liang-Barsky: shortens the segment to the part inside [x_lo, x_hi] x [y_lo, y_hi]; false if
// none of it is inside.
bool clip_segment(double& x0, double& y0, double& x1, double& y1, double x_lo, double y_lo,
                  double x_hi, double y_hi) {
  const double dx = x1 - x0, dy = y1 - y0;
  double t0 = 0.0, t1 = 1.0;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {x0 - x_lo, x_hi - x0, y0 - y_lo, y_hi - y0};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0.0) {
      t0 = std::max(t0, t);
    } else {
      t1 = std::min(t1, t);
    }
    if (t0 > t1) return false;
  }
  const double ax = x0, ay = y0;
  x0 = ax + t0 * dx;
  y0 = ay + t0 * dy;
  x1 = ax + t1 * dx;
  y1 = ay + t1 * dy;
  return true;
}

}  // namespace

void Stroke::segment(double x0, double y0, double x1, double y1) {
  if (!std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(x1) || !std::isfinite(y1)) {
    return;
  }
  const double margin = half_width_ + 1.0;
  if (!clip_segment(x0, y0, x1, y1, clip_.left - margin, clip_.top - margin, clip_.right + margin,
                    clip_.bottom + margin)) {
    return;
  }
  const int left = std::max(clip_.left, static_cast<int>(std::floor(std::min(x0, x1) - margin)));
  const int right = std::min(clip_.right, static_cast<int>(std::ceil(std::max(x0, x1) + margin)));
  const int top = std::max(clip_.top, static_cast<int>(std::floor(std::min(y0, y1) - margin)));
  const int bottom = std::min(clip_.bottom, static_cast<int>(std::ceil(std::max(y0, y1) + margin)));
  const double dx = x1 - x0, dy = y1 - y0;
  const double length2 = dx * dx + dy * dy;
  for (int y = top; y < bottom; ++y) {
    for (int x = left; x < right; ++x) {
      // Distance from the pixel centre to the segment; coverage falls off over one pixel.
      const double px = x + 0.5 - x0, py = y + 0.5 - y0;
      const double t = length2 > 0 ? std::clamp((px * dx + py * dy) / length2, 0.0, 1.0) : 0.0;
      const double distance = std::hypot(px - t * dx, py - t * dy);
      const double c = std::clamp(half_width_ + 0.5 - distance, 0.0, 1.0);
      float& cell = coverage_[static_cast<std::size_t>(y - clip_.top) *
                                  static_cast<std::size_t>(clip_.width()) +
                              static_cast<std::size_t>(x - clip_.left)];
      cell = std::max(cell, static_cast<float>(c));
    }
  }
}

void Stroke::composite(Canvas& canvas, Rgb colour) const {
  for (int y = clip_.top; y < clip_.bottom; ++y) {
    for (int x = clip_.left; x < clip_.right; ++x) {
      const float c = coverage_[static_cast<std::size_t>(y - clip_.top) *
                                    static_cast<std::size_t>(clip_.width()) +
                                static_cast<std::size_t>(x - clip_.left)];
      if (c > 0.0f) canvas.blend(x, y, colour, c);
    }
  }
}

}  // namespace mpcue::detail
