#pragma once
// PATS text alignment (docs/pats-format.md): word times come from ASR; each word spans from its
// start frame to the next word's start; a word's frames are split evenly over its word pieces
// (remainder to the last piece); each piece's vector (and id) is repeated over its frames.
//
// Frame t covers [t / fps, (t + 1) / fps) s, so a word starting at s seconds starts at frame
// floor(s * fps). The last word spans to the frame holding its end time (ceil(end * fps)), capped
// at the interval's length. Frames no word covers (before the first word, after the last) hold a
// zero vector and token id 0 ([PAD] in bert-base-uncased), as do the frames of a word that has no
// word piece.
#include <cstdint>
#include <string>
#include <vector>

#include "core/array2d.h"
#include "core/word_timing.h"

namespace zsm {

inline constexpr std::int64_t kPaddingTokenId = 0;

// Word pieces of a transcript, in order: piece p has vector vectors.row(p), BERT id token_ids[p]
// and belongs to word word_index[p] (0-based, into the word timings, silences excluded).
struct WordPieces {
  Array2D<float> vectors;              // (P, D), D = 768 for bert-base
  std::vector<std::int64_t> token_ids;  // (P)
  std::vector<std::int64_t> word_index; // (P), non-decreasing
};

struct AlignedText {
  Array2D<float> bert;               // (frames, D)
  std::vector<std::int64_t> tokens;  // (frames)
  std::size_t words_aligned = 0;     // words that got at least one frame
};

// Checks that the pieces fit the words (equal counts P, word_index non-decreasing and below
// words.size()); the message names what does not fit, e.g. "tokens has 12 entries but bert has
// 13 rows". Empty string when consistent.
std::string check_word_pieces(const WordPieces& pieces, std::size_t word_count);

// For pieces check_word_pieces accepts: the first timed word without a piece (its frames would
// have no text while the interval counts as having text), or no piece at all. A tokenizer gives
// every word at least one, so a gap means the pieces and the timings do not belong together.
// Empty when every word has one.
std::string words_without_pieces_problem(const WordPieces& pieces, std::size_t word_count);

// Throws std::invalid_argument when check_word_pieces fails (callers check first and report).
AlignedText align_word_pieces(const std::vector<WordTiming>& words, const WordPieces& pieces, std::size_t frames,
                              double fps);

// First frame of each word and the frame after its last (the PATS start_frame/end_frame), capped
// to [0, frames].
struct WordFrames {
  std::size_t start_frame = 0, end_frame = 0;
};
std::vector<WordFrames> word_frame_spans(const std::vector<WordTiming>& words, std::size_t frames, double fps);

// word_pieces.csv: a header with a column word_index (other columns, e.g. piece, are ignored), one
// row per word piece in order. Throws InputError naming the file and line.
std::vector<std::int64_t> read_word_piece_word_index_csv(const std::string& path);

}  // namespace zsm
