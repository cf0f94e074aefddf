#include "storage/catalog.h"

#include <algorithm>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string_view>

#include <xxhash.h>

#include "core/error.h"
#include "core/kill_point.h"
#include "storage/sqlite_db.h"

namespace zsm {

struct Catalog::Handle {
  SqliteDb db;
};

namespace {

// Version 1. Foreign keys tie segments to their interval (ON DELETE CASCADE), so removing or
// re-writing an interval row takes its segments with it in the same transaction.
constexpr const char* kSchemaV1 = R"sql(
CREATE TABLE IF NOT EXISTS meta (
  key TEXT PRIMARY KEY,
  value TEXT NOT NULL
);
CREATE TABLE IF NOT EXISTS speakers (
  speaker TEXT PRIMARY KEY
);
CREATE TABLE IF NOT EXISTS intervals (
  interval_id TEXT PRIMARY KEY,
  speaker TEXT NOT NULL REFERENCES speakers(speaker),
  split TEXT NOT NULL,
  start_time REAL NOT NULL,
  end_time REAL NOT NULL,
  frames INTEGER NOT NULL,
  has_pose INTEGER NOT NULL,
  has_log_mel_400 INTEGER NOT NULL,
  has_log_mel_512 INTEGER NOT NULL,
  has_bert INTEGER NOT NULL,
  has_tokens INTEGER NOT NULL,
  path TEXT NOT NULL,
  size_bytes INTEGER NOT NULL,
  mtime_ns INTEGER NOT NULL,
  content_hash TEXT NOT NULL,
  hop INTEGER NOT NULL,
  notes TEXT NOT NULL DEFAULT ''
);
CREATE INDEX IF NOT EXISTS intervals_by_speaker ON intervals(speaker, split);
CREATE TABLE IF NOT EXISTS segments (
  segment_id INTEGER PRIMARY KEY,
  interval_id TEXT NOT NULL REFERENCES intervals(interval_id) ON DELETE CASCADE,
  first_frame INTEGER NOT NULL,
  length INTEGER NOT NULL,
  UNIQUE (interval_id, first_frame)
);
CREATE TABLE IF NOT EXISTS failures (
  path TEXT NOT NULL,
  interval_id TEXT NOT NULL,
  speaker TEXT NOT NULL,
  reason TEXT NOT NULL
);
CREATE INDEX IF NOT EXISTS failures_by_interval ON failures(interval_id);
)sql";

// Version 1 -> 2: frame coverage per interval (version 1 required every modality to have T rows,
// so T is what they covered), and interval paths relative to the corpus root. Version 1 stored the
// path as ingest's command line gave it (relative to the folder ingest ran in); a PATS interval
// path ends in processed/<speaker>/<file>, which is what is kept of it.
constexpr const char* kSchemaV2Columns = R"sql(
ALTER TABLE intervals ADD COLUMN covered_frames INTEGER NOT NULL DEFAULT 0;
ALTER TABLE intervals ADD COLUMN text_frames INTEGER NOT NULL DEFAULT 0;
UPDATE intervals SET covered_frames = frames, text_frames = CASE WHEN has_bert THEN frames ELSE 0 END;
)sql";

std::optional<std::string> version1_path_in_corpus(const std::string& root, const std::string& stored) {
  namespace fs = std::filesystem;
  const fs::path p(stored);
  if (p.is_absolute()) return root.empty() ? stored : path_in_corpus(root, stored);
  std::vector<fs::path> parts(p.begin(), p.end());
  if (parts.size() >= 3 && parts[parts.size() - 3] == "processed")
    return (parts[parts.size() - 3] / parts[parts.size() - 2] / parts[parts.size() - 1]).string();
  return std::nullopt;
}

std::string root_from_catalog(const std::string& db_path, const std::string& root) {
  namespace fs = std::filesystem;
  const fs::path db_dir = fs::absolute(db_path).parent_path().lexically_normal();
  return fs::path(root).lexically_relative(db_dir).string();
}

