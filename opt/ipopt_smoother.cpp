#include "opt/ipopt_smoother.hpp"

#include <chrono>
#include <cstdarg>
#include <cstdio>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include "opt/trajectory_nlp.hpp"

namespace gmaponet::opt {

namespace {

using Ipopt::Index;
using Ipopt::Number;

// MUMPS keeps global state: one Ipopt solve at a time in this process.
std::mutex& ipoptMutex() {
  static std::mutex m;
  return m;
}

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Ipopt journal that appends to a string instead of a file or the console.
class StringJournal : public Ipopt::Journal {
 public:
  StringJournal(std::string* out, Ipopt::EJournalLevel level) : Ipopt::Journal("gmaponet", level), out_(out) {}

 protected:
  void PrintImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* str) override { out_->append(str); }
  void PrintfImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* pformat, va_list ap) override {
    va_list copy;
    va_copy(copy, ap);
    const int n = std::vsnprintf(nullptr, 0, pformat, copy);
    va_end(copy);
    if (n <= 0) return;
    std::string buf(static_cast<std::size_t>(n) + 1, '\0');
    std::vsnprintf(buf.data(), buf.size(), pformat, ap);
    buf.resize(static_cast<std::size_t>(n));
    out_->append(buf);
  }
  void FlushBufferImpl() override {}

 private:
  std::string* out_;
};

// The TNLP view of a TrajectoryNlp.
class TrajectoryTnlp : public Ipopt::TNLP {
 public:
  /// `trace`: where to append one record per iteration (null: none), tagged with `round`.
  TrajectoryTnlp(const TrajectoryNlp& nlp, std::vector<IterateRecord>* trace, int round)
      : nlp_(nlp), x_(nlp.startPoint()), trace_(trace), round_(round) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& style) override {
    n = nlp_.variableCount();
    m = nlp_.constraintCount();
    nnz_jac_g = static_cast<Index>(nlp_.jacobianNonzeros());
    nnz_h_lag = static_cast<Index>(nlp_.hessianNonzeros());
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l, Number* g_u) override {
    // Ipopt reads ±1e19 as "no bound"; infinities are clamped to it.
    constexpr double kBig = 1e19;
    for (Index i = 0; i < n; ++i) {
      x_l[i] = std::max(-kBig, nlp_.lowerBounds()[static_cast<std::size_t>(i)]);
      x_u[i] = std::min(kBig, nlp_.upperBounds()[static_cast<std::size_t>(i)]);
    }
    for (Index r = 0; r < m; ++r) {
      g_l[r] = std::max(-kBig, nlp_.constraintLower()[static_cast<std::size_t>(r)]);
      g_u[r] = std::min(kBig, nlp_.constraintUpper()[static_cast<std::size_t>(r)]);
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    if (init_x) std::copy(nlp_.startPoint().begin(), nlp_.startPoint().begin() + n, x);
    return true;
  }

  bool eval_f(Index, const Number* x, bool, Number& obj) override {
    obj = nlp_.objective(x);
    return true;
  }
  bool eval_grad_f(Index, const Number* x, bool, Number* grad) override {
    nlp_.objectiveGradient(x, grad);
    return true;
  }
  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    nlp_.constraintValues(x, g);
    return true;
  }
  bool eval_jac_g(Index, const Number* x, bool, Index, Index, Index* rows, Index* cols, Number* values) override {
    if (!values) {
      std::copy(nlp_.jacobianRows().begin(), nlp_.jacobianRows().end(), rows);
      std::copy(nlp_.jacobianCols().begin(), nlp_.jacobianCols().end(), cols);
    } else {
      nlp_.jacobianValues(x, values);
    }
    return true;
  }
  bool eval_h(Index, const Number* x, bool, Number obj_factor, Index, const Number* lambda, bool, Index, Index* rows,
              Index* cols, Number* values) override {
    if (!values) {
      std::copy(nlp_.hessianRows().begin(), nlp_.hessianRows().end(), rows);
      std::copy(nlp_.hessianCols().begin(), nlp_.hessianCols().end(), cols);
    } else {
      nlp_.hessianValues(x, obj_factor, lambda, values);
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*, const Number*, Index,
                         const Number*, const Number*, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    x_.assign(x, x + n);
  }

  bool intermediate_callback(Ipopt::AlgorithmMode mode, Index iter, Number obj_value, Number inf_pr, Number inf_du,
                             Number mu, Number, Number, Number, Number alpha_pr, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    if (trace_) {
      trace_->push_back({round_, iter, obj_value, inf_pr, inf_du, mu, alpha_pr, mode == Ipopt::RestorationPhaseMode});
    }
    return true;
  }

  const std::vector<double>& solution() const { return x_; }

 private:
  const TrajectoryNlp& nlp_;
  std::vector<double> x_;
  std::vector<IterateRecord>* trace_;
  int round_;
};

