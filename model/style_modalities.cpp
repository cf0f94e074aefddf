#include "model/style_modalities.h"

#include <sstream>

#include "core/error.h"

namespace zsm {

StyleModalities parse_style_modalities(const std::string& list) {
  StyleModalities m{false, false, false};
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item == "text") m.text = true;
    else if (item == "speech") m.speech = true;
    else if (item == "pose") m.pose = true;
    else if (!item.empty())
      throw Error("--style-modalities: unknown modality \"" + item + "\" (use a comma list of text, speech, pose)");
  }
  if (!m.text && !m.speech && !m.pose)
    throw Error("--style-modalities: name at least one of text, speech, pose");
  return m;
}

std::string style_modalities_to_string(StyleModalities m) {
  std::string out;
  auto add = [&](bool on, const char* name) {
    if (!on) return;
    if (!out.empty()) out += ",";
    out += name;
  };
  add(m.text, "text");
  add(m.speech, "speech");
  add(m.pose, "pose");
  return out;
}

}  // namespace zsm
