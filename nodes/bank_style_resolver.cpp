#include "nodes/bank_style_resolver.h"

#include "core/error.h"
#include "storage/style_bank.h"

namespace zsm {

BankStyleResolver::BankStyleResolver(const StyleBank& bank) : bank_(bank) {
  if (bank_.speakers().empty())
    throw InputError(bank_.path(), "the style bank holds no style (add speakers with `zsm-pipeline style build` or `style add`)");
}

std::vector<float> BankStyleResolver::lookup(const StyleSpecTerm& term) const {
  if (term.is_vector_id) {
    const auto v = bank_.vector(term.vector_id);
    if (!v) throw Error(bank_.path() + ": no style vector #" + std::to_string(term.vector_id) + " in the style bank");
    return v->values;
  }
  const auto s = bank_.speaker(term.speaker);
  if (!s) {
    std::string known;
    for (const auto& k : bank_.speakers()) known += (known.empty() ? "" : ", ") + k.speaker;
    throw Error(bank_.path() + ": no speaker \"" + term.speaker + "\" in the style bank (it holds: " + known +
                "; enrol a new one zero-shot with `zsm-pipeline style add`)");
  }
  return s->mean;
}

std::vector<float> BankStyleResolver::resolve(const std::string& spec_text, double scale) const {
  const StyleSpec spec = parse_style_spec(spec_text);
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<float> style = mix_style(spec, [this](const StyleSpecTerm& t) { return lookup(t); });
  if (scale != 1.0) {
    if (!mean_) mean_ = bank_.mean_style();
    style = scale_style(style, *mean_, scale);
  }
  return style;
}

}  // namespace zsm
