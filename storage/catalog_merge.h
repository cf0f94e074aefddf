#pragma once
// `zsm-pipeline catalog merge`: the catalogs of the N shards of one ingest (`ingest --shard I/N`,
// core/work_shard.h) made into one catalog whose content equals a single-process ingest of the
// same corpus with the same settings: the same speakers, intervals (every column), segments (the
// same ids: storage/catalog.h), failures and corpus root.
//
// Refused, with an InputError naming the file, before anything is written:
//   - a file that is not a catalog of this schema, or one written before shards were recorded;
//   - an incomplete shard (its ingest was killed or is still running: ingest_state != complete);
//   - shards of another partition (N differs), another corpus root or corpus listing, or other
//     ingest settings (hop) than the first shard;
//   - a shard given twice (the same I in two files, or the same file twice), a missing shard, an
//     interval present in two shards;
//   - `out` being one of the shards.
// The merged catalog is written beside `out` under a temporary name and renamed over it when
// complete, so a killed merge leaves `out` as it was.
#include <cstddef>
#include <string>
#include <vector>

namespace zsm {

struct CatalogMergeReport {
  std::size_t shards = 0, intervals = 0, segments = 0, failures = 0, speakers = 0;
  std::string corpus_root;
};

CatalogMergeReport merge_catalog_shards(const std::vector<std::string>& shard_paths, const std::string& out_path);

}  // namespace zsm
