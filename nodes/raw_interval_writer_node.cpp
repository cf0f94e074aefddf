#include "nodes/raw_interval_writer_node.h"

#include <algorithm>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "media/audio_encoder.h"
#include "storage/pats_h5.h"

namespace zsm {

namespace {

bool same_bytes(const std::string& a, const std::string& b) {
  std::error_code ea, eb;
  const auto size_a = std::filesystem::file_size(a, ea), size_b = std::filesystem::file_size(b, eb);
  if (ea || eb || size_a != size_b) return false;
  std::ifstream fa(a, std::ios::binary), fb(b, std::ios::binary);
  return fa && fb &&
         std::equal(std::istreambuf_iterator<char>(fa), std::istreambuf_iterator<char>(),
                    std::istreambuf_iterator<char>(fb), std::istreambuf_iterator<char>());
}

// The file is written reproducibly, so a rerun on an unchanged video produces the same bytes: keep
// the existing file then (and its mtime), or the PATS ingest that follows would see a changed
// file and re-catalogue every interval instead of skipping it as unchanged.
void write_unless_identical(const std::string& path, const PatsInterval& interval) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    write_pats_interval(path, interval);
    return;
  }
  const std::string fresh = path + ".new";
  write_pats_interval(fresh, interval);
  if (same_bytes(fresh, path))
    std::filesystem::remove(fresh);
  else
    std::filesystem::rename(fresh, path);
}

}  // namespace

std::string raw_interval_h5_path(const std::string& pats_out, const std::string& speaker,
                                 const std::string& interval_id) {
  return (std::filesystem::path(pats_out) / "processed" / speaker / (interval_id + ".h5")).string();
}

std::string raw_interval_audio_path(const std::string& pats_out, const std::string& speaker,
                                    const std::string& interval_id) {
  return (std::filesystem::path(pats_out) / "raw" / (speaker + "_cropped") / (interval_id + ".m4a")).string();
}

RawVideoOutcome RawIntervalWriterNode::operator()(RawAssembledInterval assembled) const {
  RawVideoOutcome o = std::move(assembled.outcome);
  const std::string path = raw_interval_h5_path(pats_out_, o.speaker, o.interval_id);
  const std::string audio = raw_interval_audio_path(pats_out_, o.speaker, o.interval_id);
  std::error_code ec;
  if (!o.ok() || !assembled.interval) {
    if (o.ok()) o.failures.push_back(OutcomeStatus::failure(OutcomeStatus::Kind::kInternal, kName, "nothing was assembled"));
    std::filesystem::remove(path, ec);
    std::filesystem::remove(audio, ec);
    return o;
  }
  try {
    std::filesystem::create_directories(std::filesystem::path(path).parent_path());
    write_unless_identical(path, *assembled.interval);
    o.h5_path = path;
    if (!assembled.speech.empty()) {
      std::filesystem::create_directories(std::filesystem::path(audio).parent_path());
      write_audio_file(audio, assembled.speech, kRawSpeechRate);
      o.audio_path = audio;
    } else {
      std::filesystem::remove(audio, ec);  // an earlier run's, of a video that has no audio now
    }
  } catch (const std::exception& e) {
    o.failures.push_back(OutcomeStatus::failure(OutcomeStatus::Kind::kIo, kName, e.what()));
    o.h5_path.clear();
    o.audio_path.clear();
    for (const std::string& p : {path, path + ".new", audio, audio + ".tmp"}) std::filesystem::remove(p, ec);
  }
  return o;
}

}  // namespace zsm
