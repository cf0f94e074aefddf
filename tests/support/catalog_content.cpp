#include "tests/support/catalog_content.h"

#include <sstream>

#include "storage/catalog.h"

namespace zsm::testing {

std::string catalog_content(const std::string& db_path) {
  const Catalog c = Catalog::open_read_only(db_path);
  std::ostringstream s;
  s.precision(17);
  s << "corpus_root " << c.meta("corpus_root").value_or("-") << "\nhop " << c.meta("hop").value_or("-") << '\n';
  for (const auto& speaker : c.speakers()) s << "speaker " << speaker << '\n';
  for (const auto& i : c.intervals())
    s << "interval " << i.interval_id << ' ' << i.speaker << ' ' << i.split << ' ' << i.path << ' ' << i.frames << ' '
      << i.covered_frames << ' ' << i.text_frames << ' ' << i.start_time << ' ' << i.end_time << ' ' << i.has_pose
      << i.has_log_mel_400 << i.has_log_mel_512 << i.has_bert << i.has_tokens << ' ' << i.content_hash << ' '
      << i.size_bytes << ' ' << i.mtime_ns << " [" << i.notes << "]\n";
  for (const auto& g : c.segments())
    s << "segment " << g.segment_id << ' ' << g.interval_id << ' ' << g.first_frame << ' ' << g.length << ' '
      << g.text_covered << '\n';
  for (const auto& f : c.failures())
    s << "failure " << f.interval_id << ' ' << f.speaker << ' ' << f.path << ": " << f.reason << '\n';
  return s.str();
}

}  // namespace zsm::testing
