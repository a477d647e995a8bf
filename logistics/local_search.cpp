#include "logistics/local_search.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <set>

namespace gmaponet::logistics {

namespace {

constexpr double kMoveEps = 1e-7;
constexpr int kCircle = 65536;
const double kPi = std::acos(-1.0);

int positiveMod(int a) {
  return ((a % kCircle) + kCircle) % kCircle;
}

/// `nodes` without index `removed` (-1: none), with `c` inserted after original index `after` (-1: at
/// the start; -2: not inserted).
std::vector<int> removeInsert(const std::vector<int>& nodes, int removed, int c, int after) {
  std::vector<int> out;
  out.reserve(nodes.size() + 1);
  if (after == -1) out.push_back(c);
  for (int k = 0; k < static_cast<int>(nodes.size()); ++k) {
    if (k != removed) out.push_back(nodes[static_cast<std::size_t>(k)]);
    if (k == after) out.push_back(c);
  }
  return out;
}

}  // namespace

std::vector<std::vector<int>> granularNeighbours(const VrpProblem& p, int k) {
  const int n = static_cast<int>(p.customers());
  std::vector<std::set<int>> related(static_cast<std::size_t>(n) + 1);
  std::vector<std::pair<double, int>> candidates;
  for (int u = 1; u <= n; ++u) {
    candidates.clear();
    const TimeWindow wu = p.windowOf(u);
    for (int v = 1; v <= n; ++v) {
      if (v == u) continue;
      double c = p.distance[static_cast<std::size_t>(v)][static_cast<std::size_t>(u)];
      if (p.hasTimeWindows()) {
        // Serving u right after v: waiting and time warp at u when v is served as early / late as allowed.
        const TimeWindow wv = p.windowOf(v);
        const double t = p.travelTime(v, u) + p.serviceOf(v);
        c += 0.2 * std::max(wu.earliest - t - wv.latest, 0.0) + 1.0 * std::max(wv.earliest + t - wu.latest, 0.0);
      }
      candidates.emplace_back(c, v);
    }
    const auto keep =
        static_cast<std::ptrdiff_t>(std::min<std::size_t>(static_cast<std::size_t>(k), candidates.size()));
    std::partial_sort(candidates.begin(), candidates.begin() + keep, candidates.end());
    for (std::ptrdiff_t i = 0; i < keep; ++i) {
      const int v = candidates[static_cast<std::size_t>(i)].second;
      related[static_cast<std::size_t>(u)].insert(v);
      related[static_cast<std::size_t>(v)].insert(u);
    }
  }
  std::vector<std::vector<int>> out(related.size());
  for (std::size_t u = 0; u < related.size(); ++u) out[u].assign(related[u].begin(), related[u].end());
  return out;
}

void LocalSearch::Sector::extend(int angle) {
  if (empty) {
    start = end = angle;
    empty = false;
    return;
  }
  if (positiveMod(angle - start) <= positiveMod(end - start)) return;  // already inside
  if (positiveMod(angle - end) <= positiveMod(start - angle)) {
    end = angle;
  } else {
    start = angle;
  }
}

bool LocalSearch::Sector::overlaps(const Sector& o) const {
  if (empty || o.empty) return false;
  return positiveMod(o.start - start) <= positiveMod(end - start) ||
         positiveMod(start - o.start) <= positiveMod(o.end - o.start);
}

LocalSearch::LocalSearch(const SegmentAlgebra& algebra, std::vector<std::vector<int>> neighbours, bool swap_star)
    : algebra_(&algebra), neighbours_(std::move(neighbours)), swap_star_(swap_star) {
  const VrpProblem& p = algebra.problem();
  have_angles_ = !p.coords.empty();
  if (have_angles_) {
    angle_.resize(p.coords.size());
    for (std::size_t i = 0; i < p.coords.size(); ++i) {
      const double a = std::atan2(p.coords[i].second - p.coords[0].second, p.coords[i].first - p.coords[0].first);
      angle_[i] = positiveMod(static_cast<int>(std::lround(32768.0 * (1.0 + a / kPi))));
    }
  }
  linear_ = algebra.linearCost();
  symmetric_ = true;
  for (std::size_t i = 0; i < p.distance.size() && symmetric_; ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (p.distance[i][j] != p.distance[j][i]) {
        symmetric_ = false;
        break;
      }
    }
  }
  route_of_.assign(p.demand.size(), -1);
  pos_of_.assign(p.demand.size(), -1);
}

