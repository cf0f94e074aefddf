#include "storage/style_bank.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <unordered_map>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/kill_point.h"
#include "core/log.h"
#include "core/style_spec_operators.h"
#include "core/text_case.h"
#include "storage/pats_validation.h"
#include "storage/sqlite_db.h"

namespace zsm {

namespace {

constexpr const char* kFormatName = "zsm-pipeline style bank";

// Version 1 (documented for sqlite3 users in the README, "Style bank file"). Vectors are float32
// little-endian blobs of style_dim values. Foreign keys tie a speaker's vectors to its row (ON
// DELETE CASCADE), so replacing or removing a speaker takes its vectors with it in one transaction.
constexpr const char* kSchemaV1 = R"sql(
CREATE TABLE IF NOT EXISTS meta (
  key TEXT PRIMARY KEY,
  value TEXT NOT NULL
);
CREATE TABLE IF NOT EXISTS speakers (
  speaker TEXT PRIMARY KEY,
  condition TEXT NOT NULL CHECK (condition IN ('seen', 'unseen')),
  origin TEXT NOT NULL,
  segments INTEGER NOT NULL,
  source_segments INTEGER NOT NULL,
  mean BLOB NOT NULL,
  spread REAL NOT NULL,
  checkpoint_hash TEXT NOT NULL,
  style_modalities TEXT NOT NULL,
  written_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%SZ', 'now'))
);
CREATE TABLE IF NOT EXISTS vectors (
  vector_id INTEGER PRIMARY KEY AUTOINCREMENT,
  speaker TEXT NOT NULL REFERENCES speakers(speaker) ON DELETE CASCADE,
  interval_id TEXT NOT NULL,
  first_frame INTEGER NOT NULL,
  split TEXT NOT NULL,
  checkpoint_hash TEXT NOT NULL,
  style_modalities TEXT NOT NULL,
  vector BLOB NOT NULL,
  UNIQUE (speaker, interval_id, first_frame)
);
CREATE INDEX IF NOT EXISTS vectors_by_segment ON vectors(interval_id, first_frame);
)sql";

void configure(SqliteDb& db, bool writable) {
  db.exec("PRAGMA foreign_keys = ON");
  if (writable) {
    // WAL: readers go on while a writer adds speakers; a killed writer leaves whole transactions.
    db.use_wal();
    db.exec("PRAGMA synchronous = NORMAL");
  }
}

std::string meta_value(const SqliteDb& db, const std::string& key) {
  auto s = db.prepare("SELECT value FROM meta WHERE key = ?");
  s.bind(1, key);
  return s.step() ? s.column_text(0) : std::string();
}

bool has_table(const SqliteDb& db, const char* name) {
  auto s = db.prepare("SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = ?");
  s.bind(1, std::string(name));
  return s.step() && s.column_int(0) == 1;
}

// Refuses what is not a bank of this schema. `creating`: an empty database is fine (it gets the
// schema); otherwise it is "not a style bank".
void check_bank(const SqliteDb& db, const std::string& path, bool creating) {
  const auto version = db.query_int("PRAGMA user_version");
  const auto tables = db.query_int("SELECT count(*) FROM sqlite_master WHERE type = 'table'");
  if (version == 0 && tables == 0) {
    if (creating) return;
    throw InputError(path, "is an empty file, not a style bank; build it with `zsm-pipeline style build`");
  }
  if (!has_table(db, "meta") || meta_value(db, "format") != kFormatName)
    throw InputError(path, "is an SQLite database but not a zsm-pipeline style bank (a catalog?); pass another --bank path");
  if (version != kStyleBankSchemaVersion)
    throw InputError(path, "is a style bank of schema version " + std::to_string(version) + "; this zsm-pipeline reads version " +
                               std::to_string(kStyleBankSchemaVersion) +
                               (version > kStyleBankSchemaVersion ? ": use a newer zsm-pipeline"
                                                                  : ": rebuild it with `zsm-pipeline style build` into a new --bank file"));
}

// What a damaged stored vector says (a bank edited with sqlite3, a disk error): it names the bank
// and the row, and how to mend it.
constexpr const char* kMendBank = ": the bank is damaged (enrol the speaker again: `zsm-pipeline style add --replace`, or `style build`)";

// Throws InputError(path, "WHAT holds N NaN or infinite values ...: the bank is damaged ...") when
// values[0, count) hold any.
void refuse_non_finite(const float* values, std::size_t count, const std::string& path, const std::string& what) {
  std::size_t first = 0;
  if (const std::size_t n = count_non_finite(values, count, &first))
    throw InputError(path, what + " holds " + std::to_string(n) + " NaN or infinite value" + (n == 1 ? "" : "s") + " (the first at " +
                               std::to_string(first) + ")" + kMendBank);
}

// The `dim` floats of a blob; InputError naming what `describe()` says when the blob holds another
// number of them or a NaN or infinity (dim 0: a bank without vectors yet, any length). The
// description is made only for a damaged blob: every vector of a bank is read through here.
template <typename Describe>
std::vector<float> blob_floats(const SqliteStatement& s, int column, std::size_t dim, const std::string& path, Describe describe,
                               bool checked = true) {
  const std::size_t bytes = s.column_bytes(column);
  if (!checked) dim = 0;
  if (dim != 0 && bytes != dim * sizeof(float))
    throw InputError(path, describe() + " has " + std::to_string(bytes) + " bytes, expected " + std::to_string(dim * sizeof(float)) + kMendBank);
  std::vector<float> out(bytes / sizeof(float));
  if (!out.empty()) std::memcpy(out.data(), s.column_blob(column), out.size() * sizeof(float));
  if (checked && count_non_finite(out.data(), out.size()) != 0) refuse_non_finite(out.data(), out.size(), path, describe());
  return out;
}

constexpr const char* kSpeakerColumns = "speaker, condition, origin, segments, mean, spread FROM speakers";

StyleBankSpeaker speaker_row(const SqliteStatement& s, std::size_t dim, const std::string& path, bool checked = true) {
  StyleBankSpeaker out;
  out.speaker = s.column_text(0);
  out.condition = s.column_text(1);
  out.origin = s.column_text(2);
  out.segments = static_cast<std::size_t>(s.column_int(3));
  out.mean = blob_floats(s, 4, dim, path, [&] { return "the mean style of speaker " + out.speaker; }, checked);
  out.spread = s.column_double(5);
  return out;
}

constexpr const char* kVectorColumns = "vector_id, speaker, interval_id, split, first_frame, vector FROM vectors";

StyleBankVector vector_row(const SqliteStatement& s, std::size_t dim, const std::string& path) {
  StyleBankVector out;
  out.vector_id = s.column_int(0);
  out.speaker = s.column_text(1);
  out.interval_id = s.column_text(2);
  out.split = s.column_text(3);
  out.first_frame = static_cast<std::size_t>(s.column_int(4));
  out.values = blob_floats(s, 5, dim, path, [&] { return "vector " + std::to_string(out.vector_id) + " (speaker " + out.speaker + ")"; });
  return out;
}

// A random 128-bit id in hex, made once per bank file.
std::string new_bank_id() {
  std::random_device rd;
  std::string out;
  char buf[9];
  for (int i = 0; i < 4; ++i) {
    std::snprintf(buf, sizeof buf, "%08x", static_cast<unsigned>(rd()));
    out += buf;
  }
  return out;
}

// Inside a write transaction: the bank gets an id when it has none (banks written before ids) and
// its write generation moves on, so that content_stamp() changes.
void count_write(SqliteDb& db) {
  db.prepare("INSERT OR IGNORE INTO meta(key, value) VALUES ('bank_id', ?)").bind(1, new_bank_id()).run();
  db.exec("INSERT INTO meta(key, value) VALUES ('generation', '1') "
          "ON CONFLICT(key) DO UPDATE SET value = CAST(CAST(value AS INTEGER) + 1 AS TEXT)");
}

}  // namespace

