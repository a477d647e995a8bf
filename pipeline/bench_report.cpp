#include "pipeline/bench.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "baselines/ompl_benchmark_log.hpp"
#include "baselines/ompl_planner.hpp"
#include "pipeline/leg.hpp"

// The benchmark's reports: rows in the planners' order, summaries per planner and problem set, the
// CSV and JSON outputs, and OMPL's benchmark logs (bench.cpp runs the problems).
namespace gmaponet::pipeline {

namespace {

std::string cellText(const core::Cell& c) {
  std::ostringstream os;
  os << c.x << ' ' << c.y << ' ' << c.z;
  return os.str();
}

std::string optionalText(const std::optional<double>& v) {
  if (!v) return "";
  std::ostringstream os;
  os.precision(10);  // as the table's other numbers: a length at a checkpoint must compare with `length`
  os << *v;
  return os.str();
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

void orderBenchRows(std::vector<BenchRow>& rows, const std::vector<std::string>& planners) {
  const auto rank = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(planners.begin(), planners.end(), name) - planners.begin());
  };
  std::stable_sort(rows.begin(), rows.end(), [&](const BenchRow& a, const BenchRow& b) {
    if (a.problem != b.problem) return a.problem < b.problem;
    const std::size_t ra = rank(a.planner);
    const std::size_t rb = rank(b.planner);
    if (ra != rb) return ra < rb;
    return a.run < b.run;
  });
}

std::vector<BenchSummary> summarize(const std::vector<BenchRow>& rows) {
  std::vector<BenchSummary> out;
  std::map<std::string, std::size_t> index;
  std::vector<std::vector<double>> times;
  std::vector<std::size_t> ratio_count;
  std::vector<std::set<std::string>> sources;
  std::vector<std::vector<double>> iterations;
  std::vector<std::vector<double>> tree_sizes;
  std::vector<std::vector<double>> flight_F;
  std::vector<std::vector<double>> smooth_ms;
  std::vector<std::vector<double>> first_solutions;
  std::vector<std::vector<std::size_t>> ratios_at;  // per checkpoint: runs with a path and an optimum
  for (const auto& r : rows) {
    auto it = index.find(r.planner);
    if (it == index.end()) {
      it = index.emplace(r.planner, out.size()).first;
      out.push_back({});
      out.back().planner = r.planner;
      times.emplace_back();
      ratio_count.push_back(0);
      sources.emplace_back();
      iterations.emplace_back();
      tree_sizes.emplace_back();
      flight_F.emplace_back();
      smooth_ms.emplace_back();
      first_solutions.emplace_back();
      ratios_at.emplace_back();
    }
    BenchSummary& s = out[it->second];
    ++s.problems;
    times[it->second].push_back(r.time_ms);
    if (r.iterations) iterations[it->second].push_back(*r.iterations);
    if (r.tree_size) tree_sizes[it->second].push_back(*r.tree_size);
    if (r.status == "success" && !r.valid) ++s.invalid;
    if (!r.smoother_status.empty()) {
      s.smoothing_failed = s.smoothing_failed.value_or(0) + (r.flight == toString(FlightSource::Fallback) ? 1 : 0);
    }
    if (!r.solved) continue;
    ++s.solved;
    if (!r.smoother_status.empty()) {
      flight_F[it->second].push_back(r.F);
      smooth_ms[it->second].push_back(r.smooth_ms);
    }
    s.mean_min_clearance_m += r.min_clearance_m;
    if (r.first_solution_ms) first_solutions[it->second].push_back(*r.first_solution_ms);
    auto& counts = ratios_at[it->second];
    for (std::size_t k = 0; k < r.length_at.size(); ++k) {
      if (k == s.at.size()) {
        s.at.push_back({});
        s.at[k].time_ms = r.length_at[k].time_ms;
        counts.push_back(0);
      }
      if (!r.length_at[k].length_m) continue;
      ++s.at[k].solved;
      if (r.optimal_length_m > 0.0) {
        s.at[k].mean_length_ratio += *r.length_at[k].length_m / r.optimal_length_m;
        ++counts[k];
      }
    }
    if (r.optimal_length_m > 0.0) {
      s.mean_length_ratio += r.length_m / r.optimal_length_m;
      s.max_rel_length_error =
          std::max(s.max_rel_length_error, std::abs(r.length_m - r.optimal_length_m) / r.optimal_length_m);
      ++ratio_count[it->second];
      sources[it->second].insert(r.optimum_source);
    }
  }
  const auto mean = [](const std::vector<double>& v) -> std::optional<double> {
    if (v.empty()) return std::nullopt;
    double sum = 0.0;
    for (double x : v) sum += x;
    return sum / static_cast<double>(v.size());
  };
  for (std::size_t i = 0; i < out.size(); ++i) {
    BenchSummary& s = out[i];
    s.success_rate = s.problems ? static_cast<double>(s.solved) / s.problems : 0.0;
    s.mean_length_ratio = ratio_count[i] ? s.mean_length_ratio / ratio_count[i] : 0.0;
    s.mean_min_clearance_m = s.solved ? s.mean_min_clearance_m / s.solved : 0.0;
    s.median_time_ms = median(times[i]);
    double sum = 0.0;
    for (double t : times[i]) sum += t;
    s.mean_time_ms = times[i].empty() ? 0.0 : sum / times[i].size();
    for (const auto& src : sources[i]) s.optimum_source += (s.optimum_source.empty() ? "" : "+") + src;
    s.mean_iterations = mean(iterations[i]);
    s.mean_tree_size = mean(tree_sizes[i]);
    s.mean_F = mean(flight_F[i]);
    s.mean_smooth_ms = mean(smooth_ms[i]);
    s.median_first_solution_ms = median(first_solutions[i]);
    s.mean_first_solution_ms = mean(first_solutions[i]).value_or(0.0);
    for (std::size_t k = 0; k < s.at.size(); ++k) {
      s.at[k].success_rate = s.problems ? static_cast<double>(s.at[k].solved) / s.problems : 0.0;
      s.at[k].mean_length_ratio = ratios_at[i][k] ? s.at[k].mean_length_ratio / ratios_at[i][k] : 0.0;
    }
  }
  return out;
}

std::string benchCsv(const std::vector<BenchRow>& rows) {
  // The trajectory-stage columns only when a smoother ran, so that path-only tables keep their shape.
  const bool smoothed =
      std::any_of(rows.begin(), rows.end(), [](const BenchRow& r) { return !r.smoother_status.empty(); });
  std::ostringstream os;
  os.precision(10);
  os << "planner,map,problem,run,start,goal,optimal_length,optimum_source,status,solved,valid,length,length_ratio,"
        "time_ms,min_clearance_m,iterations,tree_size,expansions"
     << (smoothed ? ",smoother_status,flight,F,smooth_ms" : "") << ",first_solution_ms";
  if (!rows.empty()) {
    for (const auto& a : rows.front().length_at) os << ",length_at_" << a.time_ms << "ms";
  }
  os << '\n';
  for (const auto& r : rows) {
    const bool ratio = r.solved && r.optimal_length_m > 0.0;
    os << r.planner << ',' << r.map << ',' << r.problem << ',' << r.run << ',' << cellText(r.start) << ','
       << cellText(r.goal) << ',' << r.optimal_length_m << ',' << r.optimum_source << ',' << r.status << ','
       << (r.solved ? 1 : 0) << ',' << (r.valid ? 1 : 0) << ','
       << (r.status == "success" ? std::to_string(r.length_m) : "") << ','
       << (ratio ? std::to_string(r.length_m / r.optimal_length_m) : "") << ',' << r.time_ms << ','
       << (r.status == "success" ? std::to_string(r.min_clearance_m) : "") << ',' << optionalText(r.iterations) << ','
       << optionalText(r.tree_size) << ',' << optionalText(r.expansions);
    if (smoothed) {
      const bool ran = !r.smoother_status.empty();
      os << ',' << r.smoother_status << ',' << r.flight << ',' << (ran ? std::to_string(r.F) : "") << ','
         << (ran ? std::to_string(r.smooth_ms) : "");
    }
    os << ',' << optionalText(r.first_solution_ms);
    for (const auto& a : r.length_at) os << ',' << optionalText(a.length_m);
    os << '\n';
  }
  return os.str();
}

nlohmann::json benchJson(const std::vector<BenchSummary>& summaries) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& s : summaries) {
    j[s.planner] = {{"problems", s.problems},
                    {"solved", s.solved},
                    {"invalid", s.invalid},
                    {"success_rate", s.success_rate},
                    {"mean_length_ratio", s.mean_length_ratio},
                    {"max_rel_length_error", s.max_rel_length_error},
                    {"median_time_ms", s.median_time_ms},
                    {"mean_time_ms", s.mean_time_ms},
                    {"mean_min_clearance_m", s.mean_min_clearance_m},
                    {"optimum_source", s.optimum_source}};
    if (s.mean_iterations) j[s.planner]["mean_iterations"] = *s.mean_iterations;
    if (s.mean_tree_size) j[s.planner]["mean_tree_size"] = *s.mean_tree_size;
    if (s.smoothing_failed) j[s.planner]["smoothing_failed"] = *s.smoothing_failed;
    if (s.mean_F) j[s.planner]["mean_F"] = *s.mean_F;
    if (s.mean_smooth_ms) j[s.planner]["mean_smooth_ms"] = *s.mean_smooth_ms;
    j[s.planner]["median_first_solution_ms"] = s.median_first_solution_ms;
    j[s.planner]["mean_first_solution_ms"] = s.mean_first_solution_ms;
    for (const auto& a : s.at) {
      std::ostringstream key;
      key << a.time_ms;
      j[s.planner]["at_ms"][key.str()] = {
          {"solved", a.solved}, {"success_rate", a.success_rate}, {"mean_length_ratio", a.mean_length_ratio}};
    }
  }
  return j;
}

