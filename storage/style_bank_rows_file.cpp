#include "storage/style_bank_rows_file.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <utility>

#include "core/error.h"

namespace zsm {

namespace {

static_assert(std::endian::native == std::endian::little, "the rows file is little-endian, as this host must be");

constexpr char kMagic[8] = {'Z', 'S', 'M', 'R', 'O', 'W', 'S', '1'};
constexpr std::size_t kHeaderBytes = 64;

struct Header {
  char magic[8];
  std::uint64_t rows, cols, stamp_bytes, ids_offset, values_offset, file_bytes, reserved;
};
static_assert(sizeof(Header) == kHeaderBytes);

std::uint64_t align_up(std::uint64_t n, std::uint64_t a) { return (n + a - 1) / a * a; }

Header layout(std::size_t rows, std::size_t cols, std::size_t stamp_bytes) {
  Header h{};
  std::memcpy(h.magic, kMagic, sizeof kMagic);
  h.rows = rows;
  h.cols = cols;
  h.stamp_bytes = stamp_bytes;
  h.ids_offset = align_up(kHeaderBytes + stamp_bytes, 8);
  h.values_offset = align_up(h.ids_offset + rows * sizeof(std::int64_t), 64);
  h.file_bytes = h.values_offset + rows * cols * sizeof(float);
  return h;
}

class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  int get() const { return fd_; }
  int release() { return std::exchange(fd_, -1); }

 private:
  int fd_;
};

void write_all(int fd, const void* data, std::size_t bytes, const std::string& path) {
  const char* p = static_cast<const char*>(data);
  while (bytes > 0) {
    const ssize_t n = ::write(fd, p, bytes);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw Error(path + ": cannot write the style bank's rows file: " + std::strerror(errno));
    p += n;
    bytes -= static_cast<std::size_t>(n);
  }
}

void write_zeros(int fd, std::size_t bytes, const std::string& path) {
  static const char zeros[64] = {};
  while (bytes > 0) {
    const std::size_t n = std::min(bytes, sizeof zeros);
    write_all(fd, zeros, n, path);
    bytes -= n;
  }
}

}  // namespace

std::string style_bank_rows_file_path(const std::string& bank_path) { return bank_path + ".matrix"; }

void write_style_bank_rows_file(const std::string& path, const std::string& stamp, const Array2D<float>& unit_rows,
                                const std::vector<std::int64_t>& vector_ids) {
  if (vector_ids.size() != unit_rows.rows)
    throw Error(path + ": " + std::to_string(vector_ids.size()) + " vector ids for " + std::to_string(unit_rows.rows) + " rows");
  const Header h = layout(unit_rows.rows, unit_rows.cols, stamp.size());
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  try {
    Fd fd(::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644));
    if (fd.get() < 0) throw Error(tmp + ": cannot create the style bank's rows file: " + std::strerror(errno));
    write_all(fd.get(), &h, sizeof h, tmp);
    write_all(fd.get(), stamp.data(), stamp.size(), tmp);
    write_zeros(fd.get(), h.ids_offset - kHeaderBytes - stamp.size(), tmp);
    write_all(fd.get(), vector_ids.data(), vector_ids.size() * sizeof(std::int64_t), tmp);
    write_zeros(fd.get(), h.values_offset - h.ids_offset - vector_ids.size() * sizeof(std::int64_t), tmp);
    write_all(fd.get(), unit_rows.values.data(), unit_rows.values.size() * sizeof(float), tmp);
    if (::close(fd.release()) != 0) throw Error(tmp + ": cannot write the style bank's rows file: " + std::strerror(errno));
    if (::rename(tmp.c_str(), path.c_str()) != 0)
      throw Error(path + ": cannot replace the style bank's rows file: " + std::strerror(errno));
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw;
  }
}

std::optional<MappedStyleBankRows> MappedStyleBankRows::open(const std::string& path, const std::string& stamp,
                                                             std::size_t cols, std::string* why_not) {
  const auto refuse = [&](const std::string& why) -> std::optional<MappedStyleBankRows> {
    if (why_not) *why_not = why;
    return std::nullopt;
  };
  Fd fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
  if (fd.get() < 0) return refuse(errno == ENOENT ? "missing" : std::string("unreadable: ") + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0 || static_cast<std::uint64_t>(st.st_size) < kHeaderBytes) return refuse("truncated header");
  Header h{};
  if (::pread(fd.get(), &h, sizeof h, 0) != static_cast<ssize_t>(sizeof h)) return refuse("unreadable header");
  if (std::memcmp(h.magic, kMagic, sizeof kMagic) != 0) return refuse("not a rows file");
  if (h.stamp_bytes != stamp.size()) return refuse("made from another state of the bank");
  std::string have(stamp.size(), '\0');
  if (!stamp.empty() && ::pread(fd.get(), have.data(), have.size(), kHeaderBytes) != static_cast<ssize_t>(have.size()))
    return refuse("unreadable stamp");
  if (have != stamp) return refuse("made from another state of the bank");
  if (h.cols != cols) return refuse("of another vector width");
  // Sizes from the header are trusted only once they agree with a layout computed from rows and cols.
  if (h.rows > (std::uint64_t{1} << 40) / std::max<std::uint64_t>(1, cols)) return refuse("damaged header");
  const Header expect = layout(h.rows, h.cols, h.stamp_bytes);
  if (h.ids_offset != expect.ids_offset || h.values_offset != expect.values_offset || h.file_bytes != expect.file_bytes)
    return refuse("damaged header");
  if (static_cast<std::uint64_t>(st.st_size) != h.file_bytes) return refuse("truncated");
  MappedStyleBankRows out;
  out.rows_ = h.rows;
  out.cols_ = h.cols;
  out.map_bytes_ = h.file_bytes;
  // MAP_POPULATE: the scan reads every page at once anyway; faulting them in ahead is cheaper.
  void* m = ::mmap(nullptr, out.map_bytes_, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd.get(), 0);
  if (m == MAP_FAILED) return refuse(std::string("cannot be mapped: ") + std::strerror(errno));
  out.map_ = m;
  const char* base = static_cast<const char*>(m);
  out.ids_ = reinterpret_cast<const std::int64_t*>(base + h.ids_offset);
  out.values_ = reinterpret_cast<const float*>(base + h.values_offset);
  return out;
}

MappedStyleBankRows::MappedStyleBankRows(MappedStyleBankRows&& o) noexcept
    : map_(std::exchange(o.map_, nullptr)),
      map_bytes_(std::exchange(o.map_bytes_, 0)),
      rows_(std::exchange(o.rows_, 0)),
      cols_(std::exchange(o.cols_, 0)),
      values_(std::exchange(o.values_, nullptr)),
      ids_(std::exchange(o.ids_, nullptr)) {}

MappedStyleBankRows& MappedStyleBankRows::operator=(MappedStyleBankRows&& o) noexcept {
  if (this != &o) {
    if (map_) ::munmap(map_, map_bytes_);
    map_ = std::exchange(o.map_, nullptr);
    map_bytes_ = std::exchange(o.map_bytes_, 0);
    rows_ = std::exchange(o.rows_, 0);
    cols_ = std::exchange(o.cols_, 0);
    values_ = std::exchange(o.values_, nullptr);
    ids_ = std::exchange(o.ids_, nullptr);
  }
  return *this;
}

MappedStyleBankRows::~MappedStyleBankRows() {
  if (map_) ::munmap(map_, map_bytes_);
}

}  // namespace zsm