void mean_and_spread(const std::vector<const std::vector<float>*>& vectors, std::size_t dim, std::vector<float>& mean,
                     double& spread) {
  mean.clear();
  spread = 0;
  if (vectors.empty()) return;
  std::vector<double> sum(dim, 0.0);
  for (const auto* v : vectors)
    for (std::size_t k = 0; k < dim; ++k) sum[k] += (*v)[k];
  const double n = static_cast<double>(vectors.size());
  mean.resize(dim);
  for (std::size_t k = 0; k < dim; ++k) mean[k] = static_cast<float>(sum[k] / n);
  double sq = 0;
  for (const auto* v : vectors)
    for (std::size_t k = 0; k < dim; ++k) {
      const double d = (*v)[k] - sum[k] / n;
      sq += d * d;
    }
  spread = std::sqrt(sq / n);
}

struct StyleBank::Impl {
  std::string path;
  SqliteDb db;
};

StyleBank::StyleBank(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
StyleBank::StyleBank(StyleBank&&) noexcept = default;
StyleBank& StyleBank::operator=(StyleBank&&) noexcept = default;
StyleBank::~StyleBank() = default;

StyleBank StyleBank::open(const std::string& path) {
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent))
    throw InputError(path, "the folder " + parent.string() + " does not exist; create it first");
  try {
    auto impl = std::make_unique<Impl>(Impl{path, SqliteDb(path, SqliteDb::Mode::kReadWriteCreate, "bank.db")});
    SqliteDb& db = impl->db;
    check_bank(db, path, true);
    configure(db, true);
    if (db.query_int("PRAGMA user_version") == 0) {
      SqliteTransaction tx(db);
      check_bank(db, path, true);  // another process may have created it meanwhile
      if (db.query_int("PRAGMA user_version") == 0) {
        db.exec(kSchemaV1);
        db.exec("PRAGMA user_version = " + std::to_string(kStyleBankSchemaVersion));
        auto set = db.prepare("INSERT OR REPLACE INTO meta(key, value) VALUES (?, ?)");
        set.bind(1, std::string("format")).bind(2, std::string(kFormatName)).run();
        set.bind(1, std::string("schema_version")).bind(2, std::to_string(kStyleBankSchemaVersion)).run();
        set.bind(1, std::string("bank_id")).bind(2, new_bank_id()).run();
      }
      tx.commit();
    }
    return StyleBank(std::move(impl));
  } catch (const InputError&) {
    throw;
  } catch (const Error& e) {
    throw InputError(path, std::string("is not a usable style bank (") + e.what() + ")");
  }
}

