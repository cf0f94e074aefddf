#include "synth/evaluation_pairs.h"

#include "synth/content_random.h"

namespace zsm::synth {

std::vector<EvaluationPair> choose_evaluation_pairs(const std::vector<CorpusIntervalEntry>& intervals,
                                                    const std::vector<SpeakerStyle>& styles, std::uint64_t seed,
                                                    int targets_per_condition) {
  std::vector<EvaluationPair> pairs;
  for (std::size_t i = 0; i < intervals.size(); ++i) {
    const CorpusIntervalEntry& src = intervals[i];
    if (src.split != "test" || styles[static_cast<std::size_t>(src.speaker)].unseen) continue;
    ContentRandom r(derive_seed(seed, i), "eval-pairs");
    for (bool unseen : {false, true}) {
      std::vector<int> candidates;
      for (std::size_t s = 0; s < styles.size(); ++s)
        if (styles[s].unseen == unseen && static_cast<int>(s) != src.speaker) candidates.push_back(static_cast<int>(s));
      for (int k = 0; k < targets_per_condition && !candidates.empty(); ++k) {
        const auto pick = r.below(candidates.size());
        pairs.push_back({i, candidates[pick]});
        candidates.erase(candidates.begin() + static_cast<std::ptrdiff_t>(pick));
      }
    }
  }
  return pairs;
}

std::string counterfactual_file(const std::string& interval_id, const std::string& target_speaker) {
  return "counterfactuals/" + interval_id + "__" + target_speaker + ".h5";
}

}  // namespace zsm::synth
