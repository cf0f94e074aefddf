#include "nodes/interval_read_node.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <new>
#include <memory>
#include <vector>

#include "core/content_hash.h"
#include "core/error.h"
#include "storage/pats_h5.h"
#include "storage/pats_validation.h"

namespace zsm {
namespace {

// The whole file's bytes, read() into a buffer that each thread keeps and reuses (grown in whole
// 2 MB transparent huge pages, never freed, left uninitialised). Measured on the 2-core VM (bench/ingest_bench): a fresh buffer per
// file, or an mmap of the file, costs page faults on every call (about 1 ms per 1.6 MB file, more
// than the copy read() makes), and glibc serves fresh large buffers with mmap too. Valid until the
// same thread reads the next file.
struct FileBytes {
  const unsigned char* data = nullptr;
  std::size_t size = 0;
};

// Throws InputError naming the OS's reason. Reads at most `expected_size` bytes (the size stat
// gave): fewer means the file changed while being read.
FileBytes read_bytes(const std::string& path, std::size_t expected_size) {
  struct Free {
    void operator()(unsigned char* p) const { std::free(p); }
  };
  thread_local std::unique_ptr<unsigned char, Free> buffer;
  thread_local std::size_t capacity = 0;
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InputError(path, std::string("cannot be opened for reading (") + std::strerror(errno) + "); check its permissions");
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  if (capacity < expected_size || !buffer) {
    // Whole 2 MB pages, asked to be huge pages: the kernel's copy and the scans then walk one
    // page-table entry per 2 MB instead of 512.
    constexpr std::size_t kHuge = 2u << 20;
    const std::size_t bytes = std::max<std::size_t>(kHuge, (expected_size + kHuge - 1) / kHuge * kHuge);
    void* p = std::aligned_alloc(kHuge, bytes);
    if (!p) throw std::bad_alloc();
    ::madvise(p, bytes, MADV_HUGEPAGE);
    buffer.reset(static_cast<unsigned char*>(p));
    capacity = bytes;
  }
  std::size_t size = 0;
  while (size < expected_size) {
    const ssize_t n = ::read(fd, buffer.get() + size, expected_size - size);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError(path, std::string("read error (") + std::strerror(errno) + ")");
    if (n == 0) break;
    size += static_cast<std::size_t>(n);
  }
  return {buffer.get(), size};
}

constexpr const char* kNoteSeparator = "; ";

bool same_stamp(const CatalogFileStamp& s, const PatsWorkItem& item, std::uint64_t size, std::int64_t mtime_ns,
                const std::string& hash, std::size_t hop) {
  // Not the path: the catalog keeps it relative to the corpus root, and the same file in a moved
  // corpus is the same interval (id, speaker and content hash say so).
  return s.size_bytes == size && s.mtime_ns == mtime_ns && s.content_hash == hash &&
         s.speaker == item.speaker && s.split == item.split && s.start_time == item.start_time &&
         s.end_time == item.end_time && s.hop == hop;
}

}  // namespace

IntervalOutcome IntervalReadNode::operator()(const PatsWorkItem& item) const {
  IntervalOutcome out = outcome_for(item);
  const auto fail = [&](const std::string& reason) {
    mark_failed(out, item, reason);
    return out;
  };
  try {
    struct stat st {};
    if (::stat(item.path.c_str(), &st) != 0)
      return fail(std::string("cannot be read (") + std::strerror(errno) + ")");
    const auto size = static_cast<std::uint64_t>(st.st_size);
    const std::int64_t mtime_ns = static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1000000000LL + st.st_mtim.tv_nsec;
    const FileBytes bytes = read_bytes(item.path, static_cast<std::size_t>(size));
    if (bytes.size != size) return fail("changed while being read (size " + std::to_string(size) + " then " +
                                        std::to_string(bytes.size) + " bytes); rerun ingest");
    const std::string hash = hash_bytes(bytes.data, bytes.size);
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
    // Shapes and finiteness straight from the bytes (no data copied out). A required key that does
    // not read fails the interval (the first, in key order; then damaged root attributes); an
    // optional one is left out with a note "text/tokens unreadable, left out: ...".
    const PatsImageFacts facts = probe_pats_image(item.path, bytes.data, bytes.size);
    for (const auto& rule : kPatsKeyRules)
      if (rule.required)
        for (const auto& [key, problem] : facts.unreadable)
          if (key == rule.key) return fail(problem);
    if (!facts.attributes_problem.empty()) return fail(facts.attributes_problem);
    const auto v = validate_pats_facts(facts, item.end_time - item.start_time);
    if (!v.ok()) return fail(v.reason());
    out.kind = IntervalOutcome::Kind::kCatalogued;
    out.notes = v.notes;
    out.interval.frames = v.frames;
    out.interval.covered_frames = v.covered_frames;
    out.interval.text_frames = v.text_frames;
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
