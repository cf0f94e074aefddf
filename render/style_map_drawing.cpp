#include "render/style_map_drawing.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace zsm {

namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr int kMarker = 5;  // marker radius in pixels

void draw_marker(cv::Mat& image, cv::Point p, const cv::Scalar& colour, bool unseen, int r = kMarker) {
  if (unseen) {
    const std::vector<cv::Point> tri = {{p.x, p.y - r - 1}, {p.x - r - 1, p.y + r}, {p.x + r + 1, p.y + r}};
    cv::polylines(image, tri, true, colour, 2, cv::LINE_AA);
  } else {
    cv::circle(image, p, r, colour, cv::FILLED, cv::LINE_AA);
  }
}

}  // namespace

cv::Scalar style_map_colour(std::size_t g, std::size_t n) {
  const double hue = 180.0 * static_cast<double>(g) / static_cast<double>(std::max<std::size_t>(n, 1));  // OpenCV hue: 0..180
  const double value = g % 2 ? 170 : 230;
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(hue, 200, value)), bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  const auto c = bgr.at<cv::Vec3b>(0, 0);
  return {static_cast<double>(c[0]), static_cast<double>(c[1]), static_cast<double>(c[2])};
}

namespace {

constexpr const char* kLegendHeader = "disc: seen, triangle: unseen";
constexpr double kSmallestScale = 0.3;  // Hershey simplex below this is no longer legible
constexpr int kLeft = 70, kTop = 64, kBottom = 60;

int text_width(const std::string& text, double scale) {
  int base = 0;
  return cv::getTextSize(text, kFont, scale, 1, &base).width;
}

std::string legend_label(const StyleMapGroup& g) { return g.label + (g.unseen ? " (unseen)" : ""); }

std::string more_label(std::size_t k) { return "+ " + std::to_string(k) + " more"; }

// The largest scale, from `scale` down by tenths to the floor, at which `text` is at most `width`.
double fitting_scale(const std::string& text, double scale, int width) {
  while (scale > kSmallestScale && text_width(text, scale) > width) scale = std::max(kSmallestScale, scale * 0.9);
  return scale;
}

}  // namespace

// `text` cut short with "..." to at most `width` pixels at `scale` (whole when it fits).
std::string fitted_text(const std::string& text, double scale, int width) {
  if (text_width(text, scale) <= width) return text;
  std::string cut = text;
  while (!cut.empty() && text_width(cut + "...", scale) > width) cut.pop_back();
  return cut + "...";
}

