#include "cli/progress.hpp"

#include <unistd.h>

#include <cstdio>
#include <sstream>

#include "rl/metrics.hpp"

namespace gmaponet::cli {

Progress::Progress(std::string label)
    : label_(std::move(label)), enabled_(isatty(fileno(stderr)) != 0), start_(std::chrono::steady_clock::now()),
      last_(start_ - std::chrono::seconds(1)) {}

Progress::~Progress() {
  if (enabled_ && drawn_) std::fputc('\n', stderr);
}

void Progress::update(std::size_t done, std::size_t total, const std::string& note) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (done < total && now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double pct = total ? 100.0 * static_cast<double>(done) / static_cast<double>(total) : 100.0;
  const double eta = done ? elapsed * static_cast<double>(total - done) / static_cast<double>(done) : 0.0;
  std::fprintf(stderr, "\r%s %zu/%zu (%.0f%%) %.1fs elapsed, eta %.1fs %s\033[K", label_.c_str(), done, total, pct,
               elapsed, eta, note.c_str());
  std::fflush(stderr);
  drawn_ = true;
}

void showTraining(Progress& progress, const rl::Trainer& trainer, int total_episodes) {
  std::ostringstream note;
  note.precision(2);
  note << std::fixed << "success " << rl::recentSuccessRate(trainer.records(), 100) << " (last 100)";
  progress.update(static_cast<std::size_t>(trainer.episodes()), static_cast<std::size_t>(total_episodes), note.str());
}

}  // namespace gmaponet::cli
