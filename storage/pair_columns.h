#pragma once
// The names a pairs file's header may give its columns, shared by evaluate's PAIRS.csv
// (eval/evaluation_pairs_csv.h), a study's --pairs (study/study_pairs.h) and synthesize --pairs
// (storage/synthesis_pairs_csv.h), all read by storage/pairs_csv.h, so that a file with a header
// written for one command reads in the others. A header that gives one column two of its names is refused (repeated_pair_column): which
// one a command meant is not for the reader to guess.
#include <array>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/text_case.h"
#include "storage/header_csv.h"

namespace zsm {

inline constexpr std::array<std::string_view, 2> kPairSourceColumns{"source_interval", "source"};
inline constexpr std::array<std::string_view, 3> kPairTargetColumns{"target_speaker", "target", "style"};
inline constexpr std::array<std::string_view, 2> kPairReferenceColumns{"reference_interval", "reference"};
inline constexpr std::array<std::string_view, 1> kPairConditionColumns{"condition"};
// synthesize --pairs scales each row's style by it; evaluate and study measure a speaker's own style.
inline constexpr std::array<std::string_view, 1> kPairScaleColumns{"style_scale"};

// A header name is one of these whatever its case (Source_Interval, as spreadsheets write it).
inline bool is_pair_column_name(std::string_view header_name, std::string_view name) {
  return to_lower_ascii(std::string(header_name)) == name;
}

// An interval id as a pairs file gives it: trimmed, and a whole number written as a float by
// pandas ("102000.0") read as the id it is (core/text_case.h).
inline std::string pair_interval_id(const std::string& field) { return whole_number_id(trim_whitespace(field)); }

// The index in `header` of the first of `names` it has; -1 when none.
inline int find_pair_column(const std::vector<std::string>& header, std::span<const std::string_view> names) {
  for (const std::string_view n : names)
    for (std::size_t i = 0; i < header.size(); ++i)
      if (is_pair_column_name(header[i], n)) return static_cast<int>(i);
  return -1;
}

// "the header names the target speaker twice (target_speaker and style); keep one" when `header`
// gives a column two of its names (or one name twice), else empty.
inline std::string repeated_pair_column(const std::vector<std::string>& header) {
  const std::pair<const char*, std::span<const std::string_view>> columns[] = {{"source interval", kPairSourceColumns},
                                                                               {"target speaker", kPairTargetColumns},
                                                                               {"reference interval", kPairReferenceColumns},
                                                                               {"condition", kPairConditionColumns}};
  for (const auto& [what, names] : columns) {
    std::vector<std::string> found;
    for (const auto& h : header)
      for (const std::string_view n : names)
        if (is_pair_column_name(h, n)) found.push_back(h);
    if (found.size() > 1)
      return std::string("the header names the ") + what + " twice (" + found[0] + " and " + found[1] + "); keep one";
  }
  return "";
}

// When `header` is one field holding tabs or semicolons (a TSV, or a spreadsheet saved with ';'),
// "; its fields are separated by tabs: separate them with commas", else empty: said after the
// reader's own complaint about the header.
inline std::string separator_hint(const std::vector<std::string>& header) {
  if (header.size() != 1) return "";
  if (header[0].find('\t') != std::string::npos) return "; its fields are separated by tabs: a pairs file separates them with commas";
  if (header[0].find(';') != std::string::npos) return "; its fields are separated by semicolons: a pairs file separates them with commas";
  return "";
}

// For evaluate and study, which measure transfer to a speaker's own style: empty when a
// style_scale field is empty or 1, else why the row is left out.
inline std::string unscaled_pair_problem(const std::string& style_scale, std::string_view command) {
  const std::string s = trim_whitespace(style_scale);
  if (s.empty()) return "";
  if (const auto scale = parse_finite_double(s); scale && *scale == 1.0) return "";
  return "style_scale \"" + s + "\" is not 1: " + std::string(command) +
         " measures transfer to the target speaker's own style (synthesize --pairs renders scaled styles)";
}

}  // namespace zsm
