#include "opt/trajectory_nlp.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <unordered_map>

#include "core/objective.hpp"
#include "opt/mover_motion.hpp"

namespace gmaponet::opt {

using core::Vec3;
using Mat3 = Eigen::Matrix3d;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kMaxLocal = 16;

enum class TermKind {
  TimeDiff,     // t_b − t_a (arrival-time rows)
  SegmentTime,  // weight · l_i / v_i (objective, eq 36 row, arrival-time rows)
  Energy,       // ρ · load · l_i
  Smooth,       // w |Σ c_j p_j|²
  Turn,         // (d_a · d_b − cos θ l_a l_b) / h²
  Accel,        // (v_1² − v_0²) / (l_a + l_b)
  Mover,        // ‖(q − c(τ)) / a‖₄ − 3^¼
  LengthCap,    // (|d|² − l_cap²) / h²
};

// l = sqrt(|d|² + ε²), its gradient d / l and Hessian (I − g gᵀ) / l.
struct SmoothNorm {
  double l = 0.0;
  Vec3 g = Vec3::Zero();
  Mat3 h = Mat3::Zero();
};

SmoothNorm smoothNorm(const Vec3& d, double eps2, bool hessian) {
  SmoothNorm n;
  n.l = std::sqrt(d.squaredNorm() + eps2);
  n.g = d / n.l;
  if (hessian) n.h = (Mat3::Identity() - n.g * n.g.transpose()) / n.l;
  return n;
}

std::string fmt(const Vec3& p) {
  std::ostringstream os;
  os.precision(6);
  os << '(' << p.x() << ", " << p.y() << ", " << p.z() << ") m";
  return os.str();
}

}  // namespace

struct NlpTerm {
  TermKind kind = TermKind::SegmentTime;
  int row = -1;                  // constraint row, −1 for objective terms
  int np = 0;                    // points (indices 0 … N into the path)
  std::array<int, 4> point{};
  int ns = 0;                    // scalars (global variable index, −1 = fixed t_0)
  std::array<int, 3> scalar{};
  std::array<double, 4> coeff{};  // Smooth: the finite-difference stencil
  double weight = 1.0;            // Smooth, SegmentTime: factor
  int mover = -1;
  double s = 0.0;                 // Mover: sample fraction along the segment
  Vec3 axes = Vec3::Ones();       // Mover: half axes a_k of the excluded box, metres
  double cap2 = 0.0;              // LengthCap: l_cap², m²
  int segment = 0;                // for messages
  // Filled when the structure is built.
  int nloc = 0;
  std::array<int, kMaxLocal> gidx{};
  std::array<int, kMaxLocal> jac_pos{};
  std::vector<int> hess_pos;  // nloc × nloc, lower pairs (a ≥ b) used, −1 = none
};

TrajectoryNlp::TrajectoryNlp() = default;
TrajectoryNlp::~TrajectoryNlp() = default;
TrajectoryNlp::TrajectoryNlp(TrajectoryNlp&&) noexcept = default;
TrajectoryNlp& TrajectoryNlp::operator=(TrajectoryNlp&&) noexcept = default;

// Variable layout and sparsity structure (friend of TrajectoryNlp).
struct NlpBuilder {
  TrajectoryNlp& nlp;
  std::unordered_map<long long, int> jac_index;
  std::unordered_map<long long, int> hess_index;

  int posIndex(int point, int k) const {
    if (point <= 0 || point >= nlp.segments_ || k >= nlp.dims_) return -1;
    return (point - 1) * nlp.dims_ + k;
  }
  int speedIndex(int seg) const { return (nlp.segments_ - 1) * nlp.dims_ + seg; }
  std::vector<int> time_var;  // per point: index of its arrival-time variable, −1 when it has none

  int timeIndex(int point) const { return time_var[static_cast<std::size_t>(point)]; }

  // Which local second derivatives can be nonzero (locals: 3 per point, then the scalars).
  static bool structural(TermKind kind, int np, int a, int b) {
    const int ps = 3 * np;
    const bool a_point = a < ps;
    const bool b_point = b < ps;
    switch (kind) {
      case TermKind::TimeDiff: return false;
      case TermKind::Smooth:
      case TermKind::LengthCap: return a_point && b_point && a % 3 == b % 3;
      case TermKind::Accel:
        return !(a != b && !a_point && !b_point);  // v_0 × v_1 vanishes
      default: return true;
    }
  }

  void wire(NlpTerm& t) {
    t.nloc = 3 * t.np + t.ns;
    for (int j = 0; j < t.np; ++j)
      for (int k = 0; k < 3; ++k) t.gidx[static_cast<std::size_t>(3 * j + k)] = posIndex(t.point[j], k);
    for (int j = 0; j < t.ns; ++j) t.gidx[static_cast<std::size_t>(3 * t.np + j)] = t.scalar[j];
    t.jac_pos.fill(-1);
    const long long stride = nlp.variableCount() + 1;
    if (t.row >= 0) {
      for (int a = 0; a < t.nloc; ++a) {
        const int g = t.gidx[static_cast<std::size_t>(a)];
        if (g < 0) continue;
        const long long key = static_cast<long long>(t.row) * stride + g;
        auto it = jac_index.find(key);
        if (it == jac_index.end()) {
          it = jac_index.emplace(key, static_cast<int>(nlp.jac_rows_.size())).first;
          nlp.jac_rows_.push_back(t.row);
          nlp.jac_cols_.push_back(g);
        }
        t.jac_pos[static_cast<std::size_t>(a)] = it->second;
      }
    }
    t.hess_pos.assign(static_cast<std::size_t>(t.nloc * t.nloc), -1);
    for (int a = 0; a < t.nloc; ++a) {
      for (int b = 0; b <= a; ++b) {
        const int ga = t.gidx[static_cast<std::size_t>(a)];
        const int gb = t.gidx[static_cast<std::size_t>(b)];
        if (ga < 0 || gb < 0 || !structural(t.kind, t.np, a, b)) continue;
        const long long key = static_cast<long long>(std::max(ga, gb)) * stride + std::min(ga, gb);
        auto it = hess_index.find(key);
        if (it == hess_index.end()) {
          it = hess_index.emplace(key, static_cast<int>(nlp.hess_rows_.size())).first;
          nlp.hess_rows_.push_back(std::max(ga, gb));
          nlp.hess_cols_.push_back(std::min(ga, gb));
        }
        t.hess_pos[static_cast<std::size_t>(a * t.nloc + b)] = it->second;
      }
    }
  }
};