std::string statusName(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates:
      return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop:
      return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found:
      return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition:
      return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option:
      return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception:
      return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown:
      return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory:
      return "Insufficient_Memory";
    case Ipopt::Internal_Error:
      return "Internal_Error";
  }
  return "Unknown_Return_Status_" + std::to_string(static_cast<int>(s));
}

SmoothStatus statusOf(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return SmoothStatus::Solved;
    case Ipopt::Solved_To_Acceptable_Level:
    case Ipopt::Feasible_Point_Found:
      return SmoothStatus::SolvedAcceptable;
    case Ipopt::Infeasible_Problem_Detected:
      return SmoothStatus::Infeasible;
    case Ipopt::Maximum_Iterations_Exceeded:
      return SmoothStatus::MaxIterations;
    case Ipopt::Maximum_CpuTime_Exceeded:
      return SmoothStatus::Timeout;
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
    case Ipopt::Invalid_Problem_Definition:
      return SmoothStatus::InvalidInput;
    case Ipopt::Search_Direction_Becomes_Too_Small:
    case Ipopt::Restoration_Failed:
    case Ipopt::Error_In_Step_Computation:
    case Ipopt::Invalid_Number_Detected:
      return SmoothStatus::NumericalFailure;
    default:
      return SmoothStatus::Failed;
  }
}

// One of SmootherSettings::ipopt_options, parsed by the option's registered type; false for an
// unknown name or a value Ipopt rejects (out of range, not in the option's list).
bool setOption(Ipopt::IpoptApplication& app, const std::string& name, const std::string& value) {
  const Ipopt::SmartPtr<const Ipopt::RegisteredOption> option = app.RegOptions()->GetOption(name);
  if (!IsValid(option)) return false;
  Ipopt::OptionsList& o = *app.Options();
  std::size_t used = 0;
  try {
    switch (option->Type()) {
      case Ipopt::OT_Number: {
        const double v = std::stod(value, &used);
        return used == value.size() && o.SetNumericValue(name, v);
      }
      case Ipopt::OT_Integer: {
        const int v = std::stoi(value, &used);
        return used == value.size() && o.SetIntegerValue(name, v);
      }
      case Ipopt::OT_String:
        return o.SetStringValue(name, value);
      default:
        return false;
    }
  } catch (const std::logic_error&) {  // std::stod / std::stoi: not a number, out of range
    return false;
  }
}

}  // namespace

struct IpoptSmoother::Application {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  std::string log;
  bool ready = false;
  std::string init_error;
  /// Starting-point options set per solve: their value from a relaxed start, Ipopt's default from
  /// any other, and whether ipopt_options set them (then they are left alone).
  struct StartOption {
    std::string name;
    double relaxed = 0.0;
    double ipopt_default = 0.0;
    bool user = false;
  };
  std::vector<StartOption> start_options;
};

