#include "dfsr/roadmap/door_builder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace dfsr {

bool DoorBuilder::AabbsMayMeet(const Hierarchy& h, NodeId a, NodeId b) const {
  return h[a].piece.geometry.aabb.Overlaps(h[b].piece.geometry.aabb, -options_.edge_epsilon);
}

bool DoorBuilder::MayBeAdjacent(const Hierarchy& h, NodeId a, NodeId b) const {
  const Piece& pa = h[a].piece;
  const Piece& pb = h[b].piece;
  const double eps = options_.edge_epsilon;
  if (!AabbsMayMeet(h, a, b)) return false;
  // A face of either piece that (nearly) separates them: no ball of radius eps fits between.
  // The centroids lie in the pieces: rows that hold one deep inside need no vertex scan.
  return !SeparatedByARow(pa.poly.rows(), pb.geometry.vertices, eps, &pb.geometry.centroid) &&
         !SeparatedByARow(pb.poly.rows(), pa.geometry.vertices, eps, &pa.geometry.centroid);
}

namespace {

// Rows of p that some vertex of `other` lies outside: only these can cut the other piece.
// Returns false if some row leaves no room for a ball of radius `margin` (every vertex at
// most `margin` inside it): the pieces are then not adjacent. The other piece's AABB and
// bounding sphere settle most rows without a vertex scan, with the scan's answer: a plane that
// misses either has every vertex on one side (kSure absorbs rounding).
bool CuttingRows(const Piece& p, const PolytopeGeometry& other, double margin,
                 std::vector<std::uint8_t>& cuts) {
  constexpr double kSure = 1e-12;
  const Vec3 mid = 0.5 * (other.aabb.lo + other.aabb.hi);
  const Vec3 half = 0.5 * (other.aabb.hi - other.aabb.lo);
  cuts.assign(p.poly.size(), 0);
  for (std::size_t i = 0; i < p.poly.size(); ++i) {
    const Halfspace& r = p.poly.row(i);
    const double sc = r.SignedDistance(other.centroid);
    // Contains the other piece with room for a ball: the sphere's test first, the AABB's terms
    // only where it does not settle the row.
    const bool deep = sc < -margin;
    if (deep && sc + other.radius < -kSure) continue;
    const double sm = r.SignedDistance(mid);
    const double reach = r.n.cwiseAbs().dot(half);  // Of the AABB along the normal.
    if (deep && sm + reach < -kSure) continue;
    if (sc - other.radius > kSure || sm - reach > kSure) return false;  // Every vertex outside.
    double lo = std::numeric_limits<double>::infinity();
    double hi = -lo;
    for (const Vec3& v : other.vertices) {
      const double s = r.SignedDistance(v);
      lo = std::min(lo, s);
      hi = std::max(hi, s);
      if (lo < -margin && hi > 0.0) break;  // The row cuts the points: nothing more to learn.
    }
    if (lo >= -margin) return false;
    cuts[i] = hi > 0.0;
  }
  return true;
}

}  // namespace

DoorBuilder::DoorBuilder(DoorOptions options) : options_(std::move(options)) {
  if (options_.threads < 0) throw Error("DoorOptions: threads must be >= 0 (0 = all cores)");
  pool_ = std::make_unique<WorkerPool>(options_.threads);  // One thread: loops run inline.
  scratch_.resize(static_cast<std::size_t>(pool_->size()));
}

DoorBuilder::~DoorBuilder() = default;

DoorBuilder::Counters DoorBuilder::counters() const {
  Counters sum;
  for (const Scratch& s : scratch_) {
    sum.pairs += s.counters.pairs;
    sum.lp_calls += s.counters.lp_calls;
    sum.doors += s.counters.doors;
    sum.from_roots += s.counters.from_roots;
    sum.warm_tried += s.counters.warm_tried;
    sum.warm_hits += s.counters.warm_hits;
    sum.warm_certified += s.counters.warm_certified;
  }
  return sum;
}