void migrate_to_version_2(SqliteDb& db, const std::string& db_path) {
  db.exec(kSchemaV2Columns);
  std::string root;
  {
    auto s = db.prepare("SELECT value FROM meta WHERE key = 'corpus_root'");
    if (s.step()) root = s.column_text(0);
  }
  std::vector<std::pair<std::string, std::string>> moves;
  {
    auto s = db.prepare("SELECT interval_id, path FROM intervals");
    while (s.step()) {
      const std::string id = s.column_text(0), path = s.column_text(1);
      const auto stored = version1_path_in_corpus(root, path);
      if (!stored)
        throw InputError(db_path, "was written by an older zsm-pipeline that stored interval paths relative to the folder "
                                  "ingest ran in (\"" + path + "\" is not under processed/<speaker>/); rebuild it: "
                                  "`zsm-pipeline ingest ROOT --db " + db_path + "` (unchanged files are re-read, not re-copied)");
      moves.emplace_back(id, *stored);
    }
  }
  auto update = db.prepare("UPDATE intervals SET path = ? WHERE interval_id = ?");
  for (const auto& [id, stored] : moves) update.bind(1, stored).bind(2, id).run();
  std::vector<std::pair<std::string, std::string>> failure_moves;
  {
    auto s = db.prepare("SELECT DISTINCT path FROM failures");
    while (s.step()) {
      const std::string path = s.column_text(0);
      if (std::filesystem::path(path).is_absolute() && !root.empty()) failure_moves.emplace_back(path, path_in_corpus(root, path));
    }
  }
  auto update_failure = db.prepare("UPDATE failures SET path = ? WHERE path = ?");
  for (const auto& [from, to] : failure_moves) update_failure.bind(1, to).bind(2, from).run();
  if (!root.empty())
    db.prepare("INSERT OR REPLACE INTO meta(key, value) VALUES ('corpus_root_from_catalog', ?)")
        .bind(1, root_from_catalog(db_path, root))
        .run();
}

// Inserts a segment under segment_row_id(), or the next id that is free.
class SegmentInserter {
 public:
  explicit SegmentInserter(SqliteDb& db)
      : taken_(db.prepare("SELECT count(*) FROM segments WHERE segment_id = ?")),
        insert_(db.prepare("INSERT INTO segments(segment_id, interval_id, first_frame, length) VALUES (?,?,?,?)")) {}
  void insert(const std::string& interval_id, std::size_t first_frame, std::size_t length) {
    insert_.bind(1, free_id_from(segment_row_id(interval_id, first_frame)))
        .bind(2, interval_id)
        .bind(3, static_cast<std::int64_t>(first_frame))
        .bind(4, static_cast<std::int64_t>(length))
        .run();
  }

 private:
  std::int64_t free_id_from(std::int64_t id) {
    for (;;) {
      taken_.bind(1, id);
      taken_.step();
      const bool taken = taken_.column_int(0) != 0;
      taken_.reset();
      if (!taken) return id;
      id = id == INT64_MAX ? 1 : id + 1;
    }
  }
  SqliteStatement taken_, insert_;
};

// Version 2 -> 3: segment ids from the segments' names (they were row numbers in the order ingest
// wrote them). The ingest record is written by the next ingest; until then the catalog cannot be
// merged (catalog_merge says to re-run ingest).
void migrate_to_version_3(SqliteDb& db) {
  struct Row {
    std::string interval_id;
    std::size_t first_frame, length;
  };
  std::vector<Row> rows;
  {
    auto s = db.prepare("SELECT interval_id, first_frame, length FROM segments ORDER BY interval_id, first_frame");
    while (s.step())
      rows.push_back({s.column_text(0), static_cast<std::size_t>(s.column_int(1)), static_cast<std::size_t>(s.column_int(2))});
  }
  db.exec("DELETE FROM segments");
  SegmentInserter inserter(db);
  for (const auto& r : rows) inserter.insert(r.interval_id, r.first_frame, r.length);
}

