#pragma once
// A perceptual-study kit (the paper's section 3.4), made with the library's own graphs:
//   1. each pair's source interval gestured in the target speaker's bank style (the synthesis
//      graph, pipeline/synthesis_graph.h) -> <out>/poses/<source>__<target>.h5;
//   2. the design (study/study_design.h): the model on A or B (seeded, balanced), sessions,
//      attention checks -> <out>/key.csv (the researchers' copy: which side is the model);
//   3. per stimulus four blind renders (pipeline/render_graph.h, canvas, labels only):
//      Animation A and Animation B (the transfer and the source's own gestures, both with the
//      source's speech), the Reference (the target speaker's own gestures on another interval, with
//      its own speech) and the three side by side (A | Reference | B, the source's speech)
//      -> <out>/kit/videos/<pair>_{A,B,reference,triplet}.mp4;
//   4. the page (study/study_page.h) -> <out>/kit/index.html, study.js, study.css, stimuli.js.
//   5. before the key and page: the videos and transfers an earlier run in <out> wrote (its
//      key.csv names them, or kit-files.txt, which a run writes before it writes anything else and
//      removes when done: a killed or failed run leaves it) and this kit does not use are removed,
//      with a note saying how many; files neither names are never touched. The earlier key and
//      page are removed before the videos change, so a killed run leaves no kit that looks
//      finished; a key.csv that is not a study key is refused (InputError) before anything is
//      written.
// <out>/kit/ is what participants get; key.csv and poses/ stay with the researchers.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>
#include <opencv2/core.hpp>

#include "nodes/synthesis_read_node.h"
#include "study/study_design.h"
#include "study/study_pairs.h"

namespace zsm {

class Catalog;
class ZsmstmRunner;

struct StudyKitOptions {
  std::string out;                 // the kit's folder (created)
  std::uint64_t seed = 1;
  std::size_t per_session = 0;     // stimuli per session; 0 = one session
  cv::Size canvas{640, 480};       // each animation's panel (even sizes)
  std::size_t jobs = 0;            // render drawing concurrency; 0 = all cores
  bool progress = false;
  // A key.csv already in `out` of another design (answers may have been collected with it) is
  // refused, naming it; true replaces it. A rerun of the same design completes the kit either way.
  bool replace_key = false;
};

struct StudyKitReport {
  StudyDesign design;
  std::string key_path, page_path;
  std::size_t videos = 0;
  std::vector<std::string> problems;  // pairs left out, and why
  std::vector<std::string> notes;     // e.g. a silent video where no audio file was found
  double seconds = 0;
};

// The audio of a catalogued interval: <corpus root>/raw/<speaker>_cropped/<id>.{mp3,wav,m4a,mp4},
// the first that exists ("" when none: the video is rendered silent).
std::string interval_audio_path(const std::string& corpus_root, const std::string& speaker, const std::string& interval_id);

// The Reference for a pair when the pairs file names none: the target speaker's catalogued interval
// (never the source) whose length is closest to `source_frames`, the smallest id among equals; ""
// when the speaker has no other interval.
struct CatalogInterval;
std::string pick_reference_interval(const std::vector<CatalogInterval>& intervals, const std::string& target_speaker,
                                    const std::string& source_id, std::size_t source_frames);

// Pairs whose source, target or Reference is unknown, or whose synthesis fails, are left out (in
// `problems`); throws InputError when none is left, zsm::Error when a file cannot be written.
StudyKitReport build_study_kit(const ZsmstmRunner& runner, const Catalog& catalog, const SynthesisStyleFn& style,
                               const std::vector<StudyPairRow>& pairs, const StudyKitOptions& options);

nlohmann::json study_kit_report_json(const StudyKitReport& report);

}  // namespace zsm
