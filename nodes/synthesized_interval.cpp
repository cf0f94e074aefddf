#include "nodes/synthesized_interval.h"

#include <charconv>
#include <cctype>
#include <cmath>

#include "core/error.h"
#include "pose/generated_pose_completion.h"
#include "pose/pose_normalization.h"

namespace zsm {

std::string format_style_scale(double scale) {
  // The shortest text that reads back as exactly `scale` (2.0000001 stays itself: printing with
  // six digits made it "2", the file name and the provenance of scale 2).
  // Fixed notation where it reads as a number (100000, 0.0001), else the shortest of either.
  const double m = std::abs(scale);
  const auto format = m == 0 || (m >= 1e-4 && m < 1e15) ? std::chars_format::fixed : std::chars_format::general;
  char text[64];
  const auto [end, ec] = std::to_chars(text, text + sizeof text, scale, format);
  if (ec != std::errc()) throw Error("cannot format the style scale");
  return std::string(text, end);
}

std::string synthesis_pair_file_name(const std::string& source, const std::string& style, double scale) {
  auto slug = [](const std::string& s) {
    std::string out;
    for (const char c : s) {
      const auto u = static_cast<unsigned char>(c);
      out += (u >= 0x80 || std::isalnum(u) || c == '-' || c == '.' || c == '_') ? c : '_';
    }
    return out;
  };
  std::string name = slug(source) + "__" + slug(style);
  if (scale != 1.0) name += "__x" + slug(format_style_scale(scale == 0.0 ? 0.0 : scale));  // -0 as 0
  return name + ".h5";
}

PatsInterval make_synthesized_interval(const PatsInterval& source, const Array2D<float>& generated, const std::vector<int>& joints,
                                       const SynthesisProvenance& provenance) {
  if (!source.pose_data || !source.pose_normalize)
    throw Error(provenance.source_path + ": the source needs pose/data and pose/normalize to place the synthesized pose in its frame");
  const std::size_t T = generated.rows;
  if (T > source.pose_data->rows || T > source.pose_normalize->rows)
    throw Error(provenance.source_path + ": " + std::to_string(T) + " synthesized frames but the source has " +
                std::to_string(source.pose_data->rows) + " pose frames");
  PatsInterval out;
  out.pose_normalize = complete_generated_pose(generated, joints, mean_pose_frame(*source.pose_normalize), *source.pose_normalize);
  out.pose_data = pats_normalized_to_source_pixels(*out.pose_normalize, *source.pose_data);
  out.log_mel_400 = source.log_mel_400;
  out.log_mel_512 = source.log_mel_512;
  out.silence = source.silence;
  out.text_bert = source.text_bert;
  out.text_tokens = source.text_tokens;
  out.text_w2v = source.text_w2v;
  auto& a = out.attributes;
  a["generator"] = kSynthesisGenerator;
  a["source_interval"] = provenance.source_interval;
  a["source_speaker"] = provenance.source_speaker;
  a["source_path"] = provenance.source_path;
  a["style_spec"] = provenance.style_spec;
  a["style_scale"] = format_style_scale(provenance.style_scale);
  a["checkpoint"] = provenance.checkpoint_hash;
  a["checkpoint_config"] = provenance.checkpoint_config;
  a["windowing"] = provenance.windowing;
  a["frames"] = std::to_string(T);
  a["source_frames"] = std::to_string(source.pose_data->rows);
  a["rest_pose"] = kSynthesisRestPose;
  if (!provenance.note.empty()) a["note"] = provenance.note;
  return out;
}

}  // namespace zsm
