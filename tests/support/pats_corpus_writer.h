#pragma once
// Small PATS-layout corpora for tests, written with the HDF5 C++ API (through storage/pats_h5):
// good intervals, and each kind of bad file ingest must survive.
#include <cstdint>
#include <string>
#include <vector>

#include "storage/intervals_csv.h"
#include "core/pats_interval.h"

namespace zsm::testing {

// A consistent interval of `frames` pose frames: PATS shapes, finite values, audio at 100 and
// 44100/512 frames per second, BERT and tokens. Values depend on `seed` only.
PatsInterval make_pats_interval(std::size_t frames, std::uint32_t seed);

struct CorpusInterval {
  std::string interval_id;
  std::string speaker;
  std::string split = "train";
  std::size_t frames = 200;
};

// Writes <root>/cmu_intervals_df.csv and <root>/processed/<speaker>/<id>.h5 for each interval.
// Returns the h5 paths in order.
std::vector<std::string> write_pats_corpus(const std::string& root, const std::vector<CorpusInterval>& intervals);

// Path of an interval file in a PATS root.
std::string pats_interval_path(const std::string& root, const std::string& speaker, const std::string& id);

// Writes missing_intervals.h5 with dataset "intervals" of variable-length strings.
void write_missing_intervals(const std::string& root, const std::vector<std::string>& ids);

// 8 good intervals g0..g7 over 3 speakers (oliver, bee, seth; 70 + 10 i frames, g3 of 100 frames
// without text/bert), then one of each kind of bad input: nan (a NaN in log_mel_400), truncated,
// gone (a CSV row without file), orphan (a file without row), skipme (in missing_intervals.h5).
void write_mixed_pats_corpus(const std::string& root);

}  // namespace zsm::testing
