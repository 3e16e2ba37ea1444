// dfsr_event_profile: the timed event loop of one scenario under one or more configurations
// on ONE polyhedronization (optionally cached in a file, so a profiler does not pay for it),
// with per-phase times and the door builder's work counters. A profiling tool, not the
// benchmark: the scenario runner (`dfsr run`) is the measurement of record. Under callgrind,
// --toggle-collect on DynamicRoadmap::UpdateGraph / DynamicRoadmap::Place counts t_g's and
// t_d's instructions alone (docs/MEASUREMENTS.md gives the commands).
//
//   dfsr_event_profile --scenario cluster_paper [--seed 1] [--ticks 20] [--cache FILE]
//                      [--configs default,...] [--set SWITCH=0|1]... [--threads N] [--check]
//                      [--fingerprint] [--per-event]
//
// With --check, the incremental graph is compared with the graph rebuilt from scratch after
// the last event and the roadmap must be the initial one once every obstacle has left. With
// --fingerprint, an FNV-1a hash of the graph (every edge's ends, door and width, bit for bit)
// after every event is printed: two builds that must give the same doors print the same one.
// With --per-event, each event's work is printed on its own line (the counters below, for that
// event alone): the first placement of an obstacle has no kept pieces and no warm doors, so
// its event's work is not the others' (docs/MEASUREMENTS.md, session 26).
// The cache holds the roots' kept rows only, and a cached run enumerates their vertices again
// from them (the polyhedronization enumerated them from all of the generator's rows): a run
// from a cache file and the run that wrote it (or one without --cache) give the same counters
// but not the same fingerprint (cluster_paper, seed 1: 0xd91d84675527ecc5 from the cache,
// 0x70c0792e98471139 without; docs/MEASUREMENTS.md, session 25), so compare builds with the
// same cache file.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "dfsr/bench/named_configs.hpp"
#include "dfsr/bench/scenario_runner.hpp"
#include "dfsr/bench/switches.hpp"
#include "dfsr/datasets/scenario.hpp"
#include "dfsr/geometry/fnv1a.hpp"
#include "dfsr/roadmap/cspace.hpp"
#include "dfsr/roadmap/oracles.hpp"
#include "dfsr/variants/registry.hpp"

namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

struct Args {
  std::string scenario = "cluster_paper";
  std::uint64_t seed = 1;
  int ticks = 20;
  std::string cache;
  std::vector<std::string> configs = {"default"};
  std::vector<std::pair<std::string, bool>> sets;
  int threads = 1;  ///< The door builder's (DoorOptions::threads).
  bool check = false;
  bool fingerprint = false;
  bool per_event = false;
};

[[noreturn]] void Usage(const std::string& why) {
  std::cerr
      << "dfsr_event_profile: " << why
      << "\nusage: dfsr_event_profile [--scenario NAME] [--seed N] [--ticks N] [--cache "
         "FILE] [--configs A,B] [--set SWITCH=0|1]... [--threads N] [--check] [--fingerprint] "
         "[--per-event]\n";
  std::exit(2);
}

std::vector<std::string> Split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(item);
  return out;
}

Args Parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (k == "--check") {
      a.check = true;
      continue;
    }
    if (k == "--fingerprint") {
      a.fingerprint = true;
      continue;
    }
    if (k == "--per-event") {
      a.per_event = true;
      continue;
    }
    if (i + 1 >= argc) Usage(k + " needs a value");
    const std::string v = argv[++i];
    if (k == "--scenario")
      a.scenario = v;
    else if (k == "--seed")
      a.seed = std::stoull(v);
    else if (k == "--ticks")
      a.ticks = std::stoi(v);
    else if (k == "--cache")
      a.cache = v;
    else if (k == "--threads")
      a.threads = std::stoi(v);
    else if (k == "--configs")
      a.configs = Split(v);
    else if (k == "--set") {
      const auto eq = v.find('=');
      if (eq == std::string::npos) Usage("--set needs SWITCH=0|1");
      const auto& sw = dfsr::bench::SwitchNamed(v.substr(0, eq));
      a.sets.emplace_back(sw.name, dfsr::bench::ParseSwitchValue(sw, v.substr(eq + 1)));
    } else
      Usage("unknown option " + k);
  }
  return a;
}

// The cache: the roots' rows, as doubles (count, then per root: rows, then n.x n.y n.z d).
void WriteCache(const std::string& path, const std::vector<dfsr::Piece>& roots) {
  std::ofstream out(path, std::ios::binary);
  auto put = [&](double x) { out.write(reinterpret_cast<const char*>(&x), sizeof x); };
  put(static_cast<double>(roots.size()));
  for (const dfsr::Piece& p : roots) {
    put(static_cast<double>(p.poly.size()));
    for (const dfsr::Halfspace& r : p.poly.rows()) {
      put(r.n.x());
      put(r.n.y());
      put(r.n.z());
      put(r.d);
    }
  }
  if (!out) throw dfsr::Error("cannot write " + path);
}

