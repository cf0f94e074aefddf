// Turning and mirroring a YUV 4:2:0 image (media/yuv420_image.h oriented_yuv420): every plane's
// pixels land where a counterclockwise turn or a mirror of the picture puts them, written out
// index by index here.
#include "media/yuv420_image.h"

#include <gtest/gtest.h>

#include <tuple>


namespace zsm {
namespace {

// A 6 x 4 image whose every plane pixel has its own value.
Yuv420Image numbered_image() {
  Yuv420Image im = make_yuv420_image(6, 4);
  for (int i = 0; i < im.buffer.rows * im.buffer.cols; ++i) im.buffer.data[i] = static_cast<uchar>(i);
  return im;
}

// The display orientations of the turns (media/frame_orientation.h: transpose, then mirror).
FrameOrientation turn(int degrees) {
  switch (degrees) {
    case 90: return {.transpose = true, .flip_x = false, .flip_y = true};
    case 180: return {.transpose = false, .flip_x = true, .flip_y = true};
    default: return {.transpose = true, .flip_x = true, .flip_y = false};  // 270
  }
}

// Where the pixel at (row, col) of a rows x cols plane lands after a counterclockwise turn.
cv::Point2i turned(int row, int col, int rows, int cols, int degrees) {
  switch (degrees) {
    case 90: return {row, cols - 1 - col};          // the top edge becomes the left edge
    case 180: return {cols - 1 - col, rows - 1 - row};
    default: return {rows - 1 - row, col};          // 270: the top edge becomes the right edge
  }
}

void expect_turned_plane(const cv::Mat& from, const cv::Mat& to, int degrees, const char* plane) {
  for (int r = 0; r < from.rows; ++r)
    for (int c = 0; c < from.cols; ++c) {
      const cv::Point2i p = turned(r, c, from.rows, from.cols, degrees);  // x = column, y = row
      EXPECT_EQ(to.at<uchar>(p.y, p.x), from.at<uchar>(r, c)) << plane << " (" << r << ", " << c << ") turned by " << degrees;
    }
}

TEST(Yuv420Rotation, EveryPlaneTurnsCounterclockwise) {
  const Yuv420Image im = numbered_image();
  for (const int degrees : {90, 180, 270}) {
    const Yuv420Image out = oriented_yuv420(im, turn(degrees));
    const bool swaps = degrees != 180;
    ASSERT_EQ(out.width(), swaps ? 4 : 6);
    ASSERT_EQ(out.height(), swaps ? 6 : 4);
    ASSERT_EQ(out.u.size(), cv::Size(out.width() / 2, out.height() / 2));
    // The planes stay views of the one I420 buffer an encoder reads.
    EXPECT_EQ(out.y.data, out.buffer.data);
    EXPECT_EQ(out.u.data, out.buffer.data + out.width() * out.height());
    EXPECT_EQ(out.v.data, out.buffer.data + out.width() * out.height() * 5 / 4);
    expect_turned_plane(im.y, out.y, degrees, "Y");
    expect_turned_plane(im.u, out.u, degrees, "U");
    expect_turned_plane(im.v, out.v, degrees, "V");
  }
}

TEST(Yuv420Rotation, MirrorsFlipRowsOrColumns) {
  const Yuv420Image im = numbered_image();
  const Yuv420Image left_right = oriented_yuv420(im, {.transpose = false, .flip_x = true, .flip_y = false});
  const Yuv420Image top_bottom = oriented_yuv420(im, {.transpose = false, .flip_x = false, .flip_y = true});
  for (const auto& [from, lr, tb] : {std::tuple{&im.y, &left_right.y, &top_bottom.y}, std::tuple{&im.u, &left_right.u, &top_bottom.u}})
    for (int r = 0; r < from->rows; ++r)
      for (int c = 0; c < from->cols; ++c) {
        EXPECT_EQ(lr->at<uchar>(r, from->cols - 1 - c), from->at<uchar>(r, c));
        EXPECT_EQ(tb->at<uchar>(from->rows - 1 - r, c), from->at<uchar>(r, c));
      }
}

TEST(Yuv420Rotation, NoTurnCopiesAndFourQuarterTurnsGiveTheImageBack) {
  const Yuv420Image im = numbered_image();
  const Yuv420Image same = oriented_yuv420(im, {});
  EXPECT_NE(same.buffer.data, im.buffer.data);
  EXPECT_EQ(cv::norm(same.buffer, im.buffer, cv::NORM_INF), 0);
  Yuv420Image round = im;
  for (int i = 0; i < 4; ++i) round = oriented_yuv420(round, turn(90));
  EXPECT_EQ(cv::norm(round.buffer, im.buffer, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(oriented_yuv420(oriented_yuv420(im, turn(90)), turn(270)).buffer, im.buffer, cv::NORM_INF), 0);
}

}  // namespace
}  // namespace zsm
