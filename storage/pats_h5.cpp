#include "storage/pats_h5.h"

#include <H5Cpp.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <type_traits>
#include <mutex>
#include <sstream>

#include "core/error.h"

namespace zsm {
namespace {

const std::vector<std::string>& all_keys() {
  static const std::vector<std::string> keys = {
      pats_key::kPoseData,  pats_key::kPoseNormalize, pats_key::kPoseConfidence,
      pats_key::kLogMel400, pats_key::kLogMel512,     pats_key::kSilence,
      pats_key::kTextBert,  pats_key::kTextTokens,    pats_key::kTextW2v};
  return keys;
}

void quiet_hdf5() {
  static std::once_flag once;
  std::call_once(once, [] { H5::Exception::dontPrint(); });
}

std::string shape_text(const std::vector<hsize_t>& dims) {
  std::ostringstream s;
  s << "(";
  for (std::size_t i = 0; i < dims.size(); ++i) s << (i ? ", " : "") << dims[i];
  if (dims.size() == 1) s << ",";
  s << ")";
  return s.str();
}

bool link_exists(const H5::H5File& file, const std::string& key) {
  // Check each path component: H5Lexists on "a/b" fails when "a" is absent.
  std::size_t pos = 0;
  while (true) {
    pos = key.find('/', pos + 1);
    const std::string prefix = key.substr(0, pos);
    if (H5Lexists(file.getId(), prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (pos == std::string::npos) return true;
  }
}

// Why `key` (present) did not read, for the message: what is at the key when it is not a dataset
// in this file, a compression filter this HDF5 library lacks, else HDF5's own words and the most
// likely cause.
std::string unreadable_key_problem(const H5::H5File& file, const std::string& key, const H5::Exception& e) {
  const std::string generic = "cannot read " + key + " (" + e.getDetailMsg() + "); the file may be truncated";
  H5L_info_t link{};
  if (H5Lget_info(file.getId(), key.c_str(), &link, H5P_DEFAULT) >= 0 && link.type == H5L_TYPE_EXTERNAL)
    return key + " is an external link to another file, which is not followed here: store the data in this file";
  if (link.type == H5L_TYPE_SOFT && link.u.val_size > 0 && link.u.val_size < 4096) {
    std::string target(link.u.val_size, '\0');
    if (H5Lget_val(file.getId(), key.c_str(), target.data(), target.size(), H5P_DEFAULT) >= 0) {
      target.resize(std::strlen(target.c_str()));
      if (H5Oexists_by_name(file.getId(), key.c_str(), H5P_DEFAULT) <= 0)
        return key + " is a soft link to " + target + ", which is not in the file: store the data at " + key;
    }
  }
  const hid_t object = H5Oopen(file.getId(), key.c_str(), H5P_DEFAULT);
  if (object < 0) return generic;
  const H5I_type_t type = H5Iget_type(object);
  std::string problem;
  if (type == H5I_GROUP) problem = key + " is a group, not a dataset";
  if (type == H5I_DATASET) {
    const hid_t plist = H5Dget_create_plist(object);
    const int filters = plist < 0 ? 0 : H5Pget_nfilters(plist);
    for (int i = 0; i < filters && problem.empty(); ++i) {
      unsigned flags = 0, config = 0;
      std::size_t values = 0;
      char name[64] = {};
      const H5Z_filter_t id = H5Pget_filter2(plist, static_cast<unsigned>(i), &flags, &values, nullptr, sizeof name, name, &config);
      if (id >= 0 && H5Zfilter_avail(id) <= 0)
        problem = key + " is compressed with HDF5 filter " + std::to_string(id) + (name[0] ? std::string(" (") + name + ")" : "") +
                  ", which this HDF5 library does not have: rewrite it with gzip (h5py: compression=\"gzip\")";
    }
    if (plist >= 0) H5Pclose(plist);
  }
  H5Oclose(object);
  return problem.empty() ? generic : problem;
}

H5::H5File open_for_reading(const std::string& path) {
  quiet_hdf5();
  if (!std::filesystem::exists(path)) throw InputError(path, "file does not exist");
  htri_t is_h5 = -1;
  {
    H5::Exception::dontPrint();
    is_h5 = H5Fis_hdf5(path.c_str());
  }
  if (is_h5 <= 0) throw InputError(path, "not an HDF5 file (truncated or another format); re-create or re-download it");
  try {
    return H5::H5File(path, H5F_ACC_RDONLY);
  } catch (const H5::Exception& e) {
    throw InputError(path, "cannot be opened as HDF5 (" + e.getDetailMsg() + "); the file may be truncated");
  }
}

std::vector<hsize_t> dims_of(const H5::DataSet& ds) {
  H5::DataSpace space = ds.getSpace();
  const int rank = space.getSimpleExtentNdims();
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  if (rank > 0) space.getSimpleExtentDims(dims.data());
  return dims;
}

template <typename T>
const H5::PredType& native_type();
template <>
const H5::PredType& native_type<double>() { return H5::PredType::NATIVE_DOUBLE; }
template <>
const H5::PredType& native_type<float>() { return H5::PredType::NATIVE_FLOAT; }

// What an HDF5 type class is, as the error says it (h5py's bool arrays are enums, its strings
// strings, a NumPy record array compound).
const char* type_class_name(H5T_class_t cls) {
  switch (cls) {
    case H5T_STRING: return "strings";
    case H5T_COMPOUND: return "a compound type (a record array)";
    case H5T_ENUM: return "an enum type (h5py writes bool arrays so)";
    case H5T_BITFIELD: return "a bitfield type";
    case H5T_OPAQUE: return "an opaque type";
    case H5T_REFERENCE: return "references";
    case H5T_VLEN: return "variable-length sequences";
    case H5T_ARRAY: return "an array type";
    case H5T_TIME: return "a time type";
    default: return "a non-numeric type";
  }
}

// h5py and NumPy write complex numbers as a compound of two members named r and i.
bool is_complex_compound(const H5::DataSet& ds) {
  const hid_t type = H5Dget_type(ds.getId());
  if (type < 0) return false;
  bool complex = H5Tget_class(type) == H5T_COMPOUND && H5Tget_nmembers(type) == 2;
  for (unsigned m = 0; complex && m < 2; ++m) {
    char* name = H5Tget_member_name(type, m);
    complex = name != nullptr && std::string(name) == (m == 0 ? "r" : "i");
    if (name != nullptr) H5free_memory(name);
  }
  H5Tclose(type);
  return complex;
}

void require_numeric(const std::string& path, const std::string& key, const H5::DataSet& ds) {
  const H5T_class_t cls = ds.getTypeClass();
  if (cls != H5T_FLOAT && cls != H5T_INTEGER)
    throw InputError(path, key + " is not numeric: it holds " +
                               (is_complex_compound(ds) ? std::string("complex numbers (a compound of r and i, as h5py writes them)")
                                                        : std::string(type_class_name(cls))) +
                               " (HDF5 type class " + std::to_string(static_cast<int>(cls)) + ")");
}

// The bytes of the whole file when it is read from memory (read_pats_interval_image); data is null
// when it is read from a path, and size is then the file's size (0: unknown, no size check).
struct FileImage {
  const unsigned char* data = nullptr;
  std::size_t size = 0;
};

// zlib's largest compression ratio (1032:1): no deflate stream expands by more.
constexpr std::size_t kMaxDeflateExpansion = 1032;

// Refuses a shape whose data the file cannot hold, before anything of that size is allocated: a
// damaged dataspace header can claim billions of rows. Data stored as is (contiguous or chunked
// without filters) must fit in the file; compressed data may expand at most by zlib's ratio. (A
// dataset never written, read as its fill value, has no such bound; PATS files have none.)
void require_shape_fits(const H5::DataSet& ds, const std::vector<hsize_t>& dims, const std::string& path,
                        const std::string& key, const FileImage& image) {
  if (image.size == 0) return;
  const hid_t type = H5Dget_type(ds.getId());
  const std::size_t type_size = type >= 0 ? H5Tget_size(type) : 0;
  if (type >= 0) H5Tclose(type);
  const hid_t plist = H5Dget_create_plist(ds.getId());
  const bool filtered = plist >= 0 && H5Pget_nfilters(plist) > 0;
  if (plist >= 0) H5Pclose(plist);
  std::uint64_t bytes = type_size == 0 ? 1 : type_size;
  bool overflow = false;
  for (const hsize_t d : dims) overflow = overflow || __builtin_mul_overflow(bytes, d, &bytes);
  std::uint64_t limit = image.size;
  if (filtered && __builtin_mul_overflow(limit, kMaxDeflateExpansion, &limit)) limit = ~std::uint64_t{0};
  if (overflow || bytes > limit)
    throw InputError(path, key + " has shape " + shape_text(dims) + ": " +
                               (overflow ? std::string("more bytes than can be counted") : std::to_string(bytes) + " bytes") +
                               ", more than " + (filtered ? "compressed data in " : "") + "a file of " +
                               std::to_string(image.size) + " bytes can hold; the file is truncated or damaged");
}

// The bytes of a contiguous, unfiltered dataset inside the image, or null when HDF5 has to read it
// (chunked, compressed, not allocated, or reaching past the end of a truncated image).
const unsigned char* bytes_in_image(const H5::DataSet& ds, std::size_t stored_bytes, const FileImage& image) {
  if (image.data == nullptr) return nullptr;
  const hid_t plist = H5Dget_create_plist(ds.getId());
  const bool plain = plist >= 0 && H5Pget_layout(plist) == H5D_CONTIGUOUS && H5Pget_nfilters(plist) == 0;
  if (plist >= 0) H5Pclose(plist);
  if (!plain) return nullptr;
  const haddr_t offset = H5Dget_offset(ds.getId());
  if (offset == HADDR_UNDEF || offset > image.size || stored_bytes > image.size - offset) return nullptr;
  return image.data + offset;
}

// Copies a contiguous, unfiltered dataset stored in exactly the memory type straight out of the
// file image, so the copy runs outside HDF5's global lock. False when the layout does not allow
// it (chunked, compressed, another byte order or width): the caller then lets HDF5 read it.
bool copy_from_image(const H5::DataSet& ds, const H5::PredType& mem_type, const FileImage& image, void* out,
                     std::size_t bytes) {
  if (image.data == nullptr) return false;
  const hid_t file_type = H5Dget_type(ds.getId());
  const bool same_type = file_type >= 0 && H5Tequal(file_type, mem_type.getId()) > 0;
  if (file_type >= 0) H5Tclose(file_type);
  if (!same_type) return false;
  const unsigned char* bytes_at = bytes_in_image(ds, bytes, image);
  if (bytes_at == nullptr) return false;
  std::memcpy(out, bytes_at, bytes);
  return true;
}

std::size_t beyond_float32_bits(const unsigned char* bytes, std::size_t count, std::uint64_t& first);

// Whether `ds` stores floating-point values wider than float32 (double, long double, any byte order).
bool stores_wider_than_float(const H5::DataSet& ds) {
  const hid_t type = H5Dget_type(ds.getId());
  if (type < 0) return false;
  const bool wider = H5Tget_class(type) == H5T_FLOAT && H5Tget_size(type) > sizeof(float);
  H5Tclose(type);
  return wider;
}

template <typename T>
Array2D<T> read_2d(const H5::H5File& file, const std::string& path, const std::string& key,
                   const FileImage& image = {}) {
  H5::DataSet ds = file.openDataSet(key);
  require_numeric(path, key, ds);
  const auto dims = dims_of(ds);
  if (dims.size() != 2) throw InputError(path, key + " has shape " + shape_text(dims) + ", expected 2 dimensions");
  require_shape_fits(ds, dims, path, key, image);
  Array2D<T> out(dims[0], dims[1]);
  if (out.values.empty()) return out;
  if constexpr (std::is_same_v<T, float>) {
    // HDF5 turns a double beyond float32's range into infinity without a word: read the doubles and
    // refuse those, as the probe does, so the message says what the file holds.
    if (stores_wider_than_float(ds)) {
      std::vector<double> wide(out.values.size());
      ds.read(wide.data(), H5::PredType::NATIVE_DOUBLE);
      std::uint64_t first = 0;
      const std::size_t beyond = beyond_float32_bits(reinterpret_cast<const unsigned char*>(wide.data()), wide.size(), first);
      if (beyond > 0) throw InputError(path, beyond_float32_problem(key, beyond, first, dims[1]));
      for (std::size_t i = 0; i < wide.size(); ++i) out.values[i] = static_cast<float>(wide[i]);
      return out;
    }
  }
  if (!copy_from_image(ds, native_type<T>(), image, out.values.data(), out.values.size() * sizeof(T)))
    ds.read(out.values.data(), native_type<T>());
  return out;
}

// The checks every 1-D integer key gets: numeric, one dimension (PATS stores some as (T, 1) in
// places, so a trailing unit dimension is accepted), a size the file can hold.
std::vector<hsize_t> checked_1d_dims(const H5::DataSet& ds, const std::string& path, const std::string& key,
                                     const FileImage& image) {
  require_numeric(path, key, ds);
  const auto dims = dims_of(ds);
  if (dims.size() != 1 && !(dims.size() == 2 && dims[1] == 1))
    throw InputError(path, key + " has shape " + shape_text(dims) + ", expected a 1-D array");
  require_shape_fits(ds, dims, path, key, image);
  return dims;
}

// A 1-D integer key stored as floating point (h5py writes a float array as it is). HDF5 would
// convert it to integers without a word: a fraction cut off, NaN, infinities and values beyond
// int64's range turned into 0 or its bounds. So it is read as double, and each value must be a
// whole number that int64 holds; the problem names how many are not and the first.
std::vector<std::int64_t> whole_numbers_of(const H5::DataSet& ds, std::size_t count, const std::string& path,
                                           const std::string& key) {
  std::vector<double> stored(count);
  ds.read(stored.data(), H5::PredType::NATIVE_DOUBLE);
  std::vector<std::int64_t> out(count);
  std::size_t bad = 0, first = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const double v = stored[i];
    // -2^63 is int64's lowest; 2^63, the first double above its largest, is out.
    if (std::isfinite(v) && v == std::trunc(v) && v >= -0x1p63 && v < 0x1p63) out[i] = static_cast<std::int64_t>(v);
    else if (bad++ == 0) first = i;
  }
  if (bad == 0) return out;
  char value[32];
  const auto end = std::to_chars(value, value + sizeof value, stored[first]).ptr;
  throw InputError(path, key + " is stored as floating point and has " +
                             (bad == 1 ? std::string("1 value that is not a whole number")
                                       : std::to_string(bad) + " values that are not whole numbers") +
                             " within int64's range (first at row " + std::to_string(first) + ": " +
                             std::string(value, end) + "); an integer key holds whole numbers only");
}

bool is_unsigned_64(const H5::DataSet& ds) {
  return ds.getTypeClass() == H5T_INTEGER && ds.getIntType().getSign() == H5T_SGN_NONE &&
         ds.getIntType().getSize() >= sizeof(std::uint64_t);
}

// A 1-D integer key stored as unsigned 64-bit: HDF5 would clamp values above int64's largest to it
// without a word, so they are refused as whole_numbers_of refuses what int64 cannot hold.
std::vector<std::int64_t> int64_values_of_uint64(const H5::DataSet& ds, std::size_t count, const std::string& path,
                                                 const std::string& key) {
  std::vector<std::uint64_t> stored(count);
  ds.read(stored.data(), H5::PredType::NATIVE_UINT64);
  std::vector<std::int64_t> out(count);
  std::size_t bad = 0, first = 0;
  for (std::size_t i = 0; i < count; ++i) {
    if (stored[i] <= static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) out[i] = static_cast<std::int64_t>(stored[i]);
    else if (bad++ == 0) first = i;
  }
  if (bad == 0) return out;
  throw InputError(path, key + " is stored as unsigned 64-bit integers and has " +
                             (bad == 1 ? std::string("1 value") : std::to_string(bad) + " values") +
                             " beyond int64's range (first at row " + std::to_string(first) + ": " +
                             std::to_string(stored[first]) + ")");
}

// The values of a 1-D integer key (its dims from checked_1d_dims): integers straight from the
// image where the layout allows, else through HDF5; floating point through whole_numbers_of.
std::vector<std::int64_t> read_1d_values(const H5::DataSet& ds, std::size_t count, const std::string& path,
                                         const std::string& key, const FileImage& image) {
  if (ds.getTypeClass() == H5T_FLOAT) return whole_numbers_of(ds, count, path, key);
  if (is_unsigned_64(ds)) return int64_values_of_uint64(ds, count, path, key);
  std::vector<std::int64_t> out(count);
  if (!out.empty() &&
      !copy_from_image(ds, H5::PredType::NATIVE_INT64, image, out.data(), out.size() * sizeof(std::int64_t)))
    ds.read(out.data(), H5::PredType::NATIVE_INT64);
  return out;
}

std::vector<std::int64_t> read_1d_int(const H5::H5File& file, const std::string& path, const std::string& key,
                                      const FileImage& image = {}) {
  H5::DataSet ds = file.openDataSet(key);
  return read_1d_values(ds, checked_1d_dims(ds, path, key, image)[0], path, key, image);
}

// Root attributes as text: strings as they are, scalar integers and floats (what h5py writes for
// a Python int or float) in decimal; arrays and other types are left out.
void read_attributes(const H5::H5File& file, std::map<std::string, std::string>& out) {
  H5::Group root = file.openGroup("/");
  const int n = root.getNumAttrs();
  for (int i = 0; i < n; ++i) {
    H5::Attribute attr = root.openAttribute(static_cast<unsigned>(i));
    const H5T_class_t type = attr.getTypeClass();
    // One value only: an array (h5py writes a list of strings as one) or an empty attribute
    // (h5py.Empty) has no single text, and reading one into a string would overrun it.
    const H5::DataSpace space = attr.getSpace();
    if (space.getSimpleExtentType() == H5S_NULL || space.getSimpleExtentNpoints() != 1) continue;
    if (type == H5T_STRING) {
      std::string value;
      attr.read(attr.getStrType(), value);
      out[attr.getName()] = value;
    } else if (type == H5T_INTEGER || type == H5T_FLOAT) {
      if (type == H5T_INTEGER && attr.getIntType().getSign() == H5T_SGN_NONE) {
        std::uint64_t v = 0;
        attr.read(H5::PredType::NATIVE_UINT64, &v);
        out[attr.getName()] = std::to_string(v);
      } else if (type == H5T_INTEGER) {
        std::int64_t v = 0;
        attr.read(H5::PredType::NATIVE_INT64, &v);
        out[attr.getName()] = std::to_string(v);
      } else {
        double v = 0;
        attr.read(H5::PredType::NATIVE_DOUBLE, &v);
        char text[32];
        std::snprintf(text, sizeof text, "%.17g", v);
        out[attr.getName()] = text;
      }
    }
  }
}

H5::Group ensure_group(H5::H5File& file, const std::string& key) {
  const std::string group = key.substr(0, key.rfind('/'));
  if (H5Lexists(file.getId(), group.c_str(), H5P_DEFAULT) > 0) return file.openGroup(group);
  return file.createGroup(group);
}

H5::DSetCreatPropList reproducible_props() {
  H5::DSetCreatPropList props;
  H5Pset_obj_track_times(props.getId(), false);
  return props;
}

template <typename T>
void write_2d(H5::H5File& file, const std::string& key, const Array2D<T>& a) {
  ensure_group(file, key);
  const hsize_t dims[2] = {a.rows, a.cols};
  H5::DataSpace space(2, dims);
  H5::DataSet ds = file.createDataSet(key, native_type<T>(), space, reproducible_props());
  if (!a.values.empty()) ds.write(a.values.data(), native_type<T>());
}

void write_1d(H5::H5File& file, const std::string& key, const std::vector<std::int64_t>& v) {
  ensure_group(file, key);
  const hsize_t dims[1] = {v.size()};
  H5::DataSpace space(1, dims);
  H5::DataSet ds = file.createDataSet(key, H5::PredType::NATIVE_INT64, space, reproducible_props());
  if (!v.empty()) ds.write(v.data(), H5::PredType::NATIVE_INT64);
}

}  // namespace

std::string beyond_float32_problem(const std::string& key, std::size_t count, std::uint64_t first, std::uint64_t columns) {
  const std::uint64_t cols = columns > 0 ? columns : 1;
  return key + " has " + std::to_string(count) + " value" + (count == 1 ? "" : "s") +
         " beyond float32's range, |v| > 3.4028235e38 (first at row " + std::to_string(first / cols) + ", column " +
         std::to_string(first % cols) + "), which float32 cannot hold";
}

PatsFileInfo probe_pats_file(const std::string& path) {
  H5::H5File file = open_for_reading(path);
  PatsFileInfo info;
  try {
    for (const auto& key : all_keys()) {
      if (!link_exists(file, key)) continue;
      H5::DataSet ds = file.openDataSet(key);
      const auto dims = dims_of(ds);
      info.datasets[key] = std::vector<std::uint64_t>(dims.begin(), dims.end());
    }
  } catch (const H5::Exception& e) {
    throw InputError(path, "HDF5 structure is damaged (" + e.getDetailMsg() + ")");
  }
  return info;
}

namespace {

// The keys a reader may leave out when they do not read, and where it lists them as (key, problem).
struct LeavingOut {
  const std::set<std::string>& may_be_left_out;
  std::vector<std::pair<std::string, std::string>>& left_out;
};

void read_one_key(const H5::H5File& file, const std::string& path, const std::string& key, const FileImage& image,
                  PatsInterval& out) {
  if (key == pats_key::kPoseData) out.pose_data = read_2d<double>(file, path, key, image);
  else if (key == pats_key::kPoseNormalize) out.pose_normalize = read_2d<double>(file, path, key, image);
  else if (key == pats_key::kPoseConfidence) out.pose_confidence = read_2d<double>(file, path, key, image);
  else if (key == pats_key::kLogMel400) out.log_mel_400 = read_2d<float>(file, path, key, image);
  else if (key == pats_key::kLogMel512) out.log_mel_512 = read_2d<float>(file, path, key, image);
  else if (key == pats_key::kSilence) out.silence = read_1d_int(file, path, key, image);
  else if (key == pats_key::kTextBert) out.text_bert = read_2d<float>(file, path, key, image);
  else if (key == pats_key::kTextTokens) out.text_tokens = read_1d_int(file, path, key, image);
  else if (key == pats_key::kTextW2v) out.text_w2v = read_2d<double>(file, path, key, image);
}

// Reads the `keys` wanted (all when empty). A present key that does not read throws, unless
// `leaving` lets it be left out: it is then left empty and listed with its problem.
PatsInterval read_open_interval(const H5::H5File& file, const std::string& path, const std::set<std::string>& keys,
                                std::vector<std::string>* missing, const FileImage& image = {},
                                const LeavingOut* leaving = nullptr) {
  PatsInterval out;
  const auto wanted = [&](const std::string& key) { return keys.empty() || keys.count(key) != 0; };
  for (const auto& key : all_keys()) {
    if (!wanted(key)) continue;
    std::string problem;
    try {
      if (!link_exists(file, key)) {
        if (missing) missing->push_back(key);
        continue;
      }
      read_one_key(file, path, key, image, out);
      continue;
    } catch (const H5::Exception& e) {
      problem = unreadable_key_problem(file, key, e);
    } catch (const InputError& e) {
      problem = e.problem();
    }
    if (!leaving || !leaving->may_be_left_out.count(key)) throw InputError(path, problem);
    leaving->left_out.emplace_back(key, problem);
  }
  try {
    read_attributes(file, out.attributes);
  } catch (const H5::Exception& e) {
    throw InputError(path, "cannot read root attributes (" + e.getDetailMsg() + "); the file may be truncated");
  }
  return out;
}

bool has_hdf5_signature(const unsigned char* data, std::size_t size) {
  static constexpr unsigned char kSignature[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  // The superblock sits at 0 or after a user block of 512, 1024, 2048, ... bytes.
  for (std::size_t offset = 0; offset + 8 <= size; offset = offset == 0 ? 512 : 2 * offset)
    if (std::memcmp(data + offset, kSignature, 8) == 0) return true;
  return false;
}

// File-image callbacks that let HDF5 use the caller's buffer in place (read-only) instead of
// copying it on every property-list set/copy and on open: the part of a read that holds HDF5's
// global lock shrinks to parsing and copying out the datasets.
void* image_in_place(std::size_t, H5FD_file_image_op_t, void* udata) { return udata; }
void* image_copy_unless_same(void* dest, const void* src, std::size_t size, H5FD_file_image_op_t, void*) {
  if (dest != src) std::memcpy(dest, src, size);
  return dest;
}
void* image_no_realloc(void*, std::size_t, H5FD_file_image_op_t, void*) { return nullptr; }
herr_t image_not_owned(void*, H5FD_file_image_op_t, void*) { return 0; }
void* udata_same(void* udata) { return udata; }
herr_t udata_not_owned(void*) { return 0; }

}  // namespace

namespace {

// A file read through HDF5 from its path: no bytes in memory, only its size (0: unknown) to check
// shapes against.
FileImage size_only(const std::string& path) {
  std::error_code ec;
  const std::uintmax_t file_size = std::filesystem::file_size(path, ec);
  return {nullptr, ec ? 0 : static_cast<std::size_t>(file_size)};
}

}  // namespace

PatsInterval read_pats_interval(const std::string& path, const std::set<std::string>& keys,
                                std::vector<std::string>* missing) {
  H5::H5File file = open_for_reading(path);
  return read_open_interval(file, path, keys, missing, size_only(path));
}

PatsInterval read_pats_interval_leaving_out(const std::string& path, const std::set<std::string>& may_be_left_out,
                                            std::vector<std::pair<std::string, std::string>>& left_out) {
  H5::H5File file = open_for_reading(path);
  const LeavingOut leaving{may_be_left_out, left_out};
  return read_open_interval(file, path, {}, nullptr, size_only(path), &leaving);
}

namespace {

// Opens the bytes of a whole file as an HDF5 file image, read in place (see the callbacks above).
H5::H5File open_image(const std::string& path, const void* data, std::size_t size) {
  quiet_hdf5();
  if (size == 0) throw InputError(path, "is empty (0 bytes), not an HDF5 file; re-create or re-download it");
  if (!has_hdf5_signature(static_cast<const unsigned char*>(data), size))
    throw InputError(path, "not an HDF5 file (truncated or another format); re-create or re-download it");
  const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  if (fapl < 0) throw InputError(path, "cannot create HDF5 file access properties");
  hid_t fid = -1;
  {
    H5::Exception::dontPrint();
    H5FD_file_image_callbacks_t callbacks{&image_in_place, &image_copy_unless_same, &image_no_realloc,
                                          &image_not_owned, &udata_same, &udata_not_owned, const_cast<void*>(data)};
    if (H5Pset_fapl_core(fapl, 1 << 16, false) >= 0 && H5Pset_file_image_callbacks(fapl, &callbacks) >= 0 &&
        H5Pset_file_image(fapl, const_cast<void*>(data), size) >= 0) {
      // The name only identifies the in-memory file. The core driver still tries to open a file of
      // that name (there is none, which it accepts): an absolute name at least spares the getcwd()
      // it makes for a relative one (system calls are dear on a VM).
      const std::string name = "/zsm-image:" + path;
      fid = H5Fopen(name.c_str(), H5F_ACC_RDONLY, fapl);
    }
  }
  H5Pclose(fapl);
  if (fid < 0) throw InputError(path, "cannot be opened as HDF5; the file may be truncated or damaged");
  H5::H5File file(fid);  // takes its own reference
  H5Fclose(fid);
  return file;
}

// Non-finite values among `count` IEEE values of type T (Bits: the unsigned integer of its width)
// at `bytes`, which need not be aligned. One pass over the bits (an exponent of all ones is NaN or
// inf) that vectorizes; a second pass only when there is something to count.
template <typename T, typename Bits>
std::size_t non_finite_bits(const unsigned char* bytes, std::size_t count, std::uint64_t& first) {
  static_assert(sizeof(T) == sizeof(Bits) && std::numeric_limits<T>::is_iec559);
  constexpr Bits kExponent = sizeof(T) == 8 ? static_cast<Bits>(0x7ff0000000000000ULL) : static_cast<Bits>(0x7f800000U);
  const auto at = [&](std::size_t i) {
    Bits b;
    std::memcpy(&b, bytes + i * sizeof(Bits), sizeof(Bits));
    return b;
  };
  // (~b & E) - 1 has its top bit set exactly when b's exponent is all ones (~b & E is then 0),
  // since ~b & E < 2^(bits-1) otherwise: an OR of and-not, subtract and OR, which baseline x86-64
  // (SSE2, no 64-bit compare) vectorizes for doubles too.
  Bits any = 0;
  for (std::size_t i = 0; i < count; ++i) any |= static_cast<Bits>((~at(i) & kExponent) - 1);
  if ((any >> (8 * sizeof(Bits) - 1)) == 0) return 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < count; ++i)
    if ((at(i) & kExponent) == kExponent) {
      if (n++ == 0) first = i;
    }
  return n;
}

// Finite doubles beyond float32's range among `count` at `bytes` (unaligned): magnitudes above
// FLT_MAX's (0x47EFFFFFE0000000 as a double) and below infinity's. One pass that vectorizes, a
// second only when there is something to count.
std::size_t beyond_float32_bits(const unsigned char* bytes, std::size_t count, std::uint64_t& first) {
  constexpr std::uint64_t kMagnitude = 0x7fffffffffffffffULL, kFloatMax = 0x47efffffe0000000ULL, kInfinity = 0x7ff0000000000000ULL;
  const auto beyond = [&](std::size_t i) {
    std::uint64_t b;
    std::memcpy(&b, bytes + i * sizeof b, sizeof b);
    return (b & kMagnitude) - (kFloatMax + 1) < kInfinity - (kFloatMax + 1);  // kFloatMax < |b| < kInfinity
  };
  bool any = false;
  for (std::size_t i = 0; i < count; ++i) any |= beyond(i);
  if (!any) return 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < count; ++i)
    if (beyond(i) && n++ == 0) first = i;
  return n;
}

enum class StoredAs { kDouble, kFloat, kInteger, kOther };

StoredAs stored_as(const H5::DataSet& ds) {
  const hid_t type = H5Dget_type(ds.getId());
  if (type < 0) return StoredAs::kOther;
  StoredAs as = StoredAs::kOther;
  if (H5Tequal(type, H5T_NATIVE_DOUBLE) > 0) as = StoredAs::kDouble;
  else if (H5Tequal(type, H5T_NATIVE_FLOAT) > 0) as = StoredAs::kFloat;
  else if (H5Tget_class(type) == H5T_INTEGER) as = StoredAs::kInteger;
  H5Tclose(type);
  return as;
}

std::size_t stored_type_size(const H5::DataSet& ds) {
  const hid_t type = H5Dget_type(ds.getId());
  if (type < 0) return 0;
  const std::size_t size = H5Tget_size(type);
  H5Tclose(type);
  return size;
}

// The rows of a rows x cols array of native `value_size`-byte values at `bytes` (unaligned) that
// are all 0: all their bytes 0, but for the sign bit of floating-point values (-0.0 == 0), the top
// bit of a value's last byte on this little-endian machine.
std::vector<std::uint64_t> zero_rows_of(const unsigned char* bytes, std::size_t rows, std::size_t cols, std::size_t value_size,
                                        bool floating_point) {
  static_assert(std::endian::native == std::endian::little);
  std::vector<std::uint64_t> out;
  const std::size_t row_bytes = cols * value_size;
  const unsigned char top_mask = floating_point ? 0x7f : 0xff;
  for (std::size_t r = 0; r < rows; ++r) {
    const unsigned char* row = bytes + r * row_bytes;
    unsigned char any = 0;
    for (std::size_t i = 0; i < row_bytes; ++i)
      any = static_cast<unsigned char>(any | ((i % value_size == value_size - 1) ? (row[i] & top_mask) : row[i]));
    if (any == 0) out.push_back(r);
  }
  return out;
}

// A 2-D key: the checks of read_2d, then finiteness, and doubles beyond float32's range whichever
// type the key is read as (a spectrogram stored as double with 1e39 in it is told apart from one
// holding infinity). In place where the layout allows
// (integers are always finite), else through HDF5 as double into a scratch buffer: every type
// PATS files use (float, double, integers) converts to double without overflow, so what HDF5
// reports is what the file holds (a long double beyond double's range reads as infinity).
PatsDatasetFacts probe_2d(const H5::H5File& file, const std::string& path, const std::string& key,
                          const FileImage& image) {
  H5::DataSet ds = file.openDataSet(key);
  require_numeric(path, key, ds);
  const auto dims = dims_of(ds);
  if (dims.size() != 2) throw InputError(path, key + " has shape " + shape_text(dims) + ", expected 2 dimensions");
  require_shape_fits(ds, dims, path, key, image);
  PatsDatasetFacts facts;
  facts.dims.assign(dims.begin(), dims.end());
  const std::size_t count = dims[0] * dims[1];
  if (count == 0) return facts;
  const bool is_pose = key == pats_key::kPoseData;
  if (const StoredAs as = stored_as(ds); as != StoredAs::kOther) {
    if (const unsigned char* bytes = bytes_in_image(ds, count * stored_type_size(ds), image)) {
      facts.in_place = true;
      if (is_pose) facts.zero_rows = zero_rows_of(bytes, dims[0], dims[1], stored_type_size(ds), as != StoredAs::kInteger);
      if (as == StoredAs::kDouble) {
        facts.non_finite = non_finite_bits<double, std::uint64_t>(bytes, count, facts.first_non_finite);
        facts.beyond_float32 = beyond_float32_bits(bytes, count, facts.first_beyond_float32);
      } else if (as == StoredAs::kFloat) {
        facts.non_finite = non_finite_bits<float, std::uint32_t>(bytes, count, facts.first_non_finite);
      }
      return facts;
    }
  }
  std::vector<double> values(count);
  ds.read(values.data(), H5::PredType::NATIVE_DOUBLE);
  if (is_pose)
    for (std::size_t r = 0; r < dims[0]; ++r)
      if (std::all_of(values.begin() + r * dims[1], values.begin() + (r + 1) * dims[1], [](double v) { return v == 0.0; }))
        facts.zero_rows.push_back(r);
  const auto* bytes = reinterpret_cast<const unsigned char*>(values.data());
  facts.non_finite = non_finite_bits<double, std::uint64_t>(bytes, count, facts.first_non_finite);
  facts.beyond_float32 = beyond_float32_bits(bytes, count, facts.first_beyond_float32);
  return facts;
}

// A 1-D integer key: the checks and the rules of read_1d_int. Integers that int64 holds whatever
// their values need no look at them, only their bytes inside the image; anything else is read.
PatsDatasetFacts probe_1d_int(const H5::H5File& file, const std::string& path, const std::string& key,
                              const FileImage& image) {
  H5::DataSet ds = file.openDataSet(key);
  const auto dims = checked_1d_dims(ds, path, key, image);
  PatsDatasetFacts facts;
  facts.dims.assign(dims.begin(), dims.end());
  const std::size_t count = dims[0];
  if (count == 0) return facts;
  if (stored_as(ds) == StoredAs::kInteger && !is_unsigned_64(ds) && bytes_in_image(ds, count * stored_type_size(ds), image)) {
    facts.in_place = true;
    return facts;
  }
  read_1d_values(ds, count, path, key, image);
  return facts;
}

}  // namespace

PatsInterval read_pats_interval_image(const std::string& path, const void* data, std::size_t size,
                                      const std::set<std::string>& keys, std::vector<std::string>* missing) {
  H5::H5File file = open_image(path, data, size);
  return read_open_interval(file, path, keys, missing, {static_cast<const unsigned char*>(data), size});
}

PatsImageFacts probe_pats_image(const std::string& path, const void* data, std::size_t size) {
  H5::H5File file = open_image(path, data, size);
  const FileImage image{static_cast<const unsigned char*>(data), size};
  PatsImageFacts out;
  for (const auto& key : all_keys()) {
    try {
      if (!link_exists(file, key)) continue;
      const bool one_d = key == pats_key::kSilence || key == pats_key::kTextTokens;
      out.datasets[key] = one_d ? probe_1d_int(file, path, key, image) : probe_2d(file, path, key, image);
    } catch (const InputError& e) {
      out.unreadable.emplace_back(key, e.problem());
    } catch (const H5::Exception& e) {
      out.unreadable.emplace_back(key, unreadable_key_problem(file, key, e));
    }
  }
  try {
    read_attributes(file, out.attributes);
  } catch (const H5::Exception& e) {
    out.attributes_problem = "cannot read root attributes (" + e.getDetailMsg() + "); the file may be truncated";
  }
  return out;
}

Array2D<float> read_pats_rows(const std::string& path, const std::string& key, std::size_t first,
                              std::size_t count) {
  H5::H5File file = open_for_reading(path);
  try {
    if (!link_exists(file, key)) throw InputError(path, "missing key " + key);
    H5::DataSet ds = file.openDataSet(key);
    require_numeric(path, key, ds);
    const auto dims = dims_of(ds);
    if (dims.size() != 2) throw InputError(path, key + " has shape " + shape_text(dims) + ", expected 2 dimensions");
    if (first + count > dims[0])
      throw InputError(path, key + ": rows [" + std::to_string(first) + ", " + std::to_string(first + count) +
                                 ") out of range, the dataset has " + std::to_string(dims[0]) + " rows");
    Array2D<float> out(count, dims[1]);
    if (count == 0) return out;
    H5::DataSpace file_space = ds.getSpace();
    const hsize_t start[2] = {first, 0};
    const hsize_t extent[2] = {count, dims[1]};
    file_space.selectHyperslab(H5S_SELECT_SET, extent, start);
    H5::DataSpace mem_space(2, extent);
    ds.read(out.values.data(), H5::PredType::NATIVE_FLOAT, mem_space, file_space);
    return out;
  } catch (const H5::Exception& e) {
    throw InputError(path, "cannot read " + key + " (" + e.getDetailMsg() + ")");
  }
}

void write_pats_interval(const std::string& path, const PatsInterval& interval) {
  quiet_hdf5();
  const std::string tmp = path + ".tmp";
  // A bare file name has no folder to create (create_directories("") throws).
  if (const auto folder = std::filesystem::path(path).parent_path(); !folder.empty()) std::filesystem::create_directories(folder);
  try {
    H5::H5File file(tmp, H5F_ACC_TRUNC);
    if (interval.pose_data) write_2d(file, pats_key::kPoseData, *interval.pose_data);
    if (interval.pose_normalize) write_2d(file, pats_key::kPoseNormalize, *interval.pose_normalize);
    if (interval.pose_confidence) write_2d(file, pats_key::kPoseConfidence, *interval.pose_confidence);
    if (interval.log_mel_400) write_2d(file, pats_key::kLogMel400, *interval.log_mel_400);
    if (interval.log_mel_512) write_2d(file, pats_key::kLogMel512, *interval.log_mel_512);
    if (interval.silence) write_1d(file, pats_key::kSilence, *interval.silence);
    if (interval.text_bert) write_2d(file, pats_key::kTextBert, *interval.text_bert);
    if (interval.text_tokens) write_1d(file, pats_key::kTextTokens, *interval.text_tokens);
    if (interval.text_w2v) write_2d(file, pats_key::kTextW2v, *interval.text_w2v);
    H5::Group root = file.openGroup("/");
    for (const auto& [name, value] : interval.attributes) {
      H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
      H5::Attribute attr = root.createAttribute(name, type, H5::DataSpace(H5S_SCALAR));
      attr.write(type, value);
    }
    file.close();
  } catch (const H5::Exception& e) {
    std::filesystem::remove(tmp);
    throw InputError(path, "cannot write HDF5 (" + e.getDetailMsg() + ")");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {  // a folder of that name, a read-only target: nothing half-written is left
    std::filesystem::remove(tmp);
    throw InputError(path, "cannot be written (" + ec.message() + ")" +
                               (std::filesystem::is_directory(path) ? ": it is a folder; give a file name" : ""));
  }
}

}  // namespace zsm
