#pragma once
// The style bank: an SQLite file of its own (WAL), portable without the corpus, holding the style
// vectors (the style encoder's h_style) of one checkpoint: per segment its vector, per speaker the
// mean vector, its spread and the segment count. Every vector names the checkpoint's content hash
// and the style modalities; vectors of two models never mix. A segment is named by its interval id
// and first frame (never by a catalog row id).
//
// CONTRACT (shared by `style`, `synthesize`, `study` and `evaluate`): the declarations below are
// the interface other code is written against. The implementation may add to it, not change it.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace zsm {

inline constexpr int kStyleBankSchemaVersion = 1;

struct StyleBankSpeaker {
  std::string speaker;
  std::string condition;    // "seen" (in the checkpoint's training speakers) or "unseen"
  std::string origin;       // "catalog" (style build) or the folder it was enrolled from (style add)
  std::size_t segments = 0;
  std::vector<float> mean;  // mean of its segment vectors
  double spread = 0;        // RMS distance of its segment vectors to the mean
};

struct StyleBankVector {
  std::int64_t vector_id = 0;  // the bank's row id (stable in this bank file)
  std::string speaker, interval_id, split;
  std::size_t first_frame = 0;
  std::vector<float> values;
};

class StyleBank {
 public:
  // Creates the file when missing. InputError naming the file: not a style bank, another schema.
  static StyleBank open(const std::string& path);
  // InputError when missing ("build it with `zsm-pipeline style build`"), not a bank, other schema.
  static StyleBank open_read_only(const std::string& path);
  StyleBank(StyleBank&&) noexcept;
  StyleBank& operator=(StyleBank&&) noexcept;
  ~StyleBank();

  const std::string& path() const;
  // The checkpoint content hash and style modalities ("text,speech,pose") of the bank's vectors;
  // empty while the bank holds none.
  std::string checkpoint_hash() const;
  std::string style_modalities() const;
  // InputError naming the bank when it was built with another checkpoint (both hashes and what to
  // do: rebuild with `style build`, or pass the bank's model) or other modalities.
  void require_model(const std::string& checkpoint_hash, const std::string& style_modalities) const;

  std::vector<StyleBankSpeaker> speakers() const;  // ordered by name
  std::optional<StyleBankSpeaker> speaker(const std::string& name) const;
  std::optional<StyleBankVector> vector(std::int64_t vector_id) const;
  std::vector<StyleBankVector> vectors(const std::string& speaker = {}) const;  // all when empty
  // Mean of the speakers' mean vectors (the bank's "average style"; the origin of --style-scale).
  std::vector<float> mean_style() const;

 private:
  struct Impl;
  explicit StyleBank(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace zsm
