#include "dfsr/bench/switches.hpp"

namespace dfsr::bench {

const std::vector<SwitchInfo>& Switches() {
  // Captureless lambdas: each row names the field it drives, once.
  static const std::vector<SwitchInfo> table = {
      {"root_graph", "root-graph", true,
       "door pairs of leaves answered from the root graph where exact, no LP (dfsr's; the paper "
       "computes every door by its own LP)",
       true, [](const RunConfig& c) { return c.roadmap.doors.root_graph; },
       [](RunConfig& c, bool on) { c.roadmap.doors.root_graph = on; }},
      {"active_set_lp", "active-set-lp", true,
       "door, meet and piece-size LPs by the active-set method from a feasible start, ~7x "
       "faster per door LP (dfsr's; off: Seidel's textbook algorithm alone)",
       false,
       [](const RunConfig& c) { return c.roadmap.doors.active_set_lp && c.roadmap.active_set_lp; },
       [](RunConfig& c, bool on) { c.roadmap.doors.active_set_lp = c.roadmap.active_set_lp = on; }},
      {"door_prefilter", "door-prefilter", true,
       "exact AABB-gap and separating-face tests that prove a pair not adjacent before its door "
       "LP (dfsr's; off: every pair asked gets its LP, as in the paper)",
       false, [](const RunConfig& c) { return c.roadmap.doors.prefilter; },
       [](RunConfig& c, bool on) { c.roadmap.doors.prefilter = on; }},
      {"row_trimming", "row-trimming", true,
       "one-sided trimming: rows of one piece that contain the other are left out of the door "
       "LP (dfsr's; off: the LP gets both pieces' rows)",
       false, [](const RunConfig& c) { return c.roadmap.doors.row_trimming; },
       [](RunConfig& c, bool on) { c.roadmap.doors.row_trimming = on; }},
      {"via_reuse", "via-reuse", true,
       "one row scan of a split leaf against a neighbour serves all its pieces "
       "(DoorPair::via; with row_trimming only; dfsr's; off: one scan per pair)",
       false, [](const RunConfig& c) { return c.roadmap.doors.via_reuse; },
       [](RunConfig& c, bool on) { c.roadmap.doors.via_reuse = on; }},
      {"warm_door_lps", "warm-door-lps", true,
       "each door LP starts at the optimal rows of the last door LP between the same two "
       "lineages (a piece's parent and cutting face): a box that moves a little recuts the same "
       "roots by parallel planes, so one optimality test replaces most pivots; exact (dfsr's; "
       "off: every door LP from a cold start)",
       false, [](const RunConfig& c) { return c.roadmap.doors.warm_start; },
       [](RunConfig& c, bool on) { c.roadmap.doors.warm_start = on; }},
      {"warm_door_certificate", "warm-door-certificate", true,
       "with warm_door_lps: the vertex of a door pair's remembered optimal rows, if it satisfies "
       "every row of both pieces and its multipliers are >= 0 (the LP's own optimality test), is "
       "the door, with no row trimming and no LP; exact (dfsr's; off: every pair by its LP)",
       false, [](const RunConfig& c) { return c.roadmap.doors.warm_certificate; },
       [](RunConfig& c, bool on) { c.roadmap.doors.warm_certificate = on; }},
      {"keep_unchanged_pieces", "keep-unchanged-pieces", true,
       "a restored node decomposed again in the same update keeps each former leaf whose parent "
       "and cutting plane are bit-identical (a box moving along its own axis leaves the planes "
       "parallel to the motion in place): its id and its edges to unchanged leaves stay, with no "
       "clip and no door LPs; the same leaves (dfsr's; off: every piece cut anew, as the paper "
       "deletes a restored node's pieces; acts with merged_updates)",
       false, [](const RunConfig& c) { return c.roadmap.keep_unchanged_pieces; },
       [](RunConfig& c, bool on) { c.roadmap.keep_unchanged_pieces = on; }},
      {"skip_transient_lps", "skip-transient-lps", true,
       "a leaf that a later step of the same update removes gets candidate edges without door "
       "LPs (dfsr's; off: door LPs for it too, as an update step by step does)",
       false, [](const RunConfig& c) { return c.roadmap.skip_transient_lps; },
       [](RunConfig& c, bool on) { c.roadmap.skip_transient_lps = on; }},
      {"transient_aabb_filter", "transient-aabb-filter", true,
       "with skip_transient_lps: a transient leaf's candidate edges by the AABB test alone, no "
       "separating-face scan; the same edges, other warm memory and so other largest-ball "
       "centres (dfsr's; off: the exact pre-filter)",
       false, [](const RunConfig& c) { return c.roadmap.transient_aabb_filter; },
       [](RunConfig& c, bool on) { c.roadmap.transient_aabb_filter = on; }},
      {"opposite_any_parent", "opposite-any-parent", true,
       "pieces cut by opposite faces of one obstacle's box are skipped as disjoint whatever their "
       "parents (dfsr's; off: siblings only, the paper's \"C1 and C3 [...] are naturally "
       "disjoint\"; acts with prior(skip_opposite=true))",
       false, [](const RunConfig& c) { return c.roadmap.opposite_any_parent; },
       [](RunConfig& c, bool on) { c.roadmap.opposite_any_parent = on; }},
      {"lp_certificates", "lp-certificates", true,
       "certificates that settle the meet test (separating face, a ball at the box centre) and "
       "the piece-size test (the ball at the centroid) without an LP (dfsr's; off: every test "
       "by its LP, as the paper states them)",
       false, [](const RunConfig& c) { return c.roadmap.lp_certificates; },
       [](RunConfig& c, bool on) { c.roadmap.lp_certificates = on; }},
      {"clip_pieces", "clip-pieces", true,
       "a decomposition piece by clipping its parent's cached geometry by one plane (dfsr's; "
       "off: a fresh vertex enumeration of the piece's rows)",
       false, [](const RunConfig& c) { return c.roadmap.clip_pieces; },
       [](RunConfig& c, bool on) { c.roadmap.clip_pieces = on; }},
      {"merged_updates", "merged-updates", true,
       "one graph update per obstacle event, after its restoration and decomposition (dfsr's; "
       "off: the paper's protocol, an update after each of them; t_g sums the two)",
       false, [](const RunConfig& c) { return c.merged_updates; },
       [](RunConfig& c, bool on) { c.merged_updates = on; }},
      {"true_obb", "true-obb", true,
       "decompose by the scenario's true obstacle box (dfsr's; off: the paper's box, fitted by "
       "PCA to a cloud of the obstacle's surface, which contains the true box)",
       false, [](const RunConfig& c) { return c.true_obb; },
       [](RunConfig& c, bool on) { c.true_obb = on; }},
  };
  return table;
}

const SwitchInfo& SwitchNamed(std::string_view name) {
  for (const SwitchInfo& s : Switches())
    if (name == s.name) return s;
  std::string valid;
  for (const SwitchInfo& s : Switches()) valid += std::string(valid.empty() ? "" : ", ") + s.name;
  throw Error("unknown switch '" + std::string(name) + "'; valid: " + valid);
}

bool ParseSwitchValue(const SwitchInfo& s, std::string_view text) {
  if (text == "true" || text == "1" || text == "on") return true;
  if (text == "false" || text == "0" || text == "off") return false;
  throw Error("switch " + std::string(s.name) + ": '" + std::string(text) +
              "' is not a value; use true or false");
}

}  // namespace dfsr::bench
