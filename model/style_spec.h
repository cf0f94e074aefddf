#pragma once
// Style specs for `synthesize`: which style vector to gesture in, named against a style bank.
//   SPEC  := TERM ('+' TERM)*
//   TERM  := NAME ['*' WEIGHT] | '#' VECTOR_ID ['*' WEIGHT]
// NAME is a speaker in the bank (its mean style), #123 one vector of the bank (one segment's
// style), WEIGHT a positive number (default 1). Spaces around tokens are ignored.
//   oliver                    oliver's style
//   oliver*0.7+seth*0.3       a mix: 0.7 oliver + 0.3 seth
//   #42                       the style of the bank's vector 42
// Mixing: the weights are normalised to sum 1, so a mix is always a convex combination of bank
// styles (oliver*7+seth*3 is the same mix as above; A+B is half and half). Moving beyond the
// bank's styles is --style-scale's job:
// Scaling (as ZeroEGGS scales its style embeddings): style' = mean + S * (style - mean), where mean
// is the bank's mean style (StyleBank::mean_style); S = 1 keeps the style, S = 0 gives the average
// style, S > 1 exaggerates what sets it apart, S < 0 goes the other way.
// Plain functions: the bank is reached only through a lookup callback, so the parser and the mixer
// are tested without one. Errors are zsm::Error with the spec and the position at fault.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace zsm {

struct StyleSpecTerm {
  bool is_vector_id = false;
  std::string speaker;          // when !is_vector_id
  std::int64_t vector_id = 0;   // when is_vector_id
  double weight = 1.0;          // as written (positive)
  std::string text() const;     // "oliver*0.7", "#42"
};

struct StyleSpec {
  std::vector<StyleSpecTerm> terms;
  std::string text;  // the spec as given
};

StyleSpec parse_style_spec(const std::string& text);

// A term's style vector; throws zsm::Error (e.g. "no speaker oliver in the bank") when unknown.
using StyleLookup = std::function<std::vector<float>(const StyleSpecTerm&)>;

// Weighted mean of the terms' vectors, weights normalised to sum 1. zsm::Error when the vectors'
// sizes differ.
std::vector<float> mix_style(const StyleSpec& spec, const StyleLookup& lookup);

// mean + scale * (style - mean). zsm::Error when the sizes differ.
std::vector<float> scale_style(const std::vector<float>& style, const std::vector<float>& mean, double scale);

}  // namespace zsm
