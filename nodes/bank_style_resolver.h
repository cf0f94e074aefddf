#pragma once
// Style specs (model/style_spec.h) resolved against a style bank (storage/style_bank.h): a speaker
// name gives the speaker's mean style, #ID the bank's vector ID; the mix is normalised, then moved
// from the bank's mean style by the scale. Thread-safe (one lock around the bank).
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "model/style_spec.h"

namespace zsm {

class StyleBank;

class BankStyleResolver {
 public:
  // The bank must outlive the resolver. InputError naming the bank when it holds no style.
  explicit BankStyleResolver(const StyleBank& bank);
  // zsm::Error naming the spec and the bank: a bad spec, an unknown speaker (with the bank's
  // speakers), an unknown vector id.
  std::vector<float> resolve(const std::string& spec, double scale) const;

 private:
  std::vector<float> lookup(const StyleSpecTerm& term) const;  // called with the lock held
  const StyleBank& bank_;
  mutable std::mutex mutex_;
  mutable std::optional<std::vector<float>> mean_;
};

}  // namespace zsm
