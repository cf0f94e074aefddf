#pragma once
// Flow-graph node "style_bank_writer": StyleBuildVectors -> (nothing). The only node that writes
// the style bank; runs serially. Gathers each speaker's vectors until every segment the plan lists
// for it has arrived (as a vector or as a failure), then writes complete speakers only, several
// per SQLite transaction (about `vectors_per_transaction` vectors each), so a killed run leaves
// whole speakers (rows, mean, spread, count) and a rerun completes the rest.
#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "core/log.h"
#include "nodes/style_build_messages.h"
#include "storage/style_bank.h"

namespace zsm {

struct StyleSpeakerPlan {
  std::string condition;  // seen | unseen
  std::string origin;     // "catalog"
  std::size_t source_segments = 0;
};

struct StyleSpeakerResult {
  std::string speaker, condition;
  std::size_t source_segments = 0;
  std::size_t vectors = 0;          // written
  std::size_t segments_failed = 0;  // could not be read
  std::vector<std::string> problems;
  bool written = false;
};

struct StyleWriteTally {
  std::map<std::string, StyleSpeakerResult> speakers;  // those of the plan
  std::size_t transactions = 0;
  std::size_t vectors_written = 0;
};

class StyleBankWriterNode {
 public:
  static constexpr const char* kName = "style_bank_writer";
  // `bank` and `progress` (may be null) must outlive the node.
  StyleBankWriterNode(StyleBank& bank, StyleBankModel model, std::map<std::string, StyleSpeakerPlan> plan,
                      std::size_t vectors_per_transaction, ProgressBar* progress = nullptr);

  void operator()(StyleBuildVectors vectors);
  // Writes the complete speakers still buffered (call once the graph is done).
  void flush();
  const StyleWriteTally& tally() const { return tally_; }

 private:
  void arrived(const std::string& speaker, std::size_t segments);

  StyleBank& bank_;
  StyleBankModel model_;
  std::map<std::string, StyleSpeakerPlan> plan_;
  std::size_t vectors_per_transaction_;
  ProgressBar* progress_;
  std::map<std::string, StyleBankSpeakerRecord> open_;  // speakers still receiving
  std::map<std::string, std::size_t> arrived_;
  std::vector<StyleBankSpeakerRecord> complete_;        // waiting for the next transaction
  std::size_t complete_vectors_ = 0;
  StyleWriteTally tally_;
};

}  // namespace zsm
