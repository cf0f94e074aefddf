#include "text/word_piece_alignment.h"

#include "core/text_case.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include "core/error.h"
#include "storage/csv_record_reader.h"
#include "storage/intervals_csv.h"

namespace zsm {
namespace {

std::size_t frame_of(double seconds, double fps, bool round_up, std::size_t frames) {
  const double f = seconds * fps;
  const double r = round_up ? std::ceil(f - 1e-9) : std::floor(f + 1e-9);
  if (!(r > 0)) return 0;
  return std::min(frames, static_cast<std::size_t>(r));
}

}  // namespace

std::vector<WordFrames> word_frame_spans(const std::vector<WordTiming>& words, std::size_t frames, double fps) {
  std::vector<WordFrames> spans(words.size());
  for (std::size_t w = 0; w < words.size(); ++w) {
    spans[w].start_frame = frame_of(words[w].start, fps, false, frames);
    spans[w].end_frame = w + 1 < words.size() ? frame_of(words[w + 1].start, fps, false, frames)
                                              : frame_of(words[w].end, fps, true, frames);
    spans[w].end_frame = std::max(spans[w].end_frame, spans[w].start_frame);
  }
  return spans;
}

std::string check_word_pieces(const WordPieces& p, std::size_t word_count) {
  const std::size_t P = p.vectors.rows;
  if (p.token_ids.size() != P)
    return "the token ids have " + std::to_string(p.token_ids.size()) + " entries but the vectors have " +
           std::to_string(P) + " rows";
  if (p.word_index.size() != P)
    return "the word-piece word indices have " + std::to_string(p.word_index.size()) +
           " entries but the vectors have " + std::to_string(P) + " rows";
  for (std::size_t k = 0; k < P; ++k) {
    if (p.word_index[k] < 0 || static_cast<std::size_t>(p.word_index[k]) >= word_count)
      return "word piece " + std::to_string(k) + " belongs to word " + std::to_string(p.word_index[k]) +
             " but the word timings have " + std::to_string(word_count) + " words";
    if (k > 0 && p.word_index[k] < p.word_index[k - 1])
      return "word piece " + std::to_string(k) + " goes back from word " + std::to_string(p.word_index[k - 1]) +
             " to word " + std::to_string(p.word_index[k]) + " (pieces must be in transcript order)";
  }
  return "";
}

std::string words_without_pieces_problem(const WordPieces& p, std::size_t word_count) {
  const std::size_t P = p.word_index.size();
  if (P == 0 && word_count > 0) return "it lists no word piece for the " + std::to_string(word_count) + " timed words";
  // In order and in range (check_word_pieces): a jump past a word leaves that word without a piece.
  for (std::size_t k = 0; k < P; ++k) {
    const std::int64_t expected = k == 0 ? 0 : p.word_index[k - 1] + 1;
    if (p.word_index[k] > expected)
      return "word " + std::to_string(expected) + " has no word piece (word piece " + std::to_string(k) + " belongs to word " +
             std::to_string(p.word_index[k]) + "): every timed word has at least one";
  }
  if (P > 0 && static_cast<std::size_t>(p.word_index.back()) + 1 < word_count)
    return "the word pieces end at word " + std::to_string(p.word_index.back()) + " but the word timings have " +
           std::to_string(word_count) + " words: every timed word has at least one piece";
  return "";
}

AlignedText align_word_pieces(const std::vector<WordTiming>& words, const WordPieces& p, std::size_t frames,
                              double fps) {
  const std::string problem = check_word_pieces(p, words.size());
  if (!problem.empty()) throw std::invalid_argument(problem);
  const std::size_t D = p.vectors.cols;
  AlignedText out;
  out.bert = Array2D<float>(frames, D, 0.0f);
  out.tokens.assign(frames, kPaddingTokenId);
  const auto spans = word_frame_spans(words, frames, fps);
  std::size_t k = 0;  // first piece of the current word
  for (std::size_t w = 0; w < words.size(); ++w) {
    std::size_t k_end = k;
    while (k_end < p.word_index.size() && static_cast<std::size_t>(p.word_index[k_end]) == w) ++k_end;
    const std::size_t pieces = k_end - k;
    const std::size_t n = spans[w].end_frame - spans[w].start_frame;
    if (pieces > 0 && n > 0) {
      ++out.words_aligned;
      const std::size_t each = n / pieces;
      std::size_t f = spans[w].start_frame;
      for (std::size_t q = 0; q < pieces; ++q) {
        const std::size_t count = q + 1 == pieces ? n - each * (pieces - 1) : each;
        for (std::size_t u = 0; u < count; ++u, ++f) {
          std::copy(p.vectors.row(k + q), p.vectors.row(k + q) + D, out.bert.row(f));
          out.tokens[f] = p.token_ids[k + q];
        }
      }
    }
    k = k_end;
  }
  return out;
}

std::vector<std::int64_t> read_word_piece_word_index_csv(const std::string& path) {
  refuse_folder_as_csv(path);
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot be read");
  CsvRecordReader records(in);
  std::string line;
  int col = -1;
  std::vector<std::int64_t> out;
  while (records.next(line)) {
    const std::size_t line_no = records.line();
    if (trim_whitespace(line).empty()) continue;
    const auto fields = split_csv_line(line);
    if (col < 0) {
      for (std::size_t i = 0; i < fields.size(); ++i)
        if (trim_whitespace(fields[i]) == "word_index") col = static_cast<int>(i);
      if (col < 0)
        throw InputError(path, "line " + std::to_string(line_no) +
                                   ": the header must name a column word_index (one row per word piece)");
      continue;
    }
    const auto c = static_cast<std::size_t>(col);
    const std::string v = c < fields.size() ? trim_whitespace(fields[c]) : "";
    std::size_t used = 0;
    long long value = -1;
    try {
      value = std::stoll(v, &used);
    } catch (...) {
      used = 0;
    }
    if (v.empty() || used != v.size() || value < 0)
      throw InputError(path, "line " + std::to_string(line_no) + ": word_index \"" + v +
                                 "\" is not a non-negative integer");
    out.push_back(value);
  }
  if (col < 0) throw InputError(path, "is empty: expected a header with word_index and one row per word piece");
  return out;
}

}  // namespace zsm
