#include "dfsr/roadmap/dynamic_roadmap.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "dfsr/geometry/kernel_range.hpp"
#include "dfsr/geometry/lp.hpp"

namespace dfsr {

DynamicRoadmap::DynamicRoadmap(std::vector<Piece> roots, std::unique_ptr<StabbingIndex> stabbing,
                               std::unique_ptr<RedundancyCheck> redundancy,
                               std::unique_ptr<GraphUpdater> updater, RoadmapOptions options)
    : stabbing_(std::move(stabbing)),
      redundancy_(std::move(redundancy)),
      updater_(std::move(updater)),
      options_(std::move(options)),
      doors_(options_.doors) {
  if (!stabbing_ || !redundancy_ || !updater_)
    throw Error(
        "DynamicRoadmap: a stabbing index, a redundancy check and a graph updater are required");
  if (!std::isfinite(options_.robot_radius) || options_.robot_radius < 0)
    throw Error("DynamicRoadmap: robot_radius must be finite and >= 0");
  std::vector<Aabb> boxes;
  boxes.reserve(roots.size());
  for (Piece& p : roots) {
    if (p.empty()) throw Error("DynamicRoadmap: a root polytope is empty");
    RequireKernelRange(p.geometry.aabb,
                       "DynamicRoadmap: root polytope " + std::to_string(boxes.size()));
    boxes.push_back(p.geometry.aabb);
    hierarchy_.AddRoot(std::move(p));
  }
  stabbing_->Build(boxes);
}

DynamicRoadmap::~DynamicRoadmap() = default;

GraphContext DynamicRoadmap::graph_context() {
  return GraphContext{&hierarchy_,
                      &root_adjacency_,
                      &doors_,
                      &root_edges_,
                      options_.skip_transient_lps,
                      options_.transient_aabb_filter,
                      options_.opposite_any_parent};
}

void DynamicRoadmap::BuildGraph() {
  if (hierarchy_.alive_count() != hierarchy_.root_count())
    throw Error("DynamicRoadmap::BuildGraph: must be called before any obstacle is placed");
  root_adjacency_.assign(hierarchy_.root_count(), {});
  root_edges_.assign(hierarchy_.root_count(), {});
  GraphContext ctx = graph_context();
  BuildGraphFromScratch(ctx, graph_);
  root_adjacency_ = RootAdjacency(graph_, hierarchy_.root_count());
  root_edges_.assign(hierarchy_.root_count(), {});
  for (std::size_t r = 0; r < hierarchy_.root_count(); ++r) {
    const auto n = graph_.Neighbors(static_cast<NodeId>(r));
    root_edges_[r].assign(n.begin(), n.end());
    std::sort(root_edges_[r].begin(), root_edges_[r].end(),
              [](const GraphEdge& x, const GraphEdge& y) { return x.other < y.other; });
  }
  // Roots never change: from now on their graph decides pairs of leaves where it can.
  if (options_.doors.root_graph) doors_.UseRootGraph(&root_edges_);
  doors_.StartWarmStarts();  // If DoorOptions::warm_start.
}

int DynamicRoadmap::AddObstacle() {
  obstacles_.emplace_back();
  return static_cast<int>(obstacles_.size() - 1);
}

const std::optional<Obb>& DynamicRoadmap::InflatedPose(int obstacle) const {
  CheckObstacleId(obstacle, "InflatedPose");
  return obstacles_[static_cast<std::size_t>(obstacle)].inflated;
}

DynamicRoadmap::ObstacleState DynamicRoadmap::MakeState(const Obb& inflated) {
  ObstacleState s;
  s.inflated = inflated;
  s.faces = inflated.Faces();
  s.corners = inflated.Corners();
  s.bounds = inflated.Bounds();
  s.box.Reserve(6);
  for (const Halfspace& f : s.faces) s.box.AddUnitRow(f);
  return s;
}

bool DynamicRoadmap::Meets(const Piece& piece, const Obb& box) {
  return Meets(piece, MakeState(box), std::nullopt);
}

bool DynamicRoadmap::Meets(const Piece& piece, const ObstacleState& box,
                           std::optional<double> centroid_depth) {
  if (piece.empty()) return false;
  const double tol = options_.meet_tolerance;
  if (options_.lp_certificates) {
    if (!piece.geometry.aabb.Overlaps(box.bounds)) return false;
    // Separation by a face of the box (every vertex of the piece beyond it) or of the piece.
    if (SeparatedByARow(box.faces, piece.geometry.vertices, tol) ||
        SeparatedByARow(piece.poly.rows(), box.corners, tol))
      return false;
    // A ball around the box's centre inside both proves they meet, with no LP (the LP's ball
    // is at least as large).
    const Vec3& c = box.inflated->center;
    const double inscribed = box.inflated->half.minCoeff();
    if (CentreBallProvesMeet(piece.poly, c, inscribed, tol)) return true;
    // A vertex or a corner deep in the other solid, with an inner ball (the LP's verdict).
    if (HullBallsProveMeet(piece, box.faces, box.corners, c, inscribed, tol, centroid_depth))
      return true;
  }
  // Edge-edge configurations (or every test, without certificates): the overlap LP decides.
  const ChebyshevBall ball = ChebyshevOfIntersection(piece.poly, box.box, rng_, ws_, 1e3,
                                                     box.inflated->center, lp_method());
  return ball.radius > tol;
}

void DynamicRoadmap::CheckObstacleId(int obstacle, const char* caller) const {
  if (obstacle < 0 || static_cast<std::size_t>(obstacle) >= obstacles_.size())
    throw Error(std::string("DynamicRoadmap::") + caller + ": unknown obstacle id " +
                std::to_string(obstacle));
}

std::size_t DynamicRoadmap::Place(int obstacle, const Obb& pose) {
  CheckObstacleId(obstacle, "Place");
  pose.Validate();
  ObstacleState& st = obstacles_[static_cast<std::size_t>(obstacle)];
  if (st.inflated) throw Error("DynamicRoadmap::Place: obstacle is already placed (Restore first)");
  st = MakeState(pose.Inflated(options_.robot_radius));  // Not placed: its cut list is empty.
  counters_ = {};
  candidate_buffer_.clear();
  if (options_.query)
    options_.query->Candidates(*stabbing_, *st.inflated, candidate_buffer_);
  else
    stabbing_->QueryBox(st.bounds, candidate_buffer_);
  counters_.candidates = candidate_buffer_.size();
  // Nothing under DecomposeTree touches the candidate buffer: no copy.
  for (int r : candidate_buffer_) DecomposeTree(static_cast<NodeId>(r), obstacle);
  return counters_.decomposed;
}

void DynamicRoadmap::DecomposeTree(NodeId node, int obstacle) {
  const ObstacleState& st = obstacles_[static_cast<std::size_t>(obstacle)];
  if (!Meets(hierarchy_[node].piece, st, hierarchy_[node].centroid_depth)) return;
  if (hierarchy_[node].state == NodeState::kComplete) {
    DecomposeLeaf(node, obstacle);
    return;
  }
  // By index, no copy: a leaf's decomposition adds nodes (the node vector may move) and
  // children under that leaf only, never to this node's children.
  for (std::size_t i = 0; i < hierarchy_[node].children.size(); ++i)
    DecomposeTree(hierarchy_[node].children[i], obstacle);
}

Piece DynamicRoadmap::FreshPiece(const Piece& parent, const Halfspace& cut) {
  Polytope rows = parent.poly;
  rows.AddUnitRow(cut);
  return Piece::FromPolytope(rows);  // Vertex enumeration from the rows alone.
}

namespace {

bool SameBits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}
bool SameBits(const Halfspace& a, const Halfspace& b) {
  return SameBits(a.n.x(), b.n.x()) && SameBits(a.n.y(), b.n.y()) && SameBits(a.n.z(), b.n.z()) &&
         SameBits(a.d, b.d);
}

}  // namespace

