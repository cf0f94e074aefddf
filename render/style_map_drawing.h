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

// Where the parts go in a plot's image, for the sizes `style map` takes (600x450 and up). Text
// shrinks to fit, down to a legible floor (Hershey scale 0.3), so that the title, the axis labels
// and the legend stay inside the image and apart; a legend label still too wide at the floor is cut
// short with "..."; a legend that cannot list every group lists the first ones and sums up the rest
// in a last "+ K more" line. Smaller images keep every part inside the image, the legend cut short.
struct StyleMapLayout {
  cv::Rect plot_area;                 // the scatter's frame
  cv::Rect legend;                    // its header and rows, right of the plot area
  double title_scale = 0.65, axis_label_scale = 0.55;  // Hershey font scales
  double legend_scale = 0.5, legend_header_scale = 0.4;
  int legend_header_baseline = 0;     // y of the header's baseline
  int legend_first_baseline = 0;      // y of the first row's baseline
  int legend_row_height = 20;         // pixels per legend row
  int legend_marker_radius = 5;
  std::size_t legend_rows = 0;        // groups listed (the first ones); the rest in the "more" line
  std::vector<std::string> legend_labels;  // what each row says (fitted), the "+ K more" line last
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