namespace {

// Local derivatives of a function of K consecutive differences d_k = P_{k+1} − P_k (and of scalars
// at local slots ps …), scattered onto the K + 1 points: gd[k] = ∂f/∂d_k, hd[k][m] = ∂²f/∂d_k∂d_m,
// xd[s][k] = ∂²f/∂scalar_s ∂d_k.
struct DiffDerivs {
  int k = 1;
  Vec3 gd[2] = {Vec3::Zero(), Vec3::Zero()};
  Mat3 hd[2][2] = {{Mat3::Zero(), Mat3::Zero()}, {Mat3::Zero(), Mat3::Zero()}};
  int nscalar = 0;
  Vec3 xd[2][2] = {{Vec3::Zero(), Vec3::Zero()}, {Vec3::Zero(), Vec3::Zero()}};
};

double diffCoeff(int diff, int point) { return point == diff + 1 ? 1.0 : (point == diff ? -1.0 : 0.0); }

void scatter(const DiffDerivs& d, int ps, int nloc, double* grad, double* hess) {
  for (int j = 0; j <= d.k; ++j) {
    if (grad) {
      Vec3 g = Vec3::Zero();
      for (int k = 0; k < d.k; ++k) g += diffCoeff(k, j) * d.gd[k];
      for (int c = 0; c < 3; ++c) grad[3 * j + c] += g[c];
    }
    if (!hess) continue;
    for (int l = 0; l <= d.k; ++l) {
      Mat3 block = Mat3::Zero();
      for (int k = 0; k < d.k; ++k)
        for (int m = 0; m < d.k; ++m) {
          const double c = diffCoeff(k, j) * diffCoeff(m, l);
          if (c != 0.0) block += c * d.hd[k][m];
        }
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) hess[(3 * j + r) * nloc + 3 * l + c] += block(r, c);
    }
    for (int s = 0; s < d.nscalar; ++s) {
      Vec3 x = Vec3::Zero();
      for (int k = 0; k < d.k; ++k) x += diffCoeff(k, j) * d.xd[s][k];
      for (int c = 0; c < 3; ++c) {
        hess[(ps + s) * nloc + 3 * j + c] += x[c];
        hess[(3 * j + c) * nloc + ps + s] += x[c];
      }
    }
  }
}

}  // namespace