// Version 3 -> 4: each interval's frames without a pose (segments are cut around them), so a merge
// or a re-cut with another hop cuts as ingest did. Intervals of before read as having none, as
// they were cut, and their recorded hop is cleared, so the next ingest reads each file again and
// cuts it around them.
constexpr const char* kSchemaV4Columns = R"sql(
ALTER TABLE intervals ADD COLUMN frames_without_pose TEXT NOT NULL DEFAULT '';
UPDATE intervals SET hop = 0;
)sql";

// Ascending frames as runs, "70-72,199": a long gap is a few characters.
std::string frame_runs_text(const std::vector<std::size_t>& frames) {
  std::string out;
  for (std::size_t i = 0; i < frames.size();) {
    std::size_t j = i;
    while (j + 1 < frames.size() && frames[j + 1] == frames[j] + 1) ++j;
    if (!out.empty()) out += ',';
    out += std::to_string(frames[i]);
    if (j > i) {
      out += '-';
      out += std::to_string(frames[j]);
    }
    i = j + 1;
  }
  return out;
}

std::vector<std::size_t> frame_runs(const std::string& text, const std::string& db_path, const std::string& interval_id) {
  std::vector<std::size_t> out;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find(',', pos);
    if (end == std::string::npos) end = text.size();
    const std::string run = text.substr(pos, end - pos);
    const auto dash = run.find('-');
    try {
      const std::size_t a = std::stoul(run.substr(0, dash)), b = dash == std::string::npos ? a : std::stoul(run.substr(dash + 1));
      if (b < a || b - a > (std::size_t{1} << 32)) throw std::out_of_range(run);
      for (std::size_t f = a; f <= b; ++f) out.push_back(f);
    } catch (const std::exception&) {
      throw InputError(db_path, "interval " + interval_id + ": frames_without_pose \"" + text + "\" does not read; re-run ingest");
    }
    pos = end + 1;
  }
  return out;
}

void configure(SqliteDb& db, bool writable) {
  db.exec("PRAGMA foreign_keys = ON");
  if (writable) {
    // WAL + synchronous NORMAL: a killed process never leaves a half-applied transaction.
    db.use_wal();
    db.exec("PRAGMA synchronous = NORMAL");
  }
}

bool has_meta_table(const SqliteDb& db) {
  return db.query_int("SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = 'meta'") == 1;
}

// A style bank (storage/style_bank.h) has a vectors table and no intervals: not a catalog to migrate.
void refuse_style_bank(const SqliteDb& db, const std::string& db_path) {
  const auto has = [&](const char* table) {
    return db.query_int(std::string("SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = '") + table + "'") == 1;
  };
  if (has("vectors") && !has("intervals"))
    throw InputError(db_path, "is a style bank, not a catalog (the catalog is what `zsm-pipeline ingest ROOT --db CATALOG` wrote); pass the catalog to --db");
}

// " WHERE i.split IN (?,..) AND i.speaker IN (?,..)", binding from index 1.
struct FilterSql {
  std::string where;
  std::vector<std::string> values;
};

// `text_clause`: what with_text means for the rows selected.
FilterSql filter_sql(const CatalogFilter& filter, const char* text_clause) {
  FilterSql out;
  std::vector<std::string> clauses;
  if (filter.with_text) clauses.push_back(text_clause);
  const auto add = [&](const char* column, const std::vector<std::string>& list) {
    if (list.empty()) return;
    std::string c = std::string(column) + " IN (";
    for (std::size_t i = 0; i < list.size(); ++i) c += i ? ",?" : "?";
    clauses.push_back(c + ")");
    out.values.insert(out.values.end(), list.begin(), list.end());
  };
  add("i.split", filter.splits);
  add("i.speaker", filter.speakers);
  for (std::size_t i = 0; i < clauses.size(); ++i) out.where += (i ? " AND " : " WHERE ") + clauses[i];
  return out;
}

void bind_all(SqliteStatement& s, const FilterSql& f) {
  for (std::size_t i = 0; i < f.values.size(); ++i) s.bind(static_cast<int>(i + 1), f.values[i]);
}

}  // namespace

