#pragma once
// The paper's six questions (section 3.4) and their 5-point scale, shared by the study page and
// the scoring: an answer is 1 ("Reference very similar to A") to 5 ("Reference very similar to B").
#include <array>
#include <string_view>

namespace zsm {

struct StudyFactor {
  std::string_view key;       // the responses CSV column
  std::string_view name;      // for people
  std::string_view question;  // as the page asks it
};

inline constexpr std::array<StudyFactor, 6> kStudyFactors = {{
    {"overall_resemblance", "Overall resemblance", "Please rate the overall resemblance of the Reference w.r.t. A and B."},
    {"arms_gesturing", "Arms gesturing",
     "Please rate the resemblance of the left (L) and right (R) arms gesturing of the Reference w.r.t. the left and right arm "
     "gesturing of A and B."},
    {"body_orientation", "Body orientation",
     "Please rate the resemblance of the body orientation of the Reference w.r.t. the body orientation of A and B."},
    {"gesture_amplitude", "Gesture amplitude",
     "Please rate the resemblance of the gesture amplitude of the Reference w.r.t. the gesture amplitude of A and B."},
    {"gesture_frequency", "Gesture frequency",
     "Please rate the resemblance of the gesture frequency of the Reference w.r.t. the gesture frequency of A and B."},
    {"gesture_velocity", "Gesture velocity",
     "Please rate the resemblance of the gesture velocity of the Reference w.r.t. the gesture velocity of A and B."},
}};

inline constexpr std::array<std::string_view, 5> kStudyScale = {
    "Reference is very similar to A (A much more)", "Reference is mostly similar to A", "Reference is in between A and B",
    "Reference is mostly similar to B", "Reference is very similar to B (B much more)"};

// The answer an attentive participant gives when A and B are the same video.
inline constexpr int kStudyNeutralAnswer = 3;

}  // namespace zsm
