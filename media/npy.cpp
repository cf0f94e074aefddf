#include "media/npy.h"

#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <type_traits>

#include "core/error.h"

namespace zsm {
namespace {

constexpr char kMagic[] = "\x93NUMPY";

struct NpyHeader {
  std::string descr;  // e.g. "<f4"
  bool fortran_order = false;
  std::vector<std::size_t> shape;
  std::size_t data_offset = 0;
};

std::string dict_value(const std::string& dict, const std::string& key, const std::string& path) {
  const std::string quoted1 = "'" + key + "'";
  const std::string quoted2 = "\"" + key + "\"";
  std::size_t pos = dict.find(quoted1);
  std::size_t key_len = quoted1.size();
  if (pos == std::string::npos) {
    pos = dict.find(quoted2);
    key_len = quoted2.size();
  }
  if (pos == std::string::npos) throw InputError(path, "is not a valid .npy file (no '" + key + "' in its header)");
  std::size_t v = dict.find(':', pos + key_len);
  if (v == std::string::npos) throw InputError(path, "is not a valid .npy file (bad header)");
  ++v;
  while (v < dict.size() && dict[v] == ' ') ++v;
  if (v >= dict.size()) throw InputError(path, "is not a valid .npy file (bad header)");
  std::size_t end = v;
  if (dict[v] == '\'' || dict[v] == '"') {
    end = dict.find(dict[v], v + 1);
    if (end == std::string::npos) throw InputError(path, "is not a valid .npy file (bad header)");
    return dict.substr(v + 1, end - v - 1);
  }
  if (dict[v] == '(') {
    end = dict.find(')', v);
    if (end == std::string::npos) throw InputError(path, "is not a valid .npy file (bad shape)");
    return dict.substr(v, end - v + 1);
  }
  while (end < dict.size() && dict[end] != ',' && dict[end] != '}') ++end;
  std::string value = dict.substr(v, end - v);
  while (!value.empty() && value.back() == ' ') value.pop_back();
  return value;
}

// `file_size`: the file's size in bytes, so that no header can make us allocate more than it holds.
NpyHeader read_header(std::ifstream& in, std::uintmax_t file_size, const std::string& path) {
  char magic[6];
  in.read(magic, 6);
  if (!in || std::memcmp(magic, kMagic, 6) != 0) throw InputError(path, "is not a .npy file (no NUMPY magic)");
  unsigned char version[2] = {0, 0};
  in.read(reinterpret_cast<char*>(version), 2);
  if (!in) throw InputError(path, "is truncated (incomplete .npy header)");
  std::size_t header_len = 0;
  std::size_t prefix = 0;
  if (version[0] == 1) {
    unsigned char len[2];
    in.read(reinterpret_cast<char*>(len), 2);
    header_len = static_cast<std::size_t>(len[0]) | (static_cast<std::size_t>(len[1]) << 8);
    prefix = 10;
  } else if (version[0] == 2 || version[0] == 3) {
    unsigned char len[4];
    in.read(reinterpret_cast<char*>(len), 4);
    header_len = static_cast<std::size_t>(len[0]) | (static_cast<std::size_t>(len[1]) << 8) |
                 (static_cast<std::size_t>(len[2]) << 16) | (static_cast<std::size_t>(len[3]) << 24);
    prefix = 12;
  } else {
    throw InputError(path, "has .npy format version " + std::to_string(version[0]) + ", which is not supported");
  }
  if (!in || prefix + header_len > file_size) throw InputError(path, "is truncated (incomplete .npy header)");
  std::string dict(header_len, '\0');
  in.read(dict.data(), static_cast<std::streamsize>(header_len));
  if (!in) throw InputError(path, "is truncated (incomplete .npy header)");

  NpyHeader h;
  h.descr = dict_value(dict, "descr", path);
  h.fortran_order = dict_value(dict, "fortran_order", path) == "True";
  const std::string shape = dict_value(dict, "shape", path);
  if (shape.empty() || shape.front() != '(') throw InputError(path, "is not a valid .npy file (bad shape " + shape + ")");
  std::string digits;
  for (char c : shape.substr(1)) {
    if (c >= '0' && c <= '9') {
      digits += c;
    } else if (c == ',' || c == ')') {
      if (!digits.empty()) {
        // More digits than 64 bits hold: std::stoull would throw std::out_of_range.
        if (digits.size() > 19) throw InputError(path, "is not a valid .npy file (bad shape " + shape + ")");
        h.shape.push_back(static_cast<std::size_t>(std::stoull(digits)));
      }
      digits.clear();
    } else if (c != ' ' && c != 'L') {
      throw InputError(path, "is not a valid .npy file (bad shape " + shape + ")");
    }
  }
  h.data_offset = prefix + header_len;
  return h;
}

std::size_t element_count(const NpyHeader& h, const std::string& path) {
  std::size_t n = 1;
  for (std::size_t d : h.shape)
    if (__builtin_mul_overflow(n, d, &n))
      throw InputError(path, "is not a valid .npy file (its shape has more elements than can be counted)");
  return n;
}

// Reads `count` little-endian values of `Src` and converts them to `Dst`. The data must be in the
// file (checked before anything of that size is allocated: a damaged header can claim any shape).
template <typename Src, typename Dst>
void read_values(std::ifstream& in, const NpyHeader& h, std::uintmax_t file_size, std::size_t count,
                 std::vector<Dst>& out, const std::string& path) {
  std::size_t bytes = 0;
  if (__builtin_mul_overflow(count, sizeof(Src), &bytes) || h.data_offset > file_size ||
      bytes > file_size - h.data_offset)
    throw InputError(path, "is truncated (.npy data shorter than its shape says)");
  std::vector<Src> raw(count);
  in.read(reinterpret_cast<char*>(raw.data()), static_cast<std::streamsize>(count * sizeof(Src)));
  if (static_cast<std::size_t>(in.gcount()) != count * sizeof(Src))
    throw InputError(path, "is truncated (.npy data shorter than its shape says)");
  out.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    if constexpr (std::is_same_v<Src, double> && std::is_same_v<Dst, float>) {
      // A finite float64 past float32's range would become an infinity (and the conversion is
      // undefined behaviour in C++): said as what it is, not later as "not a number".
      if (std::isfinite(raw[i]) && std::abs(raw[i]) > static_cast<double>(std::numeric_limits<float>::max())) {
        std::ostringstream value;
        value << raw[i];
        throw InputError(path, "value " + std::to_string(i) + " (" + value.str() + ") is outside float32's range");
      }
    }
    out[i] = static_cast<Dst>(raw[i]);
  }
}

std::ifstream open_npy(const std::string& path, NpyHeader& header, std::uintmax_t& file_size) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, std::filesystem::exists(path) ? "cannot be read" : "does not exist");
  std::error_code ec;
  file_size = std::filesystem::file_size(path, ec);
  if (ec) throw InputError(path, "cannot be read (" + ec.message() + ")");
  header = read_header(in, file_size, path);
  if (header.fortran_order)
    throw InputError(path, "is a Fortran-order .npy array; save it in C order (numpy.ascontiguousarray)");
  const std::string& d = header.descr;
  if (d.size() >= 2 && d[0] == '>' && d.substr(1) != "i1" && d.substr(1) != "u1")
    throw InputError(path, "holds big-endian data (" + d + "); only little-endian .npy files are supported");
  return in;
}

