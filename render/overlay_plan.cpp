#include "render/overlay_plan.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "media/yuv420_image.h"

namespace zsm {

cv::Scalar track_colour(std::size_t i) {
  static const std::array<cv::Scalar, 6> kPalette = {
      cv::Scalar(255, 0, 255),  // magenta
      cv::Scalar(255, 255, 0),  // cyan
      cv::Scalar(0, 230, 255),  // yellow
      cv::Scalar(0, 220, 0),    // green
      cv::Scalar(0, 128, 255),  // orange
      cv::Scalar(255, 90, 0),   // blue
  };
  return kPalette[i % kPalette.size()];
}

std::vector<int> track_joints(const PoseTrack& track, bool fingers) {
  std::vector<int> joints{pats_joint::kNeck};
  for (int j : default_model_joints()) joints.push_back(j);
  if (fingers)
    for (int j = pats_joint::kLHandRoot + 1; j < kPatsSkeletonJoints; ++j)
      if (j != pats_joint::kRHandRoot) joints.push_back(j);
  std::vector<int> have;
  for (int j : joints)
    if (track.present[static_cast<std::size_t>(j)]) have.push_back(j);
  std::sort(have.begin(), have.end());
  have.erase(std::unique(have.begin(), have.end()), have.end());
  return have;
}

namespace {

// The q-quantile of sorted, non-empty `v` (linear interpolation between ranks).
double quantile(const std::vector<double>& v, double q) {
  const double at = q * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(at);
  const double f = at - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] + f * (v[i + 1] - v[i]) : v[i];
}

}  // namespace