StyleMapLayout style_map_layout(const StyleMapPlot& plot) {
  StyleMapLayout l;
  const std::size_t n = plot.groups.size();
  // The legend: rows of 40 px per unit of scale, under a header; the scale shrinks until every group
  // fits the height and the widest label half the image, or the floor is reached.
  const int legend_top = kTop, legend_bottom = plot.height - 10;
  const int available = std::max(0, legend_bottom - legend_top);
  const auto header_scale = [](double scale) { return std::max(kSmallestScale, 0.8 * scale); };
  const auto rows_height = [&](double scale, std::size_t rows) {
    return static_cast<int>(std::lround(44 * scale)) + static_cast<int>(rows) * static_cast<int>(std::lround(40 * scale));
  };
  constexpr int kTextInset = 32;  // from the legend's left edge to its labels: margin and marker
  const auto legend_width = [&](double scale) {
    int w = text_width(kLegendHeader, header_scale(scale)) - (kTextInset - 10);
    for (const auto& g : plot.groups) w = std::max(w, text_width(legend_label(g), scale));
    return w + kTextInset + 10;
  };
  double scale = 0.5;
  while (scale > kSmallestScale && (rows_height(scale, n) > available || legend_width(scale) > plot.width / 2))
    scale = std::max(kSmallestScale, scale * 0.9);
  l.legend_scale = scale;
  l.legend_header_scale = header_scale(scale);
  l.legend_row_height = static_cast<int>(std::lround(40 * scale));
  l.legend_marker_radius = std::max(3, static_cast<int>(std::lround(10 * scale)));
  l.legend_rows = n;
  if (rows_height(scale, n) > available) {  // the rest goes in a "+ K more" row
    const int room = available - rows_height(scale, 0);
    l.legend_rows = static_cast<std::size_t>(std::max(0, room / l.legend_row_height - 1));
  }
  const int lw = std::min(legend_width(scale), plot.width / 2);
  const std::size_t lines = l.legend_rows + (l.legend_rows < n ? 1 : 0);
  // The last row's descenders ("g", "_") reach below its baseline, which is 10 px per unit of scale
  // above the rows' end: the rectangle holds them.
  int descent = 0;
  cv::getTextSize("gjpqy_", kFont, scale, 1, &descent);
  const int below_last = std::max(0, descent + 1 - static_cast<int>(std::lround(10 * scale)));
  l.legend = cv::Rect(plot.width - lw, legend_top, lw, std::min(available, rows_height(scale, lines) + below_last));
  l.legend_header_baseline = legend_top + static_cast<int>(std::lround(20 * scale));
  l.legend_first_baseline = legend_top + rows_height(scale, 1) - static_cast<int>(std::lround(10 * scale));
  const int label_width = lw - kTextInset - 4;
  for (std::size_t g = 0; g < l.legend_rows; ++g) l.legend_labels.push_back(fitted_text(legend_label(plot.groups[g]), scale, label_width));
  if (l.legend_rows < n) l.legend_labels.push_back(fitted_text(more_label(n - l.legend_rows), scale, label_width));
  l.plot_area = cv::Rect(kLeft, kTop, std::max(10, plot.width - kLeft - lw - 10), std::max(10, plot.height - kTop - kBottom));
  l.title_scale = fitting_scale(plot.title, 0.65, plot.width - kLeft - 10);
  l.axis_label_scale = fitting_scale(plot.x_label, 0.55, l.plot_area.width);
  l.axis_label_scale = std::min(l.axis_label_scale, fitting_scale(plot.y_label, 0.55, plot.width - 10));
  return l;
}