std::ptrdiff_t DynamicRoadmap::LatestFormerLeaf(NodeId parent) const {
  const auto p = static_cast<std::size_t>(parent);
  if (p >= former_latest_.size()) return -1;
  const std::ptrdiff_t i = former_latest_[p];
  // Stale (from an earlier update) unless it names an entry of this update for this parent.
  if (i < 0 || static_cast<std::size_t>(i) >= former_leaves_.size() ||
      former_leaves_[static_cast<std::size_t>(i)].parent != parent)
    return -1;
  return i;
}

void DynamicRoadmap::AddFormerLeaf(NodeId parent, NodeId leaf, std::size_t step) {
  const auto p = static_cast<std::size_t>(parent);
  if (p >= former_latest_.size()) former_latest_.resize(p + 1, -1);
  const std::ptrdiff_t previous = LatestFormerLeaf(parent);
  former_latest_[p] = static_cast<std::ptrdiff_t>(former_leaves_.size());
  former_leaves_.push_back({parent, leaf, step, previous});
}

std::array<const DynamicRoadmap::FormerLeaf*, 6> DynamicRoadmap::UnchangedFormerLeaves(
    NodeId node, const std::array<Halfspace, 6>& cuts) const {
  std::array<const FormerLeaf*, 6> match{};
  // Latest first: a leaf revived and deleted again in this update has a newer entry.
  for (std::ptrdiff_t i = LatestFormerLeaf(node); i >= 0;) {
    const FormerLeaf& f = former_leaves_[static_cast<std::size_t>(i)];
    i = f.previous;
    const Node& l = hierarchy_[f.leaf];
    if (!l.alive && l.readable && l.face >= 0 && l.face < 6) {
      const auto k = static_cast<std::size_t>(l.face);
      // Same parent (whose piece never changes) and the same half-space, bit for bit: the
      // clip is a pure function of the two, so the piece would be this leaf's piece exactly.
      if (!match[k] && SameBits(l.cut, cuts[k])) match[k] = &f;
    }
  }
  return match;
}

