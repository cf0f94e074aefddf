#pragma once
// Change detection for the catalog: a file's stamp (size, mtime, XXH3-128 content hash of its
// bytes), taken in one read whose bytes the caller can go on with, and whether the catalog's stamp
// of an interval (storage/catalog.h, CatalogFileStamp) still holds for it, so a rerun of ingest
// skips the interval instead of reading it again.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "storage/catalog.h"
#include "storage/pats_corpus_listing.h"

namespace zsm {

struct FileStamp {
  std::uint64_t size_bytes = 0;
  std::int64_t mtime_ns = 0;
  std::string content_hash;
  // The file's bytes, read into a buffer each thread keeps and reuses: valid until the same thread
  // stamps the next file.
  std::span<const unsigned char> bytes;
};

// Throws InputError naming the file and the OS's reason: "cannot be read (...)" when it cannot be
// stat'ed, "cannot be opened for reading (...); check its permissions", "read error (...)" (a
// folder, for one), "changed while being read (...); rerun ingest" when fewer bytes come than stat
// said.
FileStamp stamp_file(const std::string& path);

// Whether the catalog's stamp `catalogued` still holds for the file `stamp` of `item`, cut into
// segments at `hop`: the same size, mtime and content hash, the same CSV row (speaker, split, start
// and end time) and the same hop. Not the path: the catalog keeps it relative to the corpus root,
// and the same file in a moved corpus is the same interval (id, speaker and content hash say so).
bool stamp_unchanged(const CatalogFileStamp& catalogued, const PatsWorkItem& item, const FileStamp& stamp,
                     std::size_t hop);

}  // namespace zsm