StyleBank StyleBank::open_read_only(const std::string& path) {
  if (!std::filesystem::exists(path))
    throw InputError(path, "style bank does not exist; build it with `zsm-pipeline style build --db CATALOG --model MODEL --bank " +
                               path + "` (or enrol a speaker with `style add`)");
  try {
    auto impl = std::make_unique<Impl>(Impl{path, SqliteDb(path, SqliteDb::Mode::kReadOnly, "bank.db")});
    configure(impl->db, false);
    check_bank(impl->db, path, false);
    return StyleBank(std::move(impl));
  } catch (const InputError&) {
    throw;
  } catch (const Error& e) {
    throw InputError(path, std::string("is not a readable style bank (") + e.what() + ")");
  }
}

const std::string& StyleBank::path() const { return impl_->path; }
std::string StyleBank::checkpoint_hash() const { return meta_value(impl_->db, "checkpoint_hash"); }
std::string StyleBank::style_modalities() const { return meta_value(impl_->db, "style_modalities"); }
std::size_t StyleBank::style_dim() const {
  const auto v = meta_value(impl_->db, "style_dim");
  return v.empty() ? 0 : static_cast<std::size_t>(std::stoull(v));
}

void StyleBank::require_model(const std::string& hash, const std::string& modalities) const {
  const std::string have = checkpoint_hash();
  if (have.empty()) return;
  if (have != hash)
    throw InputError(impl_->path, "holds the style vectors of checkpoint " + have + ", not of the model given (" + hash +
                                      "); vectors of two models never mix: pass the bank's model, or build a bank for this "
                                      "model with `zsm-pipeline style build --bank NEW_FILE`");
  const std::string have_modalities = style_modalities();
  if (have_modalities != modalities)
    throw InputError(impl_->path, "holds styles from " + have_modalities + ", not from " + modalities +
                                      "; use a bank built with this model");
}

