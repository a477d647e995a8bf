#pragma once
/// @file Internal to the trajectory NLP (not installed, not for other folders): the blocks of terms
/// a TrajectoryNlp holds (one block per family of opt/terms/, each term with the global slots its
/// local derivatives scatter into) and NlpBuilder, which adds terms family by family and wires them
/// into the sparsity structure. Shared by trajectory_nlp.cpp (evaluation), nlp_builder.cpp (the
/// families) and trajectory_nlp_build.cpp (bounds, warm start, which rows exist).

#include <array>
#include <limits>
#include <tuple>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

#include "opt/nlp_term.hpp"
#include "opt/terms/accel.hpp"
#include "opt/terms/energy.hpp"
#include "opt/terms/length_cap.hpp"
#include "opt/terms/mover_clearance.hpp"
#include "opt/terms/segment_time.hpp"
#include "opt/terms/smoothness.hpp"
#include "opt/terms/time_link.hpp"
#include "opt/terms/turn.hpp"
#include "opt/trajectory_nlp.hpp"

namespace gmaponet::opt {

namespace detail {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

// Where one term's local derivatives go in the global vectors (filled when the term is added).
struct TermSlots {
  int row = -1;                               // constraint row, −1 for objective terms
  std::array<int, kMaxTermLocals> gidx{};     // global variable per local (−1: fixed)
  std::array<int, kMaxTermLocals> jac_pos{};  // Jacobian nonzero per local (−1: none)
  // Hessian nonzeros the term touches: (a · nloc + b, nonzero) for its structural pairs a ≥ b, in
  // the order a, then b (so that the sums are formed in the same order as a full nloc × nloc scan).
  std::vector<std::pair<int, int>> hess_pos;
};

// The terms of one family and their slots.
template <class Term>
struct TermBlock {
  std::vector<Term> terms;
  std::vector<TermSlots> slots;
};

// Position of a block type in a tuple of blocks.
template <class T, class Tuple>
struct BlockIndex;
template <class T, class... Rest>
struct BlockIndex<T, std::tuple<T, Rest...>> : std::integral_constant<int, 0> {};
template <class T, class U, class... Rest>
struct BlockIndex<T, std::tuple<U, Rest...>>
    : std::integral_constant<int, 1 + BlockIndex<T, std::tuple<Rest...>>::value> {};

template <class Tuple, class F>
void forEachBlock(Tuple& blocks, F&& f) {
  std::apply([&](auto&... b) { (f(b), ...); }, blocks);
}

}  // namespace detail

// The objective is Σ of the objective blocks, row r of g is Σ of the row blocks' terms with row r.
struct TrajectoryNlp::Terms {
  template <class Term>
  using Block = detail::TermBlock<Term>;
  std::tuple<Block<terms::SegmentTime>, Block<terms::Energy>, Block<terms::Smoothness>> objective;
  std::tuple<Block<terms::SegmentTime>, Block<terms::TimeLink>, Block<terms::Turn>, Block<terms::Accel>,
             Block<terms::MoverClearance>, Block<terms::LengthCap>>
      rows;
  std::vector<std::pair<int, int>> row_first;  // per row: (block in `rows`, term) of its first term, for messages
};

// Adds terms family by family and wires each into the sparsity structure as it is added, so that
// the nonzero order is the order of the add… calls (friend of TrajectoryNlp; nlp_builder.cpp).
class NlpBuilder {
 public:
  explicit NlpBuilder(TrajectoryNlp& nlp);

  /// A new constraint row lo ≤ g ≤ hi.
  int newRow(double lo, double hi);
  /// Eq 32's time term Σ l_i / v_i and, with a load, its energy term ρ · load · Σ l_i.
  void addEq32(double energy_per_m, double eps2);
  /// w |Σ_j c_j p_{i−1+j}|² for every window of the stencil's length that fits the path.
  void addSmoothness(double weight, const std::array<double, 4>& stencil, int points);
  /// Eq 36: Σ l_i / v_i ≤ T_max.
  void addFlightTimeRow(double t_max, double eps2);
  /// t_q − t_p − Σ_{p ≤ j < q} l_j / v_j = 0 between consecutive timed points p < q (p = 0: t_0).
  void addTimeLinks(double eps2);
  /// Turn rows at every interior waypoint.
  void addTurnRows(double cos_max, double h, double eps2);
  /// Acceleration rows between consecutive segments.
  void addAccelRows(double a_max, double eps2);
  /// Clearance rows of `mover` at pieces + 1 samples of `segment` (the last only where the next
  /// segment has no rows for it, the first not at the fixed start).
  void addMoverRows(int mover, int segment, int pieces, const core::Vec3& axes, bool close_end);
  /// |d_i|² ≤ l_cap² on a segment with clearance rows.
  void addLengthCap(int segment, double cap2, double h);

 private:
  TermVariables segmentPoints(int i) const;
  terms::SegmentTime segmentTime(int i, double weight, double eps2) const;
  template <class Term>
  void addObjective(const Term& t);
  template <class Term>
  void addRow(int row, const Term& t);
  // Global indices of the locals, and the Jacobian / Hessian nonzeros they touch (new ones appended).
  template <class Term>
  detail::TermSlots wire(const TermVariables& v, int row);

  TrajectoryNlp& nlp_;
  std::unordered_map<long long, int> jac_index_;
  std::unordered_map<long long, int> hess_index_;
};

}  // namespace gmaponet::opt
