#pragma once
// The study page's static assets: its script (study.js) and its style sheet (study.css). The
// script reads window.ZSM_STUDY (stimuli.js) and builds every page in the DOM.
#include <string_view>

namespace zsm {

std::string_view study_page_script();
std::string_view study_page_style();

}  // namespace zsm
