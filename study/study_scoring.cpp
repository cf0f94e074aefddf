#include "study/study_scoring.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "storage/header_csv.h"

namespace zsm {

std::vector<StudyResponse> read_study_responses(const std::string& path, std::vector<std::string>& problems) {
  const HeaderCsv csv = read_header_csv(path, "cannot read the responses file", "empty responses file (expected the study page's export)");
  auto column = [&](std::string_view name) {
    const std::string n(name);
    const int c = csv.column({n.c_str()});
    if (c < 0) throw InputError(path, "no column " + n + " (is this the study page's export?)");
    return c;
  };
  const int participant = column("participant"), session = column("session"), stimulus = column("stimulus");
  std::array<int, kStudyFactors.size()> factor{};
  for (std::size_t f = 0; f < kStudyFactors.size(); ++f) factor[f] = column(kStudyFactors[f].key);
  std::vector<StudyResponse> rows;
  // A page's export always holds the participant's rows: a header alone is a wrong or unsaved file.
  if (csv.records.empty()) problems.push_back(path + ": no answers, only the header (is this the export of a finished session?)");
  for (const CsvRecord& record : csv.records) {
    auto get = [&](int c) { return record.field(c); };
    StudyResponse r;
    r.where = path + ": line " + std::to_string(record.line);
    r.participant = get(participant);
    r.session = get(session);
    r.stimulus = get(stimulus);
    if (r.participant.empty() || r.stimulus.empty()) {
      problems.push_back(r.where + ": no participant or stimulus");
      continue;
    }
    bool bad = false;
    for (std::size_t f = 0; f < kStudyFactors.size(); ++f) {
      const std::string v = get(factor[f]);
      if (v.empty()) continue;
      if (v.size() != 1 || v[0] < '1' || v[0] > '5') {
        problems.push_back(r.where + ": " + std::string(kStudyFactors[f].key) + " \"" + v + "\" is not an answer from 1 to 5");
        bad = true;
        break;
      }
      r.answers[f] = v[0] - '0';
    }
    if (!bad) rows.push_back(std::move(r));
  }
  return rows;
}

int oriented_score(int answer, char model_side) { return model_side == 'B' ? answer : 6 - answer; }

namespace {

using FactorRatings = std::array<std::vector<double>, kStudyFactors.size()>;  // oriented scores per factor

// The figures of a set of stimuli from each included participant's ratings of them (one entry
// per participant; a participant with no rating in the set adds nothing).
StudyConditionScores score_ratings(const std::vector<const FactorRatings*>& people, double level) {
  StudyConditionScores c;
  std::array<std::vector<double>, kStudyFactors.size()> means;  // per participant who rated the factor
  std::vector<std::array<std::optional<double>, kStudyFactors.size()>> rows;
  std::array<std::size_t, kStudyFactors.size()> ratings{};
  for (const FactorRatings* p : people) {
    std::array<std::optional<double>, kStudyFactors.size()> row;
    bool any = false;
    for (std::size_t f = 0; f < kStudyFactors.size(); ++f) {
      const auto& scores = (*p)[f];
      if (scores.empty()) continue;
      double sum = 0;
      for (double v : scores) sum += v;
      row[f] = sum / static_cast<double>(scores.size());
      means[f].push_back(*row[f]);
      ratings[f] += scores.size();
      any = true;
    }
    if (!any) continue;
    ++c.participants;
    rows.push_back(row);
  }
  for (std::size_t f = 0; f < kStudyFactors.size(); ++f) {
    FactorScore fs;
    fs.key = kStudyFactors[f].key;
    fs.name = kStudyFactors[f].name;
    fs.mean = mean_interval(means[f], level);
    fs.vs_neutral = one_sample_t_test(means[f], kStudyNeutralAnswer);
    fs.ratings = ratings[f];
    c.factors.push_back(fs);
  }
  std::vector<double> p;
  for (std::size_t a = 0; a < kStudyFactors.size(); ++a)
    for (std::size_t b = a + 1; b < kStudyFactors.size(); ++b) {
      std::vector<double> x, y;
      for (const auto& row : rows)
        if (row[a] && row[b]) {
          x.push_back(*row[a]);
          y.push_back(*row[b]);
        }
      FactorComparison cmp;
      cmp.a = kStudyFactors[a].key;
      cmp.b = kStudyFactors[b].key;
      cmp.test = paired_t_test(x, y);
      p.push_back(cmp.test.p);
      c.comparisons.push_back(cmp);
    }
  const auto holm = holm_adjust(p);
  for (std::size_t i = 0; i < holm.size(); ++i) c.comparisons[i].p_holm = holm[i];
  return c;
}

}  // namespace

StudyScores score_study(const std::vector<StudyStimulus>& key, const std::vector<StudyResponse>& responses, double level) {
  StudyScores s;
  s.level = level;
  s.responses = responses.size();
  std::map<std::string, const StudyStimulus*> stimuli;
  std::map<std::string, std::size_t> condition_stimuli;  // transfer stimuli per condition
  for (const auto& k : key) {
    stimuli[k.id] = &k;
    if (!k.attention) ++condition_stimuli[k.pair_info.condition];
  }

  struct Participant {
    bool checked = false;
    std::vector<std::string> failed;
    FactorRatings scores;                                // all stimuli
    std::map<std::string, FactorRatings> by_condition;   // each condition's stimuli
    std::set<std::string> answered;
  };
  std::map<std::string, Participant> people;
  for (const auto& r : responses) {
    const auto it = stimuli.find(r.stimulus);
    if (it == stimuli.end()) {
      s.problems.push_back(r.where + ": stimulus " + r.stimulus + " is not in the key (another study's answers?)");
      continue;
    }
    // A key without sessions (its column is optional: 0) checks none.
    if (it->second->session > 0 && !r.session.empty() && r.session != std::to_string(it->second->session)) {
      s.problems.push_back(r.where + ": stimulus " + r.stimulus + " is in session " + std::to_string(it->second->session) +
                           " of the key, not " + r.session + ": left out (another study's answers, or an edited file?)");
      continue;
    }
    Participant& p = people[r.participant];
    if (!p.answered.insert(r.stimulus).second) {
      s.problems.push_back(r.where + ": " + r.participant + " answered " + r.stimulus + " twice: the first answer kept");
      continue;
    }
    if (it->second->attention) {
      // A check left blank (a hand-merged file; the page asks for every answer) is no check passed.
      bool answered = false, neutral = true;
      for (const auto& a : r.answers) {
        answered = answered || a.has_value();
        neutral = neutral && (!a || *a == kStudyNeutralAnswer);
      }
      p.checked = p.checked || answered;
      if (!neutral) p.failed.push_back(r.stimulus);
      continue;
    }
    FactorRatings& in_condition = p.by_condition[it->second->pair_info.condition];
    for (std::size_t f = 0; f < kStudyFactors.size(); ++f)
      if (r.answers[f]) {
        const double score = oriented_score(*r.answers[f], it->second->model_side);
        p.scores[f].push_back(score);
        in_condition[f].push_back(score);
      }
  }

  s.participants = people.size();
  std::vector<const Participant*> included;
  for (const auto& [id, p] : people) {
    if (!p.failed.empty()) {
      ++s.excluded_attention;
      std::string list;
      for (const auto& f : p.failed) {
        if (!list.empty()) list += ", ";
        list += f;
      }
      s.excluded.push_back(id + ": failed the attention check " + list);
      continue;
    }
    if (!p.checked) {
      ++s.excluded_unchecked;
      s.excluded.push_back(id + ": answered no attention check");
      continue;
    }
    if (std::all_of(p.scores.begin(), p.scores.end(), [](const std::vector<double>& v) { return v.empty(); })) {
      ++s.excluded_unrated;
      s.excluded.push_back(id + ": rated no transfer stimulus (answered the attention checks only)");
      continue;
    }
    ++s.included;
    s.responses_used += p.scores[0].size();
    included.push_back(&p);
  }
  std::vector<const FactorRatings*> all;
  for (const Participant* p : included) all.push_back(&p->scores);
  StudyConditionScores overall = score_ratings(all, level);
  s.factors = std::move(overall.factors);
  s.comparisons = std::move(overall.comparisons);

  // Conditions by name, the stimuli without one last; none when no stimulus names one.
  std::vector<std::string> names;
  for (const auto& [name, count] : condition_stimuli)
    if (!name.empty()) names.push_back(name);
  if (!names.empty() && condition_stimuli.count("")) names.push_back("");
  const FactorRatings none;
  for (const auto& name : names) {
    std::vector<const FactorRatings*> ratings;
    for (const Participant* p : included) {
      const auto it = p->by_condition.find(name);
      ratings.push_back(it == p->by_condition.end() ? &none : &it->second);
    }
    StudyConditionScores c = score_ratings(ratings, level);
    c.condition = name;
    c.stimuli = condition_stimuli[name];
    s.conditions.push_back(std::move(c));
  }
  return s;
}

namespace {
// null: a figure the values cannot give (NaN, likert_stats.h).
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
nlohmann::json test_json(const TTest& t) {
  return {{"n", t.n}, {"mean_difference", number(t.mean_difference)}, {"t", number(t.t)}, {"df", number(t.df)}, {"p", number(t.p)}};
}
}  // namespace

namespace {

nlohmann::json factors_json(const std::vector<FactorScore>& factors) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& f : factors)
    j.push_back({{"factor", f.key}, {"name", f.name}, {"n", f.mean.n}, {"mean", number(f.mean.mean)}, {"sd", number(f.mean.sd)},
                 {"ci_low", number(f.mean.low)}, {"ci_high", number(f.mean.high)}, {"ratings", f.ratings}, {"vs_3", test_json(f.vs_neutral)}});
  return j;
}