std::size_t DoorBuilder::WarmKeyHash::operator()(const WarmKey& k) const {
  // Called twice per door LP (look-up, then remember): one multiply-xorshift mix of the two
  // packed lineages, not three HashCombine rounds. (The hash decides only where an entry sits.)
  auto pack = [](const Lineage& l) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(l.node)) << 32U) |
           static_cast<std::uint64_t>(static_cast<std::uint32_t>(l.face));
  };
  std::uint64_t x = pack(k.lo) * 0x9E3779B97F4A7C15ULL ^ pack(k.hi);
  x = (x ^ (x >> 32U)) * 0xBF58476D1CE4E5B9ULL;
  return static_cast<std::size_t>(x ^ (x >> 29U));
}

bool DoorBuilder::Compute(const Hierarchy& h, NodeId a, NodeId b, GraphEdge& edge) {
  WarmResult warm;
  scratch_[0].root_memo = {};  // The hierarchy may have changed since the last call.
  if (warm_active_ && options_.warm_certificate)
    scratch_[0].normals.Clear(h.capacity(), h.root_count());
  const bool found = ComputeWith(scratch_[0], h, a, b, kNoNode, edge, &warm);
  Remember(warm);
  return found;
}

void DoorBuilder::Remember(const WarmResult& r) {
  if (!r.valid) return;
  warm_.Assign(r.key, r.rows, r.hash);  // Bounded memory: starts afresh when full.
}

DoorBuilder::WarmKey DoorBuilder::KeyOf(const Hierarchy& h, NodeId lo, NodeId hi) {
  auto lineage = [&](NodeId id) {
    const Node& n = h[id];
    return n.parent == kNoNode ? Lineage{id, -1} : Lineage{n.parent, n.face};
  };
  const Lineage la = lineage(lo), lb = lineage(hi);
  const bool ordered = la.node != lb.node ? la.node < lb.node : la.face < lb.face;
  return ordered ? WarmKey{la, lb} : WarmKey{lb, la};
}

namespace {

// The certificate's algebra for K matched rows (K a constant: the loops unroll; the same
// operations in the same order as for any K, so the point is the same bit for bit): true and
// x = (centre, radius) if the rows' point nearest the remembered optimum p is optimal over
// every row of ra and rb.
template <int K>
bool CertifiedVertex(const std::array<const Halfspace*, kLpMaxDim>& rows, const LpVec& p,
                     std::span<const Halfspace> ra, std::span<const Halfspace> rb, LpVec& x) {
  constexpr int k = K;
  auto row = [&](int u) -> const Halfspace& { return *rows[static_cast<std::size_t>(u)]; };
  // The rows' Gram matrix G (k <= 4, written out: this runs for most door pairs), factored
  // G = L D L^T; nearly dependent rows (a pivot below 1e-9 of the largest) give up.
  double l[kLpMaxDim][kLpMaxDim] = {};
  double dg[kLpMaxDim] = {};
  double gmax = 0.0;
  for (int u = 0; u < k; ++u)
    for (int v = 0; v <= u; ++v) {
      l[u][v] = row(u).n.dot(row(v).n) + 1.0;
      if (u == v) gmax = std::max(gmax, l[u][u]);
    }
  for (int j = 0; j < k; ++j) {
    double d = l[j][j];
    for (int q = 0; q < j; ++q) d -= l[j][q] * l[j][q] * dg[q];
    if (!(d > 1e-9 * gmax)) return false;
    dg[j] = d;
    for (int i = j + 1; i < k; ++i) {
      double v = l[i][j];
      for (int q = 0; q < j; ++q) v -= l[i][q] * l[j][q] * dg[q];
      l[i][j] = v / d;
    }
  }
  auto solve = [&](double* z) {  // G z = rhs, in place.
    for (int i = 0; i < k; ++i)
      for (int q = 0; q < i; ++q) z[i] -= l[i][q] * z[q];
    for (int i = 0; i < k; ++i) z[i] /= dg[i];
    for (int i = k - 1; i >= 0; --i)
      for (int q = i + 1; q < k; ++q) z[i] -= l[q][i] * z[q];
  };
  // The multipliers y of the rows for the radius's gradient e_4 (G y = a e_4 = ones), and the
  // point of the rows' planes nearest the remembered optimum p: x = p + a^T w, G w = b - a p.
  double y[kLpMaxDim], w[kLpMaxDim];
  for (int u = 0; u < k; ++u) {
    y[u] = 1.0;
    w[u] = row(u).d - row(u).n.dot(p.head<3>()) - p[3];
  }
  solve(y);
  solve(w);
  x = p;
  Eigen::Vector4d res = -Eigen::Vector4d::UnitW();  // a^T y - e_4.
  for (int u = 0; u < k; ++u) {
    x.head<3>() += w[u] * row(u).n;
    x[3] += w[u];
    res.head<3>() += y[u] * row(u).n;
    res[3] += y[u];
  }
  // y >= 0 (to the active-set method's own tolerance), a^T y = e_4 and every row satisfied
  // prove x optimal, as the LP's optimality test does: for every feasible z,
  // z_4 = y·(a z) - res·z <= x_4 + y·(b - a x) + res·(x - z) (+ the negative y's share).
  for (int u = 0; u < k; ++u)
    if (!(y[u] >= -1e-11)) return false;
  if (!(res.cwiseAbs().maxCoeff() <= 1e-12)) return false;
  const LpOptions lp;
  if (!x.allFinite() || !(x[3] <= 1e3) || !(x.head<3>().cwiseAbs().maxCoeff() < lp.bound))
    return false;
  const Vec3 c = x.head<3>();
  for (int u = 0; u < k; ++u)  // The rows tight at x (to rounding).
    if (!(std::abs(row(u).d - row(u).n.dot(c) - x[3]) <= lp.feasibility_tol)) return false;
  for (const std::span<const Halfspace> list : {ra, rb})
    for (const Halfspace& r : list)
      if (!(r.n.dot(c) + x[3] <= r.d + lp.feasibility_tol)) return false;
  return true;
}

}  // namespace

