#include "mpcue/report/plot.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "canvas.hpp"

namespace mpcue {

using detail::Canvas;
using detail::PixelRect;
using detail::Stroke;

namespace {

// Look: white paper, dark ink for text and frame, light grid, data lines 2.5 px.
constexpr Rgb kPaper{255, 255, 255};
constexpr Rgb kInk{40, 40, 40};
constexpr Rgb kFrame{90, 90, 90};
constexpr Rgb kGrid{226, 226, 226};
constexpr Rgb kZeroLine{170, 170, 170};
constexpr double kLineWidth = 2.5;
constexpr double kDashOn = 11.0, kDashOff = 7.0;  // px along the line
constexpr int kTitleScale = 3, kLabelScale = 2;
constexpr int kFigureTitleBand = 56;
// Values beyond this are clamped before scaling so that spans stay finite.
constexpr double kLargest = 1e300;

double round_step(double raw) {
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double m = raw / magnitude;
  // The nearest of 1, 2, 5, 10 (Heckbert, "Nice numbers for graph labels", Graphics Gems 1990).
  return (m < 1.5 ? 1.0 : m < 3.0 ? 2.0 : m < 7.0 ? 5.0 : 10.0) * magnitude;
}

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    v = std::clamp(v, -kLargest, kLargest);
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  [[nodiscard]] bool empty() const { return lo > hi; }
  // A range worth drawing: never empty, never zero wide.
  [[nodiscard]] Range widened() const {
    if (empty()) return {0.0, 1.0};
    if (hi > lo) return *this;
    const double half = lo == 0.0 ? 1.0 : std::abs(lo) * 0.1;
    return {lo - half, hi + half};
  }
};

// Tick labels share one format, with as many decimals as the step needs.
std::string tick_label(double value, double step) {
  if (std::abs(value) < step * 1e-6) value = 0.0;  // no "-0.00" from rounding
  const double largest = std::max(std::abs(value), step);
  if (largest >= 1e6 || step < 1e-4) return fmt::format("{:.3g}", value);
  const int decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  return fmt::format("{:.{}f}", value, decimals);
}

struct Axis {
  double lo, hi;
  std::vector<double> ticks;
  double step;
};

Axis make_axis(Range r, int target, bool snap_to_ticks) {
  r = r.widened();
  if (!snap_to_ticks) {
    auto ticks = nice_ticks(r.lo, r.hi, target);
    const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : r.hi - r.lo;
    std::erase_if(ticks,
                  [&](double t) { return t < r.lo - 1e-9 * step || t > r.hi + 1e-9 * step; });
    return {r.lo, r.hi, ticks, step};
  }
  const double pad = 0.04 * (r.hi - r.lo);
  const auto ticks = nice_ticks(r.lo - pad, r.hi + pad, target);
  const double step = ticks[1] - ticks[0];
  return {ticks.front(), ticks.back(), ticks, step};
}

// Maps data to pixels inside the plot rectangle.
struct Transform {
  PixelRect plot;
  Axis x, y;
  // Non-finite data stay non-finite (a gap), never a clamped far-away point.
  [[nodiscard]] double px(double v) const {
    if (!std::isfinite(v)) return v;
    return plot.left + (std::clamp(v, -kLargest, kLargest) - x.lo) / (x.hi - x.lo) * plot.width();
  }
  [[nodiscard]] double py(double v) const {
    if (!std::isfinite(v)) return v;
    return plot.bottom -
           (std::clamp(v, -kLargest, kLargest) - y.lo) / (y.hi - y.lo) * plot.height();
  }
};

// Strokes a polyline, broken at non-finite points, optionally dashed by arc length.
class Pen {
 public:
  Pen(Stroke& stroke, bool dashed) : stroke_(stroke), dashed_(dashed) {}

  void line_to(double x, double y) {
    if (!std::isfinite(x) || !std::isfinite(y)) {
      finish();
      return;
    }
    if (has_last_) draw(last_x_, last_y_, x, y);
    run_ = has_last_ ? run_ + 1 : 1;
    last_x_ = x;
    last_y_ = y;
    has_last_ = true;
  }

  /// Ends the current piece; a piece of one point is drawn as a dot, so it is not lost.
  void finish() {
    if (has_last_ && run_ == 1) stroke_.segment(last_x_, last_y_, last_x_, last_y_);
    has_last_ = false;
  }