void LocalSearch::load(const std::vector<Route>& routes) {
  routes_.clear();
  for (const Route& r : routes) {
    if (r.empty()) continue;
    routes_.emplace_back();
    routes_.back().nodes = r;
  }
  for (std::size_t r = 0; r < routes_.size(); ++r) update(static_cast<int>(r));
  ensureEmptyRoute();
}

std::vector<Route> LocalSearch::exportRoutes() const {
  std::vector<Route> out;
  for (const RouteData& r : routes_) {
    if (!r.nodes.empty()) out.push_back(r.nodes);
  }
  return out;
}

void LocalSearch::update(int r) {
  const SegmentAlgebra& a = *algebra_;
  RouteData& R = routes_[static_cast<std::size_t>(r)];
  const std::size_t len = R.nodes.size();
  R.prefix.resize(len + 1);
  R.suffix.resize(len + 1);
  R.prefix[0] = a.start();
  for (std::size_t k = 0; k < len; ++k) R.prefix[k + 1] = a.push(R.prefix[k], R.nodes[k]);
  R.suffix[len] = a.node(0);
  for (std::size_t k = len; k-- > 0;) R.suffix[k] = a.concat(a.node(R.nodes[k]), R.suffix[k + 1]);
  R.penalised = len == 0 ? 0.0 : a.penalisedCost(a.push(R.prefix[len], 0), w_);
  R.cum_forward.assign(len + 2, 0.0);
  R.cum_reverse.assign(len + 2, 0.0);
  for (std::size_t e = 0; e + 1 < len + 2; ++e) {
    const int from = e == 0 ? 0 : R.nodes[e - 1];
    const int to = e + 1 == len + 1 ? 0 : R.nodes[e];
    R.cum_forward[e + 1] = R.cum_forward[e] + a.distance(from, to);
    R.cum_reverse[e + 1] = R.cum_reverse[e] + a.distance(to, from);
  }
  R.modified = moves_;
  R.sector = Sector{};
  for (std::size_t k = 0; k < len; ++k) {
    route_of_[static_cast<std::size_t>(R.nodes[k])] = r;
    pos_of_[static_cast<std::size_t>(R.nodes[k])] = static_cast<int>(k);
    if (have_angles_) R.sector.extend(angle_[static_cast<std::size_t>(R.nodes[k])]);
  }
}

void LocalSearch::ensureEmptyRoute() {
  for (const RouteData& r : routes_) {
    if (r.nodes.empty()) return;
  }
  routes_.emplace_back();
  update(static_cast<int>(routes_.size()) - 1);
}

void LocalSearch::commit(int r, std::vector<int> nodes) {
  routes_[static_cast<std::size_t>(r)].nodes = std::move(nodes);
}

double LocalSearch::close(RouteState s, const int* mid, std::size_t m, const RouteData& tail, std::size_t k) const {
  const SegmentAlgebra& a = *algebra_;
  for (std::size_t i = 0; i < m; ++i) s = a.push(s, mid[i]);
  if (s.segment.last == 0 && k == tail.nodes.size()) return 0.0;  // nothing left: an empty route
  if (a.concatenable()) {
    s = a.append(s, tail.suffix[k]);
  } else {
    for (std::size_t q = k; q < tail.nodes.size(); ++q) s = a.push(s, tail.nodes[q]);
    s = a.push(s, 0);
  }
  return a.penalisedCost(s, w_);
}

double LocalSearch::price(const std::vector<int>& nodes) const {
  if (nodes.empty()) return 0.0;
  const SegmentAlgebra& a = *algebra_;
  RouteState s = a.start();
  for (int c : nodes) s = a.push(s, c);
  return a.penalisedCost(a.push(s, 0), w_);
}

