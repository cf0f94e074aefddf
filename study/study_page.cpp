#include "study/study_page.h"

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/json_text.h"
#include "study/study_page_script.h"
#include "study/study_questions.h"

namespace zsm {
namespace {

std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace

std::string study_stimuli_script(const StudyDesign& design, const StudyPageOptions& options) {
  nlohmann::json j;
  j["title"] = options.title;
  j["training_svg"] = options.training_svg;
  j["training_video"] = options.training_video;
  nlohmann::json factors = nlohmann::json::array();
  for (const auto& f : kStudyFactors) factors.push_back({{"key", f.key}, {"name", f.name}, {"question", f.question}});
  j["factors"] = factors;
  nlohmann::json scale = nlohmann::json::array();
  for (const auto& s : kStudyScale) scale.push_back(s);
  j["scale"] = scale;
  nlohmann::json sessions = nlohmann::json::array();
  for (std::size_t s = 1; s <= design.sessions; ++s) {
    nlohmann::json stimuli = nlohmann::json::array();
    for (const auto& st : design.stimuli)
      if (st.session == s)
        stimuli.push_back({{"id", st.id}, {"a", st.a_video}, {"b", st.b_video}, {"reference", st.reference_video}, {"triplet", st.triplet_video}});
    sessions.push_back(stimuli);
  }
  j["sessions"] = sessions;
  // JSON is JavaScript; "</" escaped so that no string can close a script element.
  std::string text = json_text(j, 1);
  std::string safe;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '<' && i + 1 < text.size() && text[i + 1] == '/') {
      safe += "<\\/";
      ++i;
    } else {
      safe += text[i];
    }
  }
  return "window.ZSM_STUDY = " + safe + ";\n";
}

std::vector<StudyPageFile> study_page_files(const StudyDesign& design, const StudyPageOptions& options) {
  std::string html =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>" +
      html_escape(options.title) +
      "</title>\n<link rel=\"stylesheet\" href=\"study.css\">\n</head>\n<body>\n"
      "<main id=\"app\"><noscript>This study needs JavaScript.</noscript></main>\n"
      "<script src=\"stimuli.js\"></script>\n<script src=\"study.js\"></script>\n</body>\n</html>\n";
  return {{"index.html", html},
          {"study.css", std::string(study_page_style())},
          {"study.js", std::string(study_page_script())},
          {"stimuli.js", study_stimuli_script(design, options)}};
}

void write_study_page(const std::string& dir, const StudyDesign& design, const StudyPageOptions& options) {
  std::filesystem::create_directories(dir);
  for (const auto& f : study_page_files(design, options)) {
    const auto path = (std::filesystem::path(dir) / f.name).string();
    std::ofstream out(path, std::ios::binary);
    out << f.text;
    out.flush();
    if (!out) throw Error(path + ": cannot write the study page");
  }
}

}  // namespace zsm
