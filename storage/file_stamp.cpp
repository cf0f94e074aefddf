#include "storage/file_stamp.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>

#include "core/content_hash.h"
#include "core/error.h"

namespace zsm {
namespace {

// The whole file's bytes, read() into a buffer that each thread keeps and reuses (grown in whole
// 2 MB transparent huge pages, never freed, left uninitialised). Measured on the 2-core VM (bench/ingest_bench): a fresh buffer per
// file, or an mmap of the file, costs page faults on every call (about 1 ms per 1.6 MB file, more
// than the copy read() makes), and glibc serves fresh large buffers with mmap too. Valid until the
// same thread reads the next file.
// Throws InputError naming the OS's reason. Reads at most `expected_size` bytes (the size stat
// gave): fewer means the file changed while being read.
std::span<const unsigned char> read_bytes(const std::string& path, std::size_t expected_size) {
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

}  // namespace

FileStamp stamp_file(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw InputError(path, std::string("cannot be read (") + std::strerror(errno) + ")");
  FileStamp stamp;
  stamp.size_bytes = static_cast<std::uint64_t>(st.st_size);
  stamp.mtime_ns = static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1000000000LL + st.st_mtim.tv_nsec;
  stamp.bytes = read_bytes(path, static_cast<std::size_t>(stamp.size_bytes));
  if (stamp.bytes.size() != stamp.size_bytes)
    throw InputError(path, "changed while being read (size " + std::to_string(stamp.size_bytes) + " then " +
                               std::to_string(stamp.bytes.size()) + " bytes); rerun ingest");
  stamp.content_hash = hash_bytes(stamp.bytes.data(), stamp.bytes.size());
  return stamp;
}

bool stamp_unchanged(const CatalogFileStamp& s, const PatsWorkItem& item, const FileStamp& stamp, std::size_t hop) {
  return s.size_bytes == stamp.size_bytes && s.mtime_ns == stamp.mtime_ns && s.content_hash == stamp.content_hash &&
         s.speaker == item.speaker && s.split == item.split && s.start_time == item.start_time &&
         s.end_time == item.end_time && s.hop == hop;
}

}  // namespace zsm