std::string path_in_corpus(const std::string& root, const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path r = fs::absolute(root).lexically_normal();
  const fs::path p = fs::absolute(path).lexically_normal();
  const fs::path rel = p.lexically_relative(r);
  if (rel.empty() || *rel.begin() == "..") return p.string();
  return rel.string();
}

namespace {
constexpr std::string_view kNoteSeparator = "; ";
}  // namespace

std::string join_catalog_notes(const std::vector<std::string>& notes) {
  std::string out;
  for (std::size_t i = 0; i < notes.size(); ++i) {
    if (i) out += kNoteSeparator;
    out += notes[i];
  }
  return out;
}

std::vector<std::string> split_catalog_notes(const std::string& notes) {
  std::vector<std::string> out;
  for (std::size_t pos = 0; pos < notes.size();) {
    const std::size_t end = std::min(notes.find(kNoteSeparator, pos), notes.size());
    out.push_back(notes.substr(pos, end - pos));
    pos = end + kNoteSeparator.size();
  }
  return out;
}

std::int64_t segment_row_id(const std::string& interval_id, std::size_t first_frame) {
  const std::string name = interval_id + '\0' + std::to_string(first_frame);
  const auto id = static_cast<std::int64_t>(XXH3_64bits(name.data(), name.size()) >> 1);
  return id == 0 ? 1 : id;
}

std::vector<std::size_t> segment_starts(std::size_t frames, std::size_t hop) {
  if (hop == 0) throw Error("segment hop must be at least 1 frame");
  std::vector<std::size_t> starts;
  for (std::size_t first = 0; first + kSegmentFrames <= frames; first += hop) starts.push_back(first);
  return starts;
}

std::vector<std::size_t> segment_starts(std::size_t frames, std::size_t hop, const std::vector<std::size_t>& frames_without_pose) {
  if (frames_without_pose.empty()) return segment_starts(frames, hop);
  if (hop == 0) throw Error("segment hop must be at least 1 frame");
  std::vector<std::size_t> starts;
  std::size_t begin = 0;  // of the stretch with poses
  const auto cut = [&](std::size_t end) {
    for (std::size_t first = begin; first + kSegmentFrames <= end; first += hop) starts.push_back(first);
  };
  for (const std::size_t f : frames_without_pose) {
    if (f >= frames) break;
    if (f >= begin) cut(f);
    begin = std::max(begin, f + 1);
  }
  cut(frames);
  return starts;
}

Catalog::Catalog(std::string path, std::unique_ptr<Handle> handle)
    : path_(std::move(path)), handle_(std::move(handle)) {}
Catalog::Catalog(Catalog&&) noexcept = default;
Catalog& Catalog::operator=(Catalog&&) noexcept = default;
Catalog::~Catalog() = default;

Catalog Catalog::open(const std::string& db_path) {
  const auto parent = std::filesystem::path(db_path).parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent))
    throw InputError(db_path, "the folder " + parent.string() + " does not exist; create it first");
  auto handle = std::make_unique<Handle>(Handle{SqliteDb(db_path, SqliteDb::Mode::kReadWriteCreate)});
  SqliteDb& db = handle->db;
  const auto version = db.query_int("PRAGMA user_version");
  if (version > kCatalogSchemaVersion)
    throw InputError(db_path, "catalog schema version " + std::to_string(version) +
                                  " is newer than this zsm-pipeline understands (" +
                                  std::to_string(kCatalogSchemaVersion) + "); use a newer build");
  refuse_style_bank(db, db_path);
  if (version == 0 && db.query_int("SELECT count(*) FROM sqlite_master WHERE type = 'table'") > 0 &&
      !has_meta_table(db))
    throw InputError(db_path, "is an SQLite database but not a zsm-pipeline catalog; choose another --db path");
  configure(db, true);
  if (version < kCatalogSchemaVersion) {
    SqliteTransaction tx(db);
    // Read again under the write lock: another process opening the same catalog (two ingests
    // started at once on a new --db) may have created or migrated it since the read above.
    const auto locked = db.query_int("PRAGMA user_version");
    if (locked > kCatalogSchemaVersion)  // a newer build migrated it meanwhile: not downgraded
      throw InputError(db_path, "catalog schema version " + std::to_string(locked) + " is newer than this zsm-pipeline understands (" +
                                    std::to_string(kCatalogSchemaVersion) + "); use a newer build");
    if (locked < 1) db.exec(kSchemaV1);
    if (locked < 2) migrate_to_version_2(db, db_path);
    if (locked < 3) migrate_to_version_3(db);
    if (locked < 4) db.exec(kSchemaV4Columns);
    if (locked < kCatalogSchemaVersion) db.exec("PRAGMA user_version = " + std::to_string(kCatalogSchemaVersion));
    db.prepare("INSERT OR REPLACE INTO meta(key, value) VALUES ('schema_version', ?)")
        .bind(1, std::to_string(kCatalogSchemaVersion))
        .run();
    tx.commit();
  }
  return Catalog(db_path, std::move(handle));
}