double TrajectoryNlp::evalTerm(const NlpTerm& t, const double* x, double* grad, double* hess) const {
  const int nloc = t.nloc;
  std::array<Vec3, 4> p;
  for (int j = 0; j < t.np; ++j) {
    const int idx = t.point[static_cast<std::size_t>(j)];
    Vec3 q;
    if (idx == 0) {
      q = first_;
    } else if (idx == segments_) {
      q = last_;
    } else {
      q = Vec3(0.0, 0.0, fixed_z_);
      for (int k = 0; k < dims_; ++k) q[k] = x[(idx - 1) * dims_ + k];
    }
    p[static_cast<std::size_t>(j)] = q;
  }
  std::array<double, 3> sc{};
  for (int j = 0; j < t.ns; ++j) {
    const int g = t.scalar[static_cast<std::size_t>(j)];
    sc[static_cast<std::size_t>(j)] = g >= 0 ? x[g] : t0_;
  }
  if (grad) std::fill(grad, grad + nloc, 0.0);
  if (hess) std::fill(hess, hess + nloc * nloc, 0.0);
  const int ps = 3 * t.np;  // first scalar slot
  const bool want_h = hess != nullptr;
  DiffDerivs dd;

  switch (t.kind) {
    case TermKind::TimeDiff: {
      if (grad) {
        grad[0] = -1.0;
        grad[1] = 1.0;
      }
      return sc[1] - sc[0];
    }
    case TermKind::SegmentTime: {
      const SmoothNorm n = smoothNorm(p[1] - p[0], eps2_, want_h);
      const double v = sc[0];
      const double w = t.weight;
      dd.gd[0] = w * n.g / v;
      dd.hd[0][0] = w * n.h / v;
      dd.nscalar = 1;
      dd.xd[0][0] = -w * n.g / (v * v);
      scatter(dd, ps, nloc, grad, want_h ? hess : nullptr);
      if (grad) grad[ps] = -w * n.l / (v * v);
      if (hess) hess[ps * nloc + ps] = 2.0 * w * n.l / (v * v * v);
      return w * n.l / v;
    }
    case TermKind::Energy: {
      const SmoothNorm n = smoothNorm(p[1] - p[0], eps2_, want_h);
      dd.gd[0] = energy_per_m_ * n.g;
      dd.hd[0][0] = energy_per_m_ * n.h;
      scatter(dd, ps, nloc, grad, hess);
      return energy_per_m_ * n.l;
    }
    case TermKind::Smooth: {
      Vec3 a = Vec3::Zero();
      for (int j = 0; j < t.np; ++j) a += t.coeff[static_cast<std::size_t>(j)] * p[static_cast<std::size_t>(j)];
      for (int j = 0; j < t.np; ++j) {
        const double cj = t.coeff[static_cast<std::size_t>(j)];
        if (grad) {
          for (int c = 0; c < 3; ++c) grad[3 * j + c] = 2.0 * t.weight * cj * a[c];
        }
        if (hess) {
          for (int l = 0; l < t.np; ++l)
            for (int c = 0; c < 3; ++c)
              hess[(3 * j + c) * nloc + 3 * l + c] = 2.0 * t.weight * cj * t.coeff[static_cast<std::size_t>(l)];
        }
      }
      return t.weight * a.squaredNorm();
    }
    case TermKind::Turn: {
      const Vec3 da = p[1] - p[0];
      const Vec3 db = p[2] - p[1];
      const SmoothNorm na = smoothNorm(da, eps2_, want_h);
      const SmoothNorm nb = smoothNorm(db, eps2_, want_h);
      const double s2 = 1.0 / (h_ * h_);
      const double c = cos_turn_;
      dd.k = 2;
      dd.gd[0] = s2 * (db - c * nb.l * na.g);
      dd.gd[1] = s2 * (da - c * na.l * nb.g);
      if (want_h) {
        dd.hd[0][0] = -s2 * c * nb.l * na.h;
        dd.hd[1][1] = -s2 * c * na.l * nb.h;
        dd.hd[0][1] = s2 * (Mat3::Identity() - c * na.g * nb.g.transpose());
        dd.hd[1][0] = dd.hd[0][1].transpose();
      }
      scatter(dd, ps, nloc, grad, hess);
      return s2 * (da.dot(db) - c * na.l * nb.l);
    }
    case TermKind::Accel: {
      const SmoothNorm na = smoothNorm(p[1] - p[0], eps2_, want_h);
      const SmoothNorm nb = smoothNorm(p[2] - p[1], eps2_, want_h);
      const double v0 = sc[0], v1 = sc[1];
      const double q = v1 * v1 - v0 * v0;
      const double S = na.l + nb.l;
      const double S2 = S * S;
      dd.k = 2;
      dd.gd[0] = -q / S2 * na.g;
      dd.gd[1] = -q / S2 * nb.g;
      if (want_h) {
        const double c3 = 2.0 * q / (S2 * S);
        dd.hd[0][0] = -q / S2 * na.h + c3 * na.g * na.g.transpose();
        dd.hd[1][1] = -q / S2 * nb.h + c3 * nb.g * nb.g.transpose();
        dd.hd[0][1] = c3 * na.g * nb.g.transpose();
        dd.hd[1][0] = dd.hd[0][1].transpose();
        dd.nscalar = 2;
        dd.xd[0][0] = 2.0 * v0 / S2 * na.g;
        dd.xd[0][1] = 2.0 * v0 / S2 * nb.g;
        dd.xd[1][0] = -2.0 * v1 / S2 * na.g;
        dd.xd[1][1] = -2.0 * v1 / S2 * nb.g;
      }
      scatter(dd, ps, nloc, grad, hess);
      if (grad) {
        grad[ps] = -2.0 * v0 / S;
        grad[ps + 1] = 2.0 * v1 / S;
      }
      if (hess) {
        hess[ps * nloc + ps] = -2.0 / S;
        hess[(ps + 1) * nloc + ps + 1] = 2.0 / S;
      }
      return q / S;
    }
    case TermKind::Mover: {
      const double s = t.s;
      const double tau = (1.0 - s) * sc[0] + s * sc[1];
      const MoverState st = moverState(movers_[static_cast<std::size_t>(t.mover)], tau);
      const Vec3 r = (1.0 - s) * p[0] + s * p[1] - st.position_m;
      // g = ‖u‖₄ − 3^¼ with u_k = r_k / a_k: the 4-norm grows linearly with the distance, which keeps
      // the rows well scaled far from the obstacle (Σ u⁴ itself would grow with the fourth power).
      Vec3 u, u3;
      double sum4 = 0.0;
      for (int k = 0; k < 3; ++k) {
        u[k] = r[k] / t.axes[k];
        u3[k] = u[k] * u[k] * u[k];
        sum4 += u3[k] * u[k];
      }
      const double norm = std::pow(sum4, 0.25);
      const double inv3 = 1.0 / (norm * norm * norm);
      // d‖u‖/dr_k = u_k³ / ‖u‖³ / a_k; d²‖u‖/dr_k dr_l = (3 u_k² δ_kl / ‖u‖³ − 3 u_k³ u_l³ / ‖u‖⁷) / (a_k a_l).
      const Vec3 gr = (u3 * inv3).cwiseQuotient(t.axes);
      Mat3 hr = Mat3::Zero();
      if (want_h) {
        const Vec3 w = u3.cwiseQuotient(t.axes);
        hr = -3.0 * inv3 / (norm * norm * norm * norm) * (w * w.transpose());
        for (int k = 0; k < 3; ++k) hr(k, k) += 3.0 * u[k] * u[k] * inv3 / (t.axes[k] * t.axes[k]);
      }
      // r = M z with z = (P0, P1, t0, t1): columns (1−s) e_k, s e_k, −(1−s) w, −s w (the obstacle moves
      // linearly within a leg, so M is constant there).
      std::array<Vec3, 8> col;
      for (int k = 0; k < 3; ++k) {
        col[static_cast<std::size_t>(k)] = (1.0 - s) * Vec3::Unit(k);
        col[static_cast<std::size_t>(3 + k)] = s * Vec3::Unit(k);
      }
      col[6] = -(1.0 - s) * st.velocity_mps;
      col[7] = -s * st.velocity_mps;
      for (int a = 0; a < 8; ++a) {
        if (grad) grad[a] = col[static_cast<std::size_t>(a)].dot(gr);
        if (hess) {
          const Vec3 ha = hr * col[static_cast<std::size_t>(a)];
          for (int b = 0; b < 8; ++b) hess[a * nloc + b] = ha.dot(col[static_cast<std::size_t>(b)]);
        }
      }
      return norm - std::pow(3.0, 0.25);
    }
    case TermKind::LengthCap: {
      const Vec3 d = p[1] - p[0];
      const double s2 = 1.0 / (h_ * h_);
      dd.gd[0] = 2.0 * s2 * d;
      dd.hd[0][0] = 2.0 * s2 * Mat3::Identity();
      scatter(dd, ps, nloc, grad, hess);
      return s2 * (d.squaredNorm() - t.cap2);
    }
  }
  return 0.0;
}

double TrajectoryNlp::objective(const double* x) const {
  double f = 0.0;
  for (const auto& t : objective_terms_) f += evalTerm(t, x, nullptr, nullptr);
  return f;
}

