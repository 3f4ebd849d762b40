#pragma once
// Charts of the HTML report as SVG files, drawn with cairo (its SVG surface): line charts with
// axes, ticks, labels and a legend, and a polar sky plot. Small on purpose: only what the
// report's figures need (Figs. 3 and 15 of the paper, the slot's sky).

#include <optional>
#include <string>
#include <vector>

namespace canyon::report {

struct Series {
  std::string name;
  std::string colour;        // #rrggbb
  std::vector<double> x, y;  // NaN in y breaks the line
  bool dashed = false;
  bool markers = false;  // points (circles), no line: a scatter
  double marker_radius = 4.0;
};

struct LineChart {
  std::string title, x_label, y_label;
  std::vector<Series> series;
  std::optional<double> x_min, x_max, y_min, y_max;  // default: the data's range, padded
  // Logarithmic axes (values <= 0 are left out), ticks at 1, 2, 5 x 10^k.
  bool log_x = false, log_y = false;
};

// Throws std::runtime_error naming the file when cairo cannot write it.
void write_line_chart_svg(const std::string& path, const LineChart& chart, int width = 640,
                          int height = 360);

struct SkyPoint {
  std::string id;     // e.g. G05; empty: no label (a point of a track)
  double az_deg = 0;  // from true north, clockwise
  double el_deg = 0;
  std::string colour;  // #rrggbb
  double radius = 5.5;
};

// A legend entry of a sky plot (drawn under the plot, left to right).
struct SkyLegend {
  std::string label;
  std::string colour;  // #rrggbb
};

// North up, east to the right (as seen looking up from below, the usual GNSS sky plot),
// elevation rings every 30 degrees and the mask as a dashed ring; points drawn in order.
void write_sky_plot_svg(const std::string& path, const std::string& title,
                        const std::vector<SkyPoint>& points, double mask_deg, int size = 440,
                        const std::vector<SkyLegend>& legend = {});

// "Nice" tick positions (1, 2, 5 x 10^k steps) covering [lo, hi] with about `target` ticks.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);
// Ticks of a logarithmic axis over [lo, hi] (lo > 0): 1, 2, 5 x 10^k within the range.
std::vector<double> log_ticks(double lo, double hi);

}  // namespace canyon::report
