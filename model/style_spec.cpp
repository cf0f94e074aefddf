#include "model/style_spec.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <sstream>

#include "core/error.h"

namespace zsm {

namespace {

std::string trim(const std::string& s) {
  std::size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

[[noreturn]] void bad_spec(const std::string& spec, const std::string& problem) {
  throw Error("style spec \"" + spec + "\": " + problem +
              " (expected SPEAKER, #VECTOR_ID or a mix such as A*0.7+B*0.3)");
}

std::string format_number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

std::string StyleSpecTerm::text() const {
  // append, not "lit" + string: GCC 12 -Wrestrict false positive
  std::string t = is_vector_id ? std::string("#").append(std::to_string(vector_id)) : speaker;
  if (weight != 1.0) t.append("*").append(format_number(weight));
  return t;
}

StyleSpec parse_style_spec(const std::string& text) {
  StyleSpec spec;
  spec.text = text;
  if (trim(text).empty()) bad_spec(text, "empty");
  std::size_t begin = 0, index = 0;
  while (begin <= text.size()) {
    std::size_t end = text.find('+', begin);
    if (end == std::string::npos) end = text.size();
    const std::string part = trim(text.substr(begin, end - begin));
    ++index;
    const std::string where = "term " + std::to_string(index);
    if (part.empty()) bad_spec(text, where + " is empty");
    StyleSpecTerm term;
    std::string name = part;
    const std::size_t star = part.find('*');
    if (star != std::string::npos) {
      name = trim(part.substr(0, star));
      const std::string w = trim(part.substr(star + 1));
      double weight = 0;
      const auto [ptr, ec] = std::from_chars(w.data(), w.data() + w.size(), weight);
      if (w.empty() || ec != std::errc() || ptr != w.data() + w.size())
        bad_spec(text, where + " (\"" + part + "\"): weight \"" + w + "\" is not a number");
      if (!(weight > 0) || !std::isfinite(weight)) bad_spec(text, where + " (\"" + part + "\"): weight must be a positive finite number");
      term.weight = weight;
    }
    if (name.empty()) bad_spec(text, where + " (\"" + part + "\") names no speaker or vector");
    if (name[0] == '#') {
      const std::string digits = name.substr(1);
      std::int64_t id = 0;
      const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), id);
      if (digits.empty() || ec != std::errc() || ptr != digits.data() + digits.size() || id < 0)
        bad_spec(text, where + " (\"" + part + "\"): \"" + name + "\" is not a vector id such as #42");
      term.is_vector_id = true;
      term.vector_id = id;
    } else {
      term.speaker = name;
    }
    spec.terms.push_back(std::move(term));
    begin = end + 1;
  }
  return spec;
}

std::vector<float> mix_style(const StyleSpec& spec, const StyleLookup& lookup) {
  if (spec.terms.empty()) bad_spec(spec.text, "no term");
  // Weights relative to the largest, so that their sum cannot overflow (1e308 + 1e308).
  double largest = 0;
  for (const auto& t : spec.terms) largest = std::max(largest, t.weight);
  double total = 0;
  for (const auto& t : spec.terms) total += t.weight / largest;
  std::vector<double> sum;
  for (const auto& t : spec.terms) {
    const std::vector<float> v = lookup(t);
    if (sum.empty()) sum.assign(v.size(), 0.0);
    if (v.size() != sum.size() || v.empty())
      throw Error("style spec \"" + spec.text + "\": " + t.text() + " has " + std::to_string(v.size()) +
                  " values, the first term " + std::to_string(sum.size()));
    for (std::size_t k = 0; k < v.size(); ++k) sum[k] += t.weight / largest / total * v[k];
  }
  return std::vector<float>(sum.begin(), sum.end());
}

std::vector<float> scale_style(const std::vector<float>& style, const std::vector<float>& mean, double scale) {
  if (style.size() != mean.size())
    throw Error("style scale: the style has " + std::to_string(style.size()) + " values, the mean style " +
                std::to_string(mean.size()));
  if (!std::isfinite(scale)) throw Error("style scale " + format_number(scale) + ": give a finite number");
  std::vector<float> out(style.size());
  for (std::size_t k = 0; k < style.size(); ++k) {
    out[k] = static_cast<float>(mean[k] + scale * (static_cast<double>(style[k]) - mean[k]));
    if (!std::isfinite(out[k])) throw Error("style scale " + format_number(scale) + " is too large: the scaled style is no longer finite");
  }
  return out;
}

}  // namespace zsm