void TrajectoryNlp::objectiveGradient(const double* x, double* grad) const {
  std::fill(grad, grad + variableCount(), 0.0);
  std::array<double, kMaxLocal> g{};
  for (const auto& t : objective_terms_) {
    evalTerm(t, x, g.data(), nullptr);
    for (int a = 0; a < t.nloc; ++a) {
      const int gi = t.gidx[static_cast<std::size_t>(a)];
      if (gi >= 0) grad[gi] += g[static_cast<std::size_t>(a)];
    }
  }
}

void TrajectoryNlp::constraintValues(const double* x, double* g) const {
  std::fill(g, g + constraintCount(), 0.0);
  for (const auto& t : row_terms_) g[t.row] += evalTerm(t, x, nullptr, nullptr);
}

void TrajectoryNlp::jacobianValues(const double* x, double* values) const {
  std::fill(values, values + jacobianNonzeros(), 0.0);
  std::array<double, kMaxLocal> g{};
  for (const auto& t : row_terms_) {
    evalTerm(t, x, g.data(), nullptr);
    for (int a = 0; a < t.nloc; ++a) {
      const int pos = t.jac_pos[static_cast<std::size_t>(a)];
      if (pos >= 0) values[pos] += g[static_cast<std::size_t>(a)];
    }
  }
}

void TrajectoryNlp::hessianValues(const double* x, double obj_factor, const double* lambda, double* values) const {
  std::fill(values, values + hessianNonzeros(), 0.0);
  std::array<double, kMaxLocal * kMaxLocal> h{};
  const auto add = [&](const NlpTerm& t, double factor) {
    if (factor == 0.0) return;
    evalTerm(t, x, nullptr, h.data());
    for (int a = 0; a < t.nloc; ++a)
      for (int b = 0; b <= a; ++b) {
        const int pos = t.hess_pos[static_cast<std::size_t>(a * t.nloc + b)];
        if (pos >= 0) values[pos] += factor * h[static_cast<std::size_t>(a * t.nloc + b)];
      }
  };
  for (const auto& t : objective_terms_) add(t, obj_factor);
  for (const auto& t : row_terms_) add(t, lambda[t.row]);
}

double TrajectoryNlp::smoothness(const double* x) const {
  double f = 0.0;
  for (const auto& t : objective_terms_)
    if (t.kind == TermKind::Smooth) f += evalTerm(t, x, nullptr, nullptr);
  return f;
}

double TrajectoryNlp::maxViolation(const double* x, std::string* where) const {
  double worst = 0.0;
  for (int i = 0; i < variableCount(); ++i) {
    const double v = std::max(x_lo_[static_cast<std::size_t>(i)] - x[i], x[i] - x_hi_[static_cast<std::size_t>(i)]);
    if (v > worst) {
      worst = v;
      if (where) *where = "bound of variable " + std::to_string(i);
    }
  }
  std::vector<double> g(static_cast<std::size_t>(constraintCount()));
  constraintValues(x, g.data());
  for (std::size_t r = 0; r < g.size(); ++r) {
    const double v = std::max(g_lo_[r] - g[r], g[r] - g_hi_[r]);
    if (v > worst) {
      worst = v;
      if (where) *where = describeRow(static_cast<int>(r));
    }
  }
  return worst;
}

core::Trajectory TrajectoryNlp::trajectory(const double* x) const {
  core::Trajectory t;
  t.load_kg = load_kg_;
  t.positions_m.reserve(static_cast<std::size_t>(segments_) + 1);
  t.positions_m.push_back(first_);
  for (int i = 1; i < segments_; ++i) {
    Vec3 q(0.0, 0.0, fixed_z_);
    for (int k = 0; k < dims_; ++k) q[k] = x[(i - 1) * dims_ + k];
    t.positions_m.push_back(q);
  }
  t.positions_m.push_back(last_);
  const int v0 = (segments_ - 1) * dims_;
  for (int i = 0; i < segments_; ++i) t.speeds_mps.push_back(x[v0 + i]);
  t.times_s = {t0_};
  t.retime();
  return t;
}

std::string TrajectoryNlp::describeRow(int row) const {
  if (row < 0 || row >= constraintCount()) return "row " + std::to_string(row);
  const NlpTerm& t = row_terms_[static_cast<std::size_t>(row_first_term_[static_cast<std::size_t>(row)])];
  std::ostringstream os;
  switch (t.kind) {
    case TermKind::SegmentTime: os << "flight time limit (eq 36)"; break;
    case TermKind::TimeDiff: os << "arrival time at waypoint " << t.segment; break;
    case TermKind::Turn: os << "turn limit at waypoint " << t.segment; break;
    case TermKind::Accel: os << "acceleration limit at waypoint " << t.segment; break;
    case TermKind::Mover:
      os << "clearance from moving obstacle " << t.mover << " on segment " << t.segment << " (s = " << t.s << ")";
      break;
    case TermKind::LengthCap: os << "length cap of segment " << t.segment; break;
    default: os << "row " << row; break;
  }
  return os.str();
}

ProblemSize TrajectoryNlp::size() const {
  ProblemSize s;
  s.waypoints = static_cast<std::size_t>(segments_) + 1;
  s.variables = static_cast<std::size_t>(variableCount());
  s.constraints = static_cast<std::size_t>(constraintCount());
  s.jacobian_nonzeros = jacobianNonzeros();
  s.hessian_nonzeros = hessianNonzeros();
  s.mover_constraints = mover_rows_;
  return s;
}

