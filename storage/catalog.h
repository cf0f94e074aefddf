#pragma once
// The corpus catalog: one SQLite database (WAL) listing speakers, intervals (with which
// modalities each file holds, how many frames they cover, its size, mtime and content hash), the
// 64-frame segments cut from each interval, the failures of the last ingest, and a small meta
// table (schema_version, corpus_root, corpus_root_from_catalog, hop, and the ingest record below).
// `zsm-pipeline ingest` writes it; training, the style bank, synthesis and `catalog stats` read it.
//
// Segment ids are a function of the segment's name (interval id, first frame), not of the order
// rows were written in: the same corpus gives the same ids whatever --jobs, whichever shard wrote
// an interval and in whatever order (storage/catalog_merge.h relies on it).
//
// Ingest record (schema 3; meta keys): `shard` ("I/N", "0/1" for a whole run), `corpus_listing`
// (hash of the corpus' listing: every interval's id, speaker, split, times and path, and the
// listing's failures and skipped ids, before sharding), `ingest_settings` ("hop=10": what changes
// the catalog's content), `ingest_state` ("running" from begin_ingest, "complete" from
// finish_ingest: a killed run leaves "running").
//
// Paths: every file path the catalog stores (intervals.path, failures.path) is relative to the
// corpus root when the file lies under it, so a corpus folder and its catalog can be moved or
// copied together. meta holds the root twice: absolute (corpus_root) and relative to the
// catalog's folder (corpus_root_from_catalog). Readers open files only through resolve_path().
//
// Kill safety: each write_batch() and finish_ingest() is one transaction, and an interval's row and
// its segments are always in the same one, so a killed writer leaves whole batches only.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace zsm {

inline constexpr std::size_t kSegmentFrames = 64;  // 4.3 s at 15 fps, the model's window
inline constexpr std::size_t kDefaultSegmentHop = 10;
// 2: paths relative to the corpus root, frame coverage; 3: segment ids from the segment's name, the
// ingest record (shard, corpus listing, settings, state); 4: frames without a pose
inline constexpr int kCatalogSchemaVersion = 4;

struct CatalogInterval {
  std::string interval_id, speaker, split;
  std::string path;  // as given when written; relative to the corpus root when read back
  std::size_t frames = 0;          // pose frames T
  std::size_t covered_frames = 0;  // frames the required keys all cover (segments are cut there)
  // Frames there without a pose (PatsValidation::frames_without_pose), which no segment covers;
  // said in the interval's notes too.
  std::vector<std::size_t> frames_without_pose;
  std::size_t text_frames = 0;     // frames text/bert covers (0 without it)
  double start_time = 0, end_time = 0;
  bool has_pose = false, has_log_mel_400 = false, has_log_mel_512 = false, has_bert = false,
       has_tokens = false;
  std::string content_hash;
  // File identity for the change check of a rerun.
  std::uint64_t size_bytes = 0;
  std::int64_t mtime_ns = 0;
  // Absent optional keys, "; "-separated: "missing key text/bert; missing key text/w2v"
  // (join_catalog_notes, split_catalog_notes).
  std::string notes;
};

// The notes of an interval as CatalogInterval::notes stores them (one string), and back.
std::string join_catalog_notes(const std::vector<std::string>& notes);
std::vector<std::string> split_catalog_notes(const std::string& notes);

struct CatalogSegment {
  std::int64_t segment_id = 0;  // segment_row_id(interval_id, first_frame), or the next free id after it
  std::string interval_id;
  std::string speaker;
  std::string split;
  std::string path;
  std::size_t first_frame = 0;
  std::size_t length = kSegmentFrames;
  bool text_covered = false;  // text/bert covers the whole window
};

struct CatalogFilter {
  std::vector<std::string> splits;
  std::vector<std::string> speakers;
  bool with_text = false;  // only segments (intervals) that text/bert covers (wholly, at least one segment)
};  // empty = all

// An interval that could not be catalogued, with a reason a person can act on.
struct CatalogFailure {
  std::string interval_id;  // empty when the file name gives none
  std::string speaker;      // empty when unknown
  std::string path;         // the file (h5 or CSV) at fault
  std::string reason;
  // The step that failed ("corpus_listing", or the graph node's name, "read_validate"), for the
  // log and --json. Not stored: the catalog's failures table keeps path, interval, speaker, reason.
  std::string stage{};
};

// What a rerun compares to skip an unchanged interval: the file's identity (size, mtime, content
// hash), its CSV row and the hop its segments were cut with (storage/file_stamp.h compares them).
struct CatalogFileStamp {
  std::string speaker, split, path;
  double start_time = 0, end_time = 0;
  std::uint64_t size_bytes = 0;
  std::int64_t mtime_ns = 0;
  std::string content_hash;
  std::size_t hop = 0;
  std::string notes;  // as CatalogInterval::notes
};

