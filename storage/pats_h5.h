#pragma once
// Reading and writing PATS interval files with the HDF5 C++ API.
// All failures are InputError naming the file and the key ("missing key text/bert", "not an
// HDF5 file", "pose/data has shape (10, 3), expected (T, 104)"); HDF5's own error-stack printing is
// switched off.
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "storage/pats_interval.h"

namespace zsm {

// The datasets a file holds, with their shapes, read without loading data.
struct PatsFileInfo {
  std::map<std::string, std::vector<std::uint64_t>> datasets;  // "pose/data" -> {T, 104}
  bool has(const std::string& key) const { return datasets.count(key) != 0; }
};

PatsFileInfo probe_pats_file(const std::string& path);

// Reads the given keys (all known keys when `keys` is empty). Keys absent from the file are left
// empty in the result and listed in `missing` when given; a key that is present but has the wrong
// rank or dtype class is an InputError.
PatsInterval read_pats_interval(const std::string& path, const std::set<std::string>& keys = {},
                                std::vector<std::string>* missing = nullptr);

// The same, from the bytes of a whole file already in memory (HDF5's core driver with a file image):
// reading and hashing the bytes can then run in parallel outside HDF5's global lock. `path` names
// the file in messages. HDF5 reads the buffer in place (no copy); it must stay valid during the call.
PatsInterval read_pats_interval_image(const std::string& path, const void* data, std::size_t size,
                                      const std::set<std::string>& keys = {},
                                      std::vector<std::string>* missing = nullptr);

// Rows [first, first + count) of a 2-D dataset, converted to float (for the data loader).
Array2D<float> read_pats_rows(const std::string& path, const std::string& key, std::size_t first,
                              std::size_t count);

// Writes every present modality (and the attributes). Writes to `path + ".tmp"` and renames, so a
// killed writer never leaves a half-written interval under the final name. Datasets are written
// without timestamps or compression so that equal content gives byte-identical datasets.
void write_pats_interval(const std::string& path, const PatsInterval& interval);

}  // namespace zsm