 private:
  void draw(double x0, double y0, double x1, double y1) {
    if (!dashed_) {
      stroke_.segment(x0, y0, x1, y1);
      return;
    }
    const double length = std::hypot(x1 - x0, y1 - y0);
    if (!(length > 0.0) || !std::isfinite(length)) return;
    // Walk the segment piece by piece, each piece ending at the next dash boundary.
    double done = 0.0;
    while (done < length) {
      const double period_left = (dash_on_ ? kDashOn : kDashOff) - dash_phase_;
      const double piece = std::min(period_left, length - done);
      if (dash_on_) {
        const double a = done / length, b = (done + piece) / length;
        stroke_.segment(x0 + a * (x1 - x0), y0 + a * (y1 - y0), x0 + b * (x1 - x0),
                        y0 + b * (y1 - y0));
      }
      done += piece;
      dash_phase_ += piece;
      if (dash_phase_ >= (dash_on_ ? kDashOn : kDashOff) - 1e-9) {
        dash_on_ = !dash_on_;
        dash_phase_ = 0.0;
      }
      if (length > 1e5) break;  // an off-screen giant: the clip drops it anyway
    }
  }

  Stroke& stroke_;
  bool dashed_;
  bool has_last_ = false;
  int run_ = 0;
  double last_x_ = 0.0, last_y_ = 0.0;
  bool dash_on_ = true;
  double dash_phase_ = 0.0;
};

void draw_series(Canvas& canvas, const Transform& tf, const PlotSeries& s) {
  Stroke stroke(tf.plot, kLineWidth);
  Pen pen(stroke, s.dashed);
  for (std::size_t i = 0; i < s.x.size(); ++i) pen.line_to(tf.px(s.x[i]), tf.py(s.y[i]));
  pen.finish();
  stroke.composite(canvas, s.colour);
}

void draw_legend(Canvas& canvas, const PixelRect& plot, const std::vector<PlotSeries>& series) {
  std::vector<const PlotSeries*> shown;
  for (const auto& s : series) {
    if (!s.label.empty()) shown.push_back(&s);
  }
  if (shown.empty()) return;
  constexpr int kPad = 10, kSample = 34, kGap = 10, kRow = 24;
  int text = 0;
  for (const auto* s : shown) text = std::max(text, Canvas::text_width(s->label, kLabelScale));
  const int w = kPad + kSample + kGap + text + kPad;
  const int h =
      kPad + static_cast<int>(shown.size()) * kRow - (kRow - Canvas::text_height(2)) + kPad;
  const PixelRect box{plot.right - 12 - w, plot.top + 12, plot.right - 12, plot.top + 12 + h};
  canvas.fill(box, kPaper, 0.88);
  canvas.outline(box, kGrid);
  for (std::size_t i = 0; i < shown.size(); ++i) {
    const int top = box.top + kPad + static_cast<int>(i) * kRow;
    const double mid = top + Canvas::text_height(kLabelScale) / 2.0;
    Stroke stroke(box, kLineWidth);
    Pen pen(stroke, shown[i]->dashed);
    pen.line_to(box.left + kPad, mid);
    pen.line_to(box.left + kPad + kSample, mid);
    stroke.composite(canvas, shown[i]->colour);
    canvas.text(shown[i]->label, box.left + kPad + kSample + kGap, top, kLabelScale, kInk);
  }
}

// Vertical layout of a panel: title band on top, tick and axis labels below the plot.
constexpr int kPlotTop = 34 + kTitleScale * 7;
int figure_panel_plot_height(const PixelRect& area, int label_height) {
  return area.height() - kPlotTop - 40 - 2 * label_height;
}

// The scales of a panel, and the left edge of its plot (after the y tick labels).
struct PanelScales {
  Axis x, y;
  int left = 0;
};

PanelScales panel_scales(const PlotPanel& panel, const PixelRect& area) {
  Range xr, yr;
  for (const auto& s : panel.series) {
    if (s.x.size() != s.y.size()) {
      throw std::invalid_argument(fmt::format("plot: series '{}' has {} x and {} y values", s.label,
                                              s.x.size(), s.y.size()));
    }
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      // Only points that will be drawn set the scale.
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) {
        xr.add(s.x[i]);
        yr.add(s.y[i]);
      }
    }
  }
  // As many ticks as fit: about one per 45 px of height, and x labels that never touch.
  const int th = Canvas::text_height(kLabelScale);
  const int plot_height = figure_panel_plot_height(area, th);
  PanelScales out{make_axis(xr, 10, false),
                  make_axis(yr, std::clamp(plot_height / 45, 2, 8), true)};
  for (int target = 10; target > 2; --target) {
    out.x = make_axis(xr, target, false);
    int widest = 0;
    for (const double t : out.x.ticks) {
      widest = std::max(widest, Canvas::text_width(tick_label(t, out.x.step), kLabelScale));
    }
    const double spacing = out.x.step / (out.x.hi - out.x.lo) * (area.width() - 200);
    if (spacing > widest + 24) break;
  }
  int y_label_width = 0;
  for (const double t : out.y.ticks) {
    y_label_width =
        std::max(y_label_width, Canvas::text_width(tick_label(t, out.y.step), kLabelScale));
  }
  out.left = area.left + 18 + (panel.y_label.empty() ? 0 : th + 14) + y_label_width + 10;
  return out;
}

