#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/builtin_scenarios.hpp"
#include "rl/episode_source.hpp"
#include "study/paper_reference.hpp"
#include "study/study.hpp"
#include "study/study_report.hpp"
#include "study/study_runner.hpp"
#include "tests/test_util.hpp"

namespace gmaponet::study {
namespace {

std::vector<std::string> ids(const std::vector<RunSpec>& runs) {
  std::vector<std::string> out;
  for (const auto& r : runs) out.push_back(r.id());
  return out;
}

StudySpec presets(const std::string& list, const std::string& seeds = "1-2") {
  StudySpec s;
  s.presets = parsePresetList(list);
  s.seeds = parseSeedList(seeds);
  return s;
}

TEST(StudySpec, SeedListsParseAndBadOnesAreRejected) {
  EXPECT_EQ(parseSeedList("1-10").size(), 10u);
  EXPECT_EQ(parseSeedList("3"), (std::vector<std::uint64_t>{3}));
  EXPECT_EQ(parseSeedList("9,1,4,1"), (std::vector<std::uint64_t>{1, 4, 9}));
  EXPECT_EQ(parseSeedList("1-3,8"), (std::vector<std::uint64_t>{1, 2, 3, 8}));
  for (const char* bad : {"", "5-1", "1,,2", "1,", "a", "-3", "1-", "2-x", "0-5000"}) {
    EXPECT_THROW(parseSeedList(bad), std::invalid_argument) << bad;
  }
  EXPECT_EQ(parseNeList("100,300,500"), (std::vector<int>{100, 300, 500}));
  for (const char* bad : {"", "300,100", "0", "100,100", "x"})
    EXPECT_THROW(parseNeList(bad), std::invalid_argument) << bad;
  EXPECT_THROW(parsePresetList("table4"), std::invalid_argument);
  EXPECT_THROW(parsePresetList("table1,table1"), std::invalid_argument);
  EXPECT_THROW(parsePresetList(""), std::invalid_argument);
}

TEST(StudySpec, EachPresetExpandsToTheExpectedRuns) {
  // Table 1: four GRPO variants on paper-flight-coarse, each seed, all checkpoints.
  const auto t1 = expandRuns(presets("table1"));
  EXPECT_EQ(ids(t1), (std::vector<std::string>{
                         "paper-flight-coarse.paper.grpo.s1", "paper-flight-coarse.paper.grpo.s2",
                         "paper-flight-coarse.paper.gat_grpo.s1", "paper-flight-coarse.paper.gat_grpo.s2",
                         "paper-flight-coarse.paper.mha_grpo.s1", "paper-flight-coarse.paper.mha_grpo.s2",
                         "paper-flight-coarse.paper.gmaponet.s1", "paper-flight-coarse.paper.gmaponet.s2"}));
  for (const auto& r : t1) EXPECT_EQ(r.checkpoints, (std::vector<int>{100, 300, 500}));
  // Table 2: GRPO, G-MAPONet and the four baselines.
  EXPECT_EQ(expandRuns(presets("table2")).size(), 12u);
  // Table 3: Table 2's algorithms and APF, which has no checkpoints.
  const auto t3 = expandRuns(presets("table3", "4"));
  EXPECT_EQ(ids(t3),
            (std::vector<std::string>{"paper-flight-coarse.paper.grpo.s4", "paper-flight-coarse.paper.gmaponet.s4",
                                      "paper-flight-coarse.paper.ppo.s4", "paper-flight-coarse.paper.trpo.s4",
                                      "paper-flight-coarse.paper.a3c.s4", "paper-flight-coarse.paper.dqn.s4",
                                      "paper-flight-coarse.paper.apf.s4"}));
  EXPECT_TRUE(t3.back().isApf());
  EXPECT_TRUE(t3.back().checkpoints.empty());
  // Tables 1-3 share their GRPO and G-MAPONet runs: 4 + 4 + 1 algorithms.
  StudySpec all = presets("table1,table2,table3", "1-10");
  EXPECT_EQ(expandRuns(all).size(), 90u);
  const auto list = ids(expandRuns(all));
  EXPECT_EQ(std::set<std::string>(list.begin(), list.end()).size(), list.size());
  // Figures 9 and 10: the six attention variants on the 2D and the 3D map.
  const auto f9 = expandRuns(presets("fig9"));
  ASSERT_EQ(f9.size(), 12u);
  EXPECT_EQ(f9.front().id(), "paper-2d.paper.self_grpo.s1");
  EXPECT_EQ(f9.back().id(), "paper-2d.paper.gmaponet.s2");
  const auto f10 = expandRuns(presets("fig10"));
  EXPECT_EQ(f10.front().source.builtin, "paper-3d");
  // The run list is a deterministic function of the spec; the mode is part of every id.
  all.observation = rl::ObservationMode::Full;
  EXPECT_EQ(ids(expandRuns(all)), ids(expandRuns(all)));
  EXPECT_EQ(expandRuns(all).front().id(), "paper-flight-coarse.full.grpo.s1");
  EXPECT_EQ(expandRuns(all).front().trainerSettings().env.observation.mode, rl::ObservationMode::Full);
}

TEST(StudySpec, InvalidSpecsAreRejected) {
  StudySpec s = presets("table1");
  s.seeds.clear();
  EXPECT_THROW(expandRuns(s), std::invalid_argument);
  s = presets("table1");
  s.ne = {300, 100};
  EXPECT_THROW(expandRuns(s), std::invalid_argument);
  s = presets("table1");
  s.custom_source = rl::EpisodeSource{};
  s.custom_algorithms = {"grpo"};
  EXPECT_THROW(expandRuns(s), std::invalid_argument);  // presets and a custom environment
  StudySpec c;
  c.custom_source = rl::EpisodeSource{};
  c.custom_algorithms = {"grpo", "nope"};
  EXPECT_THROW(expandRuns(c), std::invalid_argument);
}

TEST(PaperReference, TablesReproduceThePercentagesThePaperDerivesFromThem) {
  const PaperReference& p = paperReference();
  const auto v = [&](const char* table, const char* algo, int ne, Metric m) { return *p.value(table, algo, ne, m); };
  // Section 4.1.2: NCE -23.08 %, -22.58 %, -11.76 % against PPO, mean 19.14 %.
  double nce = 0.0;
  double ar = 0.0;
  for (int ne : {100, 300, 500}) {
    nce += (v("table2", "gmaponet", ne, Metric::Nce) - v("table2", "ppo", ne, Metric::Nce)) /
           v("table2", "ppo", ne, Metric::Nce) / 3.0;
    ar += (v("table2", "gmaponet", ne, Metric::Ar) - v("table2", "ppo", ne, Metric::Ar)) /
          v("table2", "ppo", ne, Metric::Ar) / 3.0;
  }
  EXPECT_NEAR(nce, -0.1914, 5e-5);
  EXPECT_NEAR(ar, 0.1620, 5e-5);
  // Section 4.1.1: the ablation's mean NCE reductions against GRPO.
  for (const auto& [algo, paper] :
       std::map<std::string, double>{{"gat_grpo", -0.7996}, {"mha_grpo", -0.7284}, {"gmaponet", -0.8970}}) {
    double r = 0.0;
    for (int ne : {100, 300, 500}) {
      r += (v("table1", algo.c_str(), ne, Metric::Nce) - v("table1", "grpo", ne, Metric::Nce)) /
           v("table1", "grpo", ne, Metric::Nce) / 3.0;
    }
    EXPECT_NEAR(r, paper, 1e-4) << algo;
  }
  // Section 4.2: FRV +8.66 % against APF.
  EXPECT_NEAR(v("table3", "gmaponet", 500, Metric::Frv) / v("table3", "apf", 0, Metric::Frv) - 1.0, 0.0866, 5e-5);
  EXPECT_EQ(v("table2", "trpo", 300, Metric::Pptc), 0.0);
  EXPECT_EQ(v("table2", "gmaponet", 100, Metric::Pptc), 1.0);
  // Every claim names algorithms its table runs, and the claims' paper numbers match the tables'.
  for (const Claim& c : p.claims) {
    StudySpec s;
    s.presets = {parsePreset(c.table)};
    const auto algos = studyTables(s).front().algorithms;
    const auto known = [&](const std::string& a) { return std::find(algos.begin(), algos.end(), a) != algos.end(); };
    for (const auto& k : c.comparisons) EXPECT_TRUE(known(k.subject) && known(k.baseline)) << c.id;
    for (const auto& k : c.completion) EXPECT_TRUE(known(k.algorithm)) << c.id;
  }
  EXPECT_GE(p.claims.size(), 15u);
}

// Rows of a synthetic Table 2 study over seeds 1-10: G-MAPONet converges in 21-30 episodes, PPO in
// 61-70 or never (seed 3 at NE 100), every other algorithm never; all complete the task from NE 300
// on, only G-MAPONet at NE 100.
std::vector<RunRow> syntheticTable2() {
  std::vector<RunRow> rows;
  for (const std::string algo : {"grpo", "gmaponet", "ppo", "trpo", "a3c", "dqn"}) {
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      for (int ne : {100, 300, 500}) {
        RunRow r;
        r.env = "paper-flight-coarse";
        r.observation = "paper";
        r.algorithm = algo;
        r.seed = seed;
        r.ne = ne;
        r.run_id = "x";
        if (algo == "gmaponet") r.nce = 20 + static_cast<int>(seed);
        if (algo == "ppo" && !(seed == 3 && ne == 100)) r.nce = 60 + static_cast<int>(seed);
        r.ar = algo == "gmaponet" ? 1.0 + 0.01 * seed : 0.5 + 0.01 * seed;
        r.pptc = algo == "gmaponet" || ne > 100;
        rows.push_back(r);
      }
    }
  }
  return rows;
}

TEST(StudyReport, AggregatesCensoredNceAsABoundAndJudgesTheClaims) {
  StudySpec spec;
  spec.presets = {Preset::Table2};
  spec.seeds = parseSeedList("1-10");
  const auto rows = syntheticTable2();
  const auto results = aggregateResults(spec, rows);
  const auto cell = [&](const std::string& algo, int ne, Metric m) {
    return *std::find_if(results.begin(), results.end(),
                         [&](const ResultRow& r) { return r.algorithm == algo && r.ne == ne && r.metric == m; });
  };
  const ResultRow ppo = cell("ppo", 100, Metric::Nce);
  EXPECT_EQ(ppo.runs, 10);
  EXPECT_EQ(ppo.not_converged, 1);
  EXPECT_TRUE(ppo.meanIsLowerBound());
  EXPECT_DOUBLE_EQ(ppo.mean, (61 + 62 + 100 + 64 + 65 + 66 + 67 + 68 + 69 + 70) / 10.0);
  EXPECT_TRUE(std::isnan(ppo.ci_high));
  ASSERT_TRUE(ppo.median.has_value());
  EXPECT_DOUBLE_EQ(*ppo.median, 66.5);  // (66 + 67) / 2: both middle runs converged
  EXPECT_EQ(*ppo.paper, 52.0);
  const ResultRow trpo = cell("trpo", 300, Metric::Nce);
  EXPECT_EQ(trpo.not_converged, 10);
  EXPECT_FALSE(trpo.median.has_value());
  EXPECT_EQ(cell("gmaponet", 500, Metric::Pptc).interval, IntervalKind::ClopperPearson);
  EXPECT_EQ(*cell("trpo", 500, Metric::Ar).paper, -15.96);

  const std::string csv = resultsCsv(results);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "table,env,observation,algorithm,ne,metric,mean,ci_low,ci_high,median,runs,not_converged,paper,interval");
  // The censored cells are written as bounds, never as numbers they did not reach.
  EXPECT_NE(csv.find("table2,paper-flight-coarse,paper,ppo,100,nce,>=69.2,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",>300,10,10,300,student-t"), std::string::npos) << csv;
  const std::string md = resultsMarkdown(spec, results);
  EXPECT_NE(md.find("| ppo | 100 | ≥ 69.2 (1/10 NE), median 66.5 | 52 |"), std::string::npos) << md;
  EXPECT_NE(md.find("median > 300"), std::string::npos);

  std::map<std::string, Verdict> verdict;
  for (const auto& c : evaluateClaims(spec, rows)) verdict[c.claim.id] = c.verdict;
  EXPECT_EQ(verdict.at("nce-vs-ppo"), Verdict::Reproduced);
  EXPECT_EQ(verdict.at("ar-vs-ppo"), Verdict::Reproduced);
  EXPECT_EQ(verdict.at("pptc-all-ne"), Verdict::Reproduced);       // 10/10 at every NE: [0.69, 1]
  EXPECT_EQ(verdict.at("pptc-baselines"), Verdict::Contradicted);  // TRPO completes at 300 and 500 here
  EXPECT_EQ(verdict.at("nce-vs-all-rl"), Verdict::Reproduced);
  EXPECT_EQ(verdict.count("frv-vs-apf"), 0u);  // Table 3 was not run
  const std::string claims = claimsMarkdown(spec, evaluateClaims(spec, rows));
  EXPECT_NE(claims.find("## nce-vs-ppo: reproduced"), std::string::npos);
  EXPECT_NE(claims.find("the paper: -19.1 %"), std::string::npos) << claims;
  // The summary table: one row per claim, a single comparison's interval, a multi-part claim's tally.
  EXPECT_NE(
      claims.find("| claim | verdict | ours: effect [95 % CI] | the paper | size | equivalence | MDE (80 %) | seeds |"),
      std::string::npos);
  EXPECT_NE(claims.find("| nce-vs-ppo | reproduced | -"), std::string::npos) << claims;
  EXPECT_NE(claims.find("seeds, 1 censored | -19.1 % | larger |"), std::string::npos) << claims;
  EXPECT_NE(claims.find("| nce-vs-all-rl | reproduced | 5 comparisons: 5 hold, 0 contradicted, 0 inconclusive | —"),
            std::string::npos)
      << claims;
  EXPECT_NE(claims.find("| pptc-baselines | contradicted | 12 statements: "), std::string::npos) << claims;
}

// Table 3 over seeds 1-10 where G-MAPONet's FRV is APF's (0.5 on every seed) times 1 + effect ± noise,
// the noise alternating in sign over the seeds (mean exactly `effect`, sd noise·√(10/9)).
std::vector<RunRow> syntheticFrv(double effect, double noise) {
  std::vector<RunRow> rows;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    for (const std::string algo : {"gmaponet", kApf}) {
      RunRow r;
      r.env = "paper-flight-coarse";
      r.observation = "paper";
      r.algorithm = algo;
      r.trained = algo != kApf;
      r.seed = seed;
      r.ne = r.trained ? 500 : 0;
      r.eval_episodes = 20;
      r.oasr = 1.0;
      const double sign = seed % 2 == 0 ? 1.0 : -1.0;
      r.frv = algo == kApf ? 0.5 : 0.5 * (1.0 + effect + sign * noise);
      rows.push_back(r);
    }
  }
  return rows;
}

// Magnitude, equivalence and power in the claims: frv-vs-apf claims +8.66 %.
TEST(StudyReport, ClaimsGetMagnitudeEquivalenceAndPower) {
  StudySpec spec;
  spec.presets = {Preset::Table3};
  spec.seeds = parseSeedList("1-10");
  const auto frvClaim = [&](double effect, double noise) {
    for (const ClaimResult& c : evaluateClaims(spec, syntheticFrv(effect, noise)))
      if (c.claim.id == "frv-vs-apf") return c;
    ADD_FAILURE() << "no frv-vs-apf claim";
    return ClaimResult{};
  };
  // Inside: +8 % ± 15 %, interval 0.08 ± 2.262 · 0.158 / √10 = [−3.3 %, +19.3 %] holds +8.66 % and 0.
  const ClaimResult inside = frvClaim(0.08, 0.15);
  ASSERT_EQ(inside.parts.size(), 1u);
  const ClaimPart& in = inside.parts[0];
  EXPECT_EQ(inside.verdict, Verdict::Inconclusive);
  EXPECT_EQ(in.magnitude, Magnitude::Consistent);
  ASSERT_TRUE(in.paper.has_value());
  EXPECT_NEAR(*in.paper, 0.0866, 1e-12);
  EXPECT_FALSE(in.equivalence->equivalent);
  EXPECT_NEAR(in.sd, 0.15 * std::sqrt(10.0 / 9.0), 1e-9);
  EXPECT_NEAR(in.mde, minimumDetectableEffect(in.sd, 10), 1e-12);
  EXPECT_TRUE(inside.open());
  // Half of 8.66 % at sd 0.158 needs far more than 30 seeds.
  EXPECT_FALSE(in.seeds_needed.has_value());
  EXPECT_FALSE(inside.seedsToClose().has_value());
  // Outside above: +50 % ± 5 % is reproduced in direction and larger than claimed.
  const ClaimResult above = frvClaim(0.5, 0.05);
  EXPECT_EQ(above.verdict, Verdict::Reproduced);
  EXPECT_EQ(above.parts[0].magnitude, Magnitude::Larger);
  EXPECT_FALSE(above.open());
  // Outside below: +2 % ± 1 % is reproduced in direction ([+1.2 %, +2.8 %] above zero) but smaller.
  const ClaimResult below = frvClaim(0.02, 0.01);
  EXPECT_EQ(below.verdict, Verdict::Reproduced);
  EXPECT_EQ(below.parts[0].magnitude, Magnitude::Smaller);
  // Equivalent within the margin: 0 ± 2 % has its 90 % interval inside ±10 %; the direction is
  // inconclusive, the claimed size excluded (smaller), so the claim is settled, not open.
  const ClaimResult none = frvClaim(0.0, 0.02);
  EXPECT_EQ(none.verdict, Verdict::Inconclusive);
  EXPECT_EQ(none.parts[0].magnitude, Magnitude::Smaller);
  ASSERT_TRUE(none.parts[0].equivalence.has_value());
  EXPECT_TRUE(none.parts[0].equivalence->equivalent);
  EXPECT_DOUBLE_EQ(none.parts[0].equivalence->margin, 0.10);
  // Equivalence within ±10 % cannot refute a claimed +8.66 % (inside the margin): the size settles it.
  EXPECT_FALSE(none.parts[0].equivalenceRefutes());
  EXPECT_TRUE(none.parts[0].settled());
  EXPECT_FALSE(none.open());
  // An open claim that 20-30 seeds can close: +4.33 % ± 6.64 %, sd 0.0664 · √(10/9) = 0.069992,
  // interval [−0.7 %, +9.3 %] (holds 0 and +8.66 %). Its 90 % interval [+0.3 %, +8.4 %] lies inside
  // ±10 %, but a claimed +8.66 % is itself within the margin, so that equivalence refutes nothing.
  // Half the claim, 0.0433, is d = 0.0433 / 0.069992 = 0.6186 standard deviations; the exact 80 %
  // points are d = 0.6264 at 22 pairs and 0.6113 at 23: 23 seeds.
  const ClaimResult closable = frvClaim(0.0433, 0.0664);
  EXPECT_EQ(closable.verdict, Verdict::Inconclusive);
  EXPECT_EQ(closable.parts[0].magnitude, Magnitude::Consistent);
  EXPECT_TRUE(closable.parts[0].equivalence->equivalent);
  EXPECT_FALSE(closable.parts[0].equivalenceRefutes());
  EXPECT_TRUE(closable.open());
  EXPECT_EQ(closable.seedsToClose(), std::optional<int>(23));

  const std::string md = claimsMarkdown(spec, evaluateClaims(spec, syntheticFrv(0.0, 0.02)));
  EXPECT_NE(md.find("| frv-vs-apf | inconclusive | "), std::string::npos) << md;
  EXPECT_NE(md.find("| +8.7 % | smaller | equivalent (±10 %, p = "), std::string::npos) << md;
  EXPECT_NE(md.find("| settled |"), std::string::npos) << md;
}

TEST(StudyReport, ProportionsOverEpisodesGetWilsonIntervalsInsideTheUnitInterval) {
  // Table 3 over seeds 1-4: G-MAPONet avoids every collision on three seeds and half on the fourth
  // (20 evaluation episodes each); APF on every seed.
  StudySpec spec;
  spec.presets = {Preset::Table3};
  spec.seeds = parseSeedList("1-4");
  std::vector<RunRow> rows;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    for (const std::string algo : {"gmaponet", kApf}) {
      RunRow r;
      r.env = "paper-flight-coarse";
      r.observation = "paper";
      r.algorithm = algo;
      r.trained = algo != kApf;
      r.seed = seed;
      r.ne = r.trained ? 500 : 0;
      r.eval_episodes = 20;
      r.oasr = algo == kApf ? 0.75 : (seed == 4 ? 0.5 : 1.0);
      r.frv = 0.1 * static_cast<double>(seed);
      rows.push_back(r);
    }
  }
  const auto results = aggregateResults(spec, rows);
  const auto cell = [&](const std::string& algo, Metric m) {
    return *std::find_if(results.begin(), results.end(),
                         [&](const ResultRow& r) { return r.algorithm == algo && r.metric == m; });
  };
  const ResultRow oasr = cell("gmaponet", Metric::Oasr);
  EXPECT_EQ(oasr.interval, IntervalKind::WilsonDesignEffect);
  EXPECT_DOUBLE_EQ(oasr.mean, 70.0 / 80.0);
  // pooledProportion({20, 20, 20, 10}, 20 each): n_eff 7 (study_stats_test); Student t would give 1.27.
  EXPECT_NEAR(oasr.ci_low, 0.315850, 1e-6);
  EXPECT_NEAR(oasr.ci_high, 0.990666, 1e-6);
  const ResultRow apf = cell(kApf, Metric::Oasr);
  EXPECT_DOUBLE_EQ(apf.mean, 0.75);
  EXPECT_GE(apf.ci_low, 0.0);
  EXPECT_LE(apf.ci_high, 1.0);
  EXPECT_EQ(cell("gmaponet", Metric::Frv).interval, IntervalKind::StudentT);  // a return, not a proportion
  const std::string csv = resultsCsv(results);
  EXPECT_NE(csv.find("table3,paper-flight-coarse,paper,gmaponet,500,oasr,0.875,0.31585"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",wilson-deff\n"), std::string::npos) << csv;
  EXPECT_NE(resultsMarkdown(spec, results).find("Wilson 95 % interval"), std::string::npos);
}