nlohmann::json comparisons_json(const std::vector<FactorComparison>& comparisons) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& c : comparisons) {
    nlohmann::json t = test_json(c.test);
    t["a"] = c.a;
    t["b"] = c.b;
    t["p_holm"] = number(c.p_holm);
    j.push_back(t);
  }
  return j;
}

// A figure of the text table: printf's `spec`, or "-" when the sample was too small for it (NaN).
std::string cell(const char* spec, double v) {
  if (std::isnan(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, spec, v);
  return buf;
}

void factors_text(std::ostringstream& out, const std::vector<FactorScore>& factors, const std::vector<FactorComparison>& comparisons,
                  const std::string& holm_family) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-20s %4s %6s %18s %8s %10s\n", "factor", "n", "mean", "CI", "ratings", "p (vs 3)");
  out << buf;
  for (const auto& f : factors) {
    std::string ci = "-";
    if (!std::isnan(f.mean.low)) {
      char interval[64];
      std::snprintf(interval, sizeof interval, "[%5.2f, %5.2f]", f.mean.low, f.mean.high);
      ci = interval;
    }
    std::snprintf(buf, sizeof buf, "%-20s %4zu %6s %18s %8zu %10s\n", f.name.c_str(), f.mean.n, cell("%.2f", f.mean.mean).c_str(), ci.c_str(),
                  f.ratings, cell("%.4g", f.vs_neutral.p).c_str());
    out << buf;
  }
  const auto ran = std::count_if(comparisons.begin(), comparisons.end(), [](const FactorComparison& c) { return !std::isnan(c.test.p); });
  out << "paired t-tests between factors (participants' means, Holm over " << holm_family << ran << (ran == 1 ? " test" : " tests");
  if (ran < static_cast<std::ptrdiff_t>(comparisons.size())) out << " that ran; - where none could: fewer than 2 participants rated both factors, or their differences do not vary";
  out << "):\n";
  for (const auto& c : comparisons) {
    std::snprintf(buf, sizeof buf, "  %-19s - %-19s diff %6s  t %8s  df %3s  p %8s  Holm %8s\n", c.a.c_str(), c.b.c_str(),
                  cell("%.3f", c.test.mean_difference).c_str(), cell("%.3f", c.test.t).c_str(), cell("%.0f", c.test.df).c_str(),
                  cell("%.4g", c.test.p).c_str(), cell("%.4g", c.p_holm).c_str());
    out << buf;
  }
}

}  // namespace

