#include "svg_plot.hpp"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <stdexcept>

#include "colour.hpp"

namespace canyon::report {
namespace {

// One SVG surface + context, checked and finished on destruction.
class SvgCanvas {
 public:
  SvgCanvas(const std::string& path, double w, double h) : path_(path) {
    surface_ = cairo_svg_surface_create(path.c_str(), w, h);
    cr_ = cairo_create(surface_);
    cairo_select_font_face(cr_, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_source_rgb(cr_, 1, 1, 1);
    cairo_paint(cr_);
  }
  ~SvgCanvas() {
    if (cr_) cairo_destroy(cr_);
    if (surface_) cairo_surface_destroy(surface_);
  }
  SvgCanvas(const SvgCanvas&) = delete;
  SvgCanvas& operator=(const SvgCanvas&) = delete;
  cairo_t* cr() const { return cr_; }
  void finish() {
    cairo_destroy(cr_);
    cr_ = nullptr;
    cairo_surface_finish(surface_);
    const cairo_status_t st = cairo_surface_status(surface_);
    cairo_surface_destroy(surface_);
    surface_ = nullptr;
    if (st != CAIRO_STATUS_SUCCESS) {
      throw std::runtime_error(path_ + ": cannot write SVG: " + cairo_status_to_string(st));
    }
  }

 private:
  std::string path_;
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
};

enum class Align { Left, Centre, Right };

void text(cairo_t* cr, double x, double y, const std::string& s, double size, Align a,
          bool bold = false) {
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  const double dx = a == Align::Left ? 0 : a == Align::Centre ? -e.x_advance / 2 : -e.x_advance;
  cairo_move_to(cr, x + dx, y);
  cairo_show_text(cr, s.c_str());
}

std::string format_tick(double v, double step) {
  char buf[32];
  const int decimals = step >= 1 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  std::snprintf(buf, sizeof buf, "%.*f", decimals, std::abs(v) < step * 1e-6 ? 0.0 : v);
  return buf;
}

// An axis value as plotted: log10 on a logarithmic axis (NaN for values <= 0).
double axis_value(double v, bool log) {
  if (!log) return v;
  return v > 0 ? std::log10(v) : NAN;
}

// The plotted range of the x or y values (log10 of them on a logarithmic axis).
void data_range(const LineChart& c, bool x, double& lo, double& hi) {
  const bool log = x ? c.log_x : c.log_y;
  lo = std::numeric_limits<double>::infinity();
  hi = -lo;
  for (const Series& s : c.series) {
    for (double raw : x ? s.x : s.y) {
      const double v = axis_value(raw, log);
      if (!std::isfinite(v)) continue;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  if (!std::isfinite(lo)) lo = 0, hi = 1;
  if (hi - lo < 1e-12) hi = lo + 1;
  if (log) lo -= 0.05 * (hi - lo), hi += 0.05 * (hi - lo);  // keep points off the frame
}

// The legend inside the plot (box left, top, width pw, height ph), on a white box sized to the
// longest name, in the corner that hides the fewest data points (`at` maps a data point to the
// page; top right on a tie).
void draw_legend(cairo_t* cr, const LineChart& c, double left, double top, double pw, double ph,
                 const std::function<std::pair<double, double>(double, double)>& at) {
  cairo_set_font_size(cr, 11);
  double longest = 0;
  int named = 0;
  for (const Series& s : c.series) {
    if (s.name.empty()) continue;
    cairo_text_extents_t e;
    cairo_text_extents(cr, s.name.c_str(), &e);
    longest = std::max(longest, e.x_advance);
    ++named;
  }
  if (named) {
    const double box_w = longest + 40, box_h = 16.0 * named + 6;
    const double xs[2] = {left + pw - box_w - 6, left + 6}, ys[2] = {top + 4, top + ph - box_h - 4};
    double box_x = xs[0], box_top = ys[0];
    long fewest = -1;
    for (const double y : ys) {
      for (const double x : xs) {
        long hidden = 0;
        for (const Series& s : c.series)
          for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
            const auto [u, v] = at(s.x[i], s.y[i]);
            hidden += u >= x && u <= x + box_w && v >= y && v <= y + box_h;
          }
        if (fewest < 0 || hidden < fewest) fewest = hidden, box_x = x, box_top = y;
      }
    }
    cairo_new_path(cr);
    cairo_rectangle(cr, box_x, box_top, box_w, box_h);
    cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.7, 0.7, 0.7);
    cairo_set_line_width(cr, 0.8);
    cairo_stroke(cr);
    const double top_of_box = box_top - 4;
    double ly = top_of_box + 18;
    for (const Series& s : c.series) {
      if (s.name.empty()) continue;
      set_source_colour(cr, s.colour);
      cairo_set_line_width(cr, 2.5);
      const double dash[] = {6, 4};
      cairo_set_dash(cr, dash, s.dashed ? 2 : 0, 0);
      if (s.markers) {
        cairo_new_path(cr);
        cairo_arc(cr, box_x + 18, ly - 4, 4.0, 0, 2 * M_PI);
        cairo_fill(cr);
      } else {
        cairo_move_to(cr, box_x + 6, ly - 4);
        cairo_line_to(cr, box_x + 30, ly - 4);
        cairo_stroke(cr);
      }
      cairo_set_dash(cr, nullptr, 0, 0);
      cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
      text(cr, box_x + 34, ly, s.name, 11, Align::Left);
      ly += 16;
    }
  }
}

}  // namespace

std::vector<double> log_ticks(double lo, double hi) {
  std::vector<double> out;
  if (!(lo > 0 && hi > lo)) return out;
  for (int k = static_cast<int>(std::floor(std::log10(lo))); k <= std::ceil(std::log10(hi)); ++k)
    for (double m : {1.0, 2.0, 5.0}) {
      const double v = m * std::pow(10.0, k);
      if (v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9)) out.push_back(v);
    }
  return out;
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> out;
  if (!(hi > lo) || target < 1) return out;
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step) {
    out.push_back(v);
  }
  return out;
}