std::vector<StyleBankSpeaker> StyleBank::speakers() const {
  auto s = impl_->db.prepare(std::string("SELECT ") + kSpeakerColumns + " ORDER BY speaker");
  std::vector<StyleBankSpeaker> out;
  const std::size_t dim = style_dim();
  while (s.step()) out.push_back(speaker_row(s, dim, impl_->path));
  return out;
}

std::optional<StyleBankSpeaker> StyleBank::speaker(const std::string& name) const {
  auto s = impl_->db.prepare(std::string("SELECT ") + kSpeakerColumns + " WHERE speaker = ?");
  s.bind(1, name);
  if (!s.step()) return std::nullopt;
  return speaker_row(s, style_dim(), impl_->path);
}

std::optional<StyleBankSpeaker> StyleBank::speaker_entry(const std::string& name) const {
  auto s = impl_->db.prepare(std::string("SELECT ") + kSpeakerColumns + " WHERE speaker = ?");
  s.bind(1, name);
  if (!s.step()) return std::nullopt;
  return speaker_row(s, style_dim(), impl_->path, /*checked=*/false);
}

std::optional<StyleBankVector> StyleBank::vector(std::int64_t vector_id) const {
  auto s = impl_->db.prepare(std::string("SELECT ") + kVectorColumns + " WHERE vector_id = ?");
  s.bind(1, vector_id);
  if (!s.step()) return std::nullopt;
  return vector_row(s, style_dim(), impl_->path);
}

std::vector<StyleBankVector> StyleBank::vectors(const std::string& speaker) const {
  auto s = impl_->db.prepare(std::string("SELECT ") + kVectorColumns +
                             (speaker.empty() ? std::string() : std::string(" WHERE speaker = ?")) + " ORDER BY vector_id");
  if (!speaker.empty()) s.bind(1, speaker);
  std::vector<StyleBankVector> out;
  const std::size_t dim = style_dim();
  while (s.step()) out.push_back(vector_row(s, dim, impl_->path));
  return out;
}

std::vector<float> StyleBank::mean_style() const {
  const auto all = speakers();
  std::vector<const std::vector<float>*> means;
  for (const auto& s : all) means.push_back(&s.mean);
  std::vector<float> mean;
  double spread = 0;
  mean_and_spread(means, style_dim(), mean, spread);
  return mean;
}

std::size_t StyleBank::vector_count() const {
  return static_cast<std::size_t>(impl_->db.query_int("SELECT coalesce(sum(segments), 0) FROM speakers"));
}

std::optional<StyleBankVector> StyleBank::segment_vector(const std::string& interval_id, std::size_t first_frame,
                                                         const std::string& speaker) const {
  auto s = impl_->db.prepare(std::string("SELECT ") + kVectorColumns + " WHERE interval_id = ? AND first_frame = ?" +
                             (speaker.empty() ? "" : " AND speaker = ?") + " ORDER BY vector_id");
  s.bind(1, interval_id).bind(2, static_cast<std::int64_t>(first_frame));
  if (!speaker.empty()) s.bind(3, speaker);
  if (!s.step()) return std::nullopt;
  StyleBankVector out = vector_row(s, style_dim(), impl_->path);
  if (s.step())
    throw InputError(impl_->path, "segment " + interval_id + ":" + std::to_string(first_frame) + " is held by speakers " +
                                      out.speaker + " and " + s.column_text(1) + "; pick one with --of " + out.speaker +
                                      " (or --of " + s.column_text(1) + "), or name the vector by its id");
  return out;
}

std::size_t StyleBank::source_segments(const std::string& speaker) const {
  auto s = impl_->db.prepare("SELECT source_segments FROM speakers WHERE speaker = ?");
  s.bind(1, speaker);
  return s.step() ? static_cast<std::size_t>(s.column_int(0)) : 0;
}