namespace {

// Gap between two axis-aligned boxes (0 when they overlap), metres.
double boxGap(const Vec3& alo, const Vec3& ahi, const Vec3& blo, const Vec3& bhi) {
  const Vec3 d = (blo - ahi).cwiseMax(alo - bhi).cwiseMax(0.0);
  return d.norm();
}

// The legs of a mover's path (closed for loops); a parked mover is one point.
std::vector<std::pair<Vec3, Vec3>> moverLegs(const core::MovingObstacle& m) {
  std::vector<std::pair<Vec3, Vec3>> legs;
  const auto& w = m.waypoints_m;
  if (w.size() == 1 || m.speed_mps <= 0.0) {
    legs.emplace_back(w.front(), w.front());
    return legs;
  }
  for (std::size_t i = 0; i + 1 < w.size(); ++i) legs.emplace_back(w[i], w[i + 1]);
  if (m.mode == core::MotionMode::Loop) legs.emplace_back(w.back(), w.front());
  return legs;
}

// Box around everywhere the obstacle's centre goes during [ta, tb].
Box moverSweptBox(const core::MovingObstacle& m, const std::vector<std::pair<Vec3, Vec3>>& legs, double ta,
                  double tb) {
  Box all{Vec3::Constant(kInf), Vec3::Constant(-kInf)};
  for (const auto& [p0, p1] : legs) {
    all.lo = all.lo.cwiseMin(p0.cwiseMin(p1));
    all.hi = all.hi.cwiseMax(p0.cwiseMax(p1));
  }
  const double cycle_s = m.speed_mps > 0.0 ? m.cycleLength() / m.speed_mps : 0.0;
  if (cycle_s <= 0.0 || tb - ta >= cycle_s) return all;
  // Positions every dt, each standing for the stretch of dt · speed around it.
  const int n = std::clamp(static_cast<int>(std::ceil((tb - ta) / 0.5)), 1, 400);
  const double dt = (tb - ta) / n;
  Box b{Vec3::Constant(kInf), Vec3::Constant(-kInf)};
  for (int k = 0; k <= n; ++k) {
    const Vec3 c = m.positionAt(ta + k * dt);
    b.lo = b.lo.cwiseMin(c);
    b.hi = b.hi.cwiseMax(c);
  }
  const Vec3 grow = Vec3::Constant(0.5 * dt * m.speed_mps);
  return {b.lo - grow, b.hi + grow};
}

// Mover samples of one segment: how many pieces and the half axes of the excluded box.
struct MoverPlan {
  int pieces = 0;  // 0: the obstacle never comes near this segment
  Vec3 axes = Vec3::Ones();
};

}  // namespace