void write_line_chart_svg(const std::string& path, const LineChart& c, int width, int height) {
  SvgCanvas canvas(path, width, height);
  cairo_t* cr = canvas.cr();
  const double left = 64, right = 16, top = 34, bottom = 50;
  const double pw = width - left - right, ph = height - top - bottom;
  double x0, x1, y0, y1;
  data_range(c, true, x0, x1);
  data_range(c, false, y0, y1);
  if (!c.y_min && !c.log_y) y0 = std::min(0.0, y0);  // error and distance charts read from zero
  if (!c.y_max && !c.log_y) y1 += 0.05 * (y1 - y0);
  if (c.x_min) x0 = axis_value(*c.x_min, c.log_x);
  if (c.x_max) x1 = axis_value(*c.x_max, c.log_x);
  if (c.y_min) y0 = axis_value(*c.y_min, c.log_y);
  if (c.y_max) y1 = axis_value(*c.y_max, c.log_y);
  // Positions of data values (log10 taken on logarithmic axes).
  auto px = [&](double v) { return left + (axis_value(v, c.log_x) - x0) / (x1 - x0) * pw; };
  auto py = [&](double v) { return top + ph - (axis_value(v, c.log_y) - y0) / (y1 - y0) * ph; };

  text(cr, left + pw / 2, 20, c.title, 13, Align::Centre, true);
  // Grid and ticks.
  cairo_set_line_width(cr, 1);
  // Ticks in data units: 1-2-5 decades on a logarithmic axis.
  const auto xt =
      c.log_x ? log_ticks(std::pow(10.0, x0), std::pow(10.0, x1)) : nice_ticks(x0, x1, 6);
  const auto yt =
      c.log_y ? log_ticks(std::pow(10.0, y0), std::pow(10.0, y1)) : nice_ticks(y0, y1, 5);
  const auto label = [](double v, const std::vector<double>& ticks, bool log) {
    if (log) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%g", v);
      return std::string(buf);
    }
    return format_tick(v, ticks.size() > 1 ? ticks[1] - ticks[0] : 1);
  };
  for (double v : xt) {
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, px(v), top);
    cairo_line_to(cr, px(v), top + ph);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    text(cr, px(v), top + ph + 16, label(v, xt, c.log_x), 11, Align::Centre);
  }
  for (double v : yt) {
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, left, py(v));
    cairo_line_to(cr, left + pw, py(v));
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    text(cr, left - 6, py(v) + 4, label(v, yt, c.log_y), 11, Align::Right);
  }
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  cairo_rectangle(cr, left, top, pw, ph);
  cairo_stroke(cr);
  text(cr, left + pw / 2, height - 10, c.x_label, 12, Align::Centre);
  cairo_save(cr);
  cairo_translate(cr, 16, top + ph / 2);
  cairo_rotate(cr, -M_PI / 2);
  text(cr, 0, 0, c.y_label, 12, Align::Centre);
  cairo_restore(cr);

  // Series, clipped to the plot area.
  cairo_save(cr);
  cairo_rectangle(cr, left, top, pw, ph);
  cairo_clip(cr);
  cairo_set_line_width(cr, 1.8);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (const Series& s : c.series) {
    set_source_colour(cr, s.colour);
    const double dash[] = {6, 4};
    cairo_set_dash(cr, dash, s.dashed ? 2 : 0, 0);
    if (s.markers) {
      for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
        const double x = px(s.x[i]), y = py(s.y[i]);
        if (!std::isfinite(x) || !std::isfinite(y)) continue;
        cairo_new_sub_path(cr);
        cairo_arc(cr, x, y, s.marker_radius, 0, 2 * M_PI);
      }
      cairo_fill(cr);
      continue;
    }
    bool pen_down = false;
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(axis_value(s.y[i], c.log_y)) ||
          !std::isfinite(axis_value(s.x[i], c.log_x))) {
        pen_down = false;
        continue;
      }
      if (pen_down) {
        cairo_line_to(cr, px(s.x[i]), py(s.y[i]));
      } else {
        cairo_move_to(cr, px(s.x[i]), py(s.y[i]));
        pen_down = true;
      }
    }
    cairo_stroke(cr);
  }
  cairo_restore(cr);
  cairo_set_dash(cr, nullptr, 0, 0);

  draw_legend(cr, c, left, top, pw, ph, [&](double x, double y) {
    return std::pair<double, double>{px(x), py(y)};
  });
  canvas.finish();
}