bool LocalSearch::tryPair(int u, int rv, int j) {
  return route_of_[static_cast<std::size_t>(u)] == rv ? tryIntra(u, j) : tryInter(u, rv, j);
}

double LocalSearch::boundOf(double distance, double load) const {
  const SegmentAlgebra& a = *algebra_;
  return a.linearCost() * distance + w_.load * a.excessLoad(load) + w_.distance * a.excessDistance(distance);
}

double LocalSearch::bound(const Piece& x) const {
  const SegmentAlgebra& a = *algebra_;
  const VrpProblem& p = a.problem();
  double distance = x.pre->segment.distance;
  double load = x.pre->segment.load;
  int last = x.pre->segment.last;
  for (std::size_t i = 0; i < x.m; ++i) {
    distance += a.distance(last, x.mid[i]);
    load += p.demand[static_cast<std::size_t>(x.mid[i])];
    last = x.mid[i];
  }
  if (last == 0 && x.k == x.tail->nodes.size()) return 0.0;  // an empty route
  const RouteSegment& tail = x.tail->suffix[x.k];
  distance += a.distance(last, tail.first) + tail.distance;
  load += tail.load;
  return boundOf(distance, load);
}

bool LocalSearch::improves(const Piece& x, const Piece& y, double base) const {
  // The bound is exact for distance objectives, so only the other models pay for a full price.
  if (bound(x) + bound(y) >= base) return false;
  if (algebra_->distanceOnly()) return true;
  return close(*x.pre, x.mid, x.m, *x.tail, x.k) + close(*y.pre, y.mid, y.m, *y.tail, y.k) < base;
}