nlohmann::json study_scores_json(const StudyScores& s) {
  nlohmann::json conditions = nlohmann::json::array();
  for (const auto& c : s.conditions)
    conditions.push_back({{"condition", c.condition}, {"stimuli", c.stimuli}, {"participants", c.participants},
                          {"factors", factors_json(c.factors)}, {"paired_t_tests", comparisons_json(c.comparisons)}});
  return {{"level", s.level},
          {"participants", {{"total", s.participants}, {"included", s.included}, {"excluded_attention", s.excluded_attention},
                            {"excluded_no_check", s.excluded_unchecked}, {"excluded_no_rating", s.excluded_unrated},
                            {"excluded", s.excluded}}},
          {"responses", s.responses},
          {"factors", factors_json(s.factors)},
          {"paired_t_tests", comparisons_json(s.comparisons)},
          {"conditions", conditions},
          {"problems", s.problems}};
}

std::string study_scores_text(const StudyScores& s) {
  std::ostringstream out;
  out << "participants: " << s.participants << ", included " << s.included << ", excluded " << s.excluded_attention
      << " for a failed attention check, " << s.excluded_unchecked << " for answering none and " << s.excluded_unrated
      << " for rating no transfer stimulus\n";
  for (const auto& e : s.excluded) out << "  excluded " << e << "\n";
  if (s.included == 0) {  // no figures to show: no table of dashes
    out << "no participant left to score\n";
    for (const auto& p : s.problems) out << "problem: " << p << "\n";
    return out.str();
  }
  out << "scores over all stimuli (1..5, higher = the Reference closer to the model, " << static_cast<int>(s.level * 100) << "% CI):\n";
  factors_text(out, s.factors, s.comparisons, "the ");
  for (const auto& c : s.conditions) {
    out << "\ncondition " << (c.condition.empty() ? "(none)" : c.condition) << ": " << c.stimuli << (c.stimuli == 1 ? " stimulus" : " stimuli") << ", rated by " << c.participants
        << " of the included participants\n";
    factors_text(out, c.factors, c.comparisons, "the condition's ");
  }
  for (const auto& p : s.problems) out << "problem: " << p << "\n";
  return out.str();
}

}  // namespace zsm