cv::Mat draw_style_map(const StyleMapPlot& plot) {
  if (plot.points.cols != 2 && plot.points.rows > 0) throw Error("style map: points must have 2 columns");
  if (plot.group_of.size() != plot.points.rows) throw Error("style map: one group per point needed");
  for (const auto g : plot.group_of)
    if (g >= plot.groups.size()) throw Error("style map: a point names group " + std::to_string(g) + " of " +
                                             std::to_string(plot.groups.size()));
  cv::Mat image(plot.height, plot.width, CV_8UC3, cv::Scalar(255, 255, 255));
  const StyleMapLayout layout = style_map_layout(plot);
  const cv::Rect& area = layout.plot_area;

  float x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  if (plot.points.rows > 0) {
    x0 = x1 = plot.points.at(0, 0);
    y0 = y1 = plot.points.at(0, 1);
    for (std::size_t i = 0; i < plot.points.rows; ++i) {
      x0 = std::min(x0, plot.points.at(i, 0));
      x1 = std::max(x1, plot.points.at(i, 0));
      y0 = std::min(y0, plot.points.at(i, 1));
      y1 = std::max(y1, plot.points.at(i, 1));
    }
  }
  const auto pad = [](float& lo, float& hi) {
    const float span = hi - lo;
    const float m = span > 0 ? 0.05f * span : 1.f;
    lo -= m;
    hi += m;
  };
  pad(x0, x1);
  pad(y0, y1);
  const auto to_pixel = [&](float x, float y) {
    return cv::Point(area.x + static_cast<int>(std::lround((x - x0) / (x1 - x0) * static_cast<float>(area.width))),
                     area.y + area.height - static_cast<int>(std::lround((y - y0) / (y1 - y0) * static_cast<float>(area.height))));
  };

  // Frame, axes through zero when inside, labels and ticks at both ends.
  const cv::Scalar ink(40, 40, 40), faint(215, 215, 215);
  if (x0 < 0 && x1 > 0) cv::line(image, to_pixel(0, y0), to_pixel(0, y1), faint, 1);
  if (y0 < 0 && y1 > 0) cv::line(image, to_pixel(x0, 0), to_pixel(x1, 0), faint, 1);
  cv::rectangle(image, area, ink, 1);
  char tick[32];
  std::snprintf(tick, sizeof tick, "%.2g", static_cast<double>(x0));
  cv::putText(image, tick, {area.x, area.y + area.height + 18}, kFont, 0.4, ink, 1, cv::LINE_AA);
  std::snprintf(tick, sizeof tick, "%.2g", static_cast<double>(x1));
  cv::putText(image, tick, {area.x + area.width - 30, area.y + area.height + 18}, kFont, 0.4, ink, 1, cv::LINE_AA);
  std::snprintf(tick, sizeof tick, "%.2g", static_cast<double>(y0));
  cv::putText(image, tick, {5, area.y + area.height}, kFont, 0.4, ink, 1, cv::LINE_AA);
  std::snprintf(tick, sizeof tick, "%.2g", static_cast<double>(y1));
  cv::putText(image, tick, {5, area.y + 10}, kFont, 0.4, ink, 1, cv::LINE_AA);
  const double axis = layout.axis_label_scale;
  cv::putText(image, plot.x_label, {area.x + (area.width - text_width(plot.x_label, axis)) / 2, plot.height - 20}, kFont, axis, ink,
              1, cv::LINE_AA);
  cv::putText(image, plot.y_label, {5, area.y - 8}, kFont, axis, ink, 1, cv::LINE_AA);
  cv::putText(image, plot.title, {kLeft, 24}, kFont, layout.title_scale, ink, 1, cv::LINE_AA);

  // Points, seen first so that the (usually few) unseen ones stay visible on top.
  const std::size_t n = plot.groups.size();
  for (int pass = 0; pass < 2; ++pass)
    for (std::size_t i = 0; i < plot.points.rows; ++i) {
      const auto& g = plot.groups[plot.group_of[i]];
      if (g.unseen != (pass == 1)) continue;
      draw_marker(image, to_pixel(plot.points.at(i, 0), plot.points.at(i, 1)), style_map_colour(plot.group_of[i], n), g.unseen);
    }

  // Legend: the header, then one row per listed group, then "+ K more" for the rest.
  const int lx = layout.legend.x + 10;
  cv::putText(image, kLegendHeader, {lx, layout.legend_header_baseline}, kFont, layout.legend_header_scale, ink, 1, cv::LINE_AA);
  const int row = layout.legend_row_height;
  for (std::size_t k = 0; k < layout.legend_labels.size(); ++k) {
    const int ly = layout.legend_first_baseline + static_cast<int>(k) * row;
    if (k < layout.legend_rows)
      draw_marker(image, {lx + 8, ly - row / 4}, style_map_colour(k, n), plot.groups[k].unseen, layout.legend_marker_radius);
    cv::putText(image, layout.legend_labels[k], {lx + 22, ly}, kFont, layout.legend_scale, ink, 1, cv::LINE_AA);
  }
  return image;
}

void write_png(const std::string& path, const cv::Mat& image) {
  namespace fs = std::filesystem;
  const fs::path tmp = fs::path(path).string() + ".tmp.png";
  bool ok = false;
  try {
    ok = cv::imwrite(tmp.string(), image);
  } catch (const cv::Exception&) {
    ok = false;
  }
  std::error_code ec;
  if (ok) fs::rename(tmp, path, ec);
  if (!ok || ec) {
    fs::remove(tmp, ec);
    throw Error(path + ": cannot write the PNG (is the folder there and writable?)");
  }
}

}  // namespace zsm
