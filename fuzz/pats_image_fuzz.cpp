// PATS interval HDF5 files from memory (storage/pats_h5.h): probe_pats_image, then
// read_pats_interval_image on the same image. The probe promises the reader's checks without the
// copies, so when it reports every present key readable and the attributes readable, the reader
// must read the image, with the shapes the probe gave (a finding otherwise).
#include <H5Epublic.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/error.h"
#include "storage/pats_h5.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // HDF5's own error stack printing: noise here
  return 0;
}

namespace {

std::vector<std::uint64_t> rows_cols(std::size_t rows, std::size_t cols) { return {rows, cols}; }

template <typename A>
void check_2d(const zsm::PatsImageFacts& facts, const char* key, const A& value) {
  const auto it = facts.datasets.find(key);
  if (it == facts.datasets.end() || !value) {
    if ((it == facts.datasets.end()) != !value) __builtin_trap();  // read and probe disagree on presence
    return;
  }
  if (it->second.dims != rows_cols(value->rows, value->cols)) __builtin_trap();
}

void check_1d(const zsm::PatsImageFacts& facts, const char* key, const std::optional<std::vector<std::int64_t>>& value) {
  const auto it = facts.datasets.find(key);
  if ((it == facts.datasets.end()) != !value) __builtin_trap();
  if (value && (it->second.dims.empty() || it->second.dims[0] != value->size())) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // A private copy: HDF5 reads the image in place, and the probe must not write to it.
  const std::vector<std::uint8_t> image(data, data + size);
  zsm::PatsImageFacts facts;
  try {
    facts = zsm::probe_pats_image("fuzz.h5", image.data(), image.size());
  } catch (const zsm::Error&) {
    return 0;
  }
  const bool all_read = facts.unreadable.empty() && facts.attributes_problem.empty();
  try {
    const zsm::PatsInterval interval = zsm::read_pats_interval_image("fuzz.h5", image.data(), image.size());
    if (all_read) {
      namespace k = zsm::pats_key;
      check_2d(facts, k::kPoseData, interval.pose_data);
      check_2d(facts, k::kPoseNormalize, interval.pose_normalize);
      check_2d(facts, k::kPoseConfidence, interval.pose_confidence);
      check_2d(facts, k::kLogMel400, interval.log_mel_400);
      check_2d(facts, k::kLogMel512, interval.log_mel_512);
      check_1d(facts, k::kSilence, interval.silence);
      check_2d(facts, k::kTextBert, interval.text_bert);
      check_1d(facts, k::kTextTokens, interval.text_tokens);
      check_2d(facts, k::kTextW2v, interval.text_w2v);
    }
  } catch (const zsm::Error&) {
    if (all_read) __builtin_trap();  // the probe found nothing wrong, the reader did
  }
  return 0;
}
