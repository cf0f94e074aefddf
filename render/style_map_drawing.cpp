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

void draw_marker(cv::Mat& image, cv::Point p, const cv::Scalar& colour, bool unseen) {
  if (unseen) {
    const std::vector<cv::Point> tri = {{p.x, p.y - kMarker - 1}, {p.x - kMarker - 1, p.y + kMarker}, {p.x + kMarker + 1, p.y + kMarker}};
    cv::polylines(image, tri, true, colour, 2, cv::LINE_AA);
  } else {
    cv::circle(image, p, kMarker, colour, cv::FILLED, cv::LINE_AA);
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

cv::Mat draw_style_map(const StyleMapPlot& plot) {
  if (plot.points.cols != 2 && plot.points.rows > 0) throw Error("style map: points must have 2 columns");
  if (plot.group_of.size() != plot.points.rows) throw Error("style map: one group per point needed");
  for (const auto g : plot.group_of)
    if (g >= plot.groups.size()) throw Error("style map: a point names group " + std::to_string(g) + " of " +
                                             std::to_string(plot.groups.size()));
  cv::Mat image(plot.height, plot.width, CV_8UC3, cv::Scalar(255, 255, 255));
  // Legend width from the longest label.
  constexpr const char* kLegendHeader = "disc: seen, triangle: unseen";
  int legend_w = 0;
  {
    int base = 0;
    legend_w = cv::getTextSize(kLegendHeader, kFont, 0.4, 1, &base).width - 20;
  }
  for (const auto& g : plot.groups) {
    int base = 0;
    legend_w = std::max(legend_w, cv::getTextSize(g.label + (g.unseen ? " (unseen)" : ""), kFont, 0.5, 1, &base).width);
  }
  legend_w = std::min(legend_w + 50, plot.width / 2);
  const int left = 70, top = 64, bottom = 60;
  const int right = legend_w + 20;
  const cv::Rect area(left, top, std::max(10, plot.width - left - right), std::max(10, plot.height - top - bottom));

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
  cv::putText(image, plot.x_label, {area.x + area.width / 2 - 60, plot.height - 20}, kFont, 0.55, ink, 1, cv::LINE_AA);
  cv::putText(image, plot.y_label, {5, area.y - 8}, kFont, 0.55, ink, 1, cv::LINE_AA);
  cv::putText(image, plot.title, {left, 24}, kFont, 0.65, ink, 1, cv::LINE_AA);

  // Points, seen first so that the (usually few) unseen ones stay visible on top.
  const std::size_t n = plot.groups.size();
  for (int pass = 0; pass < 2; ++pass)
    for (std::size_t i = 0; i < plot.points.rows; ++i) {
      const auto& g = plot.groups[plot.group_of[i]];
      if (g.unseen != (pass == 1)) continue;
      draw_marker(image, to_pixel(plot.points.at(i, 0), plot.points.at(i, 1)), style_map_colour(plot.group_of[i], n), g.unseen);
    }

  // Legend: one line per group, as many as fit.
  const int lx = plot.width - right + 10;
  int ly = top + 10;
  cv::putText(image, kLegendHeader, {lx, ly}, kFont, 0.4, ink, 1, cv::LINE_AA);
  ly += 22;
  for (std::size_t g = 0; g < n && ly < plot.height - 10; ++g, ly += 20) {
    draw_marker(image, {lx + 8, ly - 5}, style_map_colour(g, n), plot.groups[g].unseen);
    cv::putText(image, plot.groups[g].label + (plot.groups[g].unseen ? " (unseen)" : ""), {lx + 22, ly}, kFont, 0.5, ink, 1,
                cv::LINE_AA);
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