bool LocalSearch::tryInter(int u, int rv, int j) {
  const int ru = route_of_[static_cast<std::size_t>(u)];
  const RouteData& U = routes_[static_cast<std::size_t>(ru)];
  const RouteData& V = routes_[static_cast<std::size_t>(rv)];
  const auto i = static_cast<std::size_t>(pos_of_[static_cast<std::size_t>(u)]);
  const std::size_t lu = U.nodes.size();
  const std::size_t lv = V.nodes.size();
  const int x = i + 1 < lu ? U.nodes[i + 1] : 0;
  const int v = j >= 0 ? V.nodes[static_cast<std::size_t>(j)] : 0;
  const int y = static_cast<std::size_t>(j + 1) < lv ? V.nodes[static_cast<std::size_t>(j + 1)] : 0;
  const auto jv = static_cast<std::size_t>(j + 1);  // index "right after v"
  const double base = U.penalised + V.penalised - kMoveEps;
  const auto apply = [&](std::vector<int> nu, std::vector<int> nv) {
    ++moves_;
    commit(ru, std::move(nu));
    commit(rv, std::move(nv));
    update(ru);
    update(rv);
    ensureEmptyRoute();
    return true;
  };
  const auto spliced = [](const std::vector<int>& nodes, std::size_t at, std::size_t drop,
                          std::initializer_list<int> add) {
    std::vector<int> out(nodes.begin(), nodes.begin() + static_cast<std::ptrdiff_t>(at));
    out.insert(out.end(), add.begin(), add.end());
    out.insert(out.end(), nodes.begin() + static_cast<std::ptrdiff_t>(at + drop), nodes.end());
    return out;
  };
  int mu[2];
  int mv[2];

  // M1: u after v.
  mv[0] = u;
  if (improves({&U.prefix[i], nullptr, 0, &U, i + 1}, {&V.prefix[jv], mv, 1, &V, jv}, base)) {
    return apply(spliced(U.nodes, i, 1, {}), spliced(V.nodes, jv, 0, {u}));
  }
  if (x != 0) {
    // M2: (u, x) after v; M3: (x, u) after v.
    mv[0] = u;
    mv[1] = x;
    if (improves({&U.prefix[i], nullptr, 0, &U, i + 2}, {&V.prefix[jv], mv, 2, &V, jv}, base)) {
      return apply(spliced(U.nodes, i, 2, {}), spliced(V.nodes, jv, 0, {u, x}));
    }
    mv[0] = x;
    mv[1] = u;
    if (improves({&U.prefix[i], nullptr, 0, &U, i + 2}, {&V.prefix[jv], mv, 2, &V, jv}, base)) {
      return apply(spliced(U.nodes, i, 2, {}), spliced(V.nodes, jv, 0, {x, u}));
    }
  }
  if (j >= 0) {
    const auto jj = static_cast<std::size_t>(j);
    // M4: swap u and v.
    mu[0] = v;
    mv[0] = u;
    if (u < v && improves({&U.prefix[i], mu, 1, &U, i + 1}, {&V.prefix[jj], mv, 1, &V, jj + 1}, base)) {
      return apply(spliced(U.nodes, i, 1, {v}), spliced(V.nodes, jj, 1, {u}));
    }
    if (x != 0) {
      // M5: (u, x) with v.
      mv[1] = x;
      if (improves({&U.prefix[i], mu, 1, &U, i + 2}, {&V.prefix[jj], mv, 2, &V, jj + 1}, base)) {
        return apply(spliced(U.nodes, i, 2, {v}), spliced(V.nodes, jj, 1, {u, x}));
      }
      // M6: (u, x) with (v, y).
      mu[1] = y;
      if (y != 0 && u < v && improves({&U.prefix[i], mu, 2, &U, i + 2}, {&V.prefix[jj], mv, 2, &V, jj + 2}, base)) {
        return apply(spliced(U.nodes, i, 2, {v, y}), spliced(V.nodes, jj, 2, {u, x}));
      }
    }
  }
  // M8: (u, x), (v, y) -> (u, v), (x, y): U keeps its head and takes V's head reversed; V takes U's
  // tail reversed. With symmetric distances the reversed pieces have the forward lengths, so the bound
  // needs no walk.
  if (jv > 0 || x != 0) {
    bool candidate = true;
    if (symmetric_) {
      const SegmentAlgebra& a = *algebra_;
      const double du = U.prefix[i + 1].segment.distance +
                        (jv > 0 ? a.distance(u, v) + V.prefix[jv].segment.distance : a.distance(u, 0));
      const double qu = U.prefix[i + 1].segment.load + V.prefix[jv].segment.load;
      double dv = 0.0;
      if (x != 0) {
        dv = U.suffix[i + 1].distance + a.distance(x, y) + V.suffix[jv].distance;
      } else if (jv < lv) {
        dv = a.distance(0, y) + V.suffix[jv].distance;
      }
      const double qv = U.suffix[i + 1].load + V.suffix[jv].load;
      candidate = boundOf(du, qu) + (dv > 0.0 ? boundOf(dv, qv) : 0.0) < base;
    }
    if (candidate) {
      buffer_a_.assign(V.nodes.rbegin() + static_cast<std::ptrdiff_t>(lv - jv), V.nodes.rend());
      buffer_b_.assign(U.nodes.rbegin(), U.nodes.rbegin() + static_cast<std::ptrdiff_t>(lu - i - 1));
      const RouteState depot = algebra_->start();
      if (improves({&U.prefix[i + 1], buffer_a_.data(), buffer_a_.size(), &V, lv},
                   {&depot, buffer_b_.data(), buffer_b_.size(), &V, jv}, base)) {
        std::vector<int> nu(U.nodes.begin(), U.nodes.begin() + static_cast<std::ptrdiff_t>(i + 1));
        nu.insert(nu.end(), buffer_a_.begin(), buffer_a_.end());
        std::vector<int> nv = buffer_b_;
        nv.insert(nv.end(), V.nodes.begin() + static_cast<std::ptrdiff_t>(jv), V.nodes.end());
        return apply(std::move(nu), std::move(nv));
      }
    }
  }
  // M9: (u, x), (v, y) -> (u, y), (v, x): the tails are exchanged.
  if ((x != 0 || y != 0) &&
      improves({&U.prefix[i + 1], nullptr, 0, &V, jv}, {&V.prefix[jv], nullptr, 0, &U, i + 1}, base)) {
    std::vector<int> nu(U.nodes.begin(), U.nodes.begin() + static_cast<std::ptrdiff_t>(i + 1));
    nu.insert(nu.end(), V.nodes.begin() + static_cast<std::ptrdiff_t>(jv), V.nodes.end());
    std::vector<int> nv(V.nodes.begin(), V.nodes.begin() + static_cast<std::ptrdiff_t>(jv));
    nv.insert(nv.end(), U.nodes.begin() + static_cast<std::ptrdiff_t>(i + 1), U.nodes.end());
    return apply(std::move(nu), std::move(nv));
  }
  return false;
}

