#pragma once
// The study as a folder a browser opens from file:// (no server, no CDN): index.html, study.css,
// study.js (the page's logic, study/study_page_script.h) and stimuli.js (the sessions' stimuli as
// one JavaScript object: ids and video paths only, never which side is the model).
//
// The page: a start page (participant id, session), a training page on the 2-D skeleton, each
// stimulus of the session (Animation A, Reference, Animation B with the paper's six questions on
// the 5-point scale), then the export: the answers as CSV (participant,session,stimulus,<the six
// factor keys>) behind a download link and in <pre id="export">.
// URL parameters: participant=ID, session=N (skip the start page); autofill=1 (the page answers
// every question itself, 3 where A and B are the same video, and goes to the export: for tests);
// show=K (open the session's K-th stimulus, for screenshots).
#include <string>
#include <vector>

#include "study/study_design.h"

namespace zsm {

struct StudyPageFile {
  std::string name;  // relative to the kit folder
  std::string text;
};

struct StudyPageOptions {
  std::string title = "Gesture style study";
  std::string training_svg;     // study/skeleton_svg.h picture for the training page ("" for none)
  std::string training_video;   // a Reference video shown on the training page ("" for none)
};

std::vector<StudyPageFile> study_page_files(const StudyDesign& design, const StudyPageOptions& options);

// stimuli.js alone: `window.ZSM_STUDY = {...};`.
std::string study_stimuli_script(const StudyDesign& design, const StudyPageOptions& options);

// Writes the files into `dir` (created). Throws zsm::Error when a file cannot be written.
void write_study_page(const std::string& dir, const StudyDesign& design, const StudyPageOptions& options);

}  // namespace zsm