bool DoorBuilder::CertifiedWarmDoor(Scratch& s, const Hierarchy& h, NodeId lo, NodeId hi,
                                    const WarmRows& found, ChebyshevBall& ball,
                                    WarmResult& warm) const {
  const int k = found.count;
  if (k < 1) return false;
  const auto& ra = h[lo].piece.poly.rows();
  const auto& rb = h[hi].piece.poly.rows();
  // The remembered rows by normal, in both pieces' rows as they are: no trimming (a row left
  // out by trimming contains the other piece, so it holds at a ball inside both). Row u in
  // (x, t): (n_u, 1). The pieces' normal tables (the scan's rows, without the scan): a pair's
  // pieces meet many other pieces in a batch.
  std::array<const Halfspace*, kLpMaxDim> rows{};
  const auto nk = static_cast<std::size_t>(k);
  if (!s.normals.Match(std::span(found.normals).first(nk), std::span(found.hashes).first(nk), lo,
                       ra, hi, rb, rows))
    return false;
  LpVec x;
  bool certified = false;
  switch (k) {  // found.count is 1 to kLpMaxDim.
    case 1:
      certified = CertifiedVertex<1>(rows, found.point, ra, rb, x);
      break;
    case 2:
      certified = CertifiedVertex<2>(rows, found.point, ra, rb, x);
      break;
    case 3:
      certified = CertifiedVertex<3>(rows, found.point, ra, rb, x);
      break;
    default:
      certified = CertifiedVertex<4>(rows, found.point, ra, rb, x);
      break;
  }
  if (!certified) return false;
  const Vec3 c = x.head<3>();
  ball.center = c;
  ball.radius = x[3];
  ball.unbounded = false;
  warm.valid = true;
  warm.rows.count = k;
  warm.rows.normals = found.normals;
  warm.rows.hashes = found.hashes;
  warm.rows.point = x;
  return true;
}