bool LocalSearch::acceptIntra(int r, const std::vector<int>& candidate) {
  RouteData& R = routes_[static_cast<std::size_t>(r)];
  const std::size_t len = R.nodes.size();
  std::size_t a = 0;
  while (a < len && candidate[a] == R.nodes[a]) ++a;
  if (a == len) return false;
  std::size_t b = len;
  while (b > a && candidate[b - 1] == R.nodes[b - 1]) --b;
  const Piece piece{&R.prefix[a], candidate.data() + a, b - a, &R, b};
  const double base = R.penalised - kMoveEps;
  if (bound(piece) >= base) return false;
  if (!algebra_->distanceOnly() && close(*piece.pre, piece.mid, piece.m, R, b) >= base) return false;
  ++moves_;
  R.nodes = candidate;
  update(r);
  return true;
}

double LocalSearch::blocksDistance(const RouteData& R, const Block* blocks, int count) const {
  // Extended indices: 0 is the depot at the start, 1 … len the customers, len + 1 the depot at the end.
  const auto node = [&](int e) {
    return e == 0 || e == static_cast<int>(R.nodes.size()) + 1 ? 0 : R.nodes[static_cast<std::size_t>(e - 1)];
  };
  double d = 0.0;
  int last = -1;
  for (int b = 0; b < count; ++b) {
    const Block& k = blocks[b];
    if (k.from > k.to) continue;
    const int first = k.reversed ? k.to : k.from;
    if (last >= 0) d += algebra_->distance(node(last), node(first));
    d += k.reversed ? R.cum_reverse[static_cast<std::size_t>(k.to)] - R.cum_reverse[static_cast<std::size_t>(k.from)]
                    : R.cum_forward[static_cast<std::size_t>(k.to)] - R.cum_forward[static_cast<std::size_t>(k.from)];
    last = k.reversed ? k.from : k.to;
  }
  return d;
}

bool LocalSearch::tryBlocks(int r, const Block* blocks, int count) {
  RouteData& R = routes_[static_cast<std::size_t>(r)];
  const double base = R.penalised - kMoveEps;
  if (boundOf(blocksDistance(R, blocks, count), R.prefix.back().segment.load) >= base) return false;
  const int len = static_cast<int>(R.nodes.size());
  candidate_.clear();
  for (int b = 0; b < count; ++b) {
    const Block& k = blocks[b];
    const int from = std::max(k.from, 1);
    const int to = std::min(k.to, len);
    if (k.reversed) {
      for (int e = to; e >= from; --e) candidate_.push_back(R.nodes[static_cast<std::size_t>(e - 1)]);
    } else {
      for (int e = from; e <= to; ++e) candidate_.push_back(R.nodes[static_cast<std::size_t>(e - 1)]);
    }
  }
  return acceptIntra(r, candidate_);
}

