#pragma once
// Which modalities the style encoder reads (the paper's ablations drop one). Torch-free.
#include <string>

namespace zsm {

struct StyleModalities {
  bool text = true, speech = true, pose = true;
  bool operator==(const StyleModalities&) const = default;
};

// "text,speech,pose" (any non-empty subset, any order) -> modalities; zsm::Error on a bad name.
StyleModalities parse_style_modalities(const std::string& list);
std::string style_modalities_to_string(StyleModalities m);

}  // namespace zsm