bool ReadCache(const std::string& path, std::vector<dfsr::Piece>& roots) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  auto get = [&]() {
    double x = 0;
    in.read(reinterpret_cast<char*>(&x), sizeof x);
    return x;
  };
  const auto n = static_cast<std::size_t>(get());
  for (std::size_t i = 0; i < n && in; ++i) {
    const auto m = static_cast<std::size_t>(get());
    dfsr::Polytope p;
    for (std::size_t j = 0; j < m; ++j) {
      dfsr::Halfspace h;
      h.n.x() = get();
      h.n.y() = get();
      h.n.z() = get();
      h.d = get();
      p.AddUnitRow(h);
    }
    roots.push_back(dfsr::Piece::FromPolytope(p));
  }
  if (!in) throw dfsr::Error("truncated cache " + path);
  return true;
}

// The door builder's work between two readings of its counters.
dfsr::DoorBuilder::Counters Since(const dfsr::DoorBuilder::Counters& now,
                                  const dfsr::DoorBuilder::Counters& then) {
  return {now.pairs - then.pairs,
          now.lp_calls - then.lp_calls,
          now.doors - then.doors,
          now.from_roots - then.from_roots,
          now.warm_tried - then.warm_tried,
          now.warm_hits - then.warm_hits,
          now.warm_certified - then.warm_certified};
}

struct Sums {
  double td = 0, tr = 0, tg = 0;
  std::size_t events = 0, nd = 0, nr = 0, ng = 0;
  std::size_t pieces = 0,
              unchanged = 0;  ///< Pieces kept; of them, former leaves kept as they were.
};

}  // namespace