bool LocalSearch::tryIntra(int u, int j) {
  const int r = route_of_[static_cast<std::size_t>(u)];
  const int len = static_cast<int>(routes_[static_cast<std::size_t>(r)].nodes.size());
  const int i = pos_of_[static_cast<std::size_t>(u)];
  const bool has_x = i + 1 < len;
  const int v = j >= 0 ? routes_[static_cast<std::size_t>(r)].nodes[static_cast<std::size_t>(j)] : 0;
  // In extended indices (+1): u at I, v at J; the depots at 0 and len + 1.
  const int I = i + 1;
  const int J = j + 1;
  const int end = len + 1;
  Block b[5];
  // The block [s, e] moved right after extended index `after`, optionally reversed.
  const auto relocate = [&](int s, int e, int after, bool reversed) {
    if (after > e) {
      b[0] = {0, s - 1, false};
      b[1] = {e + 1, after, false};
      b[2] = {s, e, reversed};
      b[3] = {after + 1, end, false};
    } else {
      b[0] = {0, after, false};
      b[1] = {s, e, reversed};
      b[2] = {after + 1, s - 1, false};
      b[3] = {e + 1, end, false};
    }
    return tryBlocks(r, b, 4);
  };
  const auto exchange = [&](int s1, int e1, int s2, int e2) {
    if (s2 < s1) {
      std::swap(s1, s2);
      std::swap(e1, e2);
    }
    b[0] = {0, s1 - 1, false};
    b[1] = {s2, e2, false};
    b[2] = {e1 + 1, s2 - 1, false};
    b[3] = {s1, e1, false};
    b[4] = {e2 + 1, end, false};
    return tryBlocks(r, b, 5);
  };
  // M1, M2, M3: relocations after v.
  if (j != i && j != i - 1 && relocate(I, I, J, false)) return true;
  if (has_x && j != i && j != i + 1) {
    if (j != i - 1 && relocate(I, I + 1, J, false)) return true;
    if (relocate(I, I + 1, J, true)) return true;
  }
  if (j < 0) return false;
  // M4, M5, M6: exchanges.
  if (u < v && exchange(I, I, J, J)) return true;
  if (has_x && j != i && j != i + 1 && exchange(I, I + 1, J, J)) return true;
  if (has_x && u < v && j + 1 < len && (j + 1 < i || j > i + 1) && exchange(I, I + 1, J, J + 1)) return true;
  // M7: 2-opt, the stretch x … v reversed.
  if (j > i + 1) {
    b[0] = {0, I, false};
    b[1] = {I + 1, J, true};
    b[2] = {J + 1, end, false};
    if (tryBlocks(r, b, 3)) return true;
  }
  return false;
}

void LocalSearch::top3(const RouteData& into, int c, Insertion best[3]) const {
  const SegmentAlgebra& a = *algebra_;
  const int cu = c;
  for (int t = 0; t < 3; ++t) best[t] = Insertion{};
  const int len = static_cast<int>(into.nodes.size());
  for (int p = -1; p < len; ++p) {
    const int P = p >= 0 ? into.nodes[static_cast<std::size_t>(p)] : 0;
    const int S = p + 1 < len ? into.nodes[static_cast<std::size_t>(p + 1)] : 0;
    const double cost = linear_ * (a.distance(P, cu) + a.distance(cu, S) - a.distance(P, S));
    for (int t = 0; t < 3; ++t) {
      if (best[t].after == -2 || cost < best[t].cost) {
        for (int m = 2; m > t; --m) best[m] = best[m - 1];
        best[t] = {cost, p};
        break;
      }
    }
  }
}

