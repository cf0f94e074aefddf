#include "pipeline/style_map.h"

#include <cstdio>
#include <map>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/text_case.h"
#include "eval/pca.h"
#include "pipeline/style_queries.h"
#include "render/style_map_drawing.h"

namespace zsm {

StyleMapReport write_style_map(const StyleBank& bank, const std::string& png, int width, int height) {
  require_speakers(bank);
  const StyleBankMatrix m = bank.matrix();
  if (m.values.cols < 2) throw InputError(bank.path(), "holds vectors of one value: nothing to map in 2-D");
  const PcaResult p = pca(m.values, 2);
  double total = 0;  // total variance: the trace of the covariance
  if (m.values.rows > 1) {
    for (std::size_t r = 0; r < m.values.rows; ++r)
      for (std::size_t c = 0; c < m.values.cols; ++c) {
        const double d = m.values.at(r, c) - p.mean[c];
        total += d * d;
      }
    total /= static_cast<double>(m.values.rows - 1);
  }
  std::map<std::string, bool> unseen;
  for (const auto& s : bank.speakers()) unseen[s.speaker] = s.condition == "unseen";

  StyleMapPlot plot;
  plot.points = p.projections;
  plot.group_of = m.speaker_of_row;
  StyleMapReport r;
  r.bank = bank.path();
  r.png = png;
  r.points = m.values.rows;
  r.speakers = m.speaker_names.size();
  for (const auto& name : m.speaker_names) {
    plot.groups.push_back({name, unseen[name]});
    r.unseen_speakers += unseen[name] ? 1 : 0;
  }
  for (int k = 0; k < 2; ++k) r.variance_explained[k] = total > 0 ? p.variances[static_cast<std::size_t>(k)] / total : 0;
  char label[96];
  std::snprintf(label, sizeof label, "PC1 (%.0f%% of the variance)", 100 * r.variance_explained[0]);
  plot.x_label = label;
  std::snprintf(label, sizeof label, "PC2 (%.0f%%)", 100 * r.variance_explained[1]);
  plot.y_label = label;
  plot.title = "style bank: " + counted(r.points, "segment vector") + " of " + counted(r.speakers, "speaker") + ", checkpoint " +
               bank.checkpoint_hash().substr(0, 12);
  plot.width = width;
  plot.height = height;
  write_png(png, draw_style_map(plot));
  return r;
}

nlohmann::json style_map_json(const StyleMapReport& r) {
  return {{"bank", r.bank},
          {"png", r.png},
          {"points", r.points},
          {"speakers", r.speakers},
          {"unseen_speakers", r.unseen_speakers},
          {"variance_explained", {r.variance_explained[0], r.variance_explained[1]}}};
}

}  // namespace zsm