void DynamicRoadmap::DecomposeLeaf(NodeId node, int obstacle) {
  ObstacleState& st = obstacles_[static_cast<std::size_t>(obstacle)];
  // Scratch reused across leaves (DecomposeLeaf never recurses): no allocation per leaf.
  std::vector<KeptPiece>& kept = kept_buffer_;
  kept.clear();
  {
    const Piece& parent = hierarchy_[node].piece;
    const bool look_back = options_.keep_unchanged_pieces && !former_leaves_.empty();
    // The former leaf each cut leaves unchanged, then the other cuts' pieces, clipped from
    // the parent together (one conversion of its geometry for all of them).
    std::array<Halfspace, 6> cuts;
    for (std::size_t k = 0; k < 6; ++k) cuts[k] = st.faces[k].Flipped();
    const std::array<const FormerLeaf*, 6> matches =
        look_back ? UnchangedFormerLeaves(node, cuts) : std::array<const FormerLeaf*, 6>{};
    std::array<Halfspace, 6> to_clip;
    std::size_t n_clip = 0;
    for (std::size_t k = 0; k < 6; ++k)
      if (!matches[k]) to_clip[n_clip++] = cuts[k];
    std::vector<Piece>& fresh_pieces = piece_buffer_;
    if (options_.clip_pieces) {
      parent.ClippedEach(std::span<const Halfspace>(to_clip.data(), n_clip), fresh_pieces);
    } else {
      fresh_pieces.resize(n_clip);
      for (std::size_t i = 0; i < n_clip; ++i) fresh_pieces[i] = FreshPiece(parent, to_clip[i]);
    }
    std::size_t next_clip = 0;
    for (int k = 0; k < 6; ++k) {
      const FormerLeaf* match = matches[static_cast<std::size_t>(k)];
      const NodeId former = match ? match->leaf : kNoNode;
      // A fresh piece is tested where it lies and moved once, into its node, if it stays.
      const std::size_t slot = next_clip;
      const Piece* fresh = nullptr;
      if (former == kNoNode) fresh = &fresh_pieces[next_clip++];
      const Piece& q = fresh ? *fresh : hierarchy_[former].piece;
      // The same tests as a fresh piece gets, so the same pieces are kept either way.
      if (q.empty() || q.geometry.volume < options_.pieces.min_volume) {
        ++counters_.pieces_dropped;
        continue;
      }
      // The ball at the centroid that fits is a lower bound on the Chebyshev radius: it
      // settles most pieces without the LP, with the LP's verdict. Its radius is computed once
      // per piece (a former leaf's node has it) and kept for the meet certificates.
      std::optional<double> centroid_depth;
      if (options_.lp_certificates) {
        if (!fresh) centroid_depth = hierarchy_[former].centroid_depth;
        if (!centroid_depth) centroid_depth = CentroidDepth(q);
      }
      const bool settled = centroid_depth && *centroid_depth >= options_.pieces.min_radius;
      if (!settled && Chebyshev(q.poly, rng_, ws_, 1e3, q.geometry.centroid, lp_method()).radius <
                          options_.pieces.min_radius) {
        ++counters_.pieces_dropped;
        continue;
      }
      // DeRedun: drop q if a kept piece contains it; drop kept pieces q contains.
      bool redundant = false;
      for (const KeptPiece& kp : kept)
        if (redundancy_->Contains(q, kp.get(hierarchy_, fresh_pieces))) {
          redundant = true;
          break;
        }
      if (redundant) {
        ++counters_.pieces_dropped;
        continue;
      }
      const std::size_t before = kept.size();
      kept.erase(std::remove_if(kept.begin(), kept.end(),
                                [&](const KeptPiece& kp) {
                                  return redundancy_->Contains(kp.get(hierarchy_, fresh_pieces), q);
                                }),
                 kept.end());
      counters_.pieces_dropped += before - kept.size();
      kept.push_back({slot, k, centroid_depth, former, match ? match->step : 0});
    }
  }
  GraphStep step = NewStep(GraphStep::Kind::kSplit, node);
  step.removed.push_back(node);
  step.added.reserve(kept.size());  // One allocation, not one per doubling.
  for (KeptPiece& kp : kept) {
    if (kp.former == kNoNode) {
      step.added.push_back(hierarchy_.AddChild(
          node, std::move(piece_buffer_[kp.slot]), kp.face,
          st.faces[static_cast<std::size_t>(kp.face)].Flipped(), kp.centroid_depth));
      continue;
    }
    // The former leaf never leaves the graph: out of its restoration's removed list, and
    // in neither list of this step.
    auto& removed = steps_[kp.deleted_at].removed;
    const auto at = std::find(removed.begin(), removed.end(), kp.former);
    if (at == removed.end())
      throw Error("DynamicRoadmap: a former leaf is missing from the step that deleted it");
    removed.erase(at);
    hierarchy_.Revive(kp.former);
    ++counters_.pieces_unchanged;
  }
  Node& n = hierarchy_[node];
  n.state = NodeState::kDecomposed;
  n.cut_by = obstacle;
  n.cut_slot = static_cast<int>(st.cut.size());
  st.cut.push_back(node);
  ++counters_.decomposed;
  counters_.pieces_kept += kept.size();
  steps_.push_back(std::move(step));
}

