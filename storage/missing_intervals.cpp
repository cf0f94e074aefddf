#include "storage/missing_intervals.h"

#include <H5Cpp.h>

#include <filesystem>
#include <vector>

#include "core/error.h"
#include "core/text_case.h"

namespace zsm {

std::unordered_set<std::string> read_missing_intervals(const std::string& path) {
  H5::Exception::dontPrint();
  if (!std::filesystem::exists(path)) throw InputError(path, "file does not exist");
  if (H5Fis_hdf5(path.c_str()) <= 0) throw InputError(path, "not an HDF5 file; re-download missing_intervals.h5 or remove it");
  std::unordered_set<std::string> ids;
  try {
    H5::H5File file(path, H5F_ACC_RDONLY);
    if (H5Lexists(file.getId(), "intervals", H5P_DEFAULT) <= 0)
      throw InputError(path, "has no dataset 'intervals' (expected the ids of missing intervals)");
    H5::DataSet ds = file.openDataSet("intervals");
    H5::DataSpace space = ds.getSpace();
    const auto n = static_cast<std::size_t>(space.getSimpleExtentNpoints());
    // PATS ids are whole numbers for ten speakers: np.array([100002, ...]) is integers.
    if (ds.getTypeClass() == H5T_INTEGER) {
      std::vector<long long> numbers(n);
      if (n) ds.read(numbers.data(), H5::PredType::NATIVE_LLONG);
      for (const long long id : numbers) ids.insert(std::to_string(id));
      return ids;
    }
    if (ds.getTypeClass() != H5T_STRING) throw InputError(path, "dataset 'intervals' holds neither strings nor integers");
    H5::StrType type = ds.getStrType();
    if (n == 0) return ids;
    // HDF5 converts neither way between ASCII and UTF-8 strings: the memory type takes the file's
    // character set (h5py writes UTF-8 by default, older tools ASCII).
    const H5T_cset_t cset = type.getCset();
    if (type.isVariableStr()) {
      H5::StrType mem(H5::PredType::C_S1, H5T_VARIABLE);
      mem.setCset(cset);
      std::vector<char*> raw(n, nullptr);
      ds.read(raw.data(), mem);
      for (char* s : raw)
        if (s) ids.insert(trim_whitespace(s));
      H5Dvlen_reclaim(mem.getId(), space.getId(), H5P_DEFAULT, raw.data());
    } else {
      const std::size_t width = type.getSize();
      H5::StrType mem(H5::PredType::C_S1, width);
      mem.setCset(cset);
      mem.setStrpad(type.getStrpad());
      std::vector<char> buf(n * width);
      ds.read(buf.data(), mem);
      for (std::size_t i = 0; i < n; ++i) {
        std::string s(buf.data() + i * width, width);
        s.erase(s.find_last_not_of(std::string("\0 ", 2)) + 1);
        ids.insert(trim_whitespace(s));
      }
    }
  } catch (const H5::Exception& e) {
    throw InputError(path, "cannot read dataset 'intervals' (" + e.getDetailMsg() + ")");
  }
  return ids;
}

}  // namespace zsm