namespace {

std::string number(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

core::PlanStatus statusFromText(const std::string& text) {
  for (const auto st : {core::PlanStatus::Success, core::PlanStatus::NoPath, core::PlanStatus::Timeout,
                        core::PlanStatus::InvalidStart, core::PlanStatus::InvalidGoal}) {
    if (core::toString(st) == text) return st;
  }
  return core::PlanStatus::Failed;
}

// The settings each planner runs with: every OMPL setting for the OMPL planners, the common
// planner options for the others.
baselines::OmplLogProperties plannerProperties(const std::string& name, const PlannerOptions& o) {
  const auto planner = makePlanner(name, o);
  if (const auto* ompl = dynamic_cast<const baselines::OmplPlanner*>(planner.get())) {
    return baselines::toProperties(ompl->settings());
  }
  baselines::OmplLogProperties p = {{"time_budget_ms", number(o.time_budget_ms)},
                                    {"seed", std::to_string(o.seed)},
                                    {"time_aware", o.time_aware ? "1" : "0"}};
  if (o.connectivity) p["connectivity"] = std::to_string(static_cast<int>(*o.connectivity));
  if (!o.policy_dir.empty()) p["policy_dir"] = o.policy_dir;
  return p;
}

baselines::OmplLogRun omplLogRun(const BenchRow& r, double period_ms) {
  baselines::OmplLogRun run;
  auto& p = run.properties;
  p["time REAL"] = number(r.time_ms / 1000.0);
  p["solved BOOLEAN"] = r.solved ? "1" : "0";
  p["approximate solution BOOLEAN"] = "0";
  p["status ENUM"] = std::to_string(baselines::omplStatusCode(statusFromText(r.status)));
  p["seed INTEGER"] = std::to_string(r.seed);
  if (r.status == "success") p["correct solution BOOLEAN"] = r.valid ? "1" : "0";
  if (r.solved) {
    p["best cost REAL"] = number(r.length_m);
    p["solution length REAL"] = number(r.length_m);
    p["solution clearance REAL"] = number(r.min_clearance_m);
    if (r.optimal_length_m > 0.0) p["length ratio REAL"] = number(r.length_m / r.optimal_length_m);
    if (r.first_solution_ms) p["first solution time REAL"] = number(*r.first_solution_ms / 1000.0);
  }
  if (r.iterations) p["iterations INTEGER"] = number(*r.iterations);
  if (r.tree_size) p["graph states INTEGER"] = number(*r.tree_size);
  if (r.expansions) p["expansions INTEGER"] = number(*r.expansions);
  // What ompl::tools::Benchmark's progress collector records: samples every period from the start
  // of the run to its end, the best cost "inf" until there is a path.
  const auto sample = [&](double t_ms) {
    const std::optional<double> length = lengthAt(r.progress, t_ms);
    run.progress.push_back(
        {{"time REAL", number(t_ms / 1000.0)}, {"best cost REAL", length ? number(*length) : "inf"}});
  };
  std::size_t k = 0;
  for (; static_cast<double>(k) * period_ms < r.time_ms; ++k) sample(static_cast<double>(k) * period_ms);
  sample(r.time_ms);
  return run;
}

std::string logFileName(std::size_t index, const std::string& map) {
  std::string safe;
  for (const char c : map) safe += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-') ? c : '_';
  std::ostringstream os;
  os.fill('0');
  os.width(4);
  os << index;
  return os.str() + "-" + safe + ".log";
}

}  // namespace

std::vector<std::pair<std::string, std::string>> benchOmplLogs(const std::vector<BenchProblem>& problems,
                                                               const std::vector<BenchRow>& rows,
                                                               const BenchSettings& settings,
                                                               double progress_period_ms) {
  if (!(progress_period_ms > 0.0)) throw std::invalid_argument("benchOmplLogs: progress_period_ms must be > 0");
  std::map<std::string, baselines::OmplLogProperties> common;
  for (const auto& name : settings.planners) common[name] = plannerProperties(name, settings.planner_options);
  std::map<std::pair<std::size_t, std::string>, std::vector<const BenchRow*>> by_run;
  for (const auto& r : rows) by_run[{r.problem, r.planner}].push_back(&r);
  const std::string host = baselines::omplHostName();
  const auto start_time = std::chrono::system_clock::now();
  std::vector<std::pair<std::string, std::string>> out;
  for (std::size_t pi = 0; pi < problems.size(); ++pi) {
    const BenchProblem& p = problems[pi];
    baselines::OmplLogExperiment e;
    e.name = p.map + " problem " + std::to_string(pi) + (p.line > 0 ? " (line " + std::to_string(p.line) + ")" : "");
    e.host = host;
    e.start_time = start_time;
    e.seed = static_cast<std::uint32_t>(settings.planner_options.seed);
    e.max_time_s = settings.planner_options.time_budget_ms / 1000.0;
    e.run_count = static_cast<unsigned int>(settings.repeats);
    std::ostringstream setup;
    setup << "gmaponet bench\nmap: " << p.map << "\nstart cell: " << cellText(p.start)
          << "\ngoal cell: " << cellText(p.goal) << "\ncell size: " << number(p.world->cellSize()) << " m\n";
    e.parameters["problem INTEGER"] = std::to_string(pi);
    e.parameters["straight_line REAL"] =
        number((p.world->grid().center(p.goal) - p.world->grid().center(p.start)).norm());
    for (const auto& name : settings.planners) {
      baselines::OmplLogPlanner planner;
      planner.name = name;
      planner.common = common[name];
      for (const BenchRow* r : by_run[{pi, name}]) {
        if (r->optimal_length_m > 0.0 && e.parameters.count("optimal_length REAL") == 0) {
          e.parameters["optimal_length REAL"] = number(r->optimal_length_m);
          setup << "optimal length: " << number(r->optimal_length_m) << " m (" << r->optimum_source << ")\n";
        }
        e.total_duration_s += r->time_ms / 1000.0;
        planner.runs.push_back(omplLogRun(*r, progress_period_ms));
      }
      e.planners.push_back(std::move(planner));
    }
    e.setup_info = setup.str();
    out.emplace_back(logFileName(pi, p.map), baselines::omplBenchmarkLog(e));
  }
  return out;
}

nlohmann::json benchSummaryJson(const std::vector<BenchRow>& rows) {
  nlohmann::json out = benchJson(summarize(rows));
  // Per map as well, inside each planner's entry.
  std::map<std::string, std::vector<BenchRow>> by_map;
  for (const auto& r : rows) by_map[r.map].push_back(r);
  if (by_map.size() > 1) {
    for (const auto& [map, map_rows] : by_map) {
      for (const auto& s : summarize(map_rows)) out[s.planner]["by_map"][map] = benchJson({s})[s.planner];
    }
  }
  return out;
}

}  // namespace gmaponet::pipeline
