#include "nodes/interval_read_node.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <algorithm>
#include <cstring>
#include <memory>
#include <set>
#include <vector>

#include "core/content_hash.h"
#include "core/error.h"
#include "storage/pats_h5.h"
#include "storage/pats_validation.h"

namespace zsm {
namespace {

// The whole file, in a buffer left uninitialised before the read (no zero-filling pass).
struct FileBytes {
  std::unique_ptr<unsigned char[]> data;
  std::size_t size = 0;
};

// Throws InputError naming the OS's reason.
FileBytes read_bytes(const std::string& path, std::size_t expected_size) {
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) throw InputError(path, std::string("cannot be opened for reading (") + std::strerror(errno) + "); check its permissions");
  FileBytes bytes{std::unique_ptr<unsigned char[]>(new unsigned char[expected_size ? expected_size : 1]), 0};
  bytes.size = expected_size ? std::fread(bytes.data.get(), 1, expected_size, f.get()) : 0;
  if (std::ferror(f.get())) throw InputError(path, std::string("read error (") + std::strerror(errno) + ")");
  return bytes;
}

constexpr const char* kNoteSeparator = "; ";

bool same_stamp(const CatalogFileStamp& s, const PatsWorkItem& item, std::uint64_t size, std::int64_t mtime_ns,
                const std::string& hash, std::size_t hop) {
  return s.path == item.path && s.size_bytes == size && s.mtime_ns == mtime_ns && s.content_hash == hash &&
         s.speaker == item.speaker && s.split == item.split && s.start_time == item.start_time &&
         s.end_time == item.end_time && s.hop == hop;
}

// Moves one key's data from `from` into `into`.
void take_key(PatsInterval& into, PatsInterval& from, const std::string& key) {
  if (key == pats_key::kPoseData) into.pose_data = std::move(from.pose_data);
  else if (key == pats_key::kPoseNormalize) into.pose_normalize = std::move(from.pose_normalize);
  else if (key == pats_key::kPoseConfidence) into.pose_confidence = std::move(from.pose_confidence);
  else if (key == pats_key::kLogMel400) into.log_mel_400 = std::move(from.log_mel_400);
  else if (key == pats_key::kLogMel512) into.log_mel_512 = std::move(from.log_mel_512);
  else if (key == pats_key::kSilence) into.silence = std::move(from.silence);
  else if (key == pats_key::kTextBert) into.text_bert = std::move(from.text_bert);
  else if (key == pats_key::kTextTokens) into.text_tokens = std::move(from.text_tokens);
  else if (key == pats_key::kTextW2v) into.text_w2v = std::move(from.text_w2v);
}

// All keys in one pass. When that fails, the required keys (kPatsKeyRules) must still read (else
// the InputError is the failure); an optional key that does not read (wrong rank or type) is left
// out with a note "text/tokens unreadable, left out: ..." and the interval is kept.
PatsInterval read_interval_lenient(const std::string& path, const FileBytes& bytes, std::vector<std::string>& unreadable) {
  try {
    return read_pats_interval_image(path, bytes.data.get(), bytes.size);
  } catch (const InputError&) {
  }
  std::set<std::string> required;
  for (const auto& rule : kPatsKeyRules)
    if (rule.required) required.insert(rule.key);
  PatsInterval out = read_pats_interval_image(path, bytes.data.get(), bytes.size, required);
  for (const auto& rule : kPatsKeyRules) {
    if (rule.required) continue;
    try {
      PatsInterval one = read_pats_interval_image(path, bytes.data.get(), bytes.size, {rule.key});
      take_key(out, one, rule.key);
    } catch (const InputError& e) {
      unreadable.push_back(std::string(rule.key) + " unreadable, left out: " + e.problem());
    }
  }
  return out;
}

}  // namespace

IntervalOutcome IntervalReadNode::operator()(const PatsWorkItem& item) const {
  IntervalOutcome out;
  out.interval.interval_id = item.interval_id;
  out.interval.speaker = item.speaker;
  out.interval.split = item.split;
  out.interval.path = item.path;
  out.interval.start_time = item.start_time;
  out.interval.end_time = item.end_time;
  const auto fail = [&](const std::string& reason) {
    out.kind = IntervalOutcome::Kind::kFailed;
    out.failure = {item.interval_id, item.speaker, item.path, reason};
    return out;
  };
  try {
    struct stat st {};
    if (::stat(item.path.c_str(), &st) != 0)
      return fail(std::string("cannot be read (") + std::strerror(errno) + ")");
    const auto size = static_cast<std::uint64_t>(st.st_size);
    const std::int64_t mtime_ns = static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1000000000LL + st.st_mtim.tv_nsec;
    const auto bytes = read_bytes(item.path, static_cast<std::size_t>(size));
    if (bytes.size != size) return fail("changed while being read (size " + std::to_string(size) + " then " +
                                        std::to_string(bytes.size) + " bytes); rerun ingest");
    const std::string hash = hash_bytes(bytes.data.get(), bytes.size);
    out.interval.size_bytes = size;
    out.interval.mtime_ns = mtime_ns;
    out.interval.content_hash = hash;
    if (catalogued_) {
      auto it = catalogued_->find(item.interval_id);
      if (it != catalogued_->end() && same_stamp(it->second, item, size, mtime_ns, hash, hop_)) {
        out.kind = IntervalOutcome::Kind::kUnchanged;
        out.interval.notes = it->second.notes;
        for (std::size_t pos = 0; pos < it->second.notes.size();) {
          const std::size_t end = std::min(it->second.notes.find(kNoteSeparator, pos), it->second.notes.size());
          out.notes.push_back(it->second.notes.substr(pos, end - pos));
          pos = end + std::strlen(kNoteSeparator);
        }
        return out;
      }
    }
    std::vector<std::string> unreadable;
    PatsInterval interval = read_interval_lenient(item.path, bytes, unreadable);
    auto v = validate_pats_interval(interval, item.end_time - item.start_time);
    if (!v.ok()) return fail(v.reason());
    out.kind = IntervalOutcome::Kind::kCatalogued;
    for (const auto& key : unreadable) {  // said once, as unreadable rather than missing
      std::erase(v.notes, "missing key " + key.substr(0, key.find(' ')));
    }
    v.notes.insert(v.notes.end(), unreadable.begin(), unreadable.end());
    out.notes = v.notes;
    out.interval.frames = v.frames;
    out.interval.has_pose = v.has_pose;
    out.interval.has_log_mel_400 = v.has_log_mel_400;
    out.interval.has_log_mel_512 = v.has_log_mel_512;
    out.interval.has_bert = v.has_bert;
    out.interval.has_tokens = v.has_tokens;
    for (std::size_t i = 0; i < v.notes.size(); ++i) out.interval.notes += (i ? kNoteSeparator : "") + v.notes[i];
    return out;
  } catch (const InputError& e) {
    return fail(e.problem());
  } catch (const std::exception& e) {
    return fail(std::string("cannot be read: ") + e.what());
  }
}

}  // namespace zsm