Catalog Catalog::open_read_only(const std::string& db_path) {
  if (!std::filesystem::exists(db_path))
    throw InputError(db_path, "catalog does not exist; run `zsm-pipeline ingest ROOT --db " + db_path + "` first");
  std::unique_ptr<Handle> handle;
  try {
    handle = std::make_unique<Handle>(Handle{SqliteDb(db_path, SqliteDb::Mode::kReadOnly)});
    SqliteDb& db = handle->db;
    configure(db, false);
    refuse_style_bank(db, db_path);
    auto version = db.query_int("PRAGMA user_version");
    if (version >= 1 && version < kCatalogSchemaVersion && has_meta_table(db)) {
      // An older catalog: migrate it in place (one transaction), then read it.
      handle.reset();
      try {
        Catalog::open(db_path);
      } catch (const InputError&) {
        throw;
      } catch (const Error& e) {
        throw InputError(db_path, "is a catalog of schema version " + std::to_string(version) +
                                      " and could not be migrated to version " + std::to_string(kCatalogSchemaVersion) +
                                      " (" + e.what() + "); re-run `zsm-pipeline ingest ROOT --db " + db_path + "`");
      }
      handle = std::make_unique<Handle>(Handle{SqliteDb(db_path, SqliteDb::Mode::kReadOnly)});
      configure(handle->db, false);
      version = handle->db.query_int("PRAGMA user_version");
    }
    SqliteDb& checked = handle->db;
    if (version != kCatalogSchemaVersion || !has_meta_table(checked))
      throw InputError(db_path, "is not a zsm-pipeline catalog of schema version " +
                                    std::to_string(kCatalogSchemaVersion) + " (found version " +
                                    std::to_string(version) + "); re-run ingest");
  } catch (const InputError&) {
    throw;
  } catch (const Error& e) {
    throw InputError(db_path, std::string("is not a readable catalog (") + e.what() + ")");
  }
  return Catalog(db_path, std::move(handle));
}

std::string Catalog::corpus_root() const {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!root_override_.empty()) {
    if (!fs::is_directory(root_override_, ec)) throw InputError(root_override_, "--corpus-root is not a folder");
    return fs::absolute(root_override_).lexically_normal().string();
  }
  const auto recorded = meta("corpus_root");
  if (recorded && fs::is_directory(*recorded, ec)) return *recorded;
  const auto from_catalog = meta("corpus_root_from_catalog");
  if (from_catalog) {
    const fs::path candidate = (fs::absolute(path_).parent_path() / *from_catalog).lexically_normal();
    if (fs::is_directory(candidate, ec)) return candidate.string();
  }
  if (!recorded) throw InputError(path_, "records no corpus root; run `zsm-pipeline ingest ROOT --db " + path_ + "` first");
  throw InputError(path_, "the corpus it catalogues was at " + *recorded +
                              ", which is gone (nor is it beside the catalog" +
                              (from_catalog ? " at " + *from_catalog : std::string()) +
                              "); pass --corpus-root NEW_FOLDER, or re-run `zsm-pipeline ingest NEW_FOLDER --db " + path_ + "`");
}

