#pragma once
// `zsm-pipeline style export`: a style bank's vectors as files other tools read, in one folder:
//   vectors.npy   float32 (N, D), row r = the r-th vector in vector id order
//   vectors.csv   one row per vector, the same order: vector_id,speaker,condition,interval_id,
//                 first_frame,split
//   bank.json     checkpoint hash, style modalities, width, counts
// Each file is written to a temporary name and renamed, so a failed export leaves no half file.
#include <cstddef>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "storage/style_bank.h"

namespace zsm {

struct StyleExportReport {
  std::string bank, out_dir, npy_path, csv_path, json_path;
  std::size_t vectors = 0, style_dim = 0, speakers = 0;
};

// Creates `out_dir` when missing. InputError naming the bank when it is empty; zsm::Error naming a
// file that cannot be written.
StyleExportReport export_style_bank(const StyleBank& bank, const std::string& out_dir);

nlohmann::json style_export_json(const StyleExportReport& r);

}  // namespace zsm
