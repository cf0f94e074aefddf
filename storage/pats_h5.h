#pragma once
// Reading and writing PATS interval files with the HDF5 C++ API.
// All failures are InputError naming the file and the key ("missing key text/bert", "not an
// HDF5 file", "pose/data has shape (10, 3), expected (T, 104)"); HDF5's own error-stack printing is
// switched off.
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/pats_interval.h"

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

// Every key of the file, as ingest catalogs it: a key of `may_be_left_out` that is present but does
// not read (wrong rank or type, damaged, an integer key holding fractions) is left empty and listed
// in `left_out` as (key, problem), the problem read_pats_interval would have thrown; any other key
// that does not read is an InputError, as there.
PatsInterval read_pats_interval_leaving_out(const std::string& path, const std::set<std::string>& may_be_left_out,
                                            std::vector<std::pair<std::string, std::string>>& left_out);

// The same as read_pats_interval, from the bytes of a whole file already in memory (HDF5's core driver with a file image):
// reading and hashing the bytes can then run in parallel outside HDF5's global lock. `path` names
// the file in messages. HDF5 reads the buffer in place (no copy); it must stay valid during the call.
PatsInterval read_pats_interval_image(const std::string& path, const void* data, std::size_t size,
                                      const std::set<std::string>& keys = {},
                                      std::vector<std::string>* missing = nullptr);

// What ingest needs of one dataset, found without keeping its data.
struct PatsDatasetFacts {
  std::vector<std::uint64_t> dims;     // as stored: {T, 104}; {T} or {T, 1} for the 1-D keys
  std::size_t non_finite = 0;          // NaN or infinite values (2-D keys; the 1-D keys are integers)
  std::uint64_t first_non_finite = 0;  // flat (row-major) index of the first one
  // Finite values beyond float32's range (|v| > 3.4028235e38; only doubles can be), which float32
  // cannot hold (the model's features are float32); the flat index of the first one.
  std::size_t beyond_float32 = 0;
  std::uint64_t first_beyond_float32 = 0;
  bool in_place = false;               // checked on the image's bytes, HDF5 read no data
  // pose/data only: the rows whose values are all 0, frames without a pose (the raw ingest writes
  // a frame whose speaker was not found, in a gap it does not fill, so).
  std::vector<std::uint64_t> zero_rows;
};

// "KEY has N value(s) beyond float32's range, |v| > 3.4028235e38 (first at row R, column C), which
// float32 cannot hold": one wording for the probe's facts and for a read of a float key stored as
// double. `first` is the flat index, `columns` the key's width.
std::string beyond_float32_problem(const std::string& key, std::size_t count, std::uint64_t first, std::uint64_t columns);

// The known keys of one file image: shapes, finiteness, and the keys that do not read.
struct PatsImageFacts {
  std::map<std::string, PatsDatasetFacts> datasets;              // present keys that read
  std::vector<std::pair<std::string, std::string>> unreadable;  // (key, problem), in key order
  std::string attributes_problem;  // non-empty when the root attributes do not read
  std::map<std::string, std::string> attributes;  // the root attributes, as PatsInterval::attributes
};

// The checks of read_pats_interval_image (the same problems, the same messages) without copying
// any data out: a contiguous, unfiltered dataset of a native float or double type is checked for
// finiteness on the image's bytes in place (an integer one needs no check, only that its bytes lie
// inside the image); chunked, compressed or non-native datasets are read through HDF5 and checked
// alike. A key that is present but does not read (wrong rank or type, damaged) is listed in
// `unreadable` with the problem read_pats_interval_image would have thrown. Throws InputError when
// the image is not an HDF5 file or does not open. `data` must stay valid during the call.
PatsImageFacts probe_pats_image(const std::string& path, const void* data, std::size_t size);

// Rows [first, first + count) of a 2-D dataset, converted to float (for the data loader).
Array2D<float> read_pats_rows(const std::string& path, const std::string& key, std::size_t first,
                              std::size_t count);

// Writes every present modality (and the attributes). Writes to `path + ".tmp"` and renames, so a
// killed writer never leaves a half-written interval under the final name. Datasets are written
// without timestamps or compression so that equal content gives byte-identical datasets.
void write_pats_interval(const std::string& path, const PatsInterval& interval);

}  // namespace zsm
