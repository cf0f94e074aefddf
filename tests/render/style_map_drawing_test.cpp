#include "render/style_map_drawing.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <string>

namespace zsm {
namespace {

StyleMapPlot plot_of(std::size_t groups, int width, int height) {
  StyleMapPlot p;
  p.points = Array2D<float>(groups, 2);
  for (std::size_t g = 0; g < groups; ++g) {
    p.points.at(g, 0) = static_cast<float>(g);
    p.points.at(g, 1) = static_cast<float>(g % 5);
    p.group_of.push_back(static_cast<std::uint32_t>(g));
    p.groups.push_back({"speaker_" + std::to_string(g), g % 7 == 6});
  }
  p.title = "style bank: 1846 segment vectors of 22 speakers, checkpoint 76522ebfeadd";
  p.x_label = "PC1 (17% of the variance)";
  p.y_label = "PC2 (12%)";
  p.width = width;
  p.height = height;
  return p;
}

int text_width(const std::string& text, double scale) {
  int base = 0;
  return cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &base).width;
}

// At the default size every group is listed at full size; down to the smallest size the command takes (600x450),
// text shrinks, everything stays inside the image and apart, and what the legend cannot list is
// counted, not dropped without a word.
TEST(StyleMapLayout, KeepsTitleAxesAndLegendInsideTheImageAndApartAtAnySize) {
  const StyleMapLayout big = style_map_layout(plot_of(22, 1200, 900));
  EXPECT_EQ(big.legend_rows, 22u);
  EXPECT_DOUBLE_EQ(big.legend_scale, 0.5);
  EXPECT_DOUBLE_EQ(big.title_scale, 0.65);

  for (const auto& [w, h] : {std::pair{1200, 900}, std::pair{800, 600}, std::pair{600, 450}}) {
    for (const std::size_t groups : {3u, 22u, 120u}) {
      const StyleMapPlot plot = plot_of(groups, w, h);
      const StyleMapLayout l = style_map_layout(plot);
      const cv::Rect image(0, 0, w, h);
      const std::string at = std::to_string(w) + "x" + std::to_string(h) + ", " + std::to_string(groups) + " groups";
      EXPECT_EQ(l.legend & image, l.legend) << at << ": the legend leaves the image";
      EXPECT_EQ(l.plot_area & image, l.plot_area) << at;
      EXPECT_TRUE((l.legend & l.plot_area).empty()) << at << ": the legend covers the plot";
      EXPECT_LE(70 + text_width(plot.title, l.title_scale), w) << at << ": the title is cut";
      EXPECT_LE(text_width(plot.x_label, l.axis_label_scale), l.plot_area.width) << at << ": the x label runs into the legend";
      EXPECT_LE(l.legend.y + l.legend.height, h) << at;
      EXPECT_LE(l.legend_rows, groups) << at;
      EXPECT_GE(l.legend_scale, 0.3) << at;
    }
  }
  // 120 groups cannot all be listed at 600x450; 3 always can.
  EXPECT_LT(style_map_layout(plot_of(120, 600, 450)).legend_rows, 120u);
  EXPECT_EQ(style_map_layout(plot_of(3, 600, 450)).legend_rows, 3u);
}

TEST(StyleMapDrawing, DrawsAtTheSizeAskedWithNothingOnTheRightEdge) {
  for (const auto& [w, h] : {std::pair{1200, 900}, std::pair{600, 450}}) {
    const cv::Mat image = draw_style_map(plot_of(22, w, h));
    ASSERT_EQ(image.cols, w);
    ASSERT_EQ(image.rows, h);
    // No legend text runs off the image: its last two columns stay white.
    const cv::Mat edge = image.colRange(w - 2, w);
    EXPECT_EQ(cv::countNonZero(edge.reshape(1) != 255), 0) << w << "x" << h;
  }
}

}  // namespace
}  // namespace zsm
