#include "rl/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace gmaponet::rl {

std::string episodesCsv(const std::vector<EpisodeRecord>& records) {
  std::ostringstream s;
  s.precision(9);
  s << "episode,return,success,collision,steps,policy_loss,value_loss,kl,rollback,task_return\n";
  for (const auto& r : records) {
    s << r.episode << ',' << r.episode_return << ',' << (r.success ? 1 : 0) << ',' << (r.collision ? 1 : 0) << ','
      << r.steps << ',' << r.policy_loss << ',' << r.value_loss << ',' << r.kl << ',' << (r.rollback ? 1 : 0) << ',';
    if (!std::isnan(r.task_return)) s << r.task_return;
    s << '\n';
  }
  return s.str();
}

nlohmann::json toJson(const std::vector<EpisodeRecord>& records) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& r : records) {
    a.push_back({r.episode, r.episode_return, r.success, r.collision, r.steps, r.policy_loss, r.value_loss, r.kl,
                 r.rollback, std::isnan(r.task_return) ? nlohmann::json(nullptr) : nlohmann::json(r.task_return)});
  }
  return a;
}

std::vector<EpisodeRecord> recordsFromJson(const nlohmann::json& j) {
  std::vector<EpisodeRecord> out;
  try {
    for (const auto& e : j) {
      EpisodeRecord r;
      r.episode = e.at(0).get<int>();
      r.episode_return = e.at(1).get<double>();
      r.success = e.at(2).get<bool>();
      r.collision = e.at(3).get<bool>();
      r.steps = e.at(4).get<int>();
      r.policy_loss = e.at(5).get<double>();
      r.value_loss = e.at(6).get<double>();
      r.kl = e.at(7).get<double>();
      r.rollback = e.at(8).get<bool>();
      // Records written before the task return was kept have 9 entries.
      r.task_return = e.size() > 9 && !e.at(9).is_null() ? e.at(9).get<double>() : std::nan("");
      out.push_back(r);
    }
  } catch (const nlohmann::json::exception& ex) {
    throw std::invalid_argument(std::string("episode records: ") + ex.what());
  }
  return out;
}

std::optional<int> convergenceEpisode(const std::vector<EpisodeRecord>& records, int window, double threshold) {
  const int n = static_cast<int>(records.size());
  if (window < 1 || n < window) return std::nullopt;
  std::optional<int> since;
  int successes = 0;
  for (int i = 0; i < n; ++i) {
    successes += records[static_cast<std::size_t>(i)].success ? 1 : 0;
    if (i >= window) successes -= records[static_cast<std::size_t>(i - window)].success ? 1 : 0;
    if (i + 1 < window) continue;
    const bool ok = static_cast<double>(successes) >= threshold * window - 1e-9;
    if (!ok) {
      since.reset();
    } else if (!since) {
      since = records[static_cast<std::size_t>(i)].episode;
    }
  }
  return since;
}

double averageReturn(const std::vector<EpisodeRecord>& records) {
  if (records.empty()) return 0.0;
  double s = 0.0;
  for (const auto& r : records) s += r.episode_return;
  return s / static_cast<double>(records.size());
}

double recentSuccessRate(const std::vector<EpisodeRecord>& records, std::size_t count) {
  const std::size_t k = std::min(count, records.size());
  if (k == 0) return 0.0;
  std::size_t ok = 0;
  for (std::size_t i = records.size() - k; i < records.size(); ++i) ok += records[i].success ? 1 : 0;
  return static_cast<double>(ok) / static_cast<double>(k);
}

}  // namespace gmaponet::rl
