#include "render/style_map_drawing.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <string>

namespace zsm {
namespace {

StyleMapPlot plot_of(std::size_t groups, int width, int height, const std::string& prefix = "speaker_") {
  StyleMapPlot p;
  p.points = Array2D<float>(groups, 2);
  for (std::size_t g = 0; g < groups; ++g) {
    p.points.at(g, 0) = static_cast<float>(g);
    p.points.at(g, 1) = static_cast<float>(g % 5);
    p.group_of.push_back(static_cast<std::uint32_t>(g));
    p.groups.push_back({prefix + std::to_string(g), g % 7 == 6});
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

  const std::string long_name = "a_speaker_name_from_a_corpus_that_is_far_longer_than_any_legend_can_hold_";
  for (const auto& [w, h] : {std::pair{1200, 900}, std::pair{800, 600}, std::pair{600, 450}}) {
    for (const std::size_t groups : {3u, 22u, 120u}) {
      for (const std::string& prefix : {std::string("speaker_"), long_name}) {
        const StyleMapPlot plot = plot_of(groups, w, h, prefix);
        const StyleMapLayout l = style_map_layout(plot);
        const cv::Rect image(0, 0, w, h);
        const std::string at = std::to_string(w) + "x" + std::to_string(h) + ", " + std::to_string(groups) + " groups named " + prefix;
        EXPECT_EQ(l.legend & image, l.legend) << at << ": the legend leaves the image";
        EXPECT_EQ(l.plot_area & image, l.plot_area) << at;
        EXPECT_TRUE((l.legend & l.plot_area).empty()) << at << ": the legend covers the plot";
        EXPECT_LE(70 + text_width(plot.title, l.title_scale), w) << at << ": the title is cut";
        EXPECT_LE(text_width(plot.x_label, l.axis_label_scale), l.plot_area.width) << at << ": the x label runs into the legend";
        EXPECT_GE(l.legend_scale, 0.3) << at;
        EXPECT_GE(l.legend_header_scale, 0.3) << at;
        // One line per listed group, and one more that counts the rest when some are not listed.
        ASSERT_LE(l.legend_rows, groups) << at;
        ASSERT_EQ(l.legend_labels.size(), l.legend_rows + (l.legend_rows < groups ? 1 : 0)) << at;
        if (l.legend_rows < groups) {
          EXPECT_EQ(l.legend_labels.back(), "+ " + std::to_string(groups - l.legend_rows) + " more") << at;
        }
        // Every line inside the legend: its baseline inside the rect, its text inside the image.
        const int last = l.legend_first_baseline + static_cast<int>(l.legend_labels.size() - 1) * l.legend_row_height;
        EXPECT_LE(last, l.legend.y + l.legend.height) << at;
        for (const auto& label : l.legend_labels) EXPECT_LE(l.legend.x + 32 + text_width(label, l.legend_scale), w) << at << ": " << label;
        if (prefix == long_name && w == 600) {  // half of 600 px cannot hold it even at the smallest scale
          EXPECT_NE(l.legend_labels.front().find("..."), std::string::npos) << at;
        }
      }
    }
  }
  // 120 groups cannot all be listed at 600x450; 3 always can.
  EXPECT_LT(style_map_layout(plot_of(120, 600, 450)).legend_rows, 120u);
  EXPECT_EQ(style_map_layout(plot_of(3, 600, 450)).legend_rows, 3u);
}

// Nothing is drawn beside the plot but the legend: no text runs off the right edge, and the
// legend columns stay white under the legend's rectangle (where the x label and clipped rows went).
TEST(StyleMapDrawing, DrawsNothingBesideThePlotOutsideTheLegend) {
  const std::string long_name = "a_speaker_name_from_a_corpus_that_is_far_longer_than_any_legend_can_hold_";
  for (const auto& [w, h] : {std::pair{1200, 900}, std::pair{600, 450}}) {
    for (const std::size_t groups : {22u, 120u}) {
      for (const std::string& prefix : {std::string("speaker_"), long_name}) {
        const StyleMapPlot plot = plot_of(groups, w, h, prefix);
        const StyleMapLayout l = style_map_layout(plot);
        const cv::Mat image = draw_style_map(plot);
        ASSERT_EQ(image.cols, w);
        ASSERT_EQ(image.rows, h);
        const std::string at = std::to_string(w) + "x" + std::to_string(h) + ", " + std::to_string(groups) + " groups named " + prefix;
        const auto ink_in = [&](const cv::Rect& r) { return cv::countNonZero(image(r).reshape(1) != 255); };
        EXPECT_EQ(ink_in({w - 2, 0, 2, h}), 0) << at << ": text runs off the right edge";
        const int below = l.legend.y + l.legend.height;
        EXPECT_EQ(ink_in({l.legend.x, below, w - l.legend.x, h - below}), 0) << at << ": ink under the legend";
      }
    }
  }
}

}  // namespace
}  // namespace zsm