// One transaction's worth of ingest results.
struct CatalogBatch {
  std::vector<CatalogInterval> intervals;          // upserted, with their segments re-cut at `hop`
  std::vector<std::string> remove_interval_ids;    // intervals (and their segments) removed
  std::vector<CatalogFailure> failures;            // replace those of the same (path, interval_id)
  std::vector<std::string> clear_failures_of_ids;  // failures recorded for these interval ids removed
};

// `path` as the catalog stores it: relative to `root` when it lies under it (lexically, after
// making both absolute), otherwise absolute.
std::string path_in_corpus(const std::string& root, const std::string& path);

// What an ingest records about itself (meta keys, see above), so that shards can be merged only
// with the shards of the same corpus, settings and partition.
struct CatalogIngestRecord {
  std::string shard = "0/1";     // "I/N"
  std::string corpus_listing;    // hash of the corpus listing, before sharding
  std::string ingest_settings;   // e.g. "hop=10"
};
inline constexpr const char* kIngestStateRunning = "running";
inline constexpr const char* kIngestStateComplete = "complete";

// The id a segment gets: a positive 63-bit hash (XXH3) of its interval id and first frame. In the
// (about 1 in 10^12 for a PATS-sized corpus) case where another segment has it, the next free id.
std::int64_t segment_row_id(const std::string& interval_id, std::size_t first_frame);

// First frames of the segments of an interval of `frames` frames: 0, hop, 2 hop, ... while a full
// kSegmentFrames window fits. Empty when frames < kSegmentFrames. hop must be > 0.
std::vector<std::size_t> segment_starts(std::size_t frames, std::size_t hop);

// The same, avoiding `frames_without_pose` (ascending, no pose there: all-zero pose/data rows):
// each stretch between them is cut as a whole interval of its own from its first frame.
std::vector<std::size_t> segment_starts(std::size_t frames, std::size_t hop, const std::vector<std::size_t>& frames_without_pose);

class Catalog {
 public:
  // Creates the database (and the schema) when missing; migrates an older schema (InputError
  // saying to re-run ingest when a version-1 catalog's paths cannot be made relative). WAL mode.
  static Catalog open(const std::string& db_path);
  // InputError when the file is missing or not a catalog. A catalog of an older schema is migrated
  // first (which needs write access; otherwise the message says to re-run ingest).
  static Catalog open_read_only(const std::string& db_path);

  Catalog(Catalog&&) noexcept;
  Catalog& operator=(Catalog&&) noexcept;
  ~Catalog();

  const std::string& path() const { return path_; }

  // The file behind an interval's or segment's `path` column: every reader (train, style build,
  // synthesize, evaluate, render) opens interval files through this one function. The corpus root
  // is, in this order: set_corpus_root(), meta corpus_root when that folder exists, meta
  // corpus_root_from_catalog joined to the catalog's folder when that exists. InputError when
  // none exists, naming the recorded root and how to point at the new one.
  std::string resolve_path(const std::string& stored_path) const;
  // The corpus root resolve_path() uses (same rules, same error).
  std::string corpus_root() const;
  // Use `root` instead of the recorded one (--corpus-root: the corpus has moved without its catalog).
  void set_corpus_root(const std::string& root);
  // At the start of an ingest: records the root (absolute, and relative to the catalog's folder)
  // so that every batch written stores paths relative to it, the ingest record, and
  // ingest_state = running.
  void begin_ingest(const std::string& root, const CatalogIngestRecord& record = {});
  // The record of the last ingest; nullopt for a catalog written before schema 3.
  std::optional<CatalogIngestRecord> ingest_record() const;

  std::vector<CatalogInterval> intervals(const CatalogFilter& filter = {}) const;
  std::vector<CatalogSegment> segments(const CatalogFilter& filter = {}) const;
  std::vector<std::string> speakers() const;
  std::vector<CatalogFailure> failures() const;
  std::optional<std::string> meta(const std::string& key) const;
  void set_meta(const std::string& key, const std::string& value);

  // interval_id -> stamp of every catalogued interval (for the rerun change check).
  std::unordered_map<std::string, CatalogFileStamp> file_stamps() const;
  std::size_t segment_count() const;

  // Applies one batch in one transaction, segments cut with `hop` (> 0).
  void write_batch(const CatalogBatch& batch, std::size_t hop);

  // The last step of an ingest, one transaction: removes the intervals not in `keep_interval_ids`
  // (gone from the corpus), replaces the failures table by `failures`, drops speakers without
  // intervals, sets the given meta keys and ingest_state = complete.
  void finish_ingest(const std::unordered_set<std::string>& keep_interval_ids,
                     const std::vector<CatalogFailure>& failures,
                     const std::vector<std::pair<std::string, std::string>>& meta);

  // Number of write_batch() transactions committed by this object (for tests and logs).
  std::size_t batches_written() const { return batches_written_; }

 private:
  struct Handle;
  Catalog(std::string path, std::unique_ptr<Handle> handle);
  std::string path_;
  std::string root_override_;
  std::unique_ptr<Handle> handle_;
  std::size_t batches_written_ = 0;
};

}  // namespace zsm
