#pragma once
/// @file The trajectory NLP solved by Ipopt (interior point, Wächter & Biegler 2006) with MUMPS.

#include <memory>

#include "opt/smoother.hpp"

namespace gmaponet::opt {

/// Ipopt behind the Smoother interface. The Ipopt application is created once per object and reused
/// across solves (its option registry is expensive to build). Solves are serialised process-wide
/// (MUMPS is not thread-safe). The library never prints: Ipopt's console output is off and, with
/// capture_solver_log, its journal goes into SmoothResult::solver_log.
class IpoptSmoother : public Smoother {
 public:
  /// Throws std::invalid_argument for invalid settings.
  explicit IpoptSmoother(SmootherSettings settings = {});
  ~IpoptSmoother() override;
  IpoptSmoother(IpoptSmoother&&) noexcept;
  IpoptSmoother& operator=(IpoptSmoother&&) noexcept;

  std::string name() const override { return "ipopt"; }
  SmoothResult smooth(const core::World& world, const core::UavParams& uav, const SmoothQuery& query) override;
  const SmootherSettings& settings() const { return settings_; }

 private:
  struct Application;
  SmootherSettings settings_;
  std::unique_ptr<Application> app_;
};

}  // namespace gmaponet::opt
