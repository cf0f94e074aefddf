#include "synth/figure_kinematics.h"

#include <algorithm>
#include <cmath>

namespace zsm::synth {
namespace {

struct V2 {
  double x = 0, y = 0;
};
V2 operator+(V2 a, V2 b) { return {a.x + b.x, a.y + b.y}; }
V2 operator-(V2 a, V2 b) { return {a.x - b.x, a.y - b.y}; }
V2 operator*(V2 a, double s) { return {a.x * s, a.y * s}; }
double norm(V2 a) { return std::hypot(a.x, a.y); }
V2 unit(V2 a) {
  const double n = norm(a);
  return n > 1e-12 ? a * (1.0 / n) : V2{0, 1};
}
V2 rotate(V2 a, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * a.x - s * a.y, s * a.x + c * a.y};
}

constexpr double kUpperArm = 1.3;   // body units (projected, fully in the image plane)
constexpr double kForearm = 1.15;
constexpr double kPalm = 0.3;

// Finger geometry for index, middle, ring, little: base offset across the palm and segment lengths.
constexpr std::array<double, 4> kFingerOffset = {0.1, 0.035, -0.035, -0.1};
constexpr std::array<double, 4> kFingerSpread = {0.14, 0.04, -0.06, -0.16};
constexpr std::array<double, 4> kFingerScale = {1.0, 1.08, 0.98, 0.8};
constexpr std::array<double, 3> kFingerSegments = {0.17, 0.11, 0.09};
constexpr std::array<double, 3> kThumbSegments = {0.13, 0.11, 0.09};

void set(FigureJoints& j, int joint, V2 p) {
  j.x[static_cast<std::size_t>(joint)] = p.x;
  j.y[static_cast<std::size_t>(joint)] = p.y;
}

// Places one hand: root at the wrist, fingers fanned along the forearm direction.
void place_hand(FigureJoints& out, int root, V2 wrist, V2 forearm_dir, double side, const HandShape& shape,
                double unit_px) {
  const V2 f = unit(rotate(forearm_dir, side * shape.wrist_flex));
  // Across the palm, toward the body's midline (the thumb side for a palm facing the camera).
  const V2 p = V2{-f.y, f.x} * (-side);
  set(out, root, wrist);
  // Thumb: joints root+1 .. root+4.
  {
    const double e = std::clamp(shape.extension[0], 0.0, 1.0);
    V2 at = wrist + f * (0.07 * unit_px) + p * (0.07 * unit_px);
    set(out, root + 1, at);
    V2 dir = unit(rotate(f, -side * (0.75 - 0.5 * (1 - e))));
    for (int s = 0; s < 3; ++s) {
      const double len = kThumbSegments[static_cast<std::size_t>(s)] * unit_px * (0.45 + 0.55 * e);
      dir = unit(rotate(dir, side * (1 - e) * 0.5));
      at = at + dir * len;
      set(out, root + 2 + s, at);
    }
  }
  for (int k = 0; k < 4; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    const double e = std::clamp(shape.extension[kk + 1], 0.0, 1.0);
    const int first = root + 5 + 4 * k;
    V2 at = wrist + f * (kPalm * unit_px) + p * (kFingerOffset[kk] * unit_px);
    set(out, first, at);
    V2 dir = unit(rotate(f, -side * kFingerSpread[kk] * (0.4 + 0.6 * e)));
    for (int s = 0; s < 3; ++s) {
      // A curled finger points toward the palm and, seen from the front, looks shorter.
      dir = unit(rotate(dir, side * (1 - e) * 0.9));
      const double len = kFingerSegments[static_cast<std::size_t>(s)] * kFingerScale[kk] * unit_px * (0.35 + 0.65 * e);
      at = at + dir * len;
      set(out, first + 1 + s, at);
    }
  }
}

}  // namespace

FigureJoints pose_figure(const FigureFrame& fr) {
  FigureJoints out;
  const V2 neck{fr.neck_x, fr.neck_y};
  const double u = fr.unit_px;
  const double squeeze = std::cos(fr.turn);     // horizontal foreshortening of the turned torso
  const double shift = std::sin(fr.turn) * u;   // things in front of the body move toward the turn
  auto body_to_image = [&](BodyPoint b, double side, double depth) {
    const V2 local{side * b.x * u * squeeze + shift * depth, b.y * u};
    return neck + rotate(local, fr.tilt_rad);
  };
  set(out, pats_joint::kNeck, neck);

  // Head: nose above the neck, eyes above the nose.
  const V2 nose = neck + rotate(V2{shift * 0.45, -(1.0 - fr.nod) * u}, fr.tilt_rad * 0.5);
  set(out, pats_joint::kNose, nose);
  set(out, pats_joint::kREye, nose + rotate(V2{-0.17 * u * squeeze, -0.15 * u}, fr.tilt_rad * 0.5));
  set(out, pats_joint::kLEye, nose + rotate(V2{0.17 * u * squeeze, -0.15 * u}, fr.tilt_rad * 0.5));

  // Arms: side -1 is the figure's right (image left), +1 its left.
  const int shoulder_joint[2] = {pats_joint::kRShoulder, pats_joint::kLShoulder};
  const int elbow_joint[2] = {pats_joint::kRElbow, pats_joint::kLElbow};
  const int wrist_joint[2] = {pats_joint::kRWrist, pats_joint::kLWrist};
  const int hand_root[2] = {pats_joint::kRHandRoot, pats_joint::kLHandRoot};
  for (int a = 0; a < 2; ++a) {
    const auto aa = static_cast<std::size_t>(a);
    const double side = a == 0 ? -1.0 : 1.0;
    const V2 shoulder = body_to_image(BodyPoint{1.0, 0.06}, side, 0.0);
    V2 wrist = body_to_image(fr.wrist[aa], side, 0.5);
    // Two-link inverse kinematics in the image plane; the elbow bends outward, and less so when
    // the arm points partly at the camera (elbows in).
    const double l1 = kUpperArm * u, l2 = kForearm * u;
    V2 d = wrist - shoulder;
    double dist = norm(d);
    const double reach = (l1 + l2) * 0.999;
    if (dist > reach) {
      wrist = shoulder + unit(d) * reach;
      dist = reach;
    }
    dist = std::max(dist, std::abs(l1 - l2) + 1e-6);
    const V2 dir = unit(d);
    const double along = (l1 * l1 - l2 * l2 + dist * dist) / (2 * dist);
    const double h = std::sqrt(std::max(0.0, l1 * l1 - along * along));
    // Of the two elbow solutions take the one that hangs down and outward, as elbows do.
    V2 n{-dir.y, dir.x};
    if (n.y + 0.5 * side * n.x < 0) n = n * -1.0;
    const double flare = 0.35 + 0.65 * std::clamp(fr.elbow_out[aa], 0.0, 1.0);
    const V2 elbow = shoulder + dir * along + n * (h * flare);
    set(out, shoulder_joint[a], shoulder);
    set(out, elbow_joint[a], elbow);
    set(out, wrist_joint[a], wrist);
    place_hand(out, hand_root[a], wrist, wrist - elbow, side, fr.hand[aa], u);
  }
  return out;
}

}  // namespace zsm::synth
