// Trajectory-stage solve time against the number of waypoints, Ipopt (exact Hessian and L-BFGS)
// and NLopt SLSQP, with every constraint family present.
//
//   cmake --build build --target bench_smoother && build/bench/bench_smoother
//
// The problem (bench/serpentine_problem.hpp, shared with the golden-trace test): a serpentine of one-cell-wide lanes
// (10 m cells, walls of full height between the lanes, openings at alternating ends) flown by a coarse grid path of
// exactly N segments, so that the corridor boxes are tight, every lane end is a 90° corner for the turn (60°) and
// acceleration (3 m/s²) limits, the load (2 kg) makes eq 34 bind below v_max, T_max (eq 36) and the eq 33 band (10 m
// over flat ground) are bounds, and one drone per three lanes patrols across them 15 m above the path (moving-obstacle
// rows with arrival times). One benchmark iteration is one smooth() call. Counters: waypoints, variables, constraints,
// mover_rows, iterations (Ipopt, all rounds) or objective evaluations (NLopt), F_before / F_after (eq 32, seconds: the
// coarse path at cruise speed, the result), converged, valid (1 when the validator accepted the result); the label is
// the status.
//
// Flags taken before the benchmark library's: --ipopt_option=NAME=VALUE (repeatable) adds an Ipopt
// option to every Ipopt variant; --ipopt_log prints each Ipopt variant's log of its last run to stderr
// (with --ipopt_option=print_timing_statistics=yes, Ipopt's own time breakdown).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "bench/serpentine_problem.hpp"
#include "core/objective.hpp"
#include "opt/ipopt_smoother.hpp"
#include "opt/nlopt_smoother.hpp"

namespace {

using namespace gmaponet;
using bench::serpentine;

// One benchmark family: a solver and what it changes in the default settings.
struct Variant {
  std::string solver = "ipopt";
  double budget_s = 120.0;  // solver time budget (Ipopt: CPU, NLopt: wall)
  std::function<void(opt::SmootherSettings&)> tune = [](opt::SmootherSettings&) {};
};

void runSmoother(benchmark::State& state, const Variant& v) {
  const bench::SerpentineProblem p = serpentine(static_cast<int>(state.range(0)));
  opt::SmootherSettings settings;
  settings.max_cpu_time_s = v.budget_s;
  settings.max_iterations = 1000000;
  settings.nlopt_max_evaluations = 1000000;
  v.tune(settings);
  const auto smoother = opt::makeSmoother(v.solver, settings);
  opt::SmoothResult r;
  for (auto _ : state) {
    r = smoother->smooth(p.scenario.world, p.scenario.uav, p.query);
    // Not DoNotOptimize(r.after.time_s): with GCC 12 its "+m,r" constraint on a double zeroed the value.
    benchmark::DoNotOptimize(r);
  }
  state.counters["waypoints"] = static_cast<double>(r.size.waypoints);
  state.counters["variables"] = static_cast<double>(r.size.variables);
  state.counters["constraints"] = static_cast<double>(r.size.constraints);
  state.counters["mover_rows"] = static_cast<double>(r.size.mover_constraints);
  state.counters["iterations"] = r.iterations;
  state.counters["F_before"] = r.before.total();
  state.counters["F_after"] = r.after.total();
  state.counters["setup_ms"] = r.setup_ms;
  state.counters["solve_ms"] = r.solve_ms;
  state.counters["converged"] = r.converged() ? 1.0 : 0.0;
  state.counters["valid"] = r.validation.ok() ? 1.0 : 0.0;
  // A run that did not converge says why (the solver's own status or AUGLAG_SPARSE's summary).
  state.SetLabel(opt::toString(r.status) + " " + r.solver + (r.converged() ? "" : " (" + r.solver_status + ")"));
  if (settings.capture_solver_log)
    std::fprintf(stderr, "=== %d waypoints\n%s", static_cast<int>(state.range(0)), r.solver_log.c_str());
}

auto allRows(std::function<void(opt::SmootherSettings&)> tune = [](opt::SmootherSettings&) {}) {
  return [tune](opt::SmootherSettings& s) {
    tune(s);
    s.mover_rows_upfront = true;
  };
}

auto nlopt(const std::string& algorithm, bool precondition = true) {
  return [algorithm, precondition](opt::SmootherSettings& s) {
    s.nlopt_algorithm = algorithm;
    s.nlopt_precondition = precondition;
  };
}

void add(const std::string& name, const Variant& v, const std::vector<int>& sizes, bool once) {
  auto* b = benchmark::RegisterBenchmark(name.c_str(), [v](benchmark::State& st) { runSmoother(st, v); });
  for (int n : sizes) b->Arg(n);
  b->Unit(benchmark::kMillisecond);
  if (once) b->Iterations(1);  // the slow ones: one run each
}

}  // namespace

