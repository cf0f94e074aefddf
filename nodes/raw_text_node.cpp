#include "nodes/raw_text_node.h"

#include <exception>

#include "core/error.h"
#include "media/npy.h"
#include "storage/pats_validation.h"
#include "core/pats_interval.h"

namespace zsm {

RawText RawTextNode::operator()(const RawVideoJob& job) const {
  RawText r;
  r.index = job.index;
  try {
    const bool any_piece_file = !job.bert_path.empty() || !job.tokens_path.empty() || !job.word_pieces_path.empty();
    const bool all_piece_files = !job.bert_path.empty() && !job.tokens_path.empty() && !job.word_pieces_path.empty();
    const std::string stem = job.video_path.substr(0, job.video_path.rfind('.'));
    if (any_piece_file && !all_piece_files) {
      std::string missing;
      if (job.bert_path.empty()) missing += " " + stem + ".bert.npy";
      if (job.tokens_path.empty()) missing += " " + stem + ".tokens.npy";
      if (job.word_pieces_path.empty()) missing += " " + stem + ".word_pieces.csv";
      throw InputError(job.video_path, "has word-piece files but lacks" + missing + " (the three go together)");
    }
    if (job.word_timings_path.empty()) {
      if (any_piece_file)
        throw InputError(job.video_path, "has word pieces but no word timings to align them: add " + stem +
                                             ".words.json (pocketsphinx) or " + stem + ".words.csv (word,start,end)");
      r.status = OutcomeStatus::absent_because(kName, "no word timings (" + stem + ".words.json or .words.csv)");
      return r;
    }
    r.words = read_word_timings(job.word_timings_path);
    if (r.words.empty()) {
      if (any_piece_file) throw InputError(job.word_timings_path, "holds no word (only silences and fillers, or nothing) for the word pieces");
      r.status = OutcomeStatus::absent_because(kName, "no word in " + job.word_timings_path);
      return r;
    }
    if (!all_piece_files) {
      r.status = OutcomeStatus::absent_because(kName, "no word pieces (" + stem + ".bert.npy, .tokens.npy, .word_pieces.csv)");
      return r;
    }
    WordPieces p;
    p.vectors = read_npy_float32(job.bert_path);
    std::size_t first = 0;
    if (const std::size_t bad = count_non_finite(p.vectors.values.data(), p.vectors.values.size(), &first))
      throw InputError(job.bert_path, non_finite_problem("the array", bad, first, p.vectors.cols));
    if (p.vectors.cols != static_cast<std::size_t>(kBertDim))
      throw InputError(job.bert_path, "holds " + std::to_string(p.vectors.rows) + " x " + std::to_string(p.vectors.cols) +
                                          " values, expected P x " + std::to_string(kBertDim) +
                                          " (bert-base vectors, one row per word piece; a 1-D array is one column)");
    p.token_ids = read_npy_int64(job.tokens_path);
    p.word_index = read_word_piece_word_index_csv(job.word_pieces_path);
    std::string problem = check_word_pieces(p, r.words.size());
    if (problem.empty()) problem = words_without_pieces_problem(p, r.words.size());
    if (!problem.empty())
      throw InputError(job.word_pieces_path, "does not fit " + job.bert_path + ", " + job.tokens_path + " and " +
                                                 job.word_timings_path + ": " + problem);
    r.pieces = std::move(p);
  } catch (const std::exception& e) {
    r.status = OutcomeStatus::from_exception(kName, e);
  }
  return r;
}

}  // namespace zsm