void Catalog::set_corpus_root(const std::string& root) { root_override_ = root; }

std::string Catalog::resolve_path(const std::string& stored_path) const {
  const std::filesystem::path p(stored_path);
  if (p.is_absolute()) return stored_path;
  return (std::filesystem::path(corpus_root()) / p).string();
}

void Catalog::begin_ingest(const std::string& root, const CatalogIngestRecord& record) {
  const std::string root_abs = std::filesystem::absolute(root).lexically_normal().string();
  SqliteTransaction tx(handle_->db);
  set_meta("corpus_root", root_abs);
  set_meta("corpus_root_from_catalog", root_from_catalog(path_, root_abs));
  set_meta("shard", record.shard);
  set_meta("corpus_listing", record.corpus_listing);
  set_meta("ingest_settings", record.ingest_settings);
  set_meta("ingest_state", kIngestStateRunning);
  tx.commit();
}

std::optional<CatalogIngestRecord> Catalog::ingest_record() const {
  const auto shard = meta("shard");
  if (!shard) return std::nullopt;
  return CatalogIngestRecord{*shard, meta("corpus_listing").value_or(""), meta("ingest_settings").value_or("")};
}

std::vector<CatalogInterval> Catalog::intervals(const CatalogFilter& filter) const {
  const auto f = filter_sql(filter, "i.text_frames >= 64");
  auto s = handle_->db.prepare(
      "SELECT i.interval_id, i.speaker, i.split, i.path, i.frames, i.start_time, i.end_time, i.has_pose, "
      "i.has_log_mel_400, i.has_log_mel_512, i.has_bert, i.has_tokens, i.content_hash, i.size_bytes, "
      "i.mtime_ns, i.notes, i.covered_frames, i.text_frames, i.frames_without_pose FROM intervals i" +
      f.where + " ORDER BY i.speaker, i.interval_id");
  bind_all(s, f);
  std::vector<CatalogInterval> out;
  while (s.step()) {
    CatalogInterval iv;
    iv.interval_id = s.column_text(0);
    iv.speaker = s.column_text(1);
    iv.split = s.column_text(2);
    iv.path = s.column_text(3);
    iv.frames = static_cast<std::size_t>(s.column_int(4));
    iv.start_time = s.column_double(5);
    iv.end_time = s.column_double(6);
    iv.has_pose = s.column_int(7) != 0;
    iv.has_log_mel_400 = s.column_int(8) != 0;
    iv.has_log_mel_512 = s.column_int(9) != 0;
    iv.has_bert = s.column_int(10) != 0;
    iv.has_tokens = s.column_int(11) != 0;
    iv.content_hash = s.column_text(12);
    iv.size_bytes = static_cast<std::uint64_t>(s.column_int(13));
    iv.mtime_ns = s.column_int(14);
    iv.notes = s.column_text(15);
    iv.covered_frames = static_cast<std::size_t>(s.column_int(16));
    iv.text_frames = static_cast<std::size_t>(s.column_int(17));
    iv.frames_without_pose = frame_runs(s.column_text(18), path_, iv.interval_id);
    out.push_back(std::move(iv));
  }
  return out;
}

std::vector<CatalogSegment> Catalog::segments(const CatalogFilter& filter) const {
  const auto f = filter_sql(filter, "s.first_frame + s.length <= i.text_frames");
  auto s = handle_->db.prepare(
      "SELECT s.segment_id, s.interval_id, i.speaker, i.split, i.path, s.first_frame, s.length, "
      "s.first_frame + s.length <= i.text_frames FROM segments s JOIN intervals i ON i.interval_id = s.interval_id" +
      f.where + " ORDER BY i.speaker, s.interval_id, s.first_frame");
  bind_all(s, f);
  std::vector<CatalogSegment> out;
  while (s.step()) {
    CatalogSegment seg;
    seg.segment_id = s.column_int(0);
    seg.interval_id = s.column_text(1);
    seg.speaker = s.column_text(2);
    seg.split = s.column_text(3);
    seg.path = s.column_text(4);
    seg.first_frame = static_cast<std::size_t>(s.column_int(5));
    seg.length = static_cast<std::size_t>(s.column_int(6));
    seg.text_covered = s.column_int(7) != 0;
    out.push_back(std::move(seg));
  }
  return out;
}