int main(int argc, char** argv) {
  // --ipopt_option=NAME=VALUE (repeatable): more Ipopt options for every Ipopt variant, to measure
  // a setting without rebuilding; taken out of argv before the benchmark library sees it.
  std::vector<std::pair<std::string, std::string>> ipopt_options;
  // --ipopt_log: the last run's Ipopt log of every Ipopt variant on stderr (with
  // --ipopt_option=print_timing_statistics=yes, Ipopt's own time breakdown).
  bool ipopt_log = false;
  int kept = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const std::string flag = "--ipopt_option=";
    const std::size_t eq = a.find('=', flag.size());
    if (a.rfind(flag, 0) == 0 && eq != std::string::npos) {
      ipopt_options.emplace_back(a.substr(flag.size(), eq - flag.size()), a.substr(eq + 1));
    } else if (a == "--ipopt_log") {
      ipopt_log = true;
    } else {
      argv[kept++] = argv[i];
    }
  }
  argc = kept;
  const auto ipopt = [&](std::function<void(opt::SmootherSettings&)> tune) {
    return [tune, ipopt_options, ipopt_log](opt::SmootherSettings& s) {
      s.ipopt_options = ipopt_options;
      s.capture_solver_log = ipopt_log;
      tune(s);
    };
  };
  const auto none = [](opt::SmootherSettings&) {};
  const std::vector<int> sizes = {10, 50, 100, 500};
  const std::vector<int> nlopt_sizes = {10, 20, 30, 50, 100, 500};
  // Default settings: moving-obstacle rows only where a solve ran into an obstacle (none here).
  add("BM_Ipopt", {"ipopt", 120.0, ipopt(none)}, sizes, false);
  // The relaxed start against the coarse one in one run: the coarse path as the start with Ipopt's
  // own starting options and one refinement step per solve at least (BM_IpoptBefore), and each lever on
  // its own — the relaxed start with its starting options, and min_refinement_steps 0.
  const auto coarse = [](opt::SmootherSettings& s) { s.warm_start = opt::WarmStart::Coarse; };
  const auto refine_once = [](opt::SmootherSettings& s) { s.ipopt_options.emplace_back("min_refinement_steps", "1"); };
  add("BM_IpoptBefore", {"ipopt", 120.0, ipopt([coarse, refine_once](opt::SmootherSettings& s) {
                           coarse(s);
                           refine_once(s);
                         })},
      sizes, false);
  add("BM_IpoptCoarseStart", {"ipopt", 120.0, ipopt(coarse)}, sizes, false);
  add("BM_IpoptRefineOnce", {"ipopt", 120.0, ipopt(refine_once)}, sizes, false);
  // Every constraint family in the NLP: rows for the patrolling drones before the first solve.
  add("BM_IpoptAllRows", {"ipopt", 120.0, ipopt(allRows())}, sizes, false);
  // Exact Hessian against Ipopt's L-BFGS approximation.
  add("BM_IpoptLbfgs",
      {"ipopt", 60.0, ipopt([](opt::SmootherSettings& s) { s.hessian = opt::HessianMode::LimitedMemory; })}, sizes,
      true);
  // NLopt's default ("auto": SLSQP on small problems, AUGLAG_SPARSE beyond) and every candidate.
  add("BM_Nlopt", {"nlopt", 60.0, nlopt("auto")}, nlopt_sizes, true);
  add("BM_NloptAllRows", {"nlopt", 60.0, allRows(nlopt("auto"))}, nlopt_sizes, true);
  const std::vector<std::pair<std::string, std::string>> candidates = {{"slsqp", "LD_SLSQP"},
                                                                       {"mma", "LD_MMA"},
                                                                       {"ccsaq", "LD_CCSAQ"},
                                                                       {"auglag", "LD_AUGLAG"},
                                                                       {"auglag_sparse", "AUGLAG_SPARSE"}};
  for (const auto& [name, algorithm] : candidates) {
    add("BM_NloptWith/" + name, {"nlopt", 60.0, nlopt(algorithm)}, nlopt_sizes, true);
    add("BM_NloptAllRowsWith/" + name, {"nlopt", 60.0, allRows(nlopt(algorithm))}, nlopt_sizes, true);
  }
  // AUGLAG_SPARSE without its diagonal preconditioning.
  add("BM_NloptWith/auglag_sparse_unscaled", {"nlopt", 60.0, nlopt("AUGLAG_SPARSE", false)}, nlopt_sizes, true);
  add("BM_NloptAllRowsWith/auglag_sparse_unscaled", {"nlopt", 60.0, allRows(nlopt("AUGLAG_SPARSE", false))},
      nlopt_sizes, true);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