NlpBuild buildTrajectoryNlp(const core::World& world, const core::UavParams& uav, const SmoothQuery& query,
                            const SmootherSettings& settings, const NlpRound& round) {
  settings.validate();
  uav.validate();
  NlpBuild out;
  const auto fail = [&](SmoothStatus status, const std::string& message) {
    out.status = status;
    out.message = message;
    return std::move(out);
  };
  if (!(query.load_kg >= 0.0) || !std::isfinite(query.load_kg)) {
    return fail(SmoothStatus::InvalidInput, "load_kg must be a finite number >= 0");
  }
  if (!std::isfinite(query.start_time_s)) return fail(SmoothStatus::InvalidInput, "start_time_s must be finite");
  if (!query.coarse_times_s.empty() && query.coarse_times_s.size() != query.coarse_path_m.size()) {
    return fail(SmoothStatus::InvalidInput, "coarse_times_s must be empty or hold one time per coarse point");
  }
  for (const Vec3& p : query.coarse_path_m) {
    if (!p.allFinite()) return fail(SmoothStatus::InvalidInput, "the coarse path has a non-finite point");
  }
  for (double t : query.coarse_times_s) {
    if (!std::isfinite(t)) return fail(SmoothStatus::InvalidInput, "the coarse path has a non-finite time");
  }

  // Eqs 34 and 35 as bounds on every segment speed.
  const double v_top = core::maxFeasibleSpeed(uav, query.load_kg);
  if (v_top < uav.min_speed_mps) {
    std::ostringstream os;
    os << "no speed satisfies eqs 34 and 35 with a load of " << query.load_kg << " kg: the thrust allows at most "
       << core::thrustSpeedLimit(uav, query.load_kg) << " m/s, v_min is " << uav.min_speed_mps << " m/s";
    return fail(SmoothStatus::Infeasible, os.str());
  }
  const double margin = settings.limit_margin;
  const double v_lo = uav.min_speed_mps * (1.0 + margin);
  const double v_hi = std::max(v_lo, v_top * (1.0 - margin));

  const double cs = world.cellSize();
  std::vector<double> warm_times;
  CorridorSettings cset;
  cset.safety_radius_m = uav.safety_radius_m;
  cset.growth_cells = settings.corridor_growth_cells;
  cset.altitude_band = true;
  const std::vector<Vec3> pts = refineForCorridor(
      world, uav, resamplePath(query.coarse_path_m, settings.max_segment_cells * cs, query.coarse_times_s, &warm_times),
      cset, &warm_times);
  if (pts.size() < 2) return fail(SmoothStatus::InvalidInput, "the coarse path needs at least two distinct points");
  const int n_seg = static_cast<int>(pts.size()) - 1;
  const bool planar = world.grid().is2D();
  const auto seg_len = [&](int i) {
    return (pts[static_cast<std::size_t>(i + 1)] - pts[static_cast<std::size_t>(i)]).norm();
  };

  const Corridor corridor = buildCorridor(world, uav, pts, cset);
  if (!corridor.ok) return fail(SmoothStatus::NoCorridor, corridor.message);
  if (!corridor.boxes.front().contains(pts.front(), 1e-9)) {
    return fail(SmoothStatus::NoCorridor, "the start " + fmt(pts.front()) +
                                              " lies outside its free box (closer than the safety radius to an "
                                              "obstacle, or outside the eq 33 altitude band)");
  }
  if (!corridor.boxes.back().contains(pts.back(), 1e-9)) {
    return fail(SmoothStatus::NoCorridor, "the goal " + fmt(pts.back()) +
                                              " lies outside its free box (closer than the safety radius to an "
                                              "obstacle, or outside the eq 33 altitude band)");
  }

  // Warm start: the planner's timing (shifted to start at start_time_s) or cruise speed.
  const double t_max = uav.max_flight_time_s * (1.0 - margin);
  std::vector<double> times(pts.size());
  std::vector<double> speeds(static_cast<std::size_t>(n_seg));
  const double cruise = std::clamp(uav.cruise_speed_mps, v_lo, v_hi);
  times[0] = query.start_time_s;
  for (int i = 0; i < n_seg; ++i) {
    const auto u = static_cast<std::size_t>(i);
    if (!warm_times.empty()) {
      const double dt = warm_times[u + 1] - warm_times[u];
      speeds[u] = dt > 0.0 ? std::clamp(seg_len(i) / dt, v_lo, v_hi) : v_hi;
      times[u + 1] = query.start_time_s + warm_times[u + 1] - warm_times.front();
    } else {
      speeds[u] = cruise;
      times[u + 1] = times[u] + seg_len(i) / cruise;
    }
  }
  out.initial.positions_m = pts;
  out.initial.speeds_mps = speeds;
  out.initial.load_kg = query.load_kg;
  out.initial.times_s = {query.start_time_s};
  out.initial.retime();
  // A later round starts from the previous result (same waypoints, so the same corridor).
  std::vector<Vec3> warm_points = pts;
  if (round.warm && round.warm->positions_m.size() == pts.size()) {
    warm_points = round.warm->positions_m;
    speeds = round.warm->speeds_mps;
    times = round.warm->times_s;
  }

  // Which segments each moving obstacle can reach: only those get rows (and then times are variables).
  const double pad_target =
      settings.mover_pad_m > 0.0 ? settings.mover_pad_m : std::max(uav.safety_radius_m, 0.1 * cs);
  const double shape = std::pow(3.0, 0.25);  // ‖u‖₄ = 3^¼ reaches out to 3^¼ a_k along an axis
  const std::vector<core::MovingObstacle>& movers = world.movers();
  std::vector<std::vector<MoverPlan>> mover_plans(movers.size(), std::vector<MoverPlan>(static_cast<std::size_t>(n_seg)));
  out.mover_rows.assign(movers.size(), std::vector<char>(static_cast<std::size_t>(n_seg), 0));
  bool timed = false;
  const double f = settings.mover_window_fraction;
  const double slack = settings.mover_window_slack_s;
  for (std::size_t m = 0; m < movers.size(); ++m) {
    const auto legs = moverLegs(movers[m]);
    const double rel = 1.0 + movers[m].speed_mps / v_lo;  // relative motion per metre flown, at worst
    for (int i = 0; i < n_seg; ++i) {
      const auto u = static_cast<std::size_t>(i);
      const double cap = 1.5 * seg_len(i);
      const int pieces = std::clamp(static_cast<int>(std::ceil(cap * rel / (2.0 * pad_target))), 1, 64);
      const double pad = cap * rel / (2.0 * pieces);
      const Vec3 a = movers[m].half_extent_m + Vec3::Constant(uav.safety_radius_m + pad);
      const Vec3 reach = shape * a;
      const Box& box = corridor.boxes[u];
      const bool forced = m < round.forced.size() && u < round.forced[m].size() && round.forced[m][u];
      bool near = forced;
      if (!near && settings.mover_rows_upfront) {
        const double ta = query.start_time_s + (1.0 - f) * (times[u] - query.start_time_s) - slack;
        const double tb = query.start_time_s + (1.0 + f) * (times[u + 1] - query.start_time_s) + slack;
        const Box swept = moverSweptBox(movers[m], legs, ta, tb);
        near = boxGap(box.lo, box.hi, swept.lo - reach, swept.hi + reach) <= 0.0;
      }
      if (!near) continue;
      mover_plans[m][u] = {pieces, a};
      out.mover_rows[m][u] = 1;
      timed = true;
    }
  }

  auto nlp = std::unique_ptr<TrajectoryNlp>(new TrajectoryNlp());
  TrajectoryNlp& P = *nlp;
  NlpBuilder b{P, {}, {}, {}};
  P.dims_ = planar ? 2 : 3;
  P.segments_ = n_seg;
  P.timed_ = timed;  // arrival times are variables (set below, where rows need them)
  P.first_ = pts.front();
  P.last_ = pts.back();
  P.fixed_z_ = pts.front().z();
  P.t0_ = query.start_time_s;
  P.load_kg_ = query.load_kg;
  P.energy_per_m_ = uav.energy_coeff * query.load_kg;
  P.w2_ = settings.smoothness_weight_s / (cs * cs);
  P.w3_ = settings.jerk_weight_s / (cs * cs);
  P.cos_turn_ = std::cos(uav.max_turn_angle_deg * (1.0 - margin) * M_PI / 180.0);
  P.eps2_ = (1e-6 * cs) * (1e-6 * cs);
  P.movers_ = movers;
  double total = 0.0;
  for (int i = 0; i < n_seg; ++i) total += seg_len(i);
  P.h_ = total / n_seg;

  // Arrival times are variables only at the ends of segments with moving-obstacle rows.
  b.time_var.assign(pts.size(), -1);
  std::vector<int> timed_points;
  for (int i = 0; i < n_seg; ++i) {
    bool rows = false;
    for (std::size_t m = 0; m < movers.size(); ++m) rows = rows || mover_plans[m][static_cast<std::size_t>(i)].pieces > 0;
    if (!rows) continue;
    for (int q : {i, i + 1}) {
      if (q > 0 && b.time_var[static_cast<std::size_t>(q)] < 0) {
        b.time_var[static_cast<std::size_t>(q)] = 0;
        timed_points.push_back(q);
      }
    }
  }
  std::sort(timed_points.begin(), timed_points.end());
  const int first_time_var = (n_seg - 1) * P.dims_ + n_seg;
  for (std::size_t k = 0; k < timed_points.size(); ++k) {
    b.time_var[static_cast<std::size_t>(timed_points[k])] = first_time_var + static_cast<int>(k);
  }

  // Variables and their bounds.
  const int n_var = first_time_var + static_cast<int>(timed_points.size());
  P.x_lo_.assign(static_cast<std::size_t>(n_var), -kInf);
  P.x_hi_.assign(static_cast<std::size_t>(n_var), kInf);
  P.x0_.assign(static_cast<std::size_t>(n_var), 0.0);
  for (int i = 1; i < n_seg; ++i) {
    const Box box =
        corridor.boxes[static_cast<std::size_t>(i - 1)].intersect(corridor.boxes[static_cast<std::size_t>(i)]);
    for (int k = 0; k < P.dims_; ++k) {
      const auto idx = static_cast<std::size_t>(b.posIndex(i, k));
      P.x_lo_[idx] = box.lo[k];
      P.x_hi_[idx] = std::max(box.lo[k], box.hi[k]);
      P.x0_[idx] = warm_points[static_cast<std::size_t>(i)][k];
    }
  }
  for (int i = 0; i < n_seg; ++i) {
    const auto idx = static_cast<std::size_t>(b.speedIndex(i));
    P.x_lo_[idx] = v_lo;
    P.x_hi_[idx] = v_hi;
    // Without moving obstacles nothing rewards flying slower than the bounds allow, so the solver
    // starts from the fastest feasible speed (fewer iterations); with them the planner's timing
    // matters and is kept.
    P.x0_[idx] = timed || round.warm ? speeds[static_cast<std::size_t>(i)] : v_hi;
  }
  for (int q : timed_points) {
    const auto idx = static_cast<std::size_t>(b.timeIndex(q));
    P.x_lo_[idx] = query.start_time_s;
    P.x_hi_[idx] = query.start_time_s + t_max;
    // Consistent with the warm speeds: the arrival-time rows hold at the start.
    double t = query.start_time_s;
    for (int j = 0; j < q; ++j) t += seg_len(j) / P.x0_[static_cast<std::size_t>(b.speedIndex(j))];
    P.x0_[idx] = t;
  }
  for (std::size_t i = 0; i < P.x0_.size(); ++i) P.x0_[i] = std::clamp(P.x0_[i], P.x_lo_[i], P.x_hi_[i]);

  // Objective: eq 32 (Σ l_i / v_i + ρ · load · Σ l_i) plus smoothness.
  for (int i = 0; i < n_seg; ++i) {
    NlpTerm t;
    t.np = 2;
    t.point = {i, i + 1, 0, 0};
    t.segment = i;
    t.kind = TermKind::SegmentTime;
    t.ns = 1;
    t.scalar[0] = b.speedIndex(i);
    P.objective_terms_.push_back(t);
    if (P.energy_per_m_ > 0.0) {
      t.kind = TermKind::Energy;
      t.ns = 0;
      P.objective_terms_.push_back(t);
    }
  }
  if (P.w2_ > 0.0) {
    for (int i = 1; i < n_seg; ++i) {
      NlpTerm t;
      t.kind = TermKind::Smooth;
      t.np = 3;
      t.point = {i - 1, i, i + 1, 0};
      t.coeff = {1.0, -2.0, 1.0, 0.0};
      t.weight = P.w2_;
      P.objective_terms_.push_back(t);
    }
  }
  if (P.w3_ > 0.0) {
    for (int i = 1; i + 1 < n_seg; ++i) {
      NlpTerm t;
      t.kind = TermKind::Smooth;
      t.np = 4;
      t.point = {i - 1, i, i + 1, i + 2};
      t.coeff = {-1.0, 3.0, -3.0, 1.0};
      t.weight = P.w3_;
      P.objective_terms_.push_back(t);
    }
  }

  // Constraint rows.
  const auto newRow = [&](double lo, double hi) {
    P.g_lo_.push_back(lo);
    P.g_hi_.push_back(hi);
    P.row_first_term_.push_back(static_cast<int>(P.row_terms_.size()));
    return static_cast<int>(P.g_lo_.size()) - 1;
  };
  const auto segmentTime = [&](int row, int i, double weight) {
    NlpTerm t;
    t.kind = TermKind::SegmentTime;
    t.row = row;
    t.np = 2;
    t.point = {i, i + 1, 0, 0};
    t.ns = 1;
    t.scalar[0] = b.speedIndex(i);
    t.weight = weight;
    t.segment = i;
    P.row_terms_.push_back(t);
  };
  {
    const int row = newRow(-kInf, t_max);  // eq 36: Σ l_i / v_i ≤ T_max
    for (int i = 0; i < n_seg; ++i) segmentTime(row, i, 1.0);
  }
  // Arrival times: t_q − t_p − Σ_{p ≤ j < q} l_j / v_j = 0 between consecutive timed points p < q
  // (p = 0 is the fixed start). Linear in the times, so no bilinear v · t terms.
  for (std::size_t k = 0; k < timed_points.size(); ++k) {
    const int q = timed_points[k];
    const int p = k == 0 ? 0 : timed_points[k - 1];
    NlpTerm t;
    t.kind = TermKind::TimeDiff;
    t.row = newRow(0.0, 0.0);
    t.ns = 2;
    t.scalar = {b.timeIndex(p), b.timeIndex(q), 0};
    t.segment = q;
    P.row_terms_.push_back(t);
    for (int j = p; j < q; ++j) segmentTime(t.row, j, -1.0);
  }
  if (uav.max_turn_angle_deg < 180.0) {
    for (int i = 1; i < n_seg; ++i) {
      NlpTerm t;
      t.kind = TermKind::Turn;
      t.row = newRow(0.0, kInf);
      t.np = 3;
      t.point = {i - 1, i, i + 1, 0};
      t.segment = i;
      P.row_terms_.push_back(t);
    }
  }
  const double a_max = uav.max_accel_mps2 * (1.0 - margin);
  for (int i = 0; i + 1 < n_seg; ++i) {
    NlpTerm t;
    t.kind = TermKind::Accel;
    t.row = newRow(-a_max, a_max);
    t.np = 3;
    t.point = {i, i + 1, i + 2, 0};
    t.ns = 2;
    t.scalar = {b.speedIndex(i), b.speedIndex(i + 1), 0};
    t.segment = i + 1;
    P.row_terms_.push_back(t);
  }
  std::vector<char> capped(static_cast<std::size_t>(n_seg), 0);
  for (std::size_t m = 0; m < movers.size(); ++m) {
    const auto& plans = mover_plans[m];
    for (int i = 0; i < n_seg; ++i) {
      const MoverPlan& mp = plans[static_cast<std::size_t>(i)];
      if (mp.pieces == 0) continue;
      capped[static_cast<std::size_t>(i)] = 1;
      const bool close_end = i + 1 == n_seg || plans[static_cast<std::size_t>(i + 1)].pieces == 0;
      for (int j = 0; j <= mp.pieces; ++j) {
        if (j == mp.pieces && !close_end) continue;  // the next segment's first sample is this point
        if (j == 0 && i == 0) continue;              // the start at t_0 is fixed: nothing to constrain
        NlpTerm t;
        t.kind = TermKind::Mover;
        t.row = newRow(0.0, kInf);
        t.np = 2;
        t.point = {i, i + 1, 0, 0};
        t.ns = 2;
        t.scalar = {b.timeIndex(i), b.timeIndex(i + 1), 0};
        t.mover = static_cast<int>(m);
        t.s = static_cast<double>(j) / mp.pieces;
        t.axes = mp.axes;
        t.segment = i;
        P.row_terms_.push_back(t);
        ++P.mover_rows_;
      }
    }
  }
  if (n_seg > 1) {  // a single segment between the fixed ends has no freedom to cap
    for (int i = 0; i < n_seg; ++i) {
      if (!capped[static_cast<std::size_t>(i)]) continue;
      NlpTerm t;
      t.kind = TermKind::LengthCap;
      t.row = newRow(-kInf, 0.0);
      t.np = 2;
      t.point = {i, i + 1, 0, 0};
      t.cap2 = 2.25 * seg_len(i) * seg_len(i);
      t.segment = i;
      P.row_terms_.push_back(t);
    }
  }

  // Sparsity structure.
  b.jac_index.reserve(P.row_terms_.size() * 8);
  b.hess_index.reserve(static_cast<std::size_t>(n_var) * 16);
  for (auto& t : P.objective_terms_) b.wire(t);
  for (auto& t : P.row_terms_) b.wire(t);

  out.smoothness_before = P.smoothness(P.x0_.data());
  out.nlp = std::move(nlp);
  out.status = SmoothStatus::Solved;
  return out;
}