StyleBankMatrix StyleBank::matrix() const {
  StyleBankMatrix out;
  // One read transaction: the count and the rows agree even while a writer adds speakers.
  SqliteDb& db = impl_->db;
  db.exec("BEGIN");
  try {
    const std::size_t dim = style_dim();
    const std::size_t n = vector_count();
    out.values.cols = dim;
    out.values.values.reserve(n * dim);
    out.vector_ids.reserve(n);
    out.speaker_of_row.reserve(n);
    auto s = db.prepare("SELECT vector_id, speaker, vector FROM vectors ORDER BY vector_id");
    std::unordered_map<std::string, std::uint32_t> index;
    std::string last;
    std::uint32_t last_index = 0;
    while (s.step()) {
      const std::string_view name = s.column_text_view(1);
      if (out.vector_ids.empty() || name != last) {
        last.assign(name);
        auto [it, added] = index.emplace(last, static_cast<std::uint32_t>(out.speaker_names.size()));
        if (added) out.speaker_names.push_back(last);
        last_index = it->second;
      }
      const std::size_t bytes = s.column_bytes(2);
      if (bytes != dim * sizeof(float))
        throw InputError(impl_->path, "vector " + std::to_string(s.column_int(0)) + " has " + std::to_string(bytes) +
                                          " bytes, expected " + std::to_string(dim * sizeof(float)) + ": the bank is damaged");
      const auto* blob = static_cast<const float*>(s.column_blob(2));
      out.values.values.insert(out.values.values.end(), blob, blob + dim);
      const float* row = out.values.values.data() + out.values.values.size() - dim;
      if (count_non_finite(row, dim) != 0)  // the message is made only for a damaged row
        refuse_non_finite(row, dim, impl_->path, "vector " + std::to_string(s.column_int(0)) + " (speaker " + last + ")");
      out.vector_ids.push_back(s.column_int(0));
      out.speaker_of_row.push_back(last_index);
    }
    out.values.rows = out.vector_ids.size();
    out.stamp = content_stamp();
  } catch (...) {
    db.exec("COMMIT");
    throw;
  }
  db.exec("COMMIT");
  return out;
}

std::string StyleBank::content_stamp() const {
  // One statement: one snapshot of the bank.
  auto s = impl_->db.prepare(
      "SELECT (SELECT value FROM meta WHERE key = 'bank_id'), (SELECT coalesce((SELECT value FROM meta WHERE key = "
      "'generation'), '0')), (SELECT count(*) FROM vectors), (SELECT coalesce(max(vector_id), 0) FROM vectors)");
  if (!s.step() || s.column_is_null(0)) return {};
  return s.column_text(0) + "/" + s.column_text(1) + "/" + std::to_string(s.column_int(2)) + "/" +
         std::to_string(s.column_int(3));
}

