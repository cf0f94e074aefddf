#include "pose/main_speaker_tracking.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace zsm {
namespace {

constexpr int kBody25Neck = 1;

// Size weighted down by the distance of the anchor from the image centre (to half at a corner).
double prominence(const OpenPosePerson& p, const SpeakerTrackingOptions& o) {
  double x = 0, y = 0;
  if (!person_anchor(p, x, y)) return -1;
  const double size = person_size(p);
  if (o.image_width <= 0 || o.image_height <= 0) return size;
  const double cx = o.image_width / 2.0, cy = o.image_height / 2.0;
  const double half_diag = std::hypot(cx, cy);
  const double off = std::min(1.0, std::hypot(x - cx, y - cy) / half_diag);
  return size * (1.0 - 0.5 * off);
}

int most_prominent(const OpenPoseFrame& frame, const SpeakerTrackingOptions& o) {
  int best = -1;
  double best_score = -1;
  for (std::size_t i = 0; i < frame.people.size(); ++i) {
    const double s = prominence(frame.people[i], o);
    if (s > best_score + 1e-12) {  // ties keep the first listed
      best_score = s;
      best = static_cast<int>(i);
    }
  }
  return best_score >= 0 ? best : -1;
}

}  // namespace

bool person_anchor(const OpenPosePerson& p, double& x, double& y) {
  const auto neck = static_cast<std::size_t>(kBody25Neck) * 3;
  if (p.body.size() >= neck + 3 && p.body[neck + 2] > 0) {
    x = p.body[neck];
    y = p.body[neck + 1];
    return true;
  }
  double sx = 0, sy = 0;
  int n = 0;
  for (std::size_t k = 0; k + 2 < p.body.size(); k += 3)
    if (p.body[k + 2] > 0) {
      sx += p.body[k];
      sy += p.body[k + 1];
      ++n;
    }
  if (n == 0) return false;
  x = sx / n;
  y = sy / n;
  return true;
}

double person_size(const OpenPosePerson& p) {
  double x0 = std::numeric_limits<double>::max(), y0 = x0, x1 = -x0, y1 = -x0;
  bool any = false;
  for (const auto* part : {&p.body, &p.hand_left, &p.hand_right})
    for (std::size_t k = 0; k + 2 < part->size(); k += 3)
      if ((*part)[k + 2] > 0) {
        any = true;
        x0 = std::min(x0, static_cast<double>((*part)[k]));
        x1 = std::max(x1, static_cast<double>((*part)[k]));
        y0 = std::min(y0, static_cast<double>((*part)[k + 1]));
        y1 = std::max(y1, static_cast<double>((*part)[k + 1]));
      }
  return any ? std::hypot(x1 - x0, y1 - y0) : 0.0;
}

std::vector<int> track_main_speaker(const std::vector<OpenPoseFrame>& frames, const SpeakerTrackingOptions& o) {
  std::vector<int> chosen(frames.size(), -1);
  bool tracking = false;
  double last_x = 0, last_y = 0, last_size = 0;
  int missing = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const OpenPoseFrame& f = frames[i];
    int pick = -1;
    if (!tracking || missing >= o.reacquire_after_frames) {
      pick = most_prominent(f, o);
    } else {
      const double max_jump = o.max_jump_fraction * std::max(last_size, 1.0);
      double best = std::numeric_limits<double>::max();
      for (std::size_t k = 0; k < f.people.size(); ++k) {
        double x = 0, y = 0;
        if (!person_anchor(f.people[k], x, y)) continue;
        const double d = std::hypot(x - last_x, y - last_y);
        if (d <= max_jump && d < best) {
          best = d;
          pick = static_cast<int>(k);
        }
      }
    }
    chosen[i] = pick;
    if (pick >= 0) {
      const OpenPosePerson& p = f.people[static_cast<std::size_t>(pick)];
      person_anchor(p, last_x, last_y);
      last_size = person_size(p);
      tracking = true;
      missing = 0;
    } else if (tracking) {
      ++missing;
    }
  }
  return chosen;
}

}  // namespace zsm