bool LocalSearch::swapStar(int ra, int rb) {
  const RouteData& A = routes_[static_cast<std::size_t>(ra)];
  const RouteData& B = routes_[static_cast<std::size_t>(rb)];
  const SegmentAlgebra& alg = *algebra_;
  const VrpProblem& p = alg.problem();
  const auto d = [&](int i, int j) { return alg.distance(i, j); };
  const int la = static_cast<int>(A.nodes.size());
  const int lb = static_cast<int>(B.nodes.size());
  if (la == 0 || lb == 0) return false;
  const auto removal = [&](const RouteData& R, int k) {
    const int len = static_cast<int>(R.nodes.size());
    const int P = k > 0 ? R.nodes[static_cast<std::size_t>(k - 1)] : 0;
    const int S = k + 1 < len ? R.nodes[static_cast<std::size_t>(k + 1)] : 0;
    const int U = R.nodes[static_cast<std::size_t>(k)];
    return linear_ * (d(P, S) - d(P, U) - d(U, S));
  };
  const auto in_place = [&](const RouteData& R, int k, int c) {
    const int len = static_cast<int>(R.nodes.size());
    const int P = k > 0 ? R.nodes[static_cast<std::size_t>(k - 1)] : 0;
    const int S = k + 1 < len ? R.nodes[static_cast<std::size_t>(k + 1)] : 0;
    return Insertion{linear_ * (d(P, c) + d(c, S) - d(P, S)), k - 1};
  };
  const auto best_without = [&](const RouteData& R, int k, int c, const Insertion* top) {
    Insertion best = in_place(R, k, c);
    for (int t = 0; t < 3; ++t) {
      if (top[t].after == -2) break;
      if (top[t].after == k || top[t].after == k - 1) continue;
      if (top[t].cost < best.cost) best = top[t];
      break;
    }
    return best;
  };
  std::vector<std::array<Insertion, 3>> ins_a(static_cast<std::size_t>(la));  // A's customers into B
  std::vector<std::array<Insertion, 3>> ins_b(static_cast<std::size_t>(lb));  // B's customers into A
  std::vector<double> rem_a(static_cast<std::size_t>(la));
  std::vector<double> rem_b(static_cast<std::size_t>(lb));
  for (int k = 0; k < la; ++k) {
    top3(B, A.nodes[static_cast<std::size_t>(k)], ins_a[static_cast<std::size_t>(k)].data());
    rem_a[static_cast<std::size_t>(k)] = removal(A, k);
  }
  for (int k = 0; k < lb; ++k) {
    top3(A, B.nodes[static_cast<std::size_t>(k)], ins_b[static_cast<std::size_t>(k)].data());
    rem_b[static_cast<std::size_t>(k)] = removal(B, k);
  }
  const double load_a = A.prefix.back().segment.load;
  const double load_b = B.prefix.back().segment.load;
  const auto pen = [&](double load) { return w_.load * alg.excessLoad(load); };
  struct Best {
    double delta = -kMoveEps;
    int a = -1, b = -1;  // removed positions (-1: none)
    int after_in_a = -2, after_in_b = -2;
  } best;
  for (int ka = 0; ka < la; ++ka) {
    const int u = A.nodes[static_cast<std::size_t>(ka)];
    const double qu = p.demand[static_cast<std::size_t>(u)];
    for (int kb = 0; kb < lb; ++kb) {
      const int v = B.nodes[static_cast<std::size_t>(kb)];
      const double qv = p.demand[static_cast<std::size_t>(v)];
      const double dpen = pen(load_a - qu + qv) - pen(load_a) + pen(load_b - qv + qu) - pen(load_b);
      const double bound = dpen + rem_a[static_cast<std::size_t>(ka)] + rem_b[static_cast<std::size_t>(kb)];
      if (bound >= best.delta) continue;  // insertions cost >= 0 under the triangle inequality
      const Insertion iv = best_without(A, ka, v, ins_b[static_cast<std::size_t>(kb)].data());
      const Insertion iu = best_without(B, kb, u, ins_a[static_cast<std::size_t>(ka)].data());
      const double delta = bound + iv.cost + iu.cost;
      if (delta < best.delta) best = {delta, ka, kb, iv.after, iu.after};
    }
  }
  // Relocations come for free from the same tables.
  for (int ka = 0; ka < la; ++ka) {
    const double qu = p.demand[static_cast<std::size_t>(A.nodes[static_cast<std::size_t>(ka)])];
    const Insertion& top = ins_a[static_cast<std::size_t>(ka)][0];
    const double delta = rem_a[static_cast<std::size_t>(ka)] + top.cost + pen(load_a - qu) - pen(load_a) +
                         pen(load_b + qu) - pen(load_b);
    if (delta < best.delta) best = {delta, ka, -1, -2, top.after};
  }
  for (int kb = 0; kb < lb; ++kb) {
    const double qv = p.demand[static_cast<std::size_t>(B.nodes[static_cast<std::size_t>(kb)])];
    const Insertion& top = ins_b[static_cast<std::size_t>(kb)][0];
    const double delta = rem_b[static_cast<std::size_t>(kb)] + top.cost + pen(load_b - qv) - pen(load_b) +
                         pen(load_a + qv) - pen(load_a);
    if (delta < best.delta) best = {delta, -1, kb, top.after, -2};
  }
  if (best.a < 0 && best.b < 0) return false;
  const int u = best.a >= 0 ? A.nodes[static_cast<std::size_t>(best.a)] : 0;
  const int v = best.b >= 0 ? B.nodes[static_cast<std::size_t>(best.b)] : 0;
  std::vector<int> na = removeInsert(A.nodes, best.a, v, best.b >= 0 ? best.after_in_a : -2);
  std::vector<int> nb = removeInsert(B.nodes, best.b, u, best.a >= 0 ? best.after_in_b : -2);
  // The ranking used the distance part only: apply what the exact price confirms.
  if (price(na) + price(nb) >= A.penalised + B.penalised - kMoveEps) return false;
  ++moves_;
  commit(ra, std::move(na));
  commit(rb, std::move(nb));
  update(ra);
  update(rb);
  ensureEmptyRoute();
  return true;
}