std::vector<std::string> Catalog::speakers() const {
  auto s = handle_->db.prepare("SELECT speaker FROM speakers ORDER BY speaker");
  std::vector<std::string> out;
  while (s.step()) out.push_back(s.column_text(0));
  return out;
}

std::vector<CatalogFailure> Catalog::failures() const {
  auto s = handle_->db.prepare("SELECT interval_id, speaker, path, reason FROM failures ORDER BY path, interval_id, reason");
  std::vector<CatalogFailure> out;
  while (s.step()) out.push_back({s.column_text(0), s.column_text(1), s.column_text(2), s.column_text(3)});
  return out;
}

std::optional<std::string> Catalog::meta(const std::string& key) const {
  auto s = handle_->db.prepare("SELECT value FROM meta WHERE key = ?");
  s.bind(1, key);
  if (!s.step()) return std::nullopt;
  return s.column_text(0);
}

void Catalog::set_meta(const std::string& key, const std::string& value) {
  handle_->db.prepare("INSERT OR REPLACE INTO meta(key, value) VALUES (?, ?)").bind(1, key).bind(2, value).run();
}

std::unordered_map<std::string, CatalogFileStamp> Catalog::file_stamps() const {
  auto s = handle_->db.prepare(
      "SELECT interval_id, speaker, split, path, start_time, end_time, size_bytes, mtime_ns, content_hash, hop, "
      "notes FROM intervals");
  std::unordered_map<std::string, CatalogFileStamp> out;
  while (s.step()) {
    CatalogFileStamp st;
    st.speaker = s.column_text(1);
    st.split = s.column_text(2);
    st.path = s.column_text(3);
    st.start_time = s.column_double(4);
    st.end_time = s.column_double(5);
    st.size_bytes = static_cast<std::uint64_t>(s.column_int(6));
    st.mtime_ns = s.column_int(7);
    st.content_hash = s.column_text(8);
    st.hop = static_cast<std::size_t>(s.column_int(9));
    st.notes = s.column_text(10);
    out.emplace(s.column_text(0), std::move(st));
  }
  return out;
}

std::size_t Catalog::segment_count() const {
  return static_cast<std::size_t>(handle_->db.query_int("SELECT count(*) FROM segments"));
}