// `left`: where the plot starts, the same for all panels so that their time axes line up.
void draw_panel(Canvas& canvas, const PlotPanel& panel, const PixelRect& area,
                const PanelScales& scales, int left) {
  const Axis& x = scales.x;
  const Axis& y = scales.y;
  const int th = Canvas::text_height(kLabelScale);
  const int plot_height = figure_panel_plot_height(area, th);
  std::vector<std::string> y_labels;
  for (const double t : y.ticks) y_labels.push_back(tick_label(t, y.step));
  const PixelRect plot{left, area.top + kPlotTop, area.right - 28,
                       area.top + kPlotTop + plot_height};
  if (plot.width() < 10 || plot.height() < 10) return;  // nothing sensible fits
  const Transform tf{plot, x, y};

  canvas.text(panel.title, plot.left, area.top + 20, kTitleScale, kInk);
  // Grid, zero line, ticks and their labels.
  for (std::size_t i = 0; i < y.ticks.size(); ++i) {
    const int py = static_cast<int>(std::lround(tf.py(y.ticks[i])));
    canvas.fill({plot.left, py, plot.right, py + 1},
                std::abs(y.ticks[i]) < 1e-9 * y.step ? kZeroLine : kGrid);
    canvas.text(y_labels[i], plot.left - 10 - Canvas::text_width(y_labels[i], kLabelScale),
                py - th / 2, kLabelScale, kInk);
  }
  for (const double t : x.ticks) {
    const int px = static_cast<int>(std::lround(tf.px(t)));
    canvas.fill({px, plot.top, px + 1, plot.bottom}, kGrid);
    const std::string label = tick_label(t, x.step);
    canvas.text(label, px - Canvas::text_width(label, kLabelScale) / 2, plot.bottom + 9,
                kLabelScale, kInk);
  }
  for (const auto& s : panel.series) draw_series(canvas, tf, s);
  canvas.outline({plot.left - 1, plot.top - 1, plot.right + 1, plot.bottom + 1}, kFrame);
  draw_legend(canvas, plot, panel.series);

  // Axis labels: x centred under the tick labels, y turned along the left edge.
  canvas.text(panel.x_label,
              plot.left + (plot.width() - Canvas::text_width(panel.x_label, kLabelScale)) / 2,
              plot.bottom + 17 + th, kLabelScale, kInk);
  canvas.text(panel.y_label, area.left + 18,
              plot.top + (plot.height() + Canvas::text_width(panel.y_label, kLabelScale)) / 2,
              kLabelScale, kInk, true);
}

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int target) {
  if (!(lo < hi) || !std::isfinite(hi - lo) || target < 2) {
    throw std::invalid_argument(
        fmt::format("nice_ticks: bad range [{}, {}] or target {}", lo, hi, target));
  }
  const double step = round_step((hi - lo) / (target - 1));
  const double first = std::floor(lo / step + 1e-9);
  const double last = std::ceil(hi / step - 1e-9);
  std::vector<double> ticks;
  for (double k = first; k <= last && ticks.size() < 1000; k += 1.0) ticks.push_back(k * step);
  return ticks;
}

RgbImage render_figure(const Figure& figure) {
  if (figure.width < 200 || figure.width > 20000) {
    throw std::invalid_argument(
        fmt::format("plot: width {} px is outside 200..20000", figure.width));
  }
  if (figure.panel_height < 120 || figure.panel_height > 5000) {
    throw std::invalid_argument(
        fmt::format("plot: panel height {} px is outside 120..5000", figure.panel_height));
  }
  const int band = figure.title.empty() ? 0 : kFigureTitleBand;
  const int height =
      std::max(band + static_cast<int>(figure.panels.size()) * figure.panel_height, 1);
  Canvas canvas(figure.width, height, kPaper);
  if (band) {
    canvas.text(figure.title, (figure.width - Canvas::text_width(figure.title, kTitleScale)) / 2,
                (band - Canvas::text_height(kTitleScale)) / 2 + 4, kTitleScale, kInk);
  }
  const auto area = [&](std::size_t i) {
    const int top = band + static_cast<int>(i) * figure.panel_height;
    return PixelRect{0, top, figure.width, top + figure.panel_height};
  };
  std::vector<PanelScales> scales;
  int left = 0;
  for (std::size_t i = 0; i < figure.panels.size(); ++i) {
    scales.push_back(panel_scales(figure.panels[i], area(i)));
    left = std::max(left, scales.back().left);
  }
  for (std::size_t i = 0; i < figure.panels.size(); ++i) {
    draw_panel(canvas, figure.panels[i], area(i), scales[i], left);
  }
  return canvas.release();
}

void write_png(const Figure& figure, const std::filesystem::path& path) {
  write_png(render_figure(figure), path);
}

}  // namespace mpcue