GraphStep DynamicRoadmap::NewStep(GraphStep::Kind kind, NodeId node) {
  GraphStep step;
  if (!spare_steps_.empty()) {
    step = std::move(spare_steps_.back());
    spare_steps_.pop_back();
    step.removed.clear();
    step.added.clear();
  }
  step.kind = kind;
  step.node = node;
  return step;
}

void DynamicRoadmap::RemoveFromCutList(NodeId node) {
  Node& n = hierarchy_[node];
  auto& list = obstacles_[static_cast<std::size_t>(n.cut_by)].cut;
  const auto slot = static_cast<std::size_t>(n.cut_slot);
  if (slot < list.size() && list[slot] == node) {
    list[slot] = list.back();
    hierarchy_[list[slot]].cut_slot = static_cast<int>(slot);
    list.pop_back();
  }
  n.cut_by = -1;
  n.cut_slot = -1;
}

std::size_t DynamicRoadmap::Restore(int obstacle) {
  const int one[1] = {obstacle};
  return Restore(std::span<const int>(one));
}

std::size_t DynamicRoadmap::Restore(std::span<const int> obstacles) {
  for (int o : obstacles) CheckObstacleId(o, "Restore");
  counters_ = {};
  // Withdraw every obstacle before restoring anything: a node restored for one of them must
  // not be decomposed again by another that is leaving too.
  std::vector<std::pair<int, std::vector<NodeId>>> withdrawn;
  for (int o : obstacles) {
    ObstacleState& st = obstacles_[static_cast<std::size_t>(o)];
    if (!st.inflated) continue;  // Not placed (or named twice).
    withdrawn.emplace_back(o, std::move(st.cut));
    st = ObstacleState{};
  }
  for (const auto& w : withdrawn) {
    const int obstacle = w.first;  // Not a structured binding: the lambda below captures it.
    for (NodeId id : w.second) {
      // Skips nodes deleted (or restored) with a subtree restored earlier in this call; ids
      // are not recycled before UpdateGraph.
      Node& n = hierarchy_[id];
      if (!n.alive || n.state != NodeState::kDecomposed || n.cut_by != obstacle) continue;
      GraphStep step = NewStep(GraphStep::Kind::kRestore, id);
      hierarchy_.DeleteDescendants(id, step.removed, [&](NodeId d) {
        if (hierarchy_[d].cut_by >= 0 && hierarchy_[d].cut_by != obstacle) RemoveFromCutList(d);
      });
      // Its pieces that were leaves may come back unchanged when it is decomposed again.
      if (options_.keep_unchanged_pieces)
        for (NodeId d : step.removed)
          if (hierarchy_[d].parent == id) AddFormerLeaf(id, d, steps_.size());
      Node& restored = hierarchy_[id];
      restored.state = NodeState::kComplete;
      restored.cut_by = -1;
      restored.cut_slot = -1;
      step.added.push_back(id);
      steps_.push_back(std::move(step));
      ++counters_.restored;
      // Algorithm 3: decomposed again by every obstacle that is still placed and meets it.
      for (std::size_t o = 0; o < obstacles_.size(); ++o)
        if (obstacles_[o].inflated) DecomposeTree(id, static_cast<int>(o));
    }
  }
  return counters_.restored;
}

void DynamicRoadmap::UpdateGraph() {
  GraphContext ctx = graph_context();
  updater_->Update(ctx, steps_, graph_);
  // The steps' lists keep their storage for the next events' steps (NewStep).
  for (GraphStep& step : steps_) spare_steps_.push_back(std::move(step));
  steps_.clear();
  former_leaves_.clear();
  hierarchy_.ReleaseFreed();
}

}  // namespace dfsr