ChebyshevBall DoorBuilder::DoorLp(Scratch& s, NodeId lo, NodeId hi, const Vec3& hint,
                                  WarmResult* warm, const WarmRows* found) const {
  const LpMethod method = options_.active_set_lp ? LpMethod::kActiveSet : LpMethod::kSeidel;
  // Seeded from the pair: a pair asked the same way gets the same door bit for bit.
  Rng rng(HashCombine(static_cast<std::uint64_t>(lo), static_cast<std::uint64_t>(hi)));
  if (warm == nullptr) return ChebyshevOfHalfspaces(s.rows, rng, s.ws, 1e3, hint, method);
  // The remembered rows, matched by normal to this LP's rows; no guess if one is missing.
  LpBasis guess;
  const LpBasis* guess_ptr = nullptr;
  if (found != nullptr && found->count > 0) {
    std::array<const Halfspace*, kLpMaxDim> rows{};
    const auto k = static_cast<std::size_t>(found->count);
    if (MatchByNormal(std::span(found->normals).first(k), s.rows, {}, rows)) {
      guess.count = found->count;
      guess.point = found->point;
      for (std::size_t u = 0; u < k; ++u) guess.rows[u] = static_cast<int>(rows[u] - s.rows.data());
      std::sort(guess.rows.begin(), guess.rows.begin() + guess.count);
      guess_ptr = &guess;
      ++s.counters.warm_tried;
    }
  }
  LpBasis basis;
  const ChebyshevBall ball =
      ChebyshevOfHalfspaces(s.rows, guess_ptr, basis, rng, s.ws, 1e3, hint, method);
  if (guess_ptr != nullptr && basis.count == guess.count && basis.rows == guess.rows)
    ++s.counters.warm_hits;
  // Remembered only if every optimal row is a row of the pieces (not the radius cap or the box).
  const auto m = static_cast<int>(s.rows.size());
  warm->valid = basis.count > 0 && basis.rows[static_cast<std::size_t>(basis.count - 1)] < m;
  if (warm->valid) {
    warm->rows.count = basis.count;
    warm->rows.point = basis.point;
    for (std::size_t u = 0; u < static_cast<std::size_t>(basis.count); ++u) {
      const Vec3& n = s.rows[static_cast<std::size_t>(basis.rows[u])].n;
      warm->rows.normals[u] = n;
      if (options_.warm_certificate) warm->rows.hashes[u] = NormalIndex::Hash(n);
    }
  }
  return ball;
}

void DoorBuilder::ComputeMany(const Hierarchy& h, std::span<const DoorPair> pairs,
                              std::vector<GraphEdge>& edges, std::vector<std::uint8_t>& found) {
  // Every entry of edges, found and warm_results_ is written in the loop, by the thread that
  // computes it (clearing them here first was a serial pass over ~150 bytes a pair).
  edges.resize(pairs.size());
  found.resize(pairs.size());
  for (Scratch& s : scratch_) {  // Ids are recycled between calls.
    s.via = s.via_other = kNoNode;
    s.root_memo = {};
    if (warm_active_ && options_.warm_certificate) s.normals.Clear(h.capacity(), h.root_count());
  }
  // The warm-start memory is read during the batch and written after it, in pair order: the
  // doors do not depend on the thread count.
  warm_results_.resize(warm_active_ ? pairs.size() : 0);
  auto one = [&](std::size_t i, int worker) {
    const DoorPair& p = pairs[i];
    if (warm_active_) warm_results_[i].valid = false;  // The rest is written where valid.
    found[i] = ComputeWith(scratch_[static_cast<std::size_t>(worker)], h, p.a, p.b, p.via, edges[i],
                           warm_active_ ? &warm_results_[i] : nullptr)
                   ? 1
                   : 0;
  };
  // Guided chunks: a batch is ~1-4 k pairs of ~0.5 us each, and fixed chunks of 8 made the two
  // threads meet on the pool's counters and on the lines of `found` every few microseconds.
  pool_->Run(pairs.size(), one, WorkerPool::kDefaultGrain, WorkerPool::Chunks::kGuided);
  for (const WarmResult& r : warm_results_)
    if (r.valid) Remember(r);
}

