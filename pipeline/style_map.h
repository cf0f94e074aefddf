#pragma once
// `zsm-pipeline style map`: the picture people look at to see whether styles separate. The bank's
// segment vectors projected on their first two principal axes (eval/pca), one colour per speaker,
// seen speakers as discs and unseen ones as triangles, with a legend (render/style_map_drawing,
// OpenCV), written as PNG.
#include <cstddef>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "storage/style_bank.h"

namespace zsm {

struct StyleMapReport {
  std::string bank, png;
  std::size_t points = 0, speakers = 0, unseen_speakers = 0;
  double variance_explained[2] = {0, 0};  // fraction of the total variance on PC1, PC2
};

// InputError naming the bank when it is empty; zsm::Error naming the PNG when it cannot be written.
StyleMapReport write_style_map(const StyleBank& bank, const std::string& png, int width = 1200, int height = 900);

nlohmann::json style_map_json(const StyleMapReport& r);

}  // namespace zsm
