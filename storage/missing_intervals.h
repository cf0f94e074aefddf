#pragma once
// PATS' missing_intervals.h5: dataset "intervals" of strings (variable- or fixed-length), the ids of
// intervals the corpus knows to be unusable. Ingest skips them and counts them as skipped.
#include <string>
#include <unordered_set>

namespace zsm {

// Throws InputError when the file is not HDF5 or has no string dataset "intervals".
std::unordered_set<std::string> read_missing_intervals(const std::string& path);

}  // namespace zsm
