#pragma once
// PATS' missing_intervals.h5: dataset "intervals" of strings (variable- or fixed-length; spaces and
// line breaks around an id dropped) or of integers (numeric ids as h5py writes a NumPy int array),
// the ids of intervals the corpus knows to be unusable. Ingest skips them and counts them as skipped.
#include <string>
#include <unordered_set>

namespace zsm {

// Throws InputError when the file is not HDF5 or has no string or integer dataset "intervals".
std::unordered_set<std::string> read_missing_intervals(const std::string& path);

}  // namespace zsm