void StyleBank::put_speakers(const StyleBankModel& model, const std::vector<StyleBankSpeakerRecord>& records) {
  if (model.checkpoint_hash.empty() || model.style_dim == 0) throw Error("style bank: writing without a model");
  // A style spec names speakers as they are (core/style_spec_operators.h).
  for (const auto& r : records)
    if (r.speaker.empty() || holds_style_spec_operator(r.speaker) || r.speaker != trim_whitespace(r.speaker))
      throw InputError(impl_->path, "speaker name \"" + r.speaker +
                                        "\" could not be named in a style spec (--style): it is empty, holds '#', '+' or '*', or "
                                        "starts or ends with a space; rename the speaker in its corpus");
  SqliteDb& db = impl_->db;
  SqliteTransaction tx(db);
  require_model(model.checkpoint_hash, model.style_modalities);  // inside the transaction: no race with another writer
  const std::size_t have_dim = style_dim();
  if (have_dim != 0 && have_dim != model.style_dim)
    throw InputError(impl_->path, "holds vectors of " + std::to_string(have_dim) + " values, not " +
                                      std::to_string(model.style_dim) + ": the bank is damaged");
  count_write(db);
  auto set_meta = db.prepare("INSERT OR REPLACE INTO meta(key, value) VALUES (?, ?)");
  set_meta.bind(1, std::string("checkpoint_hash")).bind(2, model.checkpoint_hash).run();
  set_meta.bind(1, std::string("style_modalities")).bind(2, model.style_modalities).run();
  set_meta.bind(1, std::string("style_dim")).bind(2, std::to_string(model.style_dim)).run();
  auto remove = db.prepare("DELETE FROM speakers WHERE speaker = ?");
  auto add_speaker = db.prepare(
      "INSERT INTO speakers(speaker, condition, origin, segments, source_segments, mean, spread, checkpoint_hash, "
      "style_modalities) VALUES (?,?,?,?,?,?,?,?,?)");
  auto add_vector = db.prepare(
      "INSERT INTO vectors(speaker, interval_id, first_frame, split, checkpoint_hash, style_modalities, vector) "
      "VALUES (?,?,?,?,?,?,?)");
  for (const auto& r : records) {
    if (r.speaker.empty()) throw Error("style bank: a speaker without a name");
    if (r.condition != "seen" && r.condition != "unseen")
      throw Error("style bank: condition of " + r.speaker + " is \"" + r.condition + "\", not seen or unseen");
    std::vector<const StyleBankSegmentVector*> ordered;
    ordered.reserve(r.vectors.size());
    for (const auto& v : r.vectors) ordered.push_back(&v);
    std::sort(ordered.begin(), ordered.end(), [](const auto* a, const auto* b) {
      return a->interval_id != b->interval_id ? a->interval_id < b->interval_id : a->first_frame < b->first_frame;
    });
    std::vector<const std::vector<float>*> values;
    for (const auto* vp : ordered) {
      const auto& v = *vp;
      if (v.values.size() != model.style_dim)
        throw Error("style bank: a vector of " + r.speaker + " has " + std::to_string(v.values.size()) + " values, the model's " +
                    std::to_string(model.style_dim));
      values.push_back(&v.values);
    }
    if (values.empty()) throw Error("style bank: speaker " + r.speaker + " has no vectors to write");
    std::vector<float> mean;
    double spread = 0;
    mean_and_spread(values, model.style_dim, mean, spread);
    remove.bind(1, r.speaker).run();
    add_speaker.bind(1, r.speaker)
        .bind(2, r.condition)
        .bind(3, r.origin)
        .bind(4, static_cast<std::int64_t>(r.vectors.size()))
        .bind(5, static_cast<std::int64_t>(r.source_segments))
        .bind_blob(6, mean.data(), mean.size() * sizeof(float))
        .bind(7, spread)
        .bind(8, model.checkpoint_hash)
        .bind(9, model.style_modalities)
        .run();
    for (const auto* vp : ordered) {
      const auto& v = *vp;
      add_vector.bind(1, r.speaker)
          .bind(2, v.interval_id)
          .bind(3, static_cast<std::int64_t>(v.first_frame))
          .bind(4, v.split)
          .bind(5, model.checkpoint_hash)
          .bind(6, model.style_modalities)
          .bind_blob(7, v.values.data(), v.values.size() * sizeof(float))
          .run();
    }
  }
  tx.commit();
  kill_point("style-bank-speakers-committed");
}

bool StyleBank::remove_speaker(const std::string& name) {
  SqliteDb& db = impl_->db;
  SqliteTransaction tx(db);
  const bool removed = speaker_entry(name).has_value();
  count_write(db);
  db.prepare("DELETE FROM speakers WHERE speaker = ?").bind(1, name).run();
  if (db.query_int("SELECT count(*) FROM speakers") == 0)
    db.exec("DELETE FROM meta WHERE key IN ('checkpoint_hash', 'style_modalities', 'style_dim')");
  tx.commit();
  return removed;
}

namespace {


std::string plan_json(const StyleBankBuildRecord& r) {
  nlohmann::json plan = nlohmann::json::object();
  for (const auto& [speaker, p] : r.plan) plan[speaker] = {{"condition", p.condition}, {"source_segments", p.source_segments}};
  return plan.dump();  // strict: the plan is read back, and its names must match the bank's bytes
}

}  // namespace

