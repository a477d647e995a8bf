// claims.md: the verdicts of the paper's claims (study/study_report.hpp claimsMarkdown).

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "study/report_format.hpp"
#include "study/study_report.hpp"

namespace gmaponet::study {

using report_format::fmt;
using report_format::percent;
using report_format::seedsText;

namespace {

std::string tableTitle(const std::string& name) {
  if (name == "table1") return "Table 1";
  if (name == "table2") return "Table 2";
  if (name == "table3") return "Table 3";
  if (name == "fig9") return "Figure 9";
  if (name == "fig10") return "Figure 10";
  return name;
}

bool singleRelative(const ClaimResult& c) {
  return c.parts.size() == 1 && c.parts[0].relative;
}

// A claim's measured effect: the relative difference and its interval for a single comparison, else
// how its parts came out.
std::string claimEffect(const ClaimResult& c) {
  if (singleRelative(c)) {
    const ClaimPart& p = c.parts[0];
    if (p.pairs == 0) return "no runs";
    std::string text = percent(p.estimate) + " [" + percent(p.ci_low) + ", " + percent(p.ci_high) + "], " +
                       std::to_string(p.pairs) + " seeds";
    if (p.censored > 0) text += ", " + std::to_string(p.censored) + " censored";
    return text;
  }
  std::map<Verdict, int> n;
  for (const ClaimPart& p : c.parts) ++n[p.verdict];
  return std::to_string(c.parts.size()) +
         (c.parts.empty() || c.parts[0].relative ? " comparisons: " : " statements: ") +
         std::to_string(n[Verdict::Reproduced]) + " hold, " + std::to_string(n[Verdict::Contradicted]) +
         " contradicted, " + std::to_string(n[Verdict::Inconclusive]) + " inconclusive";
}

// The size column: the magnitude verdict of a single comparison against the claim's number, else the
// counts over the parts that have a paper value (read from the paper's tables).
std::string claimSize(const ClaimResult& c) {
  if (singleRelative(c)) return c.parts[0].paper ? toString(c.parts[0].magnitude) : "—";
  std::map<Magnitude, int> n;
  int sized = 0;
  for (const ClaimPart& p : c.parts) {
    if (p.magnitude == Magnitude::Undefined) continue;
    ++n[p.magnitude];
    ++sized;
  }
  if (sized == 0) return "—";
  return "tables: " + std::to_string(n[Magnitude::Consistent]) + " consistent, " +
         std::to_string(n[Magnitude::Smaller]) + " smaller, " + std::to_string(n[Magnitude::Larger]) + " larger";
}

std::string equivalenceText(const Equivalence& e) {
  return std::string(e.equivalent ? "equivalent" : "not shown") + " (±" + fmt(100.0 * e.margin, 0) +
         " %, p = " + fmt(e.p_value, 3) + ")";
}

std::string claimEquivalence(const ClaimResult& c) {
  if (singleRelative(c)) return c.parts[0].equivalence ? equivalenceText(*c.parts[0].equivalence) : "—";
  int tested = 0;
  int shown = 0;
  for (const ClaimPart& p : c.parts) {
    if (!p.equivalence) continue;
    ++tested;
    shown += p.equivalence->equivalent ? 1 : 0;
  }
  if (tested == 0) return "—";
  return std::to_string(shown) + " of " + std::to_string(tested) + " equivalent";
}

std::string claimMde(const ClaimResult& c) {
  double lo = INFINITY;
  double hi = -INFINITY;
  for (const ClaimPart& p : c.parts) {
    if (!p.relative || !std::isfinite(p.mde)) continue;
    lo = std::min(lo, p.mde);
    hi = std::max(hi, p.mde);
  }
  if (!std::isfinite(lo)) return "—";
  const auto pct = [](double v) { return fmt(100.0 * v, 1) + " %"; };
  return lo == hi ? "±" + pct(lo) : "±" + pct(lo) + " – " + pct(hi);
}

std::string seedsCell(const std::optional<int>& n) {
  return n ? std::to_string(*n) : "> " + std::to_string(kMaxSeeds);
}

std::string claimSeeds(const ClaimResult& c) {
  if (!c.open()) return "settled";
  return seedsCell(c.seedsToClose());
}

}  // namespace

std::string claimsMarkdown(const StudySpec& spec, const std::vector<ClaimResult>& claims, const PaperReference& paper) {
  std::ostringstream o;
  o << "# The paper's claims: observation `" << rl::toString(spec.observation) << "`, seeds " << seedsText(spec.seeds)
    << "\n\n"
    << "Each claim of " << paper.citation
    << " is judged by paired comparisons over seeds (the same seed on both sides): the relative difference "
       "(subject − baseline) / |mean baseline| per seed, averaged over the claim's NE, with its 95 % Student-t "
       "interval over seeds. **reproduced**: every comparison's interval lies on the claimed side of zero; "
       "**contradicted**: some interval lies wholly on the other side; **inconclusive**: otherwise. A completion "
       "statement (PPTC) holds when the exact binomial 95 % interval of the completion rate lies above 1/2 "
       "(completes) or below it (fails).\n\n"
    << "**size**: the paper's effect against our 95 % interval, along the claimed direction — **consistent** "
       "(inside), **smaller** (our interval lies wholly short of it, including intervals on the other side of "
       "zero) or **larger** (wholly beyond it); the claim's own percentage, or for claims without one the same "
       "statistic computed from the paper's tables (`tables:`, counts over the comparisons). **equivalence**: "
       "two one-sided paired t tests at α = 0.05 (the 90 % interval inside ± the metric's margin: 10 % for NCE, "
       "AR, FRV and success, 5 % for OASR). **MDE**: the smallest |relative difference| the paired two-sided "
       "t test (α = 0.05) detects with 80 % power at these seeds and the observed spread of the per-seed "
       "differences (exact noncentral t). **seeds**: for an open claim, the seeds (within "
    << kMinSeeds << "–" << kMaxSeeds
    << ") at which every open comparison's MDE is at most half the paper's |effect| (the equivalence margin "
       "where the paper gives none; for a completion statement, the runs at which the observed rate's exact "
       "interval would exclude 1/2); **settled**: the verdict is resolved, or a comparison excludes the "
       "claimed size (smaller), or is equivalent to no effect within a margin below the claimed |effect|.\n";
  std::map<Verdict, int> count;
  for (const ClaimResult& c : claims) ++count[c.verdict];
  int open = 0;
  for (const ClaimResult& c : claims) open += c.open() ? 1 : 0;
  o << "\nSummary: " << count[Verdict::Reproduced] << " reproduced, " << count[Verdict::Contradicted]
    << " contradicted, " << count[Verdict::Inconclusive] << " inconclusive, of " << claims.size() << " claims; " << open
    << " open.\n";
  o << "\n| claim | verdict | ours: effect [95 % CI] | the paper | size | equivalence | MDE (80 %) | seeds |\n"
       "|---|---|---|---|---|---|---|---|\n";
  for (const ClaimResult& c : claims)
    o << "| " << c.claim.id << " | " << toString(c.verdict) << " | " << claimEffect(c) << " | "
      << (c.claim.paper_relative ? percent(*c.claim.paper_relative) : "—") << " | " << claimSize(c) << " | "
      << claimEquivalence(c) << " | " << claimMde(c) << " | " << claimSeeds(c) << " |\n";
  // What it would take: the open claims and the seeds each needs.
  std::optional<int> all = 0;
  std::string listed;
  for (const ClaimResult& c : claims) {
    if (!c.open()) continue;
    const auto n = c.seedsToClose();
    listed += (listed.empty() ? "" : ", ") + c.claim.id + " (" + seedsCell(n) + ")";
    if (!n) continue;  // beyond the range: not counted in the seeds that close the others
    all = std::max(*all, *n);
  }
  o << "\nOpen claims: " << (listed.empty() ? "none" : listed) << ".";
  if (!listed.empty() && *all > 0) {
    o << " Those that " << kMaxSeeds << " seeds can close need " << *all << " seeds, "
      << std::max<int>(0, *all - static_cast<int>(spec.seeds.size())) << " more than these " << spec.seeds.size()
      << ".";
  }
  o << '\n';
  for (const ClaimResult& c : claims) {
    o << "\n## " << c.claim.id << ": " << toString(c.verdict) << "\n\n"
      << "> " << c.claim.text << " (" << tableTitle(c.claim.table) << "; " << c.claim.where << ")\n\n";
    for (const ClaimPart& p : c.parts) {
      o << "- " << p.description << ": ";
      if (p.pairs == 0) {
        o << "no runs to compare";
      } else if (p.relative) {
        o << percent(p.estimate) << " [" << percent(p.ci_low) << ", " << percent(p.ci_high) << "] over " << p.pairs
          << " seeds";
        if (p.censored > 0) o << " (" << p.censored << " censored NCE values)";
      } else {
        o << static_cast<int>(std::lround(p.estimate * p.pairs)) << "/" << p.pairs << " runs completed ["
          << fmt(p.ci_low, 2) << ", " << fmt(p.ci_high, 2) << "]";
      }
      o << " → " << toString(p.verdict);
      if (p.relative && p.pairs > 0) {
        if (p.paper) o << "; paper " << percent(*p.paper) << " → size " << toString(p.magnitude);
        if (p.equivalence) o << "; " << equivalenceText(*p.equivalence);
        o << "; MDE ±" << fmt(100.0 * p.mde, 1) << " %";
      }
      if (p.pairs > 0 && !p.settled()) o << "; open, " << seedsCell(p.seeds_needed) << " seeds";
      o << '\n';
    }
    if (c.claim.paper_relative) {
      o << "- the paper: " << percent(*c.claim.paper_relative);
      if (c.paper_value_inside) o << (*c.paper_value_inside ? " (inside our interval)" : " (outside our interval)");
      o << '\n';
    }
    if (!c.note.empty()) o << "- note: " << c.note << '\n';
  }
  return o.str();
}

}  // namespace gmaponet::study
