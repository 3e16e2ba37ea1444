// The exact safety oracle: a leaf is unsafe when its intersection with a blocked c-space voxel
// cube or an inflated obstacle box holds a ball of radius > 1e-7 m (the roadmap's own meet
// threshold). Decided on the leaf's rows, the ones a planner reads, by CGAL's exact LP; it
// shares no code with the roadmap's LPs (dfsr/geometry/lp.hpp) or clipper (polytope_geometry),
// and recomputes the inflated boxes from the scenario's obstacle poses, not from roadmap state.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "dfsr/geometry/obb.hpp"
#include "dfsr/geometry/polytope.hpp"
#include "dfsr/roadmap/cspace.hpp"
#include "dfsr/roadmap/dynamic_roadmap.hpp"
#include "dfsr/roadmap/piece.hpp"

namespace dfsr::oracle {

/// The depth threshold (m): the radius of the ball the roadmap's meet test uses.
inline constexpr double kSafetyBallRadius = 1e-7;

/// How the pairs a check looked at were decided (for timing reports and tests).
struct ExactSafetyStats {
  std::uint64_t pairs = 0;     ///< (leaf, cube-or-box) pairs considered.
  std::uint64_t rejected = 0;  ///< Decided "no ball" by the double slab test with margin.
  std::uint64_t lps = 0;       ///< Decided by the exact LP.
  std::uint64_t unsafe = 0;    ///< Pairs found unsafe.
  ExactSafetyStats& operator+=(const ExactSafetyStats& o);
};

/// Decides whether leaf ∩ solid holds a ball of radius > `radius`, where both are taken exactly
/// as their double rows say (a row's normal need not be unit). Exact: the Chebyshev LP
/// max t s.t. a_i·x + t·l_i <= b_i with rational l_i <= ‖a_i‖ (l_i^2 <= a_i·a_i checked in
/// exact arithmetic, l_i within 1e-15 relative of ‖a_i‖), solved by CGAL with CGAL::Gmpzf.
/// Its optimum is >= the true Chebyshev radius, so every intersection holding a ball of
/// radius > `radius` is reported; one whose largest ball has radius in
/// (radius·(1 - 1e-15), radius] may be reported too (never missed, at worst a hair strict).
/// A cheap double test first: if some leaf row has every corner of `solid_corners` beyond
/// -2·radius·‖a‖ (with a rounding margin), the intersection lies in a slab too thin for such a
/// ball. `solid_corners` must be the vertices of `solid` (8 for a box).
bool HoldsBall(std::span<const Halfspace> leaf, std::span<const Halfspace> solid,
               std::span<const Vec3> solid_corners, double radius = kSafetyBallRadius,
               ExactSafetyStats* stats = nullptr);

/// The Chebyshev radius of leaf ∩ solid from the same exact LP, rounded to double (an upper
/// bound to within 1e-15 relative); 0 if empty or lower-dimensional. For reporting depths.
double ExactDepth(std::span<const Halfspace> leaf, std::span<const Halfspace> solid);

/// The Chebyshev radius of a ∩ b by the same exact LP with t <= cap (the graph oracle's
/// reference width), rounded to double; negative if the intersection is empty (its magnitude
/// then means nothing).
double ExactChebyshevRadius(std::span<const Halfspace> a, std::span<const Halfspace> b,
                            double cap = 1e3);

/// A box that contains the polytope of `rows`: BoundsOfRows (oracle_lp.hpp, certified by the
/// dual), with any side it had to leave at ±1e4 m solved by CGAL's exact LP instead (rounded
/// outwards). What the oracles use for candidates and for the map-bounds test.
Aabb RowBounds(std::span<const Halfspace> rows);

/// One unsafe (leaf, solid) pair found by a check.
struct SafetyViolation {
  std::size_t leaf = 0;     ///< Index of the leaf in the checked sequence (or its NodeId).
  long voxel = -1;          ///< Grid index of the blocked voxel, or -1.
  int obstacle = -1;        ///< Obstacle index, or -1.
  bool out_of_map = false;  ///< The leaf leaves the map bounds (not a ball test).
  double depth = 0.0;       ///< Chebyshev radius of the intersection (m), see ExactDepth.
};

/// Blocked c-space voxels whose cube meets `piece` in a ball of radius > 1e-7 m, plus 1 if the
/// piece leaves the map bounds (as the volume oracle counted). Candidates are the blocked
/// voxels in the piece's bounding box computed from its rows (BoundsOfRows, oracle_lp.hpp; not
/// the cached geometry's box) grown by one voxel; each is decided on the piece's rows by
/// HoldsBall. Appends to `found` (with leaf index `leaf`) if given.
std::size_t ExactStaticViolations(const Piece& piece, const CspaceMap& map,
                                  ExactSafetyStats* stats = nullptr,
                                  std::vector<SafetyViolation>* found = nullptr,
                                  std::size_t leaf = 0);

/// The obstacle box inflated by the robot radius, as six rows computed here from the pose
/// (normals the rotation's columns, offsets n·c + half + radius), and its eight corners.
struct InflatedBox {
  std::array<Halfspace, 6> rows;
  std::array<Vec3, 8> corners;
  Vec3 lo, hi;  ///< Axis-aligned bounds of the corners.
};
InflatedBox InflateFromPose(const Obb& pose, double robot_radius);

/// (leaf, obstacle) pairs where a roadmap leaf meets an obstacle's box inflated by
/// `robot_radius` in a ball of radius > 1e-7 m. `poses[o]` is obstacle o's pose as the scenario
/// gives it (not inflated; nullopt: not placed). Reads only the leaves' rows from `roadmap`:
/// candidates are the leaves whose bounding box computed from the rows (BoundsOfRows) meets
/// the box's, so a wrong cached box cannot hide a violation.
std::size_t ExactDynamicViolations(const DynamicRoadmap& roadmap,
                                   std::span<const std::optional<Obb>> poses, double robot_radius,
                                   ExactSafetyStats* stats = nullptr,
                                   std::vector<SafetyViolation>* found = nullptr);

/// The paper's `points` query as the oracle models it, from its definition (not its code):
/// samples on a grid over the inflated box, faces and corners included, n_a + 1 per axis with
/// n_a = max(1, ceil(2 half_a / spacing)); a root is found when a sample lies in its bounding
/// box. The inflated box is recomputed from the scenario's pose.
struct PointQueryModel {
  double spacing = 0.1;  ///< m, the query's `spacing` parameter.
  /// The `cloud` query: only the grid's samples on the box's six faces (the obstacle's
  /// surface cloud), i.e. the nodes with an index 0 or n_a on some axis.
  bool surface = false;
};

/// Whether a dynamic violation of `leaf` against obstacle pose `pose` is a known miss of the
/// inexact point query, a checked claim: true only if the exact box query finds the leaf's
/// root (the root's rows meet the inflated box in a ball of radius > 1e-7 m, by HoldsBall) and
/// no sample of the query lies in the root's bounding box: neither in the exact box of the
/// root's rows (CGAL's exact LP per side, compared exactly; a sample on the boundary counts as
/// found) nor in the box the stabbing index holds for it (the root's cached bounds, which
/// vertex rounding can make an ulp or so larger). Anything else - the points found the root
/// and a leaf still meets the box - is a decomposition, index or query bug.
/// `asked`: the (uninflated) box the roadmap was given when it is not `pose` (the paper's PCA
/// fit to the obstacle's cloud); the query's samples are then over its inflation, while the
/// exact query is still asked with the true pose.
bool IsKnownPointQueryMiss(const Hierarchy& h, NodeId leaf, const Obb& pose, double robot_radius,
                           const PointQueryModel& query, const Obb* asked = nullptr);

}  // namespace dfsr::oracle
