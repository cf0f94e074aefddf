#include "render/overlay_drawing.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <opencv2/imgproc.hpp>

namespace zsm {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

// Darkens a BGR image in place (a translucent black box under text).
void shade(cv::Mat& bgr) { bgr.convertTo(bgr, -1, 0.35, 0); }

// Converts `roi` of the frame to BGR, lets `draw` paint on it (given the roi's top-left corner in
// frame pixels), and writes it back.
template <typename Draw>
void draw_in_region(Yuv420Image& frame, const cv::Rect& roi, Draw&& draw) {
  if (roi.empty()) return;
  cv::Mat bgr = yuv420_region_to_bgr(frame, roi);
  draw(bgr, roi.tl());
  bgr_to_yuv420_region(bgr, frame, roi);
}

void put_text(cv::Mat& bgr, const std::string& text, cv::Point at, double scale, const cv::Scalar& colour) {
  cv::putText(bgr, text, at, kFont, scale, colour, 1, cv::LINE_AA);
}

}  // namespace

Yuv420Image compose_panels(const Yuv420Image& source, const OverlayPlan& plan) {
  if (plan.panels.size() == 1) return source;
  Yuv420Image out = make_yuv420_image(plan.frame.width, plan.frame.height);
  for (const auto& p : plan.panels) paste_yuv420(source, out, p.area.x, p.area.y);
  return out;
}

void track_frame_points(const PlannedTrack& track, std::size_t t, std::array<double, kPatsSkeletonJoints>& x,
                        std::array<double, kPatsSkeletonJoints>& y) {
  const double* row = track.track->absolute.row(t);
  for (int j = 0; j < kPatsSkeletonJoints; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    x[jj] = row[pats_x_column(j)] * track.style.scale + track.style.offset.x;
    y[jj] = row[pats_y_column(j)] * track.style.scale + track.style.offset.y;
  }
}

void draw_overlay(Yuv420Image& frame, const OverlayPlan& plan, const std::vector<std::ptrdiff_t>& pose_frames,
                  double seconds) {
  for (const auto& panel : plan.panels) {
    // Skeletons: one region around every joint drawn in this panel.
    struct Drawn {
      const PlannedTrack* track;
      std::array<double, kPatsSkeletonJoints> x, y;
    };
    std::vector<Drawn> drawn;
    double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
    int reach = 0;
    for (std::size_t i : panel.tracks) {
      const std::ptrdiff_t t = i < pose_frames.size() ? pose_frames[i] : -1;
      const PlannedTrack& tr = plan.tracks[i];
      if (t < 0 || static_cast<std::size_t>(t) >= tr.track->frames()) continue;
      Drawn d{&tr, {}, {}};
      track_frame_points(tr, static_cast<std::size_t>(t), d.x, d.y);
      bool any = false;
      for (int j : tr.style.joints) {
        const double px = d.x[static_cast<std::size_t>(j)], py = d.y[static_cast<std::size_t>(j)];
        if (!std::isfinite(px) || !std::isfinite(py)) continue;
        x0 = std::min(x0, px), x1 = std::max(x1, px), y0 = std::min(y0, py), y1 = std::max(y1, py);
        any = true;
      }
      if (!any) continue;
      reach = std::max(reach, std::max(tr.style.body_line_width, tr.style.joint_radius) + 3);
      drawn.push_back(d);
    }
    if (!drawn.empty() && x1 >= x0) {
      const double lim = kNoPicturePixels;
      const cv::Rect box(static_cast<int>(std::floor(std::max(x0, -lim))) - reach,
                         static_cast<int>(std::floor(std::max(y0, -lim))) - reach,
                         static_cast<int>(std::ceil(std::min(x1, lim) - std::max(x0, -lim))) + 2 * reach + 1,
                         static_cast<int>(std::ceil(std::min(y1, lim) - std::max(y0, -lim))) + 2 * reach + 1);
      const cv::Rect roi = even_aligned_rect(box + panel.area.tl(), panel.area.x + panel.area.width,
                                             panel.area.y + panel.area.height) & panel.area;
      draw_in_region(frame, roi, [&](cv::Mat& bgr, cv::Point tl) {
        for (const auto& d : drawn) {
          SkeletonDrawStyle style = d.track->style;
          style.scale = 1.0;  // the points are in panel pixels already
          style.offset = cv::Point2d(panel.area.x - tl.x, panel.area.y - tl.y);
          draw_pats_skeleton(bgr, d.x, d.y, style);
        }
      });
    }

    // Legend: a swatch in the track's colour and its label.
    draw_in_region(frame, panel.legend + panel.area.tl(), [&](cv::Mat& bgr, cv::Point) {
      shade(bgr);
      const int pad = plan.pad;
      int row = 0;
      for (std::size_t i : panel.tracks) {
        const int top = pad / 2 + row * plan.line_height;
        const int sw = plan.line_height * 2 / 3;
        cv::rectangle(bgr, cv::Rect(pad, top + (plan.line_height - sw) / 2, sw, sw), plan.tracks[i].colour, cv::FILLED);
        put_text(bgr, plan.tracks[i].track->label, cv::Point(2 * pad + sw, top + plan.line_height * 3 / 4),
                 plan.font_scale, cv::Scalar(255, 255, 255));
        ++row;
      }
    });

    // Annotation strip: time, then each track's speaker, style and checkpoint.
    draw_in_region(frame, panel.strip + panel.area.tl(), [&](cv::Mat& bgr, cv::Point) {
      shade(bgr);
      char time[32];
      std::snprintf(time, sizeof time, "t %.2f s", seconds);
      put_text(bgr, std::string(time) + "   " + panel.strip_text, cv::Point(8, bgr.rows - bgr.rows / 4),
               plan.font_scale, cv::Scalar(255, 255, 255));
    });
  }
}

}  // namespace zsm
