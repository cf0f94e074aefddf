#include "storage/word_timings.h"

#include "core/text_case.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "storage/csv_record_reader.h"
#include "storage/intervals_csv.h"

namespace zsm {
namespace {

using nlohmann::json;

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

bool parse_seconds(const std::string& text, double& out) {
  const std::string t = trim_whitespace(text);
  if (t.empty()) return false;
  std::size_t used = 0;
  try {
    out = std::stod(t, &used);
  } catch (...) {
    return false;
  }
  return used == t.size() && std::isfinite(out);
}

// `where[i]`: where words[i] is in the file ("line 7", "utterance 2's w[3]"), for messages;
// `prefix` names the utterance ("" when the file holds one).
void append_utterance(const json& utt, const std::string& prefix, const std::string& path, std::vector<WordTiming>& words,
                      std::vector<std::string>& where) {
  if (!utt.is_object() || !utt.contains("w") || !utt["w"].is_array())
    throw InputError(path, "has no \"w\" word list: not a pocketsphinx alignment (expected {\"w\": [{\"t\", \"b\", \"d\"}]})");
  const json& w = utt["w"];
  for (std::size_t i = 0; i < w.size(); ++i) {
    const json& e = w[i];
    if (!e.is_object() || !e.contains("t") || !e["t"].is_string() || !e.contains("b") || !e["b"].is_number() ||
        !e.contains("d") || !e["d"].is_number())
      throw InputError(path, "w[" + std::to_string(i) + "] lacks a string \"t\" or numeric \"b\" and \"d\"");
    const std::string token = e["t"].get<std::string>();
    if (is_silence_or_filler(token)) continue;
    const double b = e["b"].get<double>(), d = e["d"].get<double>();
    if (!std::isfinite(b) || !std::isfinite(d) || b < 0 || d < 0)
      throw InputError(path, "w[" + std::to_string(i) + "] (\"" + token + "\") has a negative or invalid time");
    words.push_back({strip_pronunciation_variant(token), b, b + d});
    where.push_back(prefix + "w[" + std::to_string(i) + "]");
  }
}

// The words in the file's order must be in time order: word pieces' word_index counts them in that
// order, so sorting them would give a word another word's pieces.
void require_time_order(const std::vector<WordTiming>& words, const std::vector<std::string>& where, const std::string& path) {
  for (std::size_t i = 1; i < words.size(); ++i)
    if (words[i].start < words[i - 1].start) {
      char times[64];
      std::snprintf(times, sizeof times, "%.3f s, before %.3f s", words[i].start, words[i - 1].start);
      throw InputError(path, where[i] + " (\"" + words[i].word + "\") starts at " + times + " for the word before it, " + where[i - 1] +
                                 " (\"" + words[i - 1].word +
                                 "\"): list the words in time order (word pieces' word_index counts them in the file's order)");
    }
}

}  // namespace

std::string strip_pronunciation_variant(const std::string& word) {
  if (word.size() >= 3 && word.back() == ')') {
    const std::size_t open = word.rfind('(');
    if (open != std::string::npos && open > 0 && open + 2 < word.size() &&
        std::all_of(word.begin() + static_cast<std::ptrdiff_t>(open) + 1, word.end() - 1,
                    [](char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }))
      return word.substr(0, open);
  }
  return word;
}

bool is_silence_or_filler(const std::string& word) {
  if (word.empty()) return true;
  const std::string w = to_lower_ascii(strip_pronunciation_variant(word));
  if (w == "<sil>" || w == "<s>" || w == "</s>" || w == "sil") return true;
  if (w.front() == '[' && w.back() == ']') return true;
  if (w.size() >= 4 && w.rfind("++", 0) == 0 && w.compare(w.size() - 2, 2, "++") == 0) return true;
  return false;
}

std::vector<WordTiming> read_pocketsphinx_alignment(const std::string& path) {
  const std::string text = read_text(path);
  std::vector<WordTiming> words;
  std::vector<std::string> where;
  json doc = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!doc.is_discarded()) {
    if (doc.is_array())
      for (std::size_t u = 0; u < doc.size(); ++u)
        append_utterance(doc[u], doc.size() > 1 ? "utterance " + std::to_string(u + 1) + "'s " : std::string(), path, words, where);
    else
      append_utterance(doc, "", path, words, where);
  } else {
    // JSON Lines: one utterance object per line (pocketsphinx 5's output for several utterances).
    std::istringstream lines(text);
    std::string line;
    std::size_t n = 0;
    while (std::getline(lines, line)) {
      ++n;
      if (trim_whitespace(line).empty()) continue;
      json utt = json::parse(line, nullptr, false);
      if (utt.is_discarded())
        throw InputError(path, "line " + std::to_string(n) + " is not valid JSON (expected a pocketsphinx alignment)");
      append_utterance(utt, "line " + std::to_string(n) + "'s ", path, words, where);
    }
  }
  require_time_order(words, where, path);
  return words;
}

std::vector<WordTiming> read_word_timings_csv(const std::string& path) {
  refuse_folder_as_csv(path);
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot be read");
  CsvRecordReader records(in);
  std::string line;
  int c_word = -1, c_start = -1, c_end = -1;
  std::vector<WordTiming> words;
  std::vector<std::string> where;
  while (records.next(line)) {
    const std::size_t line_no = records.line();
    if (trim_whitespace(line).empty()) continue;
    const auto fields = split_csv_line(line);
    if (c_word < 0) {
      for (std::size_t i = 0; i < fields.size(); ++i) {
        const std::string h = to_lower_ascii(trim_whitespace(fields[i]));
        if (h == "word") c_word = static_cast<int>(i);
        if (h == "start") c_start = static_cast<int>(i);
        if (h == "end") c_end = static_cast<int>(i);
      }
      if (c_word < 0 || c_start < 0 || c_end < 0)
        throw InputError(path, "line " + std::to_string(line_no) +
                                   ": the header must name the columns word, start, end (times in seconds)");
      continue;
    }
    const auto need = static_cast<std::size_t>(std::max({c_word, c_start, c_end}));
    if (fields.size() <= need)
      throw InputError(path, "line " + std::to_string(line_no) + ": has " + std::to_string(fields.size()) +
                                 " fields, expected word, start, end");
    WordTiming w;
    w.word = trim_whitespace(fields[static_cast<std::size_t>(c_word)]);
    if (!parse_seconds(fields[static_cast<std::size_t>(c_start)], w.start) ||
        !parse_seconds(fields[static_cast<std::size_t>(c_end)], w.end) || w.start < 0 || w.end < w.start)
      throw InputError(path, "line " + std::to_string(line_no) +
                                 ": start and end must be seconds with 0 <= start <= end");
    if (is_silence_or_filler(w.word)) continue;
    words.push_back(std::move(w));
    where.push_back("line " + std::to_string(line_no));
  }
  if (c_word < 0) throw InputError(path, "is empty: expected a header word,start,end and one row per word");
  require_time_order(words, where, path);
  return words;
}

std::vector<WordTiming> read_word_timings(const std::string& path) {
  const auto dot = path.rfind('.');
  const std::string ext = dot == std::string::npos ? "" : to_lower_ascii(path.substr(dot));
  if (ext == ".json") return read_pocketsphinx_alignment(path);
  if (ext == ".csv") return read_word_timings_csv(path);
  throw InputError(path, "word timings must be a pocketsphinx .json alignment or a .csv with word,start,end");
}

}  // namespace zsm
