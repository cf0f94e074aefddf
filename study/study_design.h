#pragma once
// The design of a perceptual study (the paper's section 3.4): each (source interval, target speaker)
// pair is one stimulus, a triplet Animation A / Reference / Animation B where the Reference is the
// target speaker's own gestures and A and B are the model's transfer and the source's own gestures,
// in a seeded random order that puts the model on A for half of the stimuli (balanced: the counts
// differ by at most one). Stimuli are split into sessions of N, in a seeded random order; every
// session opens with an attention check and has a second one in its middle (A and B the same
// video, so the attentive answer is 3, "in between"). key.csv records it all: which side is the
// model for every stimulus, and which rows are attention checks.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace zsm {

struct StudyPair {
  std::string source_id, source_speaker;  // the interval whose speech is gestured (catalog id)
  std::string target_speaker;             // the style: a speaker of the bank
  std::string reference_id;               // the target speaker's own interval shown as Reference
  std::string condition;                  // free text carried to the key (seen / unseen), may be empty
};

struct StudyStimulus {
  std::string id;             // "p03": the third pair; "check2-1": session 2's first attention check
  std::size_t session = 0;    // 1-based
  std::size_t position = 0;   // 1-based within the session
  bool attention = false;
  std::size_t pair = 0;       // index into the pairs (for a check, the pair whose videos it reuses)
  char model_side = 'A';      // 'A' or 'B'; '-' for an attention check
  StudyPair pair_info;        // copied from the pair, for the key
  // Videos, relative to the kit folder.
  std::string a_video, b_video, reference_video, triplet_video;
};

struct StudyDesign {
  std::vector<StudyPair> pairs;
  std::vector<StudyStimulus> stimuli;  // in presentation order: session 1 first, by position
  std::size_t sessions = 0;
  std::uint64_t seed = 0;
  std::size_t per_session = 0;
};

// n sides, 'A' or 'B', n / 2 of one and the rest the other (which one gets the odd one is drawn),
// in a random order; the same seed gives the same sides. std::mt19937_64 with our own unbiased
// draws, so the sides do not depend on the standard library.
std::vector<char> balanced_model_sides(std::size_t n, std::uint64_t seed);

// Video file names of pair i (0-based) of n: "videos/p03_A.mp4", "_B", "_reference", "_triplet".
std::string study_pair_id(std::size_t i, std::size_t n);
std::string study_video_path(const std::string& pair_id, const std::string& part);

// per_session = 0: one session of every stimulus. Throws std::invalid_argument with no pairs.
StudyDesign design_study(std::vector<StudyPair> pairs, std::size_t per_session, std::uint64_t seed);

// key.csv: one row per stimulus (attention checks included), header
// stimulus,session,position,kind,model_side,source_interval,source_speaker,target_speaker,
// reference_interval,condition,a_video,b_video,reference_video,triplet_video; kind is transfer or
// attention.
void write_study_key(const std::string& path, const StudyDesign& design);
// Throws InputError naming the file: unreadable, a missing column, a bad kind or side, a repeated
// stimulus.
std::vector<StudyStimulus> read_study_key(const std::string& path);

}  // namespace zsm
