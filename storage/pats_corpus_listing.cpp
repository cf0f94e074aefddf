#include "storage/pats_corpus_listing.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

#include "core/content_hash.h"
#include "core/error.h"
#include "core/hidden_file.h"
#include "core/text_case.h"
#include "storage/intervals_csv.h"
#include "storage/missing_intervals.h"

namespace zsm {
namespace fs = std::filesystem;

namespace {

struct FilesOnDisk {
  std::map<std::pair<std::string, std::string>, std::string> files;  // (speaker, id) -> path
  std::vector<std::pair<std::string, std::string>> shadowed;          // (path not read, path read)
};

// processed/<speaker>/<id>.h5 -> (speaker, id) for every interval file on disk. The extension in
// any case (.H5 from a copy off a case-insensitive disk); where <id>.h5 and <id>.H5 both exist,
// <id>.h5 is read and the other is reported.
FilesOnDisk files_on_disk(const fs::path& root) {
  FilesOnDisk out;
  const fs::path processed = root / "processed";
  std::error_code ec;
  if (!fs::is_directory(processed, ec)) return out;
  for (const auto& speaker_dir : fs::directory_iterator(processed, ec)) {
    if (!speaker_dir.is_directory(ec)) continue;
    const std::string speaker = speaker_dir.path().filename().string();
    if (is_hidden_file_name(speaker)) continue;
    std::vector<fs::path> other_case;
    for (const auto& entry : fs::directory_iterator(speaker_dir.path(), ec)) {
      // *.h5.tmp: a writer's unfinished file. Anything else named *.h5 (even a folder) is an
      // interval file; reading it says what is wrong with it.
      if (is_hidden_file_name(entry.path().filename().string())) continue;  // macOS' ._X.h5 (core/hidden_file.h)
      const std::string ext = entry.path().extension().string();
      if (ext == ".h5") out.files[{speaker, entry.path().stem().string()}] = entry.path().string();
      else if (to_lower_ascii(ext) == ".h5") other_case.push_back(entry.path());
    }
    std::sort(other_case.begin(), other_case.end());
    for (const auto& p : other_case) {
      const auto [it, inserted] = out.files.try_emplace({speaker, p.stem().string()}, p.string());
      if (!inserted) out.shadowed.emplace_back(p.string(), it->second);
    }
  }
  return out;
}

}  // namespace

PatsCorpusListing list_pats_corpus(const std::string& root_text) {
  const fs::path root(root_text);
  const fs::path csv_path = root / kIntervalsCsvName;
  if (!fs::exists(csv_path)) throw InputError(root_text, std::string("has no ") + kIntervalsCsvName + ": not a PATS folder");
  PatsCorpusListing out;

  std::unordered_set<std::string> missing;
  const fs::path missing_path = root / kMissingIntervalsName;
  if (fs::exists(missing_path)) {
    try {
      missing = read_missing_intervals(missing_path.string());
    } catch (const InputError& e) {
      out.failures.push_back({"", "", e.path(), e.problem() + " (no interval is skipped because of it)"});
    }
  }

  FilesOnDisk on_disk = files_on_disk(root);
  auto& files = on_disk.files;
  for (const auto& [ignored, read] : on_disk.shadowed)
    out.failures.push_back({"", "", ignored,
                            "not read: " + fs::path(read).filename().string() +
                                " is the same interval's file under the same name but for the case of its extension; "
                                "remove one"});
  std::set<std::pair<std::string, std::string>> used_files;
  std::unordered_map<std::string, std::size_t> line_of_id;  // id -> CSV line (main CSV)
  std::set<std::string> skipped;

  // Each bad row's failure names the interval and speaker when they read (a bad time or dataset),
  // so that the interval's failure is found by its id, and a shard takes the row it owns.
  // (The main CSV's rows only: a refused row of the transforms CSV may share its id with a good
  // interval of the main one, and a name that is not UTF-8 is not put in a failure's id.)
  const auto bad_rows = [&](const IntervalsCsv& csv, const fs::path& path, bool name_intervals) {
    std::map<std::size_t, const IntervalRow*> refused_at;
    if (name_intervals)
      for (const auto& row : csv.refused_rows)
        if (is_utf8(row.interval_id) && is_utf8(row.speaker)) refused_at[row.line] = &row;
    for (std::size_t i = 0; i < csv.bad_rows.size(); ++i) {
      const std::string& bad = csv.bad_rows[i];
      const std::string after_path = bad.substr(std::min(bad.size(), path.string().size() + 1));  // "<line>: <problem>"
      const auto refused = refused_at.find(csv.bad_row_lines[i]);
      const std::string id = refused != refused_at.end() ? refused->second->interval_id : "";
      const std::string speaker = refused != refused_at.end() ? refused->second->speaker : "";
      out.failures.push_back({id, speaker, path.string(),
                              "line " + after_path + "; fix the row (PATS columns, times like '0 days 00:01:23.456000')"});
    }
  };

  // A file whose row was refused is accounted for by that row's failure, not also a file without one.
  const auto refused_rows_use_their_files = [&](const IntervalsCsv& csv) {
    for (const auto& row : csv.refused_rows)
      if (files.count({row.speaker, row.interval_id})) used_files.insert({row.speaker, row.interval_id});
  };
  // Speaker folders holding a file of each id, for a row whose speaker has none.
  std::multimap<std::string, std::string> speakers_of_id;
  for (const auto& [key, path] : files) speakers_of_id.emplace(key.second, key.first);

  // Files a row under another speaker points to: explained by that row's failure, unless a row of
  // the transforms CSV uses them (checked after it).
  std::set<std::pair<std::string, std::string>> named_elsewhere;

  const IntervalsCsv main_csv = read_intervals_csv(csv_path.string());
  bad_rows(main_csv, csv_path, true);
  refused_rows_use_their_files(main_csv);
  std::set<std::pair<std::string, std::string>> main_keys;
  for (const auto& row : main_csv.rows) {
    const auto key = std::make_pair(row.speaker, row.interval_id);
    main_keys.insert(key);
    if (auto it = line_of_id.find(row.interval_id); it != line_of_id.end()) {
      out.failures.push_back({row.interval_id, row.speaker, csv_path.string(),
                              "interval id listed twice (lines " + std::to_string(it->second) + " and " +
                                  std::to_string(row.line) + "); the second row is ignored, remove one"});
      continue;
    }
    line_of_id[row.interval_id] = row.line;
    if (missing.count(row.interval_id)) {
      skipped.insert(row.interval_id);
      if (files.count(key)) used_files.insert(key);
      continue;
    }
    auto file = files.find(key);
    if (file == files.end()) {
      const auto expected = (root / "processed" / row.speaker / (row.interval_id + ".h5")).string();
      std::string elsewhere;  // the id's files under other speakers' folders
      for (auto [it, end] = speakers_of_id.equal_range(row.interval_id); it != end; ++it) {
        const std::string& there = files.at({it->second, row.interval_id});  // .h5 or .H5, as on disk
        elsewhere += (elsewhere.empty() ? "" : ", ") + ("processed/" + it->second + "/" + fs::path(there).filename().string());
        named_elsewhere.insert({it->second, row.interval_id});
      }
      out.failures.push_back({row.interval_id, row.speaker, expected,
                              "the CSV row (line " + std::to_string(row.line) + ") has no file" +
                                  (elsewhere.empty() ? "; restore the file, or list the id in missing_intervals.h5"
                                                     : " under speaker " + row.speaker + ", but " + elsewhere +
                                                           " exists: move the file, or fix the row's speaker")});
      continue;
    }
    used_files.insert(key);
    out.items.push_back({row.interval_id, row.speaker, row.split, file->second, row.start_time, row.end_time});
  }

  const fs::path transforms_path = root / kTransformsCsvName;
  if (fs::exists(transforms_path)) {
    try {
      const IntervalsCsv transforms = read_intervals_csv(transforms_path.string());
      bad_rows(transforms, transforms_path, false);
      refused_rows_use_their_files(transforms);
      for (const auto& row : transforms.rows) {
        const auto key = std::make_pair(row.speaker, row.interval_id);
        if (main_keys.count(key) || used_files.count(key)) continue;
        auto file = files.find(key);
        if (file == files.end()) {
          ++out.transform_rows_without_file;
          continue;
        }
        used_files.insert(key);
        if (missing.count(row.interval_id)) {
          skipped.insert(row.interval_id);
          continue;
        }
        if (line_of_id.count(row.interval_id)) {
          out.failures.push_back({row.interval_id, row.speaker, file->second,
                                  "interval id is already used by another speaker in " + std::string(kIntervalsCsvName) +
                                      "; ids must be unique, rename the file"});
          continue;
        }
        line_of_id[row.interval_id] = row.line;
        out.items.push_back({row.interval_id, row.speaker, row.split, file->second, row.start_time, row.end_time});
      }
    } catch (const InputError& e) {
      out.failures.push_back({"", "", e.path(), e.problem()});
    }
  }

  used_files.insert(named_elsewhere.begin(), named_elsewhere.end());
  for (const auto& [key, path] : files) {
    if (used_files.count(key)) continue;
    if (missing.count(key.second)) {
      skipped.insert(key.second);
      continue;
    }
    out.failures.push_back({key.second, key.first, path,
                            std::string("the file has no row in ") + kIntervalsCsvName +
                                " (its split and times are unknown); add a row or remove the file"});
  }

  std::sort(out.items.begin(), out.items.end(), [](const PatsWorkItem& a, const PatsWorkItem& b) {
    return std::tie(a.speaker, a.interval_id) < std::tie(b.speaker, b.interval_id);
  });
  out.skipped_ids.assign(skipped.begin(), skipped.end());
  return out;
}

std::string corpus_listing_hash(const PatsCorpusListing& listing, const std::string& root) {
  // One line per fact, sorted; fields separated by a byte no name holds.
  std::vector<std::string> lines;
  const auto line = [](std::initializer_list<std::string> fields) {
    std::string out;
    for (const auto& f : fields) out += f + '\x1f';
    return out;
  };
  for (const auto& it : listing.items)
    lines.push_back(line({"item", it.interval_id, it.speaker, it.split, path_in_corpus(root, it.path),
                          std::to_string(it.start_time), std::to_string(it.end_time)}));
  for (const auto& f : listing.failures)
    lines.push_back(line({"failure", f.interval_id, f.speaker, f.path.empty() ? f.path : path_in_corpus(root, f.path), f.reason}));
  for (const auto& id : listing.skipped_ids) lines.push_back(line({"skipped", id}));
  lines.push_back(line({"transform_rows_without_file", std::to_string(listing.transform_rows_without_file)}));
  std::sort(lines.begin(), lines.end());
  std::string all;
  for (const auto& l : lines) all += l + '\n';
  return hash_bytes(all.data(), all.size());
}

PatsCorpusListing listing_shard(const PatsCorpusListing& listing, const WorkShard& shard, const std::string& root) {
  if (shard.whole()) return listing;
  PatsCorpusListing out;
  for (const auto& it : listing.items)
    if (shard.owns(it.interval_id)) out.items.push_back(it);
  for (const auto& f : listing.failures)
    if (shard.owns(!f.interval_id.empty() ? f.interval_id : path_in_corpus(root, f.path))) out.failures.push_back(f);
  for (const auto& id : listing.skipped_ids)
    if (shard.owns(id)) out.skipped_ids.push_back(id);
  out.transform_rows_without_file = shard.index == 0 ? listing.transform_rows_without_file : 0;
  return out;
}

}  // namespace zsm