bool DoorBuilder::ComputeWith(Scratch& s, const Hierarchy& h, NodeId a, NodeId b, NodeId via,
                              GraphEdge& edge, WarmResult* warm) const {
  const NodeId lo = std::min(a, b);
  const NodeId hi = std::max(a, b);
  const Piece& pa = h[lo].piece;
  const Piece& pb = h[hi].piece;
  const double eps = options_.edge_epsilon;
  ++s.counters.pairs;
  if (options_.prefilter && !pa.geometry.aabb.Overlaps(pb.geometry.aabb, -eps)) return false;
  const NodeId ra = h[lo].root, rb = h[hi].root;
  if (root_edges_ != nullptr && ra != rb && !(lo == ra && hi == rb)) {
    Scratch::RootDoorMemo& m = s.root_memo;
    if (m.lo != std::min(ra, rb) || m.hi != std::max(ra, rb)) {
      m.lo = std::min(ra, rb);
      m.hi = std::max(ra, rb);
      const auto& edges = (*root_edges_)[static_cast<std::size_t>(m.lo)];
      const auto it = std::lower_bound(edges.begin(), edges.end(), m.hi,
                                       [](const GraphEdge& e, NodeId id) { return e.other < id; });
      m.door = it == edges.end() || it->other != m.hi ? nullptr : &*it;
      m.leaf = {kNoNode, kNoNode};
    }
    if (m.door == nullptr) {
      ++s.counters.from_roots;
      return false;  // The roots are not adjacent.
    }
    const GraphEdge& door = *m.door;
    // Whether the door ball lies in leaf id, remembered for two leaves: the one tested with
    // `partner` stays (it is the leaf the next pairs share).
    auto holds = [&](NodeId id, NodeId partner) {
      for (std::size_t u = 0; u < 2; ++u)
        if (m.leaf[u] == id) return m.holds[u];
      // The ball must lie in the leaf's AABB first: a cheap test that rejects most leaves.
      const Piece& p = h[id].piece;
      const Aabb& box = p.geometry.aabb;
      const bool in = !(((door.door.array() - door.width) < box.lo.array() - 1e-9).any() ||
                        ((door.door.array() + door.width) > box.hi.array() + 1e-9).any()) &&
                      std::ranges::all_of(p.poly.rows(), [&](const Halfspace& r) {
                        return r.SignedDistance(door.door) + door.width <= 1e-12;
                      });
      const std::size_t u = m.leaf[0] == partner ? 1 : 0;
      m.leaf[u] = id;
      m.holds[u] = in;
      return in;
    };
    if (holds(lo, hi) && holds(hi, lo)) {
      ++s.counters.from_roots;
      ++s.counters.doors;
      ChebyshevBall ball;
      ball.center = door.door;
      ball.radius = door.width;
      return Finish(h, a, b, ball, edge);
    }
  }
  // Two roots: their door never changes, and from a cold start it is the initial graph's bit
  // for bit (a restored roadmap has the initial graph exactly), so they are never warm.
  const bool roots = h[lo].parent == kNoNode && h[hi].parent == kNoNode;
  const bool warm_pair = warm_active_ && warm != nullptr && options_.active_set_lp && !roots;
  const WarmRows* found = nullptr;
  if (warm_pair) {
    warm->key = KeyOf(h, lo, hi);
    warm->hash = WarmKeyHash{}(warm->key);
    found = warm_.Find(warm->key, warm->hash);
  }
  // The warm certificate: the last optimal rows of the same lineages, if still optimal, with
  // no trimming and no LP.
  if (options_.warm_certificate && found != nullptr) {
    ChebyshevBall ball;
    if (CertifiedWarmDoor(s, h, lo, hi, *found, ball, *warm)) {
      ++s.counters.warm_certified;
      if (ball.radius < options_.edge_epsilon) return false;
      ++s.counters.doors;
      return Finish(h, a, b, ball, edge);
    }
  }
  // A row of one piece that contains the other piece does not change the intersection, so it
  // can be left out of the LP - from one side only (both at once would not be exact). Trim
  // the piece with more rows; the scan also proves some pairs not adjacent.
  auto trim = [&](const Piece& p, const Piece& q, std::vector<Halfspace>& rows) {
    const bool trim_p = p.poly.size() >= q.poly.size();
    const Piece& trimmed = trim_p ? p : q;
    if (!CuttingRows(trimmed, (trim_p ? q : p).geometry, eps, s.cuts)) return false;
    rows.clear();
    for (const Piece* x : {&p, &q}) {  // p's rows first, whichever is trimmed.
      for (std::size_t i = 0; i < x->poly.size(); ++i)
        if (x != &trimmed || s.cuts[i]) rows.push_back(x->poly.row(i));
    }
    return true;
  };
  if (!options_.row_trimming) {
    // Every row of both (the paper's LP); the face tests may still prove the pair apart.
    if (options_.prefilter && !MayBeAdjacent(h, lo, hi)) return false;
    s.rows.assign(pa.poly.rows().begin(), pa.poly.rows().end());
    s.rows.insert(s.rows.end(), pb.poly.rows().begin(), pb.poly.rows().end());
  } else if (via != kNoNode && options_.via_reuse) {
    const Piece& pv = h[via].piece;
    const Piece& pc = h[a].piece;
    const Piece& pn = h[b].piece;
    if (s.via != via || s.via_other != b) {
      s.via = via;
      s.via_other = b;
      s.via_trimmed_via = pv.poly.size() >= pn.poly.size();
      s.via_adjacent = s.via_trimmed_via ? CuttingRows(pv, pn.geometry, eps, s.via_cuts)
                                         : CuttingRows(pn, pv.geometry, eps, s.via_cuts);
    }
    if (!s.via_adjacent) return false;  // No ball fits in via ∩ b, so none in a ∩ b.
    s.rows.clear();
    // a's rows, then b's; the trimmed side keeps the rows that cut the other. a's rows are a
    // subsequence of via's, then its cut, so one forward match finds each one's flag (a row
    // not found, the cut, is kept).
    std::size_t j = 0;
    for (const Halfspace& r : pc.poly.rows()) {
      if (s.via_trimmed_via)
        while (j < pv.poly.size() && !(pv.poly.row(j).n == r.n && pv.poly.row(j).d == r.d)) ++j;
      if (!s.via_trimmed_via || j == pv.poly.size() || s.via_cuts[j]) s.rows.push_back(r);
    }
    for (std::size_t i = 0; i < pn.poly.size(); ++i)
      if (s.via_trimmed_via || s.via_cuts[i]) s.rows.push_back(pn.poly.row(i));
  } else if (!trim(pa, pb, s.rows)) {
    return false;
  }
  ++s.counters.lp_calls;
  // Start at the middle of the AABBs' overlap: near the intersection, and a function of the pair.
  const Vec3 hint = 0.5 * (pa.geometry.aabb.lo.cwiseMax(pb.geometry.aabb.lo) +
                           pa.geometry.aabb.hi.cwiseMin(pb.geometry.aabb.hi));
  const ChebyshevBall ball = DoorLp(s, lo, hi, hint, warm_pair ? warm : nullptr, found);
  if (ball.radius < options_.edge_epsilon) return false;
  ++s.counters.doors;
  return Finish(h, a, b, ball, edge);
}

bool DoorBuilder::Finish(const Hierarchy& h, NodeId a, NodeId b, const ChebyshevBall& ball,
                         GraphEdge& edge) const {
  const Piece& pa = h[std::min(a, b)].piece;
  const Piece& pb = h[std::max(a, b)].piece;
  edge.other = b;
  edge.width = ball.radius;
  edge.door = options_.point ? options_.point->Compute(pa, pb, ball) : ball.center;
  const Vec3& ca = h[a].piece.geometry.centroid;
  const Vec3& cb = h[b].piece.geometry.centroid;
  edge.cost = (ca - edge.door).norm() + (edge.door - cb).norm();
  return true;
}

}  // namespace dfsr