void write_sky_plot_svg(const std::string& path, const std::string& title,
                        const std::vector<SkyPoint>& points, double mask_deg, int size,
                        const std::vector<SkyLegend>& legend) {
  // Legend rows under the plot: as many entries per row as fit.
  const int per_row = std::max(1, (size - 20) / 110);
  const int legend_rows = static_cast<int>((legend.size() + per_row - 1) / per_row);
  SvgCanvas canvas(path, size, size + 24 + (legend_rows ? 8 + 18 * legend_rows : 0));
  cairo_t* cr = canvas.cr();
  const double cx = size / 2.0, cy = size / 2.0 + 24, radius = size / 2.0 - 30;
  auto at = [&](double az_deg, double el_deg, double& x, double& y) {
    const double r = radius * (90.0 - el_deg) / 90.0;  // zenith in the centre
    const double az = az_deg * M_PI / 180.0;
    x = cx + r * std::sin(az);
    y = cy - r * std::cos(az);
  };
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  text(cr, cx, 18, title, 13, Align::Centre, true);
  cairo_set_line_width(cr, 1);
  for (double el : {0.0, 30.0, 60.0}) {
    cairo_set_source_rgb(cr, 0.75, 0.75, 0.75);
    cairo_new_path(cr);
    cairo_arc(cr, cx, cy, radius * (90 - el) / 90, 0, 2 * M_PI);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.45, 0.45, 0.45);
    text(cr, cx + 3, cy - radius * (90 - el) / 90 + 12, format_tick(el, 1) + "\u00b0", 10,
         Align::Left);
  }
  for (int az = 0; az < 360; az += 30) {
    double x, y;
    at(az, 0, x, y);
    cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
    cairo_new_path(cr);
    cairo_move_to(cr, cx, cy);
    cairo_line_to(cr, x, y);
    cairo_stroke(cr);
  }
  const char* compass[] = {"N", "E", "S", "W"};
  for (int k = 0; k < 4; ++k) {
    double x, y;
    at(90.0 * k, -12, x, y);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    text(cr, x, y + 5, compass[k], 13, Align::Centre, true);
  }
  if (mask_deg > 0) {
    const double dash[] = {5, 4};
    cairo_set_dash(cr, dash, 2, 0);
    cairo_set_source_rgb(cr, 0.8, 0.2, 0.2);
    cairo_new_path(cr);
    cairo_arc(cr, cx, cy, radius * (90 - mask_deg) / 90, 0, 2 * M_PI);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
  }
  // Labels that would overlap one drawn before move down a line, then up, then to the left.
  std::vector<std::pair<double, double>> placed;  // baseline-left corners of the labels drawn
  const auto free_at = [&](double x, double y) {
    for (const auto& [u, v] : placed)
      if (std::abs(u - x) < 24 && std::abs(v - y) < 10) return false;
    return true;
  };
  for (const SkyPoint& p : points) {
    double x, y;
    at(p.az_deg, std::max(0.0, p.el_deg), x, y);
    set_source_colour(cr, p.colour);
    cairo_new_path(cr);
    cairo_arc(cr, x, y, p.radius, 0, 2 * M_PI);
    cairo_fill(cr);
    if (p.id.empty()) continue;
    const double lx = x + p.radius + 1.5, ly = y + 4;
    const std::pair<double, double> tries[] = {
        {lx, ly}, {lx, ly + 10}, {lx, ly - 10}, {x - p.radius - 25, ly}, {lx, ly + 20}};
    std::pair<double, double> spot = tries[0];
    for (const auto& t : tries)
      if (free_at(t.first, t.second)) {
        spot = t;
        break;
      }
    placed.push_back(spot);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    text(cr, spot.first, spot.second, p.id, 10, Align::Left);
  }
  for (std::size_t k = 0; k < legend.size(); ++k) {
    const double lx = 10 + 110.0 * static_cast<double>(k % per_row);
    const double ly = size + 24 + 18.0 * static_cast<double>(k / per_row + 1);
    set_source_colour(cr, legend[k].colour);
    cairo_new_path(cr);
    cairo_arc(cr, lx + 5, ly - 4, 5, 0, 2 * M_PI);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    text(cr, lx + 14, ly, legend[k].label, 11, Align::Left);
  }
  canvas.finish();
}

}  // namespace canyon::report