std::optional<StyleBankBuildRecord> StyleBank::build_record() const {
  const SqliteDb& db = impl_->db;
  const std::string shard = meta_value(db, "build_shard");
  if (shard.empty()) return std::nullopt;
  StyleBankBuildRecord r;
  r.shard = shard;
  r.selection = meta_value(db, "build_selection");
  r.settings = meta_value(db, "build_settings");
  const auto plan = nlohmann::json::parse(meta_value(db, "build_plan"), nullptr, false);
  if (!plan.is_object()) throw InputError(impl_->path, "records a sharded build whose plan (meta build_plan) is not JSON: the bank is damaged");
  try {
    for (const auto& [speaker, p] : plan.items())
      r.plan.emplace_back(speaker, StyleBankShardPlanEntry{p.at("condition").get<std::string>(), p.at("source_segments").get<std::size_t>()});
  } catch (const nlohmann::json::exception& e) {
    throw InputError(impl_->path, std::string("records a sharded build whose plan is damaged (") + e.what() + ")");
  }
  const auto state = nlohmann::json::parse(meta_value(db, "build_state"), nullptr, false);
  if (state.is_object()) {
    r.complete = state.value("complete", false);
    r.segments_failed = state.value("segments_failed", std::size_t{0});
  }
  return r;
}

void StyleBank::begin_sharded_build(const StyleBankBuildRecord& record) {
  SqliteDb& db = impl_->db;
  SqliteTransaction tx(db);
  if (const auto have = build_record()) {
    if (have->shard != record.shard)
      throw InputError(impl_->path, "is shard " + have->shard + " of a sharded style build, not " + record.shard +
                                        "; give each shard its own --bank file");
    if (have->selection != record.selection)
      throw InputError(impl_->path, "is shard " + have->shard + " of a style build of another selection (" + have->settings +
                                        "; now " + record.settings +
                                        "): the catalog or the options changed; rebuild the shards into new --bank files");
  } else if (db.query_int("SELECT count(*) FROM speakers") > 0) {
    throw InputError(impl_->path, "already holds speakers of a whole build or of `style add`; a sharded build writes a bank "
                                  "of its own: pass a new --bank file");
  }
  auto set = db.prepare("INSERT OR REPLACE INTO meta(key, value) VALUES (?, ?)");
  set.bind(1, std::string("build_shard")).bind(2, record.shard).run();
  set.bind(1, std::string("build_selection")).bind(2, record.selection).run();
  set.bind(1, std::string("build_settings")).bind(2, record.settings).run();
  set.bind(1, std::string("build_plan")).bind(2, plan_json(record)).run();
  set.bind(1, std::string("build_state")).bind(2, nlohmann::json{{"complete", false}}.dump()).run();
  tx.commit();
}

void StyleBank::finish_sharded_build(std::size_t segments_failed) {
  SqliteDb& db = impl_->db;
  SqliteTransaction tx(db);
  if (meta_value(db, "build_shard").empty()) throw Error("style bank: finishing a sharded build that was not begun");
  db.prepare("INSERT OR REPLACE INTO meta(key, value) VALUES ('build_state', ?)")
      .bind(1, nlohmann::json{{"complete", true}, {"segments_failed", segments_failed}}.dump())
      .run();
  tx.commit();
}

void warn_if_style_bank_shard(const StyleBank& bank, const std::string& reader) {
  const auto record = bank.build_record();
  if (!record) return;
  log_warn(reader + ": " + bank.path() + " is shard " + record->shard + " of a sharded style build" +
           (record->complete ? "" : " (still incomplete)") +
           ": its speakers hold that shard's segments only, their means are partial; merge the shards with `zsm-pipeline "
           "style merge --out BANK SHARD...`");
}

void StyleBank::require_not_shard(const std::string& doing) const {
  const std::string shard = meta_value(impl_->db, "build_shard");
  if (shard.empty()) return;
  throw InputError(impl_->path, "is shard " + shard + " of a sharded style build (its speakers hold that shard's segments only); " +
                                    doing + " works on whole banks: merge the shards first with `zsm-pipeline style merge --out BANK "
                                    "SHARD...` and use BANK");
}

}  // namespace zsm
