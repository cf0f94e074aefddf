#include "tests/support/raw_speaker_folder.h"

#include <cstdio>
#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "tests/support/temp_dir.h"

namespace zsm::testing {

namespace fs = std::filesystem;

namespace {

std::string frame_name(const std::string& stem, std::size_t i) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "_%012zu_keypoints.json", i);
  std::string name = stem;
  name += buf;
  return name;
}

void write_npy(const std::string& path, const std::string& descr, const std::string& shape, const void* data,
               std::size_t bytes) {
  std::string header = "{'descr': '";
  header += descr;
  header += "', 'fortran_order': False, 'shape': ";
  header += shape;
  header += ", }";
  const std::size_t total = 10 + header.size() + 1;
  header.append((64 - total % 64) % 64, ' ');
  header.push_back('\n');
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("cannot write " + path);
  out.write("\x93NUMPY\x01\x00", 8);
  const auto len = static_cast<std::uint16_t>(header.size());
  const char le[2] = {static_cast<char>(len & 0xff), static_cast<char>(len >> 8)};
  out.write(le, 2);
  out.write(header.data(), static_cast<std::streamsize>(header.size()));
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(bytes));
}

}  // namespace

fs::path add_signer_video(const fs::path& root, const std::string& speaker, const std::string& stem) {
  const fs::path dir = root / speaker;
  fs::create_directories(dir / (stem + "_openpose"));
  const fs::path video = dir / (stem + ".mp4");
  fs::copy_file(fs::path(fixtures_dir()) / "video" / "signer-720p-9f.mp4", video, fs::copy_options::overwrite_existing);
  for (std::size_t i = 0; i < 9; ++i) {
    char src[64];  // "video_%012zu_keypoints.json"
    std::snprintf(src, sizeof src, "video_%012zu_keypoints.json", i);
    fs::copy_file(fs::path(fixtures_dir()) / "openpose" / src, dir / (stem + "_openpose") / frame_name(stem, i),
                  fs::copy_options::overwrite_existing);
  }
  return video;
}

void write_synthetic_openpose(const fs::path& folder, const std::string& stem, std::size_t frames, bool bystander) {
  fs::create_directories(folder);
  for (std::size_t i = 0; i < frames; ++i) {
    const double dx = 0.5 * static_cast<double>(i);
    auto person = [&](double cx, double cy, double scale) {
      nlohmann::json p;
      std::vector<double> body, left, right;
      for (int k = 0; k < 25; ++k) {
        body.push_back(cx + dx + scale * (k % 5 - 2) * 10);
        body.push_back(cy + scale * (k / 5) * 12);
        body.push_back(k >= 8 && k <= 14 ? 0.0 : 0.8);  // legs not in view
      }
      body[3] = cx + dx;  // neck
      body[4] = cy;
      body[6] = cx + dx - scale * 20;  // the right shoulder beside it (the grid put it on the neck: no shoulder width)
      body[7] = cy;
      for (int k = 0; k < 21; ++k) {
        left.insert(left.end(), {cx + dx + scale * (40 + k), cy + scale * (30 + k), 0.6});
        right.insert(right.end(), {cx + dx - scale * (40 + k), cy + scale * (30 + k), 0.6});
      }
      p["person_id"] = {-1};
      p["pose_keypoints_2d"] = body;
      p["hand_left_keypoints_2d"] = left;
      p["hand_right_keypoints_2d"] = right;
      return p;
    };
    nlohmann::json doc;
    doc["version"] = 1.3;
    doc["people"] = nlohmann::json::array();
    if (bystander) doc["people"].push_back(person(30, 30, 0.3));
    doc["people"].push_back(person(180, 120, 1.0));
    std::ofstream(folder / frame_name(stem, i)) << doc.dump();
  }
}

void write_npy_int64(const std::string& path, const std::vector<std::int64_t>& values) {
  std::string shape = "(";
  shape += std::to_string(values.size());
  shape += ",)";
  write_npy(path, "<i8", shape, values.data(), values.size() * 8);
}

void write_npy_f32(const std::string& path, std::size_t rows, std::size_t cols, const std::vector<float>& values) {
  if (values.size() != rows * cols) throw std::invalid_argument("write_npy_f32: size mismatch");
  std::string shape = "(";
  shape += std::to_string(rows);
  shape += ", ";
  shape += std::to_string(cols);
  shape += ")";
  write_npy(path, "<f4", shape, values.data(), values.size() * 4);
}

void write_text_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path.string());
  out << text;
}

}  // namespace zsm::testing