void Catalog::write_batch(const CatalogBatch& batch, std::size_t hop) {
  if (hop == 0) throw Error("segment hop must be at least 1 frame");
  SqliteDb& db = handle_->db;
  SqliteTransaction tx(db);
  auto remove_interval = db.prepare("DELETE FROM intervals WHERE interval_id = ?");
  auto add_speaker = db.prepare("INSERT OR IGNORE INTO speakers(speaker) VALUES (?)");
  auto add_interval = db.prepare(
      "INSERT INTO intervals(interval_id, speaker, split, start_time, end_time, frames, has_pose, "
      "has_log_mel_400, has_log_mel_512, has_bert, has_tokens, path, size_bytes, mtime_ns, content_hash, hop, "
      "notes, covered_frames, text_frames, frames_without_pose) VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
  const std::string root = meta("corpus_root").value_or("");
  const auto stored = [&](const std::string& path) { return root.empty() || path.empty() ? path : path_in_corpus(root, path); };
  SegmentInserter add_segment(db);
  auto clear_failures = db.prepare("DELETE FROM failures WHERE interval_id = ?");
  auto replace_failure = db.prepare("DELETE FROM failures WHERE path = ? AND interval_id = ?");
  auto add_failure = db.prepare("INSERT INTO failures(path, interval_id, speaker, reason) VALUES (?,?,?,?)");

  for (const auto& id : batch.remove_interval_ids) remove_interval.bind(1, id).run();
  for (const auto& iv : batch.intervals) {
    // Delete first: the cascade removes the old segments, so a re-cut with another hop is exact.
    remove_interval.bind(1, iv.interval_id).run();
    add_speaker.bind(1, iv.speaker).run();
    add_interval.bind(1, iv.interval_id)
        .bind(2, iv.speaker)
        .bind(3, iv.split)
        .bind(4, iv.start_time)
        .bind(5, iv.end_time)
        .bind(6, static_cast<std::int64_t>(iv.frames))
        .bind(7, std::int64_t{iv.has_pose})
        .bind(8, std::int64_t{iv.has_log_mel_400})
        .bind(9, std::int64_t{iv.has_log_mel_512})
        .bind(10, std::int64_t{iv.has_bert})
        .bind(11, std::int64_t{iv.has_tokens})
        .bind(12, stored(iv.path))
        .bind(13, static_cast<std::int64_t>(iv.size_bytes))
        .bind(14, iv.mtime_ns)
        .bind(15, iv.content_hash)
        .bind(16, static_cast<std::int64_t>(hop))
        .bind(17, iv.notes)
        .bind(18, static_cast<std::int64_t>(iv.covered_frames))
        .bind(19, static_cast<std::int64_t>(iv.text_frames))
        .bind(20, frame_runs_text(iv.frames_without_pose))
        .run();
    for (const auto first : segment_starts(iv.covered_frames, hop, iv.frames_without_pose)) add_segment.insert(iv.interval_id, first, kSegmentFrames);
  }
  for (const auto& id : batch.clear_failures_of_ids) clear_failures.bind(1, id).run();
  for (const auto& f : batch.failures) {
    replace_failure.bind(1, stored(f.path)).bind(2, f.interval_id).run();
    add_failure.bind(1, stored(f.path)).bind(2, f.interval_id).bind(3, f.speaker).bind(4, f.reason).run();
  }
  kill_point("catalog-batch-written");
  tx.commit();
  kill_point("catalog-batch-committed");
  ++batches_written_;
}

void Catalog::finish_ingest(const std::unordered_set<std::string>& keep_interval_ids,
                            const std::vector<CatalogFailure>& failures,
                            const std::vector<std::pair<std::string, std::string>>& meta) {
  SqliteDb& db = handle_->db;
  SqliteTransaction tx(db);
  std::vector<std::string> stale;
  {
    auto ids = db.prepare("SELECT interval_id FROM intervals");
    while (ids.step()) {
      auto id = ids.column_text(0);
      if (!keep_interval_ids.count(id)) stale.push_back(std::move(id));
    }
  }
  auto remove_interval = db.prepare("DELETE FROM intervals WHERE interval_id = ?");
  for (const auto& id : stale) remove_interval.bind(1, id).run();
  db.exec("DELETE FROM speakers WHERE speaker NOT IN (SELECT DISTINCT speaker FROM intervals)");
  db.exec("DELETE FROM failures");
  auto add_failure = db.prepare("INSERT INTO failures(path, interval_id, speaker, reason) VALUES (?,?,?,?)");
  const std::string root = this->meta("corpus_root").value_or("");
  for (const auto& f : failures)
    add_failure.bind(1, root.empty() || f.path.empty() ? f.path : path_in_corpus(root, f.path)).bind(2, f.interval_id).bind(3, f.speaker).bind(4, f.reason).run();
  auto set = db.prepare("INSERT OR REPLACE INTO meta(key, value) VALUES (?, ?)");
  for (const auto& [key, value] : meta) set.bind(1, key).bind(2, value).run();
  set.bind(1, "ingest_state").bind(2, kIngestStateComplete).run();
  tx.commit();
  ++batches_written_;
}

}  // namespace zsm
