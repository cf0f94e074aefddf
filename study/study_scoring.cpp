#include "study/study_scoring.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "storage/intervals_csv.h"

namespace zsm {

std::vector<StudyResponse> read_study_responses(const std::string& path, std::vector<std::string>& problems) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot read the responses file");
  std::string line;
  if (!std::getline(in, line)) throw InputError(path, "empty responses file (expected the study page's export)");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  const auto header = split_csv_line(line);
  auto column = [&](std::string_view name) {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    throw InputError(path, "no column " + std::string(name) + " (is this the study page's export?)");
  };
  const int participant = column("participant"), session = column("session"), stimulus = column("stimulus");
  std::array<int, kStudyFactors.size()> factor{};
  for (std::size_t f = 0; f < kStudyFactors.size(); ++f) factor[f] = column(kStudyFactors[f].key);
  std::vector<StudyResponse> rows;
  std::size_t number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const auto cells = split_csv_line(line);
    auto get = [&](int c) { return static_cast<std::size_t>(c) < cells.size() ? cells[static_cast<std::size_t>(c)] : std::string(); };
    StudyResponse r;
    r.where = path + ": line " + std::to_string(number);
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

StudyScores score_study(const std::vector<StudyStimulus>& key, const std::vector<StudyResponse>& responses, double level) {
  StudyScores s;
  s.level = level;
  s.responses = responses.size();
  std::map<std::string, const StudyStimulus*> stimuli;
  for (const auto& k : key) stimuli[k.id] = &k;

  struct Participant {
    bool checked = false;
    std::vector<std::string> failed;
    std::array<std::vector<double>, kStudyFactors.size()> scores;
    std::set<std::string> answered;
  };
  std::map<std::string, Participant> people;
  for (const auto& r : responses) {
    const auto it = stimuli.find(r.stimulus);
    if (it == stimuli.end()) {
      s.problems.push_back(r.where + ": stimulus " + r.stimulus + " is not in the key (another study's answers?)");
      continue;
    }
    Participant& p = people[r.participant];
    if (!p.answered.insert(r.stimulus).second) {
      s.problems.push_back(r.where + ": " + r.participant + " answered " + r.stimulus + " twice: the first answer kept");
      continue;
    }
    if (it->second->attention) {
      p.checked = true;
      for (const auto& a : r.answers)
        if (a && *a != kStudyNeutralAnswer) {
          p.failed.push_back(r.stimulus);
          break;
        }
      continue;
    }
    for (std::size_t f = 0; f < kStudyFactors.size(); ++f)
      if (r.answers[f]) p.scores[f].push_back(oriented_score(*r.answers[f], it->second->model_side));
  }

  s.participants = people.size();
  std::array<std::vector<double>, kStudyFactors.size()> means;  // per included participant
  std::vector<std::array<std::optional<double>, kStudyFactors.size()>> rows;
  std::array<std::size_t, kStudyFactors.size()> ratings{};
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
    ++s.included;
    std::array<std::optional<double>, kStudyFactors.size()> row;
    for (std::size_t f = 0; f < kStudyFactors.size(); ++f) {
      if (p.scores[f].empty()) continue;
      double sum = 0;
      for (double v : p.scores[f]) sum += v;
      row[f] = sum / static_cast<double>(p.scores[f].size());
      means[f].push_back(*row[f]);
      ratings[f] += p.scores[f].size();
      s.responses_used += f == 0 ? p.scores[f].size() : 0;
    }
    rows.push_back(row);
  }
  for (std::size_t f = 0; f < kStudyFactors.size(); ++f) {
    FactorScore fs;
    fs.key = kStudyFactors[f].key;
    fs.name = kStudyFactors[f].name;
    fs.mean = mean_interval(means[f], level);
    fs.vs_neutral = one_sample_t_test(means[f], kStudyNeutralAnswer);
    fs.ratings = ratings[f];
    s.factors.push_back(fs);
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
      FactorComparison c;
      c.a = kStudyFactors[a].key;
      c.b = kStudyFactors[b].key;
      c.test = paired_t_test(x, y);
      p.push_back(c.test.p);
      s.comparisons.push_back(c);
    }
  const auto holm = holm_adjust(p);
  for (std::size_t i = 0; i < holm.size(); ++i) s.comparisons[i].p_holm = holm[i];
  return s;
}

namespace {
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(v > 0 ? "inf" : "-inf"); }
nlohmann::json test_json(const TTest& t) {
  return {{"n", t.n}, {"mean_difference", t.mean_difference}, {"t", number(t.t)}, {"df", t.df}, {"p", t.p}};
}
}  // namespace

nlohmann::json study_scores_json(const StudyScores& s) {
  nlohmann::json factors = nlohmann::json::array();
  for (const auto& f : s.factors)
    factors.push_back({{"factor", f.key}, {"name", f.name}, {"n", f.mean.n}, {"mean", f.mean.mean}, {"sd", f.mean.sd},
                       {"ci_low", f.mean.low}, {"ci_high", f.mean.high}, {"ratings", f.ratings}, {"vs_3", test_json(f.vs_neutral)}});
  nlohmann::json comparisons = nlohmann::json::array();
  for (const auto& c : s.comparisons) {
    nlohmann::json j = test_json(c.test);
    j["a"] = c.a;
    j["b"] = c.b;
    j["p_holm"] = c.p_holm;
    comparisons.push_back(j);
  }
  return {{"level", s.level},
          {"participants", {{"total", s.participants}, {"included", s.included}, {"excluded_attention", s.excluded_attention},
                            {"excluded_no_check", s.excluded_unchecked}, {"excluded", s.excluded}}},
          {"responses", s.responses},
          {"factors", factors},
          {"paired_t_tests", comparisons},
          {"problems", s.problems}};
}

std::string study_scores_text(const StudyScores& s) {
  std::ostringstream out;
  char buf[256];
  out << "participants: " << s.participants << ", included " << s.included << ", excluded " << s.excluded_attention
      << " for a failed attention check and " << s.excluded_unchecked << " for answering none\n";
  for (const auto& e : s.excluded) out << "  excluded " << e << "\n";
  std::snprintf(buf, sizeof buf, "%-20s %4s %6s %18s %8s %10s\n", "factor", "n", "mean", "CI", "ratings", "p (vs 3)");
  out << "scores (1..5, higher = the Reference closer to the model, " << static_cast<int>(s.level * 100) << "% CI):\n" << buf;
  for (const auto& f : s.factors) {
    std::snprintf(buf, sizeof buf, "%-20s %4zu %6.2f   [%5.2f, %5.2f] %8zu %10.4g\n", f.name.c_str(), f.mean.n, f.mean.mean, f.mean.low,
                  f.mean.high, f.ratings, f.vs_neutral.p);
    out << buf;
  }
  out << "paired t-tests between factors (participants' means):\n";
  for (const auto& c : s.comparisons) {
    std::snprintf(buf, sizeof buf, "  %-19s - %-19s diff %6.3f  t %8.3f  df %3.0f  p %8.4g  Holm %8.4g\n", c.a.c_str(), c.b.c_str(),
                  c.test.mean_difference, c.test.t, c.test.df, c.test.p, c.p_holm);
    out << buf;
  }
  for (const auto& p : s.problems) out << "problem: " << p << "\n";
  return out.str();
}

}  // namespace zsm