namespace {

// Everything about a result that does not depend on the solver: the trajectory at x, eq 32 after,
// smoothness, the NLP's own violation and the validator's report. A converged status becomes
// Infeasible when x violates the NLP by more than `violation_tol` (naming the row).
void finishResult(const core::World& world, const core::UavParams& uav, const TrajectoryNlp& nlp,
                  const std::vector<double>& x, double violation_tol, SmoothResult& result) {
  result.trajectory = nlp.trajectory(x.data());
  result.after = core::evaluateObjective(result.trajectory, uav);
  result.smoothness_after = nlp.smoothness(x.data());
  result.size = nlp.size();
  std::string where;
  result.max_constraint_violation = nlp.maxViolation(x.data(), &where);
  if (result.converged() && result.max_constraint_violation > violation_tol) {
    std::ostringstream os;
    os << result.solver << " stopped (" << result.solver_status << ") at a point that violates the " << where
       << " by " << result.max_constraint_violation;
    result.status = SmoothStatus::Infeasible;
    result.message = os.str();
  } else if (!result.converged() && result.status != SmoothStatus::MaxIterations &&
             result.status != SmoothStatus::Timeout && result.max_constraint_violation > violation_tol) {
    result.status = SmoothStatus::Infeasible;  // e.g. SLSQP's "incompatible constraints"
  }
  result.validation = core::validateTrajectory(world, result.trajectory, uav);
}

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

SmoothResult runSmoothing(const core::World& world, const core::UavParams& uav, const SmoothQuery& query,
                          const SmootherSettings& settings, const std::string& solver, const NlpSolveFn& solve) {
  SmoothResult result;
  result.solver = solver;
  NlpRound round;
  core::Trajectory previous;
  for (int r = 0; r < settings.max_mover_rounds; ++r) {
    const auto t_setup = std::chrono::steady_clock::now();
    NlpBuild build = buildTrajectoryNlp(world, uav, query, settings, round);
    result.setup_ms += msSince(t_setup);
    if (r == 0) {
      result.initial = build.initial;
      if (!build.initial.positions_m.empty()) result.before = core::evaluateObjective(build.initial, uav);
      result.smoothness_before = build.smoothness_before;
    }
    if (!build.nlp) {
      result.status = build.status;
      result.message = build.message;
      result.solver_status = "not_run";
      return result;
    }
    result.message.clear();
    const std::vector<double> x = solve(*build.nlp, result);
    ++result.rounds;
    if (!result.converged() && result.message.empty()) result.message = solver + " returned " + result.solver_status;
    finishResult(world, uav, *build.nlp, x, 1e-5, result);
    if (!result.converged() || world.movers().empty()) break;
    // Rows for the obstacle nearest to every moving collision, where the window left them out.
    bool added = false;
    round.forced = build.mover_rows;
    for (const core::Violation& v : result.validation.violations) {
      if (v.kind != core::ViolationKind::MovingCollision) continue;
      std::size_t nearest = 0;
      double best = kInf;
      for (std::size_t m = 0; m < world.movers().size(); ++m) {
        const double d = world.movers()[m].distance(v.where_m, v.t_s);
        if (d < best) {
          best = d;
          nearest = m;
        }
      }
      auto& row = round.forced[nearest];
      const auto k = static_cast<std::size_t>(settings.mover_row_neighbours);
      const std::size_t lo = v.segment > k ? v.segment - k : 0;
      for (std::size_t s = lo; s <= v.segment + k && s < row.size(); ++s) {
        if (!row[s]) added = true;
        row[s] = 1;
      }
    }
    if (!added) break;
    // The first repeat starts from the planner's timing, which dodged the obstacles; later ones
    // from the last result, which already has rows for the earlier collisions.
    previous = result.trajectory;
    round.warm = r == 0 ? nullptr : &previous;
  }
  if (!result.validation.ok()) {
    const core::Violation& v = result.validation.violations.front();
    std::ostringstream os;
    if (!result.message.empty()) os << result.message << "; ";
    os << "validation: " << result.validation.brief() << " (first: " << v.what << ")";
    result.message = os.str();
  }
  return result;
}

}  // namespace gmaponet::opt