IpoptSmoother::IpoptSmoother(SmootherSettings settings)
    : settings_(std::move(settings)), app_(std::make_unique<Application>()) {
  settings_.validate();
  const std::lock_guard<std::mutex> lock(ipoptMutex());
  // No console journal: the library never prints.
  app_->app = new Ipopt::IpoptApplication(false);
  if (settings_.capture_solver_log) {
    app_->app->Jnlst()->AddJournal(
        new StringJournal(&app_->log, static_cast<Ipopt::EJournalLevel>(settings_.solver_log_level)));
  }
  Ipopt::OptionsList& o = *app_->app->Options();
  o.SetStringValue("sb", "yes");
  o.SetIntegerValue("print_level", 0);
  o.SetIntegerValue("max_iter", settings_.max_iterations);
  o.SetNumericValue("max_cpu_time", settings_.max_cpu_time_s);
  o.SetNumericValue("tol", settings_.tolerance);
  o.SetNumericValue("constr_viol_tol", settings_.constraint_tolerance);
  o.SetStringValue("linear_solver", "mumps");
  // MUMPS allocates its workspace on every factorization; Ipopt's default of 1000 % of the estimate
  // costs page faults worth ~20 % of a small solve. Ipopt enlarges it by itself when MUMPS needs more.
  o.SetIntegerValue("mumps_mem_percent", 10);
  // Iterative refinement only when the residual asks for it (Ipopt still checks it after every
  // solve): Ipopt's default of at least one refinement step costs a MUMPS back-solve, which at
  // these sizes is dominated by MUMPS's per-call overhead (measured in docs/results/trajectory.md).
  o.SetIntegerValue("min_refinement_steps", 0);
  o.SetStringValue("mu_strategy", settings_.adaptive_mu ? "adaptive" : "monotone");
  o.SetStringValue("hessian_approximation", settings_.hessian == HessianMode::Exact ? "exact" : "limited-memory");
  switch (settings_.derivative_test) {
    case DerivativeTest::None:
      o.SetStringValue("derivative_test", "none");
      break;
    case DerivativeTest::FirstOrder:
      o.SetStringValue("derivative_test", "first-order");
      break;
    case DerivativeTest::SecondOrder:
      o.SetStringValue("derivative_test", "second-order");
      break;
  }
  for (const auto& [name, value] : settings_.ipopt_options) {
    if (!setOption(*app_->app, name, value)) {
      app_->init_error = "Invalid_Option " + name + " = " + value;
      return;
    }
  }
  // From a relaxed start (opt/warm_start.hpp): a small barrier parameter and bound push, so that
  // Ipopt does not first move away to the central path at mu = 0.1, and no least-squares estimate of
  // the constraint multipliers (the NLP has only inequality rows then, and the start is close to an
  // optimum where the turn rows are mostly inactive): it costs a factorisation of its own.
  const std::pair<const char*, double> relaxed_values[] = {{"mu_init", settings_.relaxed_mu_init},
                                                           {"bound_push", settings_.relaxed_bound_push},
                                                           {"bound_frac", settings_.relaxed_bound_push},
                                                           {"constr_mult_init_max", 0.0}};
  for (const auto& [name, relaxed] : relaxed_values) {
    Application::StartOption so{name, relaxed, app_->app->RegOptions()->GetOption(name)->DefaultNumber(), false};
    for (const auto& user : settings_.ipopt_options) so.user = so.user || user.first == name;
    app_->start_options.push_back(so);
  }
  // Initialize from an empty stream: Initialize() would read an ipopt.opt from the working folder.
  std::istringstream no_options;
  const Ipopt::ApplicationReturnStatus init = app_->app->Initialize(no_options);
  app_->ready = init == Ipopt::Solve_Succeeded;
  if (!app_->ready) app_->init_error = statusName(init);
}

IpoptSmoother::~IpoptSmoother() {
  if (!app_) return;
  const std::lock_guard<std::mutex> lock(ipoptMutex());
  app_.reset();
}
IpoptSmoother::IpoptSmoother(IpoptSmoother&&) noexcept = default;
IpoptSmoother& IpoptSmoother::operator=(IpoptSmoother&&) noexcept = default;

SmoothResult IpoptSmoother::smooth(const core::World& world, const core::UavParams& uav, const SmoothQuery& query) {
  return runSmoothing(world, uav, query, settings_, "ipopt", [&](const TrajectoryNlp& nlp, SmoothResult& result) {
    if (!app_->ready) {
      result.status = SmoothStatus::Failed;
      result.solver_status = app_->init_error;
      result.message = "Ipopt could not be initialised (" + app_->init_error + ")";
      return nlp.startPoint();
    }
    Ipopt::SmartPtr<TrajectoryTnlp> tnlp =
        new TrajectoryTnlp(nlp, settings_.record_iterates ? &result.iterates : nullptr, result.rounds);
    const std::lock_guard<std::mutex> lock(ipoptMutex());
    for (const Application::StartOption& so : app_->start_options) {
      if (!so.user) app_->app->Options()->SetNumericValue(so.name, nlp.relaxedStart() ? so.relaxed : so.ipopt_default);
    }
    app_->log.clear();
    const auto t_solve = std::chrono::steady_clock::now();
    const Ipopt::ApplicationReturnStatus status =
        app_->app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(tnlp)));
    result.solve_ms += msSince(t_solve);
    const Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app_->app->Statistics();
    if (IsValid(stats)) result.iterations += stats->IterationCount();
    result.solver_log += app_->log;
    result.status = statusOf(status);
    result.solver_status = statusName(status);
    return tnlp->solution();
  });
}

}  // namespace gmaponet::opt