std::string base_type(const std::string& descr) {
  if (!descr.empty() && (descr[0] == '<' || descr[0] == '=' || descr[0] == '|' || descr[0] == '>')) return descr.substr(1);
  return descr;
}

}  // namespace

void write_npy_float32(const std::string& path, const Array2D<float>& a) {
  std::string dict = "{'descr': '<f4', 'fortran_order': False, 'shape': (" + std::to_string(a.rows) + ", " +
                     std::to_string(a.cols) + "), }";
  // Pad with spaces so that magic + version + length + dict + '\n' is a multiple of 64 (numpy's own layout).
  const std::size_t unpadded = 10 + dict.size() + 1;
  dict.append((64 - unpadded % 64) % 64, ' ');
  dict += '\n';

  const std::filesystem::path target(path);
  const std::filesystem::path tmp = target.string() + ".tmp." + std::to_string(getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(path + ": cannot be written (cannot create " + tmp.string() + "); check the folder exists and is writable");
    out.write(kMagic, 6);
    const char version[2] = {1, 0};
    out.write(version, 2);
    const auto len = static_cast<std::uint16_t>(dict.size());
    const char len_bytes[2] = {static_cast<char>(len & 0xff), static_cast<char>(len >> 8)};
    out.write(len_bytes, 2);
    out.write(dict.data(), static_cast<std::streamsize>(dict.size()));
    out.write(reinterpret_cast<const char*>(a.values.data()),
              static_cast<std::streamsize>(a.values.size() * sizeof(float)));
    out.close();
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw Error(path + ": cannot be written (disk full?)");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, target, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw Error(path + ": cannot be written (" + ec.message() + ")");
  }
}

Array2D<float> read_npy_float32(const std::string& path) {
  NpyHeader h;
  std::uintmax_t file_size = 0;
  std::ifstream in = open_npy(path, h, file_size);
  if (h.shape.size() > 2)
    throw InputError(path, "holds a " + std::to_string(h.shape.size()) + "-D array; a 1-D or 2-D one was expected");
  Array2D<float> a;
  a.rows = h.shape.empty() ? 1 : h.shape[0];
  a.cols = h.shape.size() == 2 ? h.shape[1] : 1;
  const std::size_t n = element_count(h, path);
  const std::string t = base_type(h.descr);
  if (t == "f4")
    read_values<float>(in, h, file_size, n, a.values, path);
  else if (t == "f8")
    read_values<double>(in, h, file_size, n, a.values, path);
  else
    throw InputError(path, "holds dtype " + h.descr + "; float32 or float64 was expected");
  return a;
}

std::vector<std::int64_t> read_npy_int64(const std::string& path) {
  NpyHeader h;
  std::uintmax_t file_size = 0;
  std::ifstream in = open_npy(path, h, file_size);
  const std::size_t n = element_count(h, path);
  const std::string t = base_type(h.descr);
  std::vector<std::int64_t> v;
  if (t == "i8")
    read_values<std::int64_t>(in, h, file_size, n, v, path);
  else if (t == "i4")
    read_values<std::int32_t>(in, h, file_size, n, v, path);
  else
    throw InputError(path, "holds dtype " + h.descr + "; int32 or int64 was expected");
  return v;
}

}  // namespace zsm
