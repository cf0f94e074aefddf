#include "storage/catalog_merge.h"

#include <filesystem>
#include <map>
#include <optional>
#include <unordered_set>

#include "core/error.h"
#include "core/output_over_input.h"
#include "core/work_shard.h"
#include "storage/catalog.h"
#include "storage/sqlite_db.h"

namespace zsm {
namespace {

namespace fs = std::filesystem;

// A catalog's stored path made absolute again (stored paths are relative to the corpus root).
std::string absolute_in(const std::string& root, const std::string& stored) {
  if (stored.empty() || fs::path(stored).is_absolute()) return stored;
  return (fs::path(root) / stored).string();
}

struct Shard {
  std::string path;
  Catalog catalog;
  WorkShard shard;
  CatalogIngestRecord record;
  std::string corpus_root, hop;
};

Shard open_shard(const std::string& path) {
  Catalog catalog = Catalog::open_read_only(path);
  const auto record = catalog.ingest_record();
  if (!record)
    throw InputError(path, "records no shard (written before shards were recorded); re-run `zsm-pipeline ingest ROOT --db " +
                               path + " --shard I/N`");
  if (catalog.meta("ingest_state") != kIngestStateComplete)
    throw InputError(path, "is an incomplete shard: its ingest (shard " + record->shard +
                               ") did not finish, it was killed or is still running; re-run the same `zsm-pipeline ingest "
                               "ROOT --db " + path + " --shard " + record->shard + "`, which completes it");
  WorkShard shard;
  try {
    shard = parse_work_shard(record->shard, {});
  } catch (const Error& e) {
    throw InputError(path, std::string("records a shard that is not I/N (") + e.what() + ")");
  }
  Shard out{path, std::move(catalog), shard, *record, "", ""};
  out.corpus_root = out.catalog.meta("corpus_root").value_or("");
  out.hop = out.catalog.meta("hop").value_or("");
  return out;
}

// Every shard of the same ingest as the first one (corpus, listing, settings), each index once,
// none missing.
void check_shards_belong_together(const std::vector<Shard>& shards) {
  const Shard& first = shards.front();
  const auto differs = [&](const Shard& s, const std::string& what, const std::string& mine, const std::string& theirs) {
    throw InputError(s.path, "is not a shard of the same ingest as " + first.path + ": its " + what + " is " + mine +
                                 ", theirs " + theirs + "; merge only the shards of one `ingest --shard I/N` run");
  };
  std::vector<std::pair<std::string, WorkShard>> partition;
  for (const Shard& s : shards) {
    if (s.corpus_root != first.corpus_root) differs(s, "corpus root", s.corpus_root, first.corpus_root);
    if (s.record.corpus_listing != first.record.corpus_listing)
      differs(s, "corpus listing (the corpus changed between the shards' runs, or is another corpus)",
              s.record.corpus_listing, first.record.corpus_listing);
    if (s.record.ingest_settings != first.record.ingest_settings)
      differs(s, "ingest settings", s.record.ingest_settings, first.record.ingest_settings);
    partition.emplace_back(s.path, s.shard);
  }
  require_whole_partition(partition, "ingest");
}

}  // namespace

namespace {

// The merge replaces `out_path` whole: refused unless it is new or a catalog (of any schema
// version: an earlier merge), so a style bank or any other file given by mistake is kept.
void refuse_out_that_is_no_catalog(const std::string& out_path) {
  std::error_code ec;
  if (fs::is_directory(out_path, ec)) throw InputError(out_path, "is a folder: --out is the merged catalog's file");
  const fs::path parent = fs::absolute(out_path).parent_path();
  if (!fs::is_directory(parent, ec)) throw InputError(out_path, "cannot be written: its folder " + parent.string() + " does not exist");
  if (!fs::exists(out_path, ec) || fs::file_size(out_path, ec) == 0) return;  // new, or made empty (mktemp)
  const auto refuse = [&](const std::string& what) {
    throw InputError(out_path, "exists and is " + what + ", which the merge would replace: choose another --out, or remove the file");
  };
  bool intervals = false, segments = false, vectors = false;
  try {
    const SqliteDb db(out_path, SqliteDb::Mode::kReadOnly);
    const auto has = [&](const char* table) {
      return db.query_int(std::string("SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = '") + table + "'") == 1;
    };
    intervals = has("intervals");
    segments = has("segments");
    vectors = has("vectors");
    if (db.query_int("SELECT count(*) FROM sqlite_master") == 0) return;  // an empty database
  } catch (const Error&) {
    refuse("no SQLite database");
  }
  if (vectors && !intervals) refuse("a style bank");
  if (!intervals || !segments) refuse("an SQLite database but no catalog");
}

}  // namespace

CatalogMergeReport merge_catalog_shards(const std::vector<std::string>& shard_paths, const std::string& out_path) {
  if (shard_paths.empty()) throw Error("catalog merge: no shard catalogs given");
  std::error_code ec;
  for (const auto& p : shard_paths)
    if (same_file(p, out_path)) throw InputError(out_path, "is one of the shards given (" + p + "); choose another --out");
  refuse_out_that_is_no_catalog(out_path);
  std::vector<Shard> shards;
  for (const auto& p : shard_paths) shards.push_back(open_shard(p));
  check_shards_belong_together(shards);

  const Shard& first = shards.front();
  std::size_t hop = 0;
  try {
    hop = static_cast<std::size_t>(std::stoul(first.hop));
  } catch (const std::exception&) {
  }
  if (hop == 0) throw InputError(first.path, "records no segment hop (meta hop = \"" + first.hop + "\"); re-run its ingest");
  // Everything is read before the output is touched.
  CatalogBatch batch;
  std::vector<CatalogFailure> failures;
  std::unordered_set<std::string> ids;
  std::map<std::string, std::string> owner;  // interval id -> shard file
  for (const Shard& s : shards) {
    for (auto& iv : s.catalog.intervals()) {
      const auto [it, inserted] = owner.emplace(iv.interval_id, s.path);
      if (!inserted)
        throw InputError(s.path, "holds interval " + iv.interval_id + ", which " + it->second +
                                     " holds too: these are not shards of one partition");
      iv.path = absolute_in(s.corpus_root, iv.path);
      ids.insert(iv.interval_id);
      batch.intervals.push_back(std::move(iv));
    }
    for (auto& f : s.catalog.failures()) {
      f.path = absolute_in(s.corpus_root, f.path);
      failures.push_back(std::move(f));
    }
  }

  const std::string tmp = out_path + ".merging";
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(tmp + suffix, ec);
  CatalogMergeReport report;
  {
    Catalog out = Catalog::open(tmp);
    out.begin_ingest(first.corpus_root, {"0/1", first.record.corpus_listing, first.record.ingest_settings});
    out.write_batch(batch, hop);
    out.finish_ingest(ids, failures, {{"corpus_root", first.corpus_root}, {"hop", first.hop}});
    // (The root relative to the catalog's folder is the same for the temporary name beside out.)
    report.segments = out.segment_count();
    report.speakers = out.speakers().size();
    report.failures = out.failures().size();
  }
  for (const char* suffix : {"-wal", "-shm"}) fs::remove(out_path + suffix, ec);
  fs::rename(tmp, out_path);
  report.shards = shards.size();
  report.intervals = ids.size();
  report.corpus_root = first.corpus_root;
  return report;
}

}  // namespace zsm
