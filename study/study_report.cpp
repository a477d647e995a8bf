#include "study/study_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

#include "core/output_files.hpp"
#include "study/report_format.hpp"

namespace gmaponet::study {

using report_format::fmt;
using report_format::percent;
using report_format::seedsText;

namespace {

const std::vector<int> kPaperNe = {100, 300, 500};

// The paper NE whose numbers sit beside a study NE: the k-th of three study NE reads the paper's
// k-th (the inverse of studyNe); otherwise only an NE the paper used itself has a paper value.
int paperNeOf(int ne, const std::vector<int>& study_ne) {
  if (ne == 0) return 0;
  if (study_ne.size() == kPaperNe.size()) {
    const auto it = std::find(study_ne.begin(), study_ne.end(), ne);
    if (it != study_ne.end()) return kPaperNe[static_cast<std::size_t>(it - study_ne.begin())];
  }
  return ne;
}

bool isPaperTable(const std::string& table) {
  return table == "table1" || table == "table2" || table == "table3";
}

int precisionOf(Metric m) {
  switch (m) {
    case Metric::Nce:
      return 1;
    case Metric::Ar:
    case Metric::Frv:
      return 2;
    default:
      return 3;
  }
}

// The runs of one table cell: rows of the table's environment, observation, algorithm and NE.
std::vector<const RunRow*> cellRuns(const std::vector<RunRow>& runs, const std::string& env,
                                    const std::string& observation, const std::string& algorithm, int ne) {
  std::vector<const RunRow*> cell;
  for (const RunRow& r : runs) {
    if (r.env == env && r.observation == observation && r.algorithm == algorithm && r.ne == ne) cell.push_back(&r);
  }
  return cell;
}

const RunRow* findRun(const std::vector<RunRow>& runs, const std::string& env, const std::string& observation,
                      const std::string& algorithm, int ne, std::uint64_t seed) {
  for (const RunRow& r : runs) {
    if (r.env == env && r.observation == observation && r.algorithm == algorithm && r.ne == ne && r.seed == seed)
      return &r;
  }
  return nullptr;
}

bool applies(const std::string& algorithm, Metric m) {
  return algorithm != kApf || (m != Metric::Nce && m != Metric::Ar);
}

std::string oursCell(const ResultRow& r) {
  const int p = precisionOf(r.metric);
  std::ostringstream o;
  if (r.metric == Metric::Pptc) {
    o << static_cast<int>(std::lround(r.mean * r.runs)) << "/" << r.runs << " [" << fmt(r.ci_low, 2) << ", "
      << fmt(r.ci_high, 2) << "]";
    return o.str();
  }
  if (r.meanIsLowerBound()) {
    o << "≥ " << fmt(r.mean, p) << " (" << r.not_converged << "/" << r.runs << " NE), median ";
    o << (r.median ? fmt(*r.median, p) : "> " + std::to_string(r.ne));
    return o.str();
  }
  o << fmt(r.mean, p);
  if (std::isfinite(r.ci_low)) o << " [" << fmt(r.ci_low, p) << ", " << fmt(r.ci_high, p) << "]";
  if (r.metric == Metric::Nce && r.median) o << ", median " << fmt(*r.median, p);
  return o.str();
}

std::string paperCell(Metric m, const std::optional<double>& v) {
  if (!v) return "—";
  switch (m) {
    case Metric::Pptc:
      return *v > 0.5 ? "✓" : "×";
    case Metric::Nce:
      return fmt(*v, 0);
    default:
      return fmt(*v, 4);
  }
}

std::string metricTitle(Metric m) {
  switch (m) {
    case Metric::Nce:
      return "NCE";
    case Metric::Ar:
      return "AR";
    case Metric::Pptc:
      return "PPTC";
    case Metric::Frv:
      return "FRV";
    case Metric::Oasr:
      return "OASR";
    case Metric::Success:
      return "success";
    case Metric::Spl:
      return "SPL";
  }
  return "?";
}

std::string neList(const std::vector<int>& ne) {
  std::string s;
  for (int v : ne) s += (s.empty() ? "" : "/") + std::to_string(v);
  return s;
}

// The paper's relative difference of one comparison from its own tables: the mean over the
// comparison's NE of (subject − baseline) / |baseline| (the statistic behind the paper's percentages:
// Table 2's NCE of G-MAPONet against PPO gives its −19.14 %). Empty without every number.
std::optional<double> paperEffect(const PaperReference& paper, const Claim& claim, const ClaimComparison& c) {
  if (claim.comparisons.size() == 1 && claim.paper_relative) return claim.paper_relative;
  if (!isPaperTable(claim.table) || c.ne.empty()) return std::nullopt;
  double sum = 0.0;
  for (int ne : c.ne) {
    const auto s = paper.value(claim.table, c.subject, c.subject == kApf ? 0 : ne, claim.metric);
    const auto b = paper.value(claim.table, c.baseline, c.baseline == kApf ? 0 : ne, claim.metric);
    if (!s || !b || *b == 0.0) return std::nullopt;
    sum += (*s - *b) / std::abs(*b);
  }
  return sum / static_cast<double>(c.ne.size());
}

// The fewest runs n in [kMinSeeds, kMaxSeeds] at which the completion rate observed so far, as k = round(rate·n)
// of n, has an exact interval that excludes 1/2 on the side of the rate.
std::optional<int> runsToDecideCompletion(double rate) {
  for (int n = kMinSeeds; n <= kMaxSeeds; ++n) {
    const Proportion p = clopperPearson(static_cast<int>(std::lround(rate * n)), n);
    if (p.ci_low > 0.5 || p.ci_high < 0.5) return n;
  }
  return std::nullopt;
}

ClaimPart compare(const StudySpec& spec, const TableSpec& table, const std::vector<RunRow>& runs, const Claim& claim,
                  const ClaimComparison& c, const PaperReference& paper) {
  ClaimPart part;
  part.paper = paperEffect(paper, claim, c);
  part.size_claimed = claim.comparisons.size() == 1 && claim.paper_relative.has_value();
  part.sd = part.mde = std::nan("");
  std::vector<int> study_ne;
  for (int ne : c.ne) study_ne.push_back(studyNe(ne, spec.ne));
  part.description = c.subject + " vs " + c.baseline + ", NE " + neList(study_ne);
  const std::string env = table.source.describe();
  const std::string obs = rl::toString(spec.observation);
  std::vector<std::vector<double>> subject(study_ne.size());
  std::vector<std::vector<double>> baseline(study_ne.size());
  for (std::uint64_t seed : spec.seeds) {
    std::vector<const RunRow*> s_rows;
    std::vector<const RunRow*> b_rows;
    for (int ne : study_ne) {
      s_rows.push_back(findRun(runs, env, obs, c.subject, c.subject == kApf ? 0 : ne, seed));
      b_rows.push_back(findRun(runs, env, obs, c.baseline, c.baseline == kApf ? 0 : ne, seed));
    }
    const auto missing = [](const std::vector<const RunRow*>& v) {
      return std::any_of(v.begin(), v.end(), [](const RunRow* r) { return r == nullptr; });
    };
    if (missing(s_rows) || missing(b_rows)) continue;
    for (std::size_t k = 0; k < study_ne.size(); ++k) {
      const auto sv = s_rows[k]->value(claim.metric);
      const auto bv = b_rows[k]->value(claim.metric);
      if (!sv || !bv) continue;
      subject[k].push_back(*sv);
      baseline[k].push_back(*bv);
      if (claim.metric == Metric::Nce)
        part.censored += (s_rows[k]->censored() ? 1 : 0) + (b_rows[k]->censored() ? 1 : 0);
    }
  }
  if (subject.front().empty()) return part;  // no pairs: inconclusive
  const PairedComparison pc = comparePaired(subject, baseline);
  part.pairs = pc.pairs;
  part.estimate = pc.relative;
  part.ci_low = pc.ci_low;
  part.ci_high = pc.ci_high;
  part.verdict = verdictFor(pc, claim.lower_is_better);
  part.sd = pc.sd;
  if (!pc.defined()) return part;
  part.equivalence = tost(pc.relative, pc.sd, pc.pairs, equivalenceMargin(claim.metric), kAlpha);
  part.mde = minimumDetectableEffect(pc.sd, pc.pairs, kAlpha, kPower);
  if (part.paper) part.magnitude = magnitudeVerdict(pc.ci_low, pc.ci_high, *part.paper);
  const double target =
      part.paper && *part.paper != 0.0 ? 0.5 * std::abs(*part.paper) : equivalenceMargin(claim.metric);
  part.seeds_needed = pairsNeeded(pc.sd, target, kMinSeeds, kMaxSeeds, kAlpha, kPower);
  return part;
}

ClaimPart completion(const StudySpec& spec, const TableSpec& table, const std::vector<RunRow>& runs,
                     const ClaimCompletion& c) {
  ClaimPart part;
  part.relative = false;
  const int ne = studyNe(c.ne, spec.ne);
  part.description = c.algorithm + (c.completes ? " completes" : " fails") + " at NE " + std::to_string(ne);
  const auto cell = cellRuns(runs, table.source.describe(), rl::toString(spec.observation), c.algorithm, ne);
  if (cell.empty()) return part;
  int done = 0;
  for (const RunRow* r : cell) done += r->pptc ? 1 : 0;
  const Proportion p = clopperPearson(done, static_cast<int>(cell.size()));
  part.pairs = p.trials;
  part.estimate = p.rate;
  part.ci_low = p.ci_low;
  part.ci_high = p.ci_high;
  part.verdict = c.completes ? verdictForPositive(p.ci_low - 0.5, p.ci_high - 0.5)
                             : verdictForPositive(0.5 - p.ci_high, 0.5 - p.ci_low);
  part.seeds_needed = runsToDecideCompletion(p.rate);
  return part;
}

}  // namespace

bool ClaimPart::equivalenceRefutes() const {
  if (!equivalence || !equivalence->equivalent) return false;
  return !paper || std::abs(*paper) > equivalence->margin;
}

bool ClaimPart::settled() const {
  if (verdict != Verdict::Inconclusive) return true;
  if (size_claimed && (magnitude == Magnitude::Smaller || magnitude == Magnitude::Larger)) return true;
  return equivalenceRefutes();
}

double equivalenceMargin(Metric m) {
  switch (m) {
    case Metric::Nce:
    case Metric::Ar:
    case Metric::Frv:
    case Metric::Success:
      return 0.10;
    case Metric::Oasr:
    case Metric::Spl:
      return 0.05;
    case Metric::Pptc:
      return 0.0;
  }
  return 0.0;
}

bool ClaimResult::open() const {
  if (verdict != Verdict::Inconclusive) return false;
  // A claim needs every part: one part whose size or equivalence refutes it closes it.
  const bool refuted = std::any_of(parts.begin(), parts.end(), [](const ClaimPart& p) {
    return (p.size_claimed && p.magnitude == Magnitude::Smaller) || p.equivalenceRefutes();
  });
  return !refuted;
}

std::optional<int> ClaimResult::seedsToClose() const {
  if (!open()) return std::nullopt;
  int most = 0;
  for (const ClaimPart& p : parts) {
    if (p.settled()) continue;
    if (!p.seeds_needed) return std::nullopt;
    most = std::max(most, *p.seeds_needed);
  }
  return most;
}

std::string toString(IntervalKind k) {
  switch (k) {
    case IntervalKind::StudentT:
      return "student-t";
    case IntervalKind::ClopperPearson:
      return "clopper-pearson";
    case IntervalKind::WilsonDesignEffect:
      return "wilson-deff";
  }
  return "?";
}

std::vector<ResultRow> aggregateResults(const StudySpec& spec, const std::vector<RunRow>& runs) {
  const PaperReference& paper = paperReference();
  std::vector<ResultRow> out;
  const std::string obs = rl::toString(spec.observation);
  for (const TableSpec& t : studyTables(spec)) {
    const std::string env = t.source.describe();
    for (const std::string& algo : t.algorithms) {
      const std::vector<int> nes = algo == kApf ? std::vector<int>{0} : t.ne;
      for (int ne : nes) {
        const auto cell = cellRuns(runs, env, obs, algo, ne);
        if (cell.empty()) continue;
        for (Metric m : t.metrics) {
          if (!applies(algo, m)) continue;
          ResultRow r;
          r.table = t.name;
          r.env = env;
          r.observation = obs;
          r.algorithm = algo;
          r.ne = ne;
          r.metric = m;
          r.runs = static_cast<int>(cell.size());
          std::vector<double> values;
          for (const RunRow* run : cell) values.push_back(*run->value(m));
          r.median = median(values);
          if (m == Metric::Nce) {
            std::vector<std::optional<double>> nce;
            for (const RunRow* run : cell) nce.push_back(run->nce ? std::optional<double>(*run->nce) : std::nullopt);
            const CensoredSummary s = summarizeCensored(nce, ne);
            r.not_converged = s.censored;
            r.mean = s.restricted.mean;
            r.ci_low = s.restricted.ci_low;
            r.ci_high = s.exact() ? s.restricted.ci_high : std::nan("");
            r.median = s.median;
          } else if (m == Metric::Pptc) {
            int done = 0;
            for (const RunRow* run : cell) done += run->pptc ? 1 : 0;
            const Proportion p = clopperPearson(done, r.runs);
            r.interval = IntervalKind::ClopperPearson;
            r.mean = p.rate;
            r.ci_low = p.ci_low;
            r.ci_high = p.ci_high;
          } else if (m == Metric::Oasr || m == Metric::Success) {
            // A fraction of evaluation episodes: Wilson over the pooled episodes at the effective
            // sample size of the spread between seeds (never outside [0, 1], unlike Student t).
            std::vector<int> k;
            std::vector<int> n;
            for (const RunRow* run : cell) {
              n.push_back(run->eval_episodes);
              k.push_back(static_cast<int>(std::lround(*run->value(m) * run->eval_episodes)));
            }
            const PooledProportion p = pooledProportion(k, n);
            r.interval = IntervalKind::WilsonDesignEffect;
            r.mean = p.interval.rate;
            r.ci_low = p.interval.ci_low;
            r.ci_high = p.interval.ci_high;
          } else {
            const MeanInterval mi = meanInterval(values);
            r.mean = mi.mean;
            r.ci_low = mi.ci_low;
            r.ci_high = mi.ci_high;
          }
          if (isPaperTable(t.name)) r.paper = paper.value(t.name, algo, paperNeOf(ne, spec.ne), m);
          out.push_back(r);
        }
      }
    }
  }
  return out;
}

std::vector<ClaimResult> evaluateClaims(const StudySpec& spec, const std::vector<RunRow>& runs,
                                        const PaperReference& paper) {
  std::vector<ClaimResult> out;
  for (const TableSpec& table : studyTables(spec)) {
    for (const Claim& claim : paper.claims) {
      if (claim.table != table.name) continue;
      ClaimResult result;
      result.claim = claim;
      for (const ClaimComparison& c : claim.comparisons)
        result.parts.push_back(compare(spec, table, runs, claim, c, paper));
      for (const ClaimCompletion& c : claim.completion) result.parts.push_back(completion(spec, table, runs, c));
      std::vector<Verdict> verdicts;
      for (const ClaimPart& p : result.parts) verdicts.push_back(p.verdict);
      result.verdict = combineVerdicts(verdicts);
      if (claim.paper_relative && result.parts.size() == 1 && result.parts[0].pairs >= 2 &&
          std::isfinite(result.parts[0].ci_low)) {
        result.paper_value_inside =
            result.parts[0].ci_low <= *claim.paper_relative && *claim.paper_relative <= result.parts[0].ci_high;
      }
      int censored = 0;
      for (const ClaimPart& p : result.parts) censored += p.censored;
      if (censored > 0) {
        result.note = std::to_string(censored) +
                      " compared NCE values were censored (the run never converged) and count as NE, so the "
                      "differences involving them are bounds, not measurements";
      }
      out.push_back(result);
    }
  }
  return out;
}

std::string resultsCsv(const std::vector<ResultRow>& rows) {
  std::ostringstream o;
  o.precision(9);
  o << "table,env,observation,algorithm,ne,metric,mean,ci_low,ci_high,median,runs,not_converged,paper,interval\n";
  const auto num = [](double v) {
    std::ostringstream s;
    s.precision(9);
    if (std::isfinite(v)) s << v;
    return s.str();
  };
  for (const ResultRow& r : rows) {
    o << r.table << ',' << r.env << ',' << r.observation << ',' << r.algorithm << ',' << r.ne << ','
      << toString(r.metric) << ',' << (r.meanIsLowerBound() ? ">=" : "") << num(r.mean) << ',' << num(r.ci_low) << ','
      << num(r.ci_high) << ',' << (r.median ? num(*r.median) : ">" + std::to_string(r.ne)) << ',' << r.runs << ','
      << r.not_converged << ',' << (r.paper ? num(*r.paper) : "") << ',' << toString(r.interval) << '\n';
  }
  return o.str();
}

std::string resultsMarkdown(const StudySpec& spec, const std::vector<ResultRow>& rows, const PaperReference& paper) {
  std::ostringstream o;
  o << "# Results: observation `" << rl::toString(spec.observation) << "`, seeds " << seedsText(spec.seeds) << " ("
    << spec.seeds.size() << " runs per cell), NE " << neList(spec.ne) << "\n\n"
    << "Ours: mean [95 % confidence interval over seeds, Student t], except PPTC: runs whose greedy policy of the "
       "NE checkpoint reached the goal [exact Clopper-Pearson 95 % interval], and OASR and success: the fraction of "
       "all evaluation episodes [Wilson 95 % interval at the effective sample size of the spread between seeds, "
       "Student-t critical value; inside [0, 1]]. AR is the mean training task return (without the shaping "
       "term). NCE is censored at NE: a run that "
       "never converged counts as \"NE\", so with such runs the mean is a lower bound (≥, with the count of "
       "runs that did not converge) and the median is \"> NE\" when they are half or more. The paper's numbers "
       "(one run each) are from "
    << paper.citation << " (doi " << paper.doi << "), transcribed in data/paper/g-maponet-2025.json.\n";
  for (const TableSpec& t : studyTables(spec)) {
    o << "\n## " << t.caption << " — " << t.source.describe() << "\n\n";
    const bool with_paper = isPaperTable(t.name);
    o << "| algorithm | NE |";
    for (Metric m : t.metrics)
      o << ' ' << metricTitle(m) << (with_paper ? " (ours) | " + metricTitle(m) + " (paper) |" : " |");
    o << "\n|---|---|";
    for (std::size_t k = 0; k < t.metrics.size() * (with_paper ? 2 : 1); ++k) o << "---|";
    o << '\n';
    for (const std::string& algo : t.algorithms) {
      const std::vector<int> nes = algo == kApf ? std::vector<int>{0} : t.ne;
      for (int ne : nes) {
        std::ostringstream line;
        bool any = false;
        line << "| " << algo << " | " << (ne == 0 ? std::string("—") : std::to_string(ne)) << " |";
        for (Metric m : t.metrics) {
          const auto it = std::find_if(rows.begin(), rows.end(), [&](const ResultRow& r) {
            return r.table == t.name && r.algorithm == algo && r.ne == ne && r.metric == m;
          });
          if (it != rows.end()) any = true;
          line << ' ' << (it != rows.end() ? oursCell(*it) : std::string("—")) << " |";
          if (with_paper) {
            line << ' '
                 << paperCell(m, it != rows.end() ? it->paper : paper.value(t.name, algo, paperNeOf(ne, spec.ne), m))
                 << " |";
          }
        }
        if (any) o << line.str() << '\n';
      }
    }
  }
  return o.str();
}

void writeStudyReport(const StudySpec& spec, const std::vector<RunRow>& runs, const std::filesystem::path& out,
                      const std::string& incomplete) {
  const std::vector<ResultRow> results = aggregateResults(spec, runs);
  const std::string head = incomplete.empty() ? "" : "> **Incomplete:** " + incomplete + "\n\n";
  core::OutputSet files(out);
  files.add("runs.csv", runsCsv(runs));
  files.add("results.csv", resultsCsv(results));
  files.add("results.md", head + resultsMarkdown(spec, results));
  files.add("claims.md", head + claimsMarkdown(spec, evaluateClaims(spec, runs)));
  files.commit();
}

}  // namespace gmaponet::study
