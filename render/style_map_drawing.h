#pragma once
// Drawing the style map: 2-D points (the PCA of a style bank's segment vectors) as a scatter plot,
// one colour per group (speaker), seen groups as filled discs and unseen ones as hollow triangles,
// a legend beside the plot, a title and axis labels. A plain OpenCV kernel on plain buffers.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/array2d.h"

namespace zsm {

struct StyleMapGroup {
  std::string label;  // shown in the legend
  bool unseen = false;
};

struct StyleMapPlot {
  Array2D<float> points;                 // (N, 2)
  std::vector<std::uint32_t> group_of;   // (N): index into groups
  std::vector<StyleMapGroup> groups;
  std::string title, x_label, y_label;
  int width = 1200, height = 900;        // the whole image, legend included
};

// Where the parts go in a plot's image. Text shrinks to fit (down to a legible floor), so that at
// any size the title, the axis labels and the legend stay inside the image and apart; a legend that
// still cannot list every group lists what fits and sums up the rest in a last "+ K more" line.
struct StyleMapLayout {
  cv::Rect plot_area;                 // the scatter's frame
  cv::Rect legend;                    // its header and rows, right of the plot area
  double title_scale = 0.65, axis_label_scale = 0.55, legend_scale = 0.5;  // Hershey font scales
  int legend_row_height = 20;         // pixels per legend row
  std::size_t legend_rows = 0;        // groups listed (the first ones); the rest in the "more" line
};
StyleMapLayout style_map_layout(const StyleMapPlot& plot);

// Colour (BGR) of group g of n: hues spread evenly, alternating two brightnesses.
cv::Scalar style_map_colour(std::size_t g, std::size_t n);

// The picture (CV_8UC3, white background). Throws zsm::Error when the buffers disagree in size.
cv::Mat draw_style_map(const StyleMapPlot& plot);

// Writes `image` as PNG atomically (a temporary file beside it, then rename). zsm::Error naming the
// file when it cannot be written.
void write_png(const std::string& path, const cv::Mat& image);

}  // namespace zsm