void LocalSearch::run(std::vector<Route>& routes, const Penalties& penalties, std::mt19937_64& rng) {
  w_ = penalties;
  load(routes);
  const int n = static_cast<int>(algebra_->problem().customers());
  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 1);
  std::shuffle(order.begin(), order.end(), rng);
  for (auto& list : neighbours_) std::shuffle(list.begin(), list.end(), rng);
  tested_.assign(static_cast<std::size_t>(n) + 1, -1);
  for (loop_ = 0;; ++loop_) {
    bool improved = false;
    for (int u : order) {
      const std::int64_t last = tested_[static_cast<std::size_t>(u)];
      tested_[static_cast<std::size_t>(u)] = moves_;
      for (int v : neighbours_[static_cast<std::size_t>(u)]) {
        const int rv = route_of_[static_cast<std::size_t>(v)];
        if (loop_ > 0 && std::max(routes_[static_cast<std::size_t>(route_of_[static_cast<std::size_t>(u)])].modified,
                                  routes_[static_cast<std::size_t>(rv)].modified) <= last) {
          continue;
        }
        if (tryPair(u, rv, pos_of_[static_cast<std::size_t>(v)])) {
          improved = true;
          continue;
        }
        if (pos_of_[static_cast<std::size_t>(v)] == 0 && tryPair(u, rv, -1)) improved = true;
      }
      if (loop_ > 0) {
        for (std::size_t r = 0; r < routes_.size(); ++r) {
          if (!routes_[r].nodes.empty()) continue;
          if (tryInter(u, static_cast<int>(r), -1)) improved = true;
          break;
        }
      }
    }
    if (swap_star_) {
      for (std::size_t ra = 0; ra < routes_.size(); ++ra) {
        if (routes_[ra].nodes.empty()) continue;
        const std::int64_t last = routes_[ra].tested_swap_star;
        routes_[ra].tested_swap_star = moves_;
        for (std::size_t rb = ra + 1; rb < routes_.size(); ++rb) {
          if (routes_[rb].nodes.empty()) continue;
          if (loop_ > 0 && routes_[ra].modified <= last && routes_[rb].modified <= last) continue;
          if (have_angles_ && !routes_[ra].sector.overlaps(routes_[rb].sector)) continue;
          if (swapStar(static_cast<int>(ra), static_cast<int>(rb))) improved = true;
        }
      }
    }
    if (!improved) break;
  }
  routes = exportRoutes();
}

bool LocalSearch::swapStarSweep(std::vector<Route>& routes, const Penalties& penalties) {
  w_ = penalties;
  load(routes);
  bool any = false;
  for (std::size_t ra = 0; ra < routes_.size(); ++ra) {
    for (std::size_t rb = ra + 1; rb < routes_.size(); ++rb) {
      if (swapStar(static_cast<int>(ra), static_cast<int>(rb))) any = true;
    }
  }
  routes = exportRoutes();
  return any;
}

}  // namespace gmaponet::logistics