void fit_box(const std::vector<const PoseTrack*>& tracks, const std::vector<std::vector<int>>& joints,
             const cv::Rect& target, double& scale, cv::Point2d& offset, std::size_t* left_out) {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  std::size_t outliers = 0;
  for (std::size_t k = 0; k < tracks.size(); ++k) {
    const Array2D<double>& a = tracks[k]->absolute;
    std::vector<cv::Point2d> points;
    std::vector<double> xs, ys, extents;  // extents: each frame's own span (its larger side)
    for (std::size_t t = 0; t < a.rows; ++t) {
      double fx0 = std::numeric_limits<double>::infinity(), fy0 = fx0, fx1 = -fx0, fy1 = -fx0;
      for (int j : joints[k]) {
        const double x = a.at(t, pats_x_column(j)), y = a.at(t, pats_y_column(j));
        if (!std::isfinite(x) || !std::isfinite(y)) continue;
        if (std::abs(x) > kNoPicturePixels || std::abs(y) > kNoPicturePixels) {  // would be the figure's size in every frame
          ++outliers;
          continue;
        }
        points.emplace_back(x, y), xs.push_back(x), ys.push_back(y);
        fx0 = std::min(fx0, x), fx1 = std::max(fx1, x), fy0 = std::min(fy0, y), fy1 = std::max(fy1, y);
      }
      if (fx1 >= fx0) extents.push_back(std::max(fx1 - fx0, fy1 - fy0));
    }
    if (points.empty()) continue;
    for (auto* v : {&xs, &ys, &extents}) std::sort(v->begin(), v->end());
    // The figure's size: its typical frame's span, or the central 80 % of its positions where a
    // frame holds one joint; neither moves for one wild value. A position more than 3 sizes from
    // the track's median is no pose (gestures reach about one size out), and is left out.
    const double size = std::max({1.0, quantile(extents, 0.5), quantile(xs, 0.9) - quantile(xs, 0.1),
                                  quantile(ys, 0.9) - quantile(ys, 0.1)});
    const double cx = quantile(xs, 0.5), cy = quantile(ys, 0.5);
    for (const auto& [x, y] : points) {
      if (std::abs(x - cx) > 3 * size || std::abs(y - cy) > 3 * size) {
        ++outliers;
        continue;
      }
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
  }
  if (left_out) *left_out = outliers;
  scale = 1.0;
  offset = {0, 0};
  if (!(x1 >= x0) || !(y1 >= y0)) return;
  const double w = std::max(x1 - x0, 1.0), h = std::max(y1 - y0, 1.0);
  scale = std::min(target.width / w, target.height / h);
  offset.x = target.x + (target.width - w * scale) / 2 - x0 * scale;
  offset.y = target.y + (target.height - h * scale) / 2 - y0 * scale;
}

OverlayPlan make_overlay_plan(const std::vector<PoseTrack>& tracks, const OverlayPlanOptions& o) {
  if (tracks.empty()) throw std::invalid_argument("make_overlay_plan: no track");
  if (o.panel.width <= 0 || o.panel.height <= 0 || o.panel.width % 2 || o.panel.height % 2)
    throw std::invalid_argument("make_overlay_plan: panel size must be positive and even");
  OverlayPlan plan;
  const int W = o.panel.width, H = o.panel.height;
  const std::size_t n_panels = o.layout == RenderLayout::kSideBySide ? tracks.size() : 1;
  plan.frame = cv::Size(W * static_cast<int>(n_panels), H);
  plan.font_scale = std::max(0.35, 0.55 * H / 720.0);
  int baseline = 0;
  const cv::Size glyphs = cv::getTextSize("Ag", cv::FONT_HERSHEY_SIMPLEX, plan.font_scale, 1, &baseline);
  plan.line_height = glyphs.height + baseline + std::max(4, H / 120);
  const int body_width = std::max(2, static_cast<int>(std::lround(H / 180.0)));

  for (std::size_t p = 0; p < n_panels; ++p) {
    PlannedPanel panel;
    panel.area = cv::Rect(W * static_cast<int>(p), 0, W, H);
    plan.panels.push_back(panel);
  }
  std::vector<std::vector<int>> joints;
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    PlannedTrack t;
    t.track = &tracks[i];
    t.colour = track_colour(o.blind ? 0 : i);
    t.panel = o.layout == RenderLayout::kSideBySide ? i : 0;
    t.style.bone_colour.fill(t.colour);
    // The left arm and hand a darker shade of the track's colour, so left and right read apart.
    const cv::Scalar left = t.colour * 0.6;
    for (int j = pats_joint::kLShoulder; j <= pats_joint::kLWrist; ++j) t.style.bone_colour[static_cast<std::size_t>(j)] = left;
    for (int j = pats_joint::kLHandRoot; j < pats_joint::kRHandRoot; ++j) t.style.bone_colour[static_cast<std::size_t>(j)] = left;
    t.style.body_line_width = body_width;
    t.style.finger_line_width = std::max(1, body_width / 2);
    t.style.joint_radius = body_width;
    t.style.joints = track_joints(tracks[i], o.fingers);
    joints.push_back(t.style.joints);
    plan.panels[t.panel].tracks.push_back(i);
    plan.tracks.push_back(t);
  }

  const int pad = std::max(4, H / 90);
  plan.pad = pad;
  for (auto& panel : plan.panels) {
    // Legend, top left: a swatch and the label of each track of the panel.
    int widest = 0;
    for (std::size_t i : panel.tracks)
      widest = std::max(widest, cv::getTextSize(plan.tracks[i].track->label, cv::FONT_HERSHEY_SIMPLEX, plan.font_scale, 1,
                                                &baseline).width);
    const int swatch = plan.line_height;
    panel.legend = even_aligned_rect(
        cv::Rect(pad, pad, 3 * pad + swatch + widest, pad + plan.line_height * static_cast<int>(panel.tracks.size())), W, H);
    // Annotation strip along the bottom.
    panel.strip = even_aligned_rect(cv::Rect(0, H - plan.line_height - pad, W, plan.line_height + pad), W, H);
    std::string text;
    for (std::size_t i : panel.tracks) {
      const PoseTrack& tr = *plan.tracks[i].track;
      std::string s = tr.label + (o.blind ? "" : ":");
      if (o.blind) {
        text += (text.empty() ? "" : "   ") + s;
        continue;
      }
      if (!tr.speaker.empty()) s += " speaker " + tr.speaker;
      if (!tr.style_spec.empty()) s += " | style " + tr.style_spec;
      if (!tr.checkpoint_hash.empty()) s += " | ckpt " + tr.checkpoint_hash.substr(0, 12);
      if (tr.speaker.empty() && tr.style_spec.empty() && tr.checkpoint_hash.empty()) s += " " + tr.pose_key;
      text += (text.empty() ? "" : "   ") + s;
    }
    panel.strip_text = text;
  }

  // Pose pixels -> panel pixels.
  if (o.fit == PoseFit::kBox || o.fit == PoseFit::kBoxPerPanel) {
    const int mx = W / 20, my = H / 20;
    const cv::Rect target(mx, my, W - 2 * mx, H - 2 * my - plan.line_height - pad);
    // One mapping for all panels (same scale, to compare), or one per panel.
    std::vector<std::vector<std::size_t>> groups;
    if (o.fit == PoseFit::kBox) {
      groups.emplace_back();
      for (std::size_t i = 0; i < plan.tracks.size(); ++i) groups.back().push_back(i);
    } else {
      for (const auto& panel : plan.panels) groups.push_back(panel.tracks);
    }
    for (const auto& group : groups) {
      std::vector<const PoseTrack*> fitted;
      std::vector<std::vector<int>> fitted_joints;
      for (const std::size_t i : group) {
        fitted.push_back(plan.tracks[i].track);
        fitted_joints.push_back(joints[i]);
      }
      double scale = 1;
      cv::Point2d offset;
      std::size_t outliers = 0;
      fit_box(fitted, fitted_joints, target, scale, offset, &outliers);
      plan.box_outliers += outliers;
      for (const std::size_t i : group) {
        plan.tracks[i].style.scale = scale;
        plan.tracks[i].style.offset = offset;
      }
    }
  }
  return plan;
}

}  // namespace zsm