TEST(StudyRunner, StagedCheckpointsAreTheSeparateRuns) {
  // One unit trained to 20, evaluated, then on to 37 (neither a multiple of the 16-episode batch)
  // gives, at each checkpoint, exactly the rows, records and evaluation of a unit trained to that
  // NE alone (the study reads NE 100 and 300 from checkpoints of the 500-episode run).
  RunSpec staged;
  staged.source.builtin = "paper-2d";
  staged.observation = rl::ObservationMode::Paper;
  staged.algorithm = "gmaponet";
  staged.seed = 3;
  staged.checkpoints = {20, 37};
  staged.eval_episodes = 2;
  RunSpec short_run = staged;
  short_run.checkpoints = {20};
  RunSpec long_run = staged;
  long_run.checkpoints = {37};
  const test::TempDir dir;
  const auto rows = executeRun(staged, dir.path() / "staged", {}).rows;
  const auto short_rows = executeRun(short_run, dir.path() / "short", {}).rows;
  const auto long_rows = executeRun(long_run, dir.path() / "long", {}).rows;
  ASSERT_EQ(rows.size(), 2u);
  ASSERT_EQ(short_rows.size(), 1u);
  ASSERT_EQ(long_rows.size(), 1u);
  const auto same = [](RunRow a, RunRow b) {
    a.wall_s = b.wall_s = 0.0;  // the only field that is measured, not computed
    EXPECT_EQ(a.toJson(), b.toJson());
  };
  same(rows[0], short_rows[0]);
  same(rows[1], long_rows[0]);
  EXPECT_EQ(rows[1].env_steps, long_rows[0].env_steps);
  const std::string staged_episodes = test::readAll((dir.path() / "staged" / "episodes.csv").string());
  const std::string short_episodes = test::readAll((dir.path() / "short" / "episodes.csv").string());
  EXPECT_EQ(staged_episodes, test::readAll((dir.path() / "long" / "episodes.csv").string()));
  EXPECT_EQ(staged_episodes.substr(0, short_episodes.size()), short_episodes);
  // The greedy evaluations agree but for the measured decision time.
  const auto evalWithoutTiming = [](const std::filesystem::path& file) {
    std::istringstream in(test::readAll(file.string()));
    std::string line;
    std::string out;
    std::getline(in, line);
    std::vector<std::string> header;
    std::stringstream hs(line);
    for (std::string f; std::getline(hs, f, ',');) header.push_back(f);
    while (std::getline(in, line)) {
      std::stringstream ls(line);
      std::size_t k = 0;
      for (std::string f; std::getline(ls, f, ','); ++k)
        if (k >= header.size() || header[k] != "decision_ms") out += f + ",";
      out += "\n";
    }
    return out;
  };
  EXPECT_EQ(evalWithoutTiming(dir.path() / "staged" / "eval-20.csv"),
            evalWithoutTiming(dir.path() / "short" / "eval-20.csv"));
  EXPECT_EQ(evalWithoutTiming(dir.path() / "staged" / "eval-37.csv"),
            evalWithoutTiming(dir.path() / "long" / "eval-37.csv"));
  // A finished unit is reused; a record of another version (older code) is not.
  ASSERT_TRUE(loadRun(staged, dir.path() / "staged").has_value());
  EXPECT_FALSE(loadRun(short_run, dir.path() / "staged").has_value());  // another spec
  const auto record = dir.path() / "short" / "run.json";
  nlohmann::json j = nlohmann::json::parse(test::readAll(record.string()));
  j.erase("version");
  std::ofstream(record) << j.dump();
  EXPECT_FALSE(loadRun(short_run, dir.path() / "short").has_value());
}