int main(int argc, char** argv) try {
  using namespace dfsr;
  using variants::Seam;
  const Args a = Parse(argc, argv);
  variants::RegisterBuiltinVariants();
  datasets::ScenarioOptions so;
  so.ticks = a.ticks;
  const datasets::Scenario sc = datasets::MakeScenario(a.scenario, a.seed, so);

  std::vector<Piece> roots;
  if (a.cache.empty() || !ReadCache(a.cache, roots)) {
    const bench::RunConfig base = bench::NamedConfig(a.configs.front());
    PolyhedronizationOptions popt = bench::PolyhedronizationFor(base, sc.roadmap);
    popt.seed = HashCombine(sc.seed, popt.seed);  // As the scenario runner seeds it.
    auto generator = variants::SeedGenerators().Create(base.variants[Seam::kSeedGenerator]);
    const CspaceMap cspace = CspaceMap::Build(sc.map, sc.robot_radius);
    const auto t0 = Clock::now();
    roots = Polyhedronize(cspace, *generator, popt).polytopes;
    std::cerr << "polyhedronization " << roots.size() << " polytopes, " << Seconds(t0, Clock::now())
              << " s\n";
    if (!a.cache.empty()) WriteCache(a.cache, roots);
  }

  int failures = 0;
  for (const std::string& name : a.configs) {
    bench::RunConfig cfg = bench::NamedConfig(name);
    for (const auto& [sw, on] : a.sets) bench::SwitchNamed(sw).set(cfg, on);
    cfg.threads = a.threads;
    RoadmapOptions ropt = cfg.roadmap;
    ropt.doors.threads = cfg.threads;  // As the scenario runner sets it.
    ropt.robot_radius = sc.robot_radius;
    ropt.query = variants::StabbingQueries().Create(cfg.variants[Seam::kQuery]);
    ropt.doors.point = variants::DoorPoints().Create(cfg.variants[Seam::kDoor]);
    DynamicRoadmap roadmap(roots, variants::StabbingIndexes().Create(cfg.variants[Seam::kStabbing]),
                           variants::RedundancyChecks().Create(cfg.variants[Seam::kRedundancy]),
                           variants::GraphUpdaters().Create(cfg.variants[Seam::kGraphUpdate]),
                           ropt);
    auto g0 = Clock::now();
    roadmap.BuildGraph();
    const double build_s = Seconds(g0, Clock::now());
    const NavigationGraph initial = roadmap.graph();
    const DoorBuilder::Counters c0 = roadmap.doors().counters();
    std::vector<int> ids;
    for (std::size_t o = 0; o < sc.obstacles.size(); ++o) ids.push_back(roadmap.AddObstacle());
    Sums s;
    Fnv1a fingerprint;
    DoorBuilder::Counters before = c0;
    auto event = [&](int id, const std::optional<Obb>& pose) {
      const std::size_t pieces0 = s.pieces, unchanged0 = s.unchanged;
      auto t0 = Clock::now();
      if (roadmap.Restore(id) > 0) {
        s.tr += Seconds(t0, Clock::now());
        ++s.nr;
      }
      if (!cfg.merged_updates && roadmap.HasPendingChanges()) {
        t0 = Clock::now();
        roadmap.UpdateGraph();
        s.tg += Seconds(t0, Clock::now());
      }
      if (pose) {
        t0 = Clock::now();
        if (roadmap.Place(id, *pose) > 0) {
          s.td += Seconds(t0, Clock::now());
          ++s.nd;
        }
        s.pieces += roadmap.last_counters().pieces_kept;
        s.unchanged += roadmap.last_counters().pieces_unchanged;
      }
      if (roadmap.HasPendingChanges()) {
        t0 = Clock::now();
        roadmap.UpdateGraph();
        s.tg += Seconds(t0, Clock::now());
        ++s.ng;
      }
      ++s.events;
      if (a.per_event) {
        const DoorBuilder::Counters now = roadmap.doors().counters();
        const DoorBuilder::Counters e = Since(now, before);
        before = now;
        std::printf(
            "  event %zu (obstacle %d, %s): door pairs %zu, LPs %zu, doors %zu, from roots %zu; "
            "warm %zu/%zu, certified %zu; pieces %zu, unchanged %zu\n",
            s.events, id, pose ? "placed" : "removed", e.pairs, e.lp_calls, e.doors, e.from_roots,
            e.warm_tried, e.warm_hits, e.warm_certified, s.pieces - pieces0,
            s.unchanged - unchanged0);
      }
      if (a.fingerprint)
        for (const auto& e : roadmap.graph().EdgeList()) {
          fingerprint.AddBytes(&e.a, sizeof e.a);
          fingerprint.AddBytes(&e.b, sizeof e.b);
          fingerprint.AddBytes(e.door.data(), 3 * sizeof(double));
          fingerprint.AddBytes(&e.width, sizeof e.width);
        }
    };
    const auto w0 = Clock::now();
    for (int t = 0; t < sc.ticks; ++t)
      for (std::size_t o = 0; o < sc.obstacles.size(); ++o)
        event(ids[o], sc.obstacles[o].PlacedAt(t / sc.tick_hz));
    const std::size_t leaves = roadmap.graph().vertex_count();
    const std::size_t edges = roadmap.graph().edge_count();
    bool ok = true;
    if (a.check) {
      const GraphDiff d = CompareWithRebuilt(roadmap);
      ok = d.empty();
      std::cout << "  check: rebuilt graph " << (ok ? "equal" : "DIFFERENT") << " ("
                << d.missing_edges << " missing, " << d.extra_edges << " extra, "
                << d.door_mismatches << " doors)\n";
    }
    for (int id : ids) event(id, std::nullopt);
    const double wall = Seconds(w0, Clock::now());
    if (a.check) {
      const bool restored = IsRestoredTo(roadmap, initial);
      std::cout << "  check: restored to the initial roadmap " << (restored ? "yes" : "NO") << "\n";
      ok = ok && restored;
    }
    if (!ok) ++failures;
    const DoorBuilder::Counters c = Since(roadmap.doors().counters(), c0);
    const double per = 1e3 / static_cast<double>(s.events);
    std::printf(
        "%s: %zu roots, %zu edges (build %.3f s); %zu events, wall %.3f s\n"
        "  t_d %.4f ms (%zu events)  t_r %.4f ms  t_g %.4f ms  (means over decomposing / "
        "restoring / updating events)\n  per event: t_d %.4f  t_r %.4f  t_g %.4f ms\n"
        "  last: %zu leaves, %zu edges\n  door pairs %zu, LPs %zu, doors %zu, from roots %zu "
        "(per event %.1f / %.1f / %.1f / %.1f)\n  warm-started door LPs %zu, of which optimal at "
        "once %zu; pairs answered by the warm certificate %zu\n  pieces %zu, of which former "
        "leaves kept unchanged %zu\n",
        name.c_str(), roots.size(), initial.edge_count(), build_s, s.events, wall,
        s.nd ? 1e3 * s.td / static_cast<double>(s.nd) : 0.0, s.nd,
        s.nr ? 1e3 * s.tr / static_cast<double>(s.nr) : 0.0,
        s.ng ? 1e3 * s.tg / static_cast<double>(s.ng) : 0.0, s.td * per, s.tr * per, s.tg * per,
        leaves, edges, c.pairs, c.lp_calls, c.doors, c.from_roots,
        static_cast<double>(c.pairs) / static_cast<double>(s.events),
        static_cast<double>(c.lp_calls) / static_cast<double>(s.events),
        static_cast<double>(c.doors) / static_cast<double>(s.events),
        static_cast<double>(c.from_roots) / static_cast<double>(s.events), c.warm_tried,
        c.warm_hits, c.warm_certified, s.pieces, s.unchanged);
    if (a.fingerprint)
      std::printf("  fingerprint of the graph after every event: 0x%016llx\n",
                  static_cast<unsigned long long>(fingerprint.value()));
  }
  return failures == 0 ? 0 : 1;
} catch (const std::exception& e) {
  std::cerr << "dfsr_event_profile: error: " << e.what() << "\n";
  return 1;
}
