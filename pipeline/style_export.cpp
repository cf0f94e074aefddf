#include "pipeline/style_export.h"

#include <filesystem>
#include <fstream>
#include <map>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/json_text.h"
#include "media/npy.h"
#include "pipeline/style_queries.h"
#include "storage/intervals_csv.h"

namespace zsm {

namespace fs = std::filesystem;

namespace {

void write_text_atomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw Error(path.string() + ": cannot write (is the folder writable, the disk full?)");
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw Error(path.string() + ": cannot write (" + ec.message() + ")");
}

}  // namespace

StyleExportReport export_style_bank(const StyleBank& bank, const std::string& out_dir) {
  require_speakers(bank);
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (!fs::is_directory(out_dir)) throw Error(out_dir + ": cannot create the export folder" + (ec ? " (" + ec.message() + ")" : ""));
  const auto speakers = bank.speakers();
  std::map<std::string, std::string> condition;
  for (const auto& s : speakers) condition[s.speaker] = s.condition;
  const auto vectors = bank.vectors();
  const std::size_t dim = vectors.empty() ? 0 : vectors.front().values.size();

  StyleExportReport r;
  r.bank = bank.path();
  r.out_dir = out_dir;
  r.npy_path = (fs::path(out_dir) / "vectors.npy").string();
  r.csv_path = (fs::path(out_dir) / "vectors.csv").string();
  r.json_path = (fs::path(out_dir) / "bank.json").string();
  r.vectors = vectors.size();
  r.style_dim = dim;
  r.speakers = speakers.size();

  Array2D<float> values(vectors.size(), dim);
  std::string csv = "vector_id,speaker,condition,interval_id,first_frame,split\n";
  for (std::size_t i = 0; i < vectors.size(); ++i) {
    const auto& v = vectors[i];
    std::copy(v.values.begin(), v.values.end(), values.row(i));
    csv += std::to_string(v.vector_id) + "," + csv_quote(v.speaker) + "," + condition[v.speaker] + "," + csv_quote(v.interval_id) +
           "," + std::to_string(v.first_frame) + "," + csv_quote(v.split) + "\n";
  }
  write_npy_float32(r.npy_path, values);
  write_text_atomically(r.csv_path, csv);
  const nlohmann::json meta = {{"bank", fs::absolute(bank.path()).string()},
                               {"checkpoint_hash", bank.checkpoint_hash()},
                               {"style_modalities", bank.style_modalities()},
                               {"style_dim", dim},
                               {"vectors", vectors.size()},
                               {"speakers", speakers.size()}};
  write_text_atomically(r.json_path, json_text(meta, 2) + "\n");
  return r;
}

nlohmann::json style_export_json(const StyleExportReport& r) {
  return {{"bank", r.bank},         {"out", r.out_dir},         {"vectors_npy", r.npy_path}, {"vectors_csv", r.csv_path},
          {"bank_json", r.json_path}, {"vectors", r.vectors}, {"style_dim", r.style_dim}, {"speakers", r.speakers}};
}

}  // namespace zsm