TEST(StudyRunner, RunRowsRoundTripThroughJsonAndTheCsvMarksCensoredNce) {
  RunRow r;
  r.run_id = "paper-2d.paper.grpo.s1";
  r.env = "paper-2d";
  r.observation = "paper";
  r.algorithm = "grpo";
  r.seed = 1;
  r.ne = 100;
  r.ar = 0.25;
  r.ar_shaped = 1.5;
  r.eval_episodes = 20;
  r.end = "step_limit";
  const RunRow back = RunRow::fromJson(r.toJson());
  EXPECT_EQ(back.toJson(), r.toJson());
  EXPECT_TRUE(back.censored());
  EXPECT_EQ(*back.value(Metric::Nce), 100.0);
  const std::string csv = runsCsv({r});
  EXPECT_NE(csv.find(",100,NE,0,"), std::string::npos) << csv;
  RunRow apf = r;
  apf.algorithm = kApf;
  apf.trained = false;
  EXPECT_FALSE(apf.value(Metric::Nce).has_value());
  EXPECT_FALSE(apf.censored());
}

TEST(StudyRunner, ApfIsScoredUnderTheRlRewardOnTheSameEpisodes) {
  // A straight diagonal through free cells becomes diagonal grid moves.
  core::VoxelGrid free(5, 5, 1, 1.0);
  const auto diagonal =
      gridCellsAlong({free.center({0, 0, 0}), free.center({4, 4, 0})}, free, core::Connectivity::Eight);
  EXPECT_EQ(diagonal.size(), 5u);
  EXPECT_TRUE((diagonal.back() == core::Cell{4, 4, 0}));
  // Around a blocked corner the moves keep A*'s bounding-box rule: no diagonal across (1, 0).
  core::VoxelGrid corner(3, 3, 1, 1.0);
  corner.setOccupied({1, 0, 0});
  const auto around = gridCellsAlong({corner.center({0, 0, 0}), {0.55, 1.45, 0.5}, corner.center({2, 1, 0})}, corner,
                                     core::Connectivity::Eight);
  for (std::size_t k = 1; k < around.size(); ++k) EXPECT_FALSE((around[k] == core::Cell{1, 0, 0}));
  EXPECT_TRUE((around.back() == core::Cell{2, 1, 0}));

  // On the paper's 2D map APF reaches the goal, and its score is the RL reward of its moves.
  for (rl::ObservationMode mode : {rl::ObservationMode::Paper, rl::ObservationMode::Full}) {
    const rl::EnvSettings env = studyEnvSettings(mode);
    rl::EpisodeSource src;
    src.builtin = "paper-2d";
    const rl::EpisodeMaps maps(src, env);
    const auto map = maps.map(1, rl::MapStream::Evaluation, 0);
    const ApfEpisode e = scoreApf(*map, env, 1);
    EXPECT_EQ(e.status, core::PlanStatus::Success);
    EXPECT_EQ(e.end, rl::StepEvent::Goal);
    // Task return: the goal reward less one hundredth per cell flown (no hovering in APF's path).
    EXPECT_NEAR(e.task_return, 1.0 - 0.01 * e.length_cells, 1e-9);
    EXPECT_GE(e.length_cells, 6 * std::sqrt(2.0) - 1e-9);  // the octile distance bounds any path
  }
}

}  // namespace
}  // namespace gmaponet::study
