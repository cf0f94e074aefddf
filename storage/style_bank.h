#pragma once
// The style bank: an SQLite file of its own (WAL), portable without the corpus, holding the style
// vectors (the style encoder's h_style) of one checkpoint: per segment its vector, per speaker the
// mean vector, its spread and the segment count. Every vector names the checkpoint's content hash
// and the style modalities; vectors of two models never mix. A segment is named by its interval id
// and first frame (never by a catalog row id).
//
// CONTRACT (shared by `style`, `synthesize`, `study` and `evaluate`): the declarations below are
// the interface other code is written against. The implementation may add to it, not change it.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/array2d.h"

namespace zsm {

inline constexpr int kStyleBankSchemaVersion = 1;

struct StyleBankSpeaker {
  std::string speaker;
  std::string condition;    // "seen" (in the checkpoint's training speakers) or "unseen"
  std::string origin;       // "catalog" (style build) or the folder it was enrolled from (style add)
  std::size_t segments = 0;
  std::vector<float> mean;  // mean of its segment vectors
  double spread = 0;        // RMS distance of its segment vectors to the mean
};

// What the writer names every row with: the checkpoint's content hash and style modalities, and
// the vector width.
struct StyleBankModel {
  std::string checkpoint_hash;
  std::string style_modalities;  // "text,speech,pose"
  std::size_t style_dim = 0;
};

// One segment's vector, as the writer gets it.
struct StyleBankSegmentVector {
  std::string interval_id, split;
  std::size_t first_frame = 0;
  std::vector<float> values;
};

// One speaker, as written in one transaction: its vectors (the mean and spread are computed from
// them) and how many segments its source listed (read or not), which a rerun compares.
struct StyleBankSpeakerRecord {
  std::string speaker, condition, origin;
  std::size_t source_segments = 0;
  std::vector<StyleBankSegmentVector> vectors;
};

// Every vector of the bank as one contiguous row-major matrix (row r = vector_ids[r]), for exact
// scans; speaker_of_row indexes speaker_names.
struct StyleBankMatrix {
  Array2D<float> values;
  std::vector<std::int64_t> vector_ids;
  std::vector<std::uint32_t> speaker_of_row;
  std::vector<std::string> speaker_names;
  std::string stamp;  // the bank's content_stamp() in the same read transaction as the rows
};

// Mean of `vectors` (all of `dim` values) and their RMS distance to it. Empty mean when none.
void mean_and_spread(const std::vector<const std::vector<float>*>& vectors, std::size_t dim,
                     std::vector<float>& mean, double& spread);

// What a sharded build (`style build --shard I/N`) records in its bank, so that `style merge` can
// tell that its inputs are the N shards of one build (pipeline/style_bank_merge.h). A bank that
// holds one is that shard only: its speakers hold the shard's segments, their means are partial,
// and nothing but the same build writes into it. Banks of whole builds and `style add` hold none.
struct StyleBankShardPlanEntry {
  std::string condition;            // seen | unseen
  std::size_t source_segments = 0;  // the speaker's segments in this shard
};

struct StyleBankBuildRecord {
  std::string shard;      // "I/N"
  std::string selection;  // hash of the whole build's segment selection: equal for every shard
  std::string settings;   // what chose the selection (catalog, splits, speakers), for messages
  // This shard's speakers: also those none of whose segments could be read (absent from speakers()).
  std::vector<std::pair<std::string, StyleBankShardPlanEntry>> plan;
  bool complete = false;  // the shard's build ran to its end
  std::size_t segments_failed = 0;
};

struct StyleBankVector {
  std::int64_t vector_id = 0;  // the bank's row id (stable in this bank file)
  std::string speaker, interval_id, split;
  std::size_t first_frame = 0;
  std::vector<float> values;
};

class StyleBank {
 public:
  // Creates the file when missing. InputError naming the file: not a style bank, another schema.
  static StyleBank open(const std::string& path);
  // InputError when missing ("build it with `zsm-pipeline style build`"), not a bank, other schema.
  static StyleBank open_read_only(const std::string& path);
  StyleBank(StyleBank&&) noexcept;
  StyleBank& operator=(StyleBank&&) noexcept;
  ~StyleBank();

  const std::string& path() const;
  // The checkpoint content hash and style modalities ("text,speech,pose") of the bank's vectors;
  // empty while the bank holds none.
  std::string checkpoint_hash() const;
  std::string style_modalities() const;
  // InputError naming the bank when it was built with another checkpoint (both hashes and what to
  // do: rebuild with `style build`, or pass the bank's model) or other modalities.
  void require_model(const std::string& checkpoint_hash, const std::string& style_modalities) const;

  std::vector<StyleBankSpeaker> speakers() const;  // ordered by name
  // The speaker's row; InputError when its stored mean is damaged (another length, NaN or infinity).
  std::optional<StyleBankSpeaker> speaker(const std::string& name) const;
  // The same without checking the mean (which may be empty or damaged): whether the speaker is
  // there, for what replaces or removes it, so a damaged speaker can be mended.
  std::optional<StyleBankSpeaker> speaker_entry(const std::string& name) const;
  std::optional<StyleBankVector> vector(std::int64_t vector_id) const;
  std::vector<StyleBankVector> vectors(const std::string& speaker = {}) const;  // all when empty
  // Mean of the speakers' mean vectors (the bank's "average style"; the origin of --style-scale).
  std::vector<float> mean_style() const;

  // ---- additions (not part of the contract above) ----
  std::size_t vector_count() const;
  std::size_t style_dim() const;  // 0 while empty
  // The segment's vector; when several speakers hold the same (interval, first frame), `speaker`
  // chooses (InputError naming the bank when it is ambiguous).
  std::optional<StyleBankVector> segment_vector(const std::string& interval_id, std::size_t first_frame,
                                                const std::string& speaker = {}) const;
  // How many segments the speaker's source listed when it was written (0 when absent).
  std::size_t source_segments(const std::string& speaker) const;
  // One pass over the vector blobs (in vector id order).
  StyleBankMatrix matrix() const;
  // Names the bank's current vectors: its id (random, made with the file), its write generation
  // (counted by put_speakers and remove_speaker), its vector count and last vector id; it changes
  // with every write, by this program or any other. Empty for a bank written before banks had an
  // id (its next write gives it one). Derived files (storage/style_bank_rows_file.h) carry it.
  std::string content_stamp() const;

  // Writer side: writes or replaces each speaker (its vectors, mean, spread, count) in ONE
  // transaction, so a killed writer leaves whole speakers only. A speaker's vectors are stored in
  // (interval id, first frame) order, so its rows and mean do not depend on the order in which its
  // segments were computed (a build with --jobs, the shards of a merge). require_model() first (the bank's
  // model is set by the first write); every vector must have model.style_dim values.
  void put_speakers(const StyleBankModel& model, const std::vector<StyleBankSpeakerRecord>& speakers);
  // Removes a speaker and its vectors; false when it was not there.
  bool remove_speaker(const std::string& name);

  // ---- sharded builds ----
  std::optional<StyleBankBuildRecord> build_record() const;
  // Starts or resumes a sharded build: the record is written with complete = false. InputError
  // naming the bank when it holds another build's record (another shard, or a selection that
  // changed: the catalog or the options differ), or speakers without a record.
  void begin_sharded_build(const StyleBankBuildRecord& record);
  // The build ran to its end: complete = true, with the count of segments that could not be read.
  void finish_sharded_build(std::size_t segments_failed);
  // InputError naming the bank when it is a shard of a sharded build, for writers other than that
  // build (`doing`: "style add", ...), and what to do instead.
  void require_not_shard(const std::string& doing) const;

 private:
  struct Impl;
  explicit StyleBank(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// A warning (log) that `reader` reads a shard of a sharded style build, whose speakers hold that
// shard's segments only; nothing when the bank is whole.
void warn_if_style_bank_shard(const StyleBank& bank, const std::string& reader);

}  // namespace zsm
