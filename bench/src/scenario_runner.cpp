#include "dfsr/bench/scenario_runner.hpp"

#include <ctime>

#include <chrono>
#include <optional>
#include <sstream>

#include "dfsr/bench/host_probe.hpp"
#include "dfsr/bench/named_configs.hpp"
#include "dfsr/bench/realtime_memory.hpp"
#include "dfsr/bench/switches.hpp"
#include "dfsr/geometry/obb_fit.hpp"
#include "dfsr/reports/context.hpp"
#include "dfsr/roadmap/oracles.hpp"
#include "dfsr/variants/capabilities.hpp"
#include "dfsr/variants/exact_safety.hpp"
#include "dfsr/variants/graph_oracle.hpp"
#include "dfsr/variants/registry.hpp"
#include "dfsr/variants/spec.hpp"

namespace dfsr::bench {
namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

std::string Text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

double TimedRegionNow(bool cpu) {
  if (cpu) {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
  }
  return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}

PolyhedronizationOptions PolyhedronizationFor(const RunConfig& cfg,
                                              const datasets::ScenarioRoadmap& own) {
  PolyhedronizationOptions o = cfg.polyhedronization;
  if (own.target_coverage) o.target_coverage = *own.target_coverage;
  if (own.box_half) o.box_half = *own.box_half;
  if (cfg.coverage) o.target_coverage = *cfg.coverage;
  return o;
}

reports::RunRecord RunScenario(const datasets::Scenario& sc, const RunConfig& cfg) {
  variants::RegisterBuiltinVariants();
  const auto wall0 = Clock::now();
  auto say = [&](const std::string& s) {
    if (cfg.progress) cfg.progress(s);
  };
  // Variants first: a missing spec or a combination a capability rules out fails before any
  // work, with the reason.
  using variants::Seam;
  for (const variants::SeamInfo& info : variants::Seams())
    if (cfg.variants[info.seam].empty())
      throw Error("configuration '" + cfg.config + "': no " + info.title + " given");
  variants::RequireCompatible(cfg.variants);
  auto generator = variants::SeedGenerators().Create(cfg.variants[Seam::kSeedGenerator]);
  auto stabbing = variants::StabbingIndexes().Create(cfg.variants[Seam::kStabbing]);
  auto redundancy = variants::RedundancyChecks().Create(cfg.variants[Seam::kRedundancy]);
  auto updater = variants::GraphUpdaters().Create(cfg.variants[Seam::kGraphUpdate]);
  std::shared_ptr<const StabbingQuery> query =
      variants::StabbingQueries().Create(cfg.variants[Seam::kQuery]);
  std::shared_ptr<const DoorPoint> door = variants::DoorPoints().Create(cfg.variants[Seam::kDoor]);
  if (sc.tick_hz <= 0 || !std::isfinite(sc.tick_hz))
    throw Error("scenario '" + sc.name + "': tick rate must be positive");
  if (cfg.prefault_mib < 0 || cfg.prefault_mib > kMaxPrefaultMib)
    throw Error("run setting prefault_mib must be in [0, " + std::to_string(kMaxPrefaultMib) +
                "] MiB, got " + std::to_string(cfg.prefault_mib));

  reports::RunRecord rec;
  rec.scenario = sc.name;
  rec.config = cfg.config;
  rec.seed = sc.seed;
  rec.variants = cfg.variants.ToRecordMap();
  rec.map_description = sc.description;
  rec.dynamic_obstacles = sc.obstacles.size();
  rec.ticks = static_cast<std::size_t>(sc.ticks);
  rec.context = reports::CaptureContext(cfg.threads);
  rec.parameters = sc.parameters;
  if (cfg.batch_ticks) rec.parameters["batch_ticks"] = "1";
  if (cfg.cpu_clock) rec.parameters["cpu_clock"] = "1";
  rec.parameters["prefault_mib"] = std::to_string(cfg.prefault_mib);  // Every run: its memory.
  // The switches (bench/switches.hpp): root_graph always, the others when not at their
  // fallback, so records made before them keep their parameters.
  for (const SwitchInfo& sw : Switches())
    if (sw.record_always || sw.get(cfg) != sw.fallback)
      rec.parameters[sw.name] = sw.get(cfg) ? "1" : "0";
  if (!ExpectsExactSafety(cfg)) rec.parameters["inexact_query"] = "1";  // Violations expected.

  say(sc.name + ": c-space (robot radius " + std::to_string(sc.robot_radius) + " m)");
  const CspaceMap cspace = CspaceMap::Build(sc.map, sc.robot_radius);

  PolyhedronizationOptions popt = PolyhedronizationFor(cfg, sc.roadmap);
  // A scenario with its own settings records the ones in force (the others' records keep
  // their keys).
  if (sc.roadmap.target_coverage || sc.roadmap.box_half) {
    rec.parameters["coverage"] = Text(popt.target_coverage);
    rec.parameters["box_half"] =
        Text(popt.box_half.x()) + "," + Text(popt.box_half.y()) + "," + Text(popt.box_half.z());
  }
  popt.seed = HashCombine(sc.seed, popt.seed);
  popt.threads = cfg.threads;
  std::size_t last_reported = 0;
  const auto poly0 = Clock::now();
  std::vector<reports::CoveragePoint> trace;
  popt.progress = [&](std::size_t n, double rho) {
    trace.push_back({n, Seconds(poly0, Clock::now()), rho});
    if (n >= last_reported + 250) {
      last_reported = n;
      std::ostringstream s;
      s << sc.name << ": polyhedronization " << n << " polytopes, coverage " << rho;
      say(s.str());
    }
  };
  PolyhedronizationResult poly = Polyhedronize(cspace, *generator, popt);
  rec.roadmap.polytopes = poly.polytopes.size();
  rec.roadmap.coverage = poly.coverage;
  rec.roadmap.build_s = poly.seconds;
  rec.roadmap.samples = poly.samples;
  rec.roadmap.rejected = poly.rejected;
  // Thin the trace to at most 512 points, keeping the last.
  const std::size_t stride = trace.size() / 512 + 1;
  for (std::size_t i = 0; i < trace.size(); ++i)
    if (i % stride == 0 || i + 1 == trace.size()) rec.coverage_trace.push_back(trace[i]);

  // The exact safety oracle's work (reported through progress, not recorded).
  oracle::ExactSafetyStats oracle_stats;
  double oracle_s = 0.0;
  std::vector<oracle::SafetyViolation> found;
  // Each violation named in the progress (leaf, voxel or obstacle, depth), so a finding can be
  // traced; the record keeps only the count.
  auto report = [&](const std::string& where) {
    for (const oracle::SafetyViolation& v : found) {
      std::ostringstream m;
      m << sc.name << ": safety violation " << where << ": leaf " << v.leaf;
      if (v.out_of_map) m << " leaves the map bounds";
      if (v.voxel >= 0) m << ", blocked voxel " << v.voxel;
      if (v.obstacle >= 0) m << ", obstacle " << v.obstacle;
      if (!v.out_of_map) m << ", depth (Chebyshev radius) " << v.depth << " m";
      say(m.str());
    }
    found.clear();
  };
  if (cfg.check_static) {
    say(sc.name + ": static safety oracle over " + std::to_string(poly.polytopes.size()) +
        " polytopes");
    const auto s0 = Clock::now();
    for (std::size_t i = 0; i < poly.polytopes.size(); ++i)
      rec.checks.safety_violations +=
          oracle::ExactStaticViolations(poly.polytopes[i], cspace, &oracle_stats, &found, i);
    oracle_s += Seconds(s0, Clock::now());
    report("(static, polytope index)");
  }

  RoadmapOptions ropt = cfg.roadmap;
  ropt.robot_radius = sc.robot_radius;
  ropt.query = query;
  ropt.doors.point = door;
  ropt.doors.threads = cfg.threads;
  DynamicRoadmap roadmap(std::move(poly.polytopes), std::move(stabbing), std::move(redundancy),
                         std::move(updater), ropt);
  const auto g0 = Clock::now();
  roadmap.BuildGraph();
  rec.roadmap.graph_build_s = Seconds(g0, Clock::now());
  rec.roadmap.edges = roadmap.graph().edge_count();
  const NavigationGraph initial = roadmap.graph();
  say(sc.name + ": " + std::to_string(rec.roadmap.polytopes) + " polytopes, " +
      std::to_string(rec.roadmap.edges) + " edges; running " + std::to_string(sc.ticks) + " ticks");

  std::vector<double> td, tr, tg, ttick;
  const DoorBuilder::Counters doors0 = roadmap.doors().counters();
  std::uint64_t decomposed = 0, kept = 0, dropped = 0, restored_nodes = 0;
  std::size_t event = 0;
  // Each obstacle's pose as the scenario placed it (not inflated): what the oracle checks
  // against, independent of the roadmap's own copy.
  std::vector<std::optional<Obb>> placed(sc.obstacles.size());
  // The box each obstacle was placed with when it is not its true pose (the paper's PCA fit):
  // what the inexact query's model samples.
  std::vector<std::optional<Obb>> asked(sc.obstacles.size());
  const std::size_t total_events = static_cast<std::size_t>(sc.ticks) * sc.obstacles.size();
  // Under the paper's points query a violation may be a known miss, checked by the oracle's
  // own model of the query (the cloud query: its surface samples); under any other inexact
  // query none is.
  std::optional<oracle::PointQueryModel> points;
  if (!ExpectsExactSafety(cfg)) {
    const variants::VariantSpec q = variants::VariantSpec::Parse(
        variants::StabbingQueries().Canonical(cfg.variants[Seam::kQuery]));
    if (q.name == "points") points = oracle::PointQueryModel{std::stod(q.params.at("spacing"))};
    if (q.name == "cloud")
      points = oracle::PointQueryModel{std::stod(q.params.at("spacing")), /*surface=*/true};
  }
  oracle::GraphOracleOptions gopt;
  gopt.edge_epsilon = ropt.doors.edge_epsilon;
  // 1 pair in 256 by the exact LP per check (another sample each check): the exact LP costs
  // about 70 double LPs, and 1 in 16 made the oracle 20x the cluster run's own time.
  gopt.exact_sample = 256;
  gopt.ball_centre_doors = variants::CapabilitiesOf(Seam::kDoor, cfg.variants[Seam::kDoor])
                               .Provides(variants::Capability::kBallCentreDoors);
  oracle::GraphOracleReport graph_stats;
  // The graph oracle's LP answers for leaves an event left alone, reused from check to check
  // (the same report as without it: GraphOracleMemo).
  oracle::GraphOracleMemo graph_memo;
  double graph_oracle_s = 0.0;
  auto check = [&](bool force) {
    if (cfg.check_every <= 0) return;
    if (!force && event % static_cast<std::size_t>(cfg.check_every) != 0) return;
    ++rec.checks.checked_events;
    const auto s0 = Clock::now();
    rec.checks.safety_violations +=
        oracle::ExactDynamicViolations(roadmap, placed, sc.robot_radius, &oracle_stats, &found);
    for (const oracle::SafetyViolation& v : found)
      if (points && oracle::IsKnownPointQueryMiss(
                        roadmap.hierarchy(), static_cast<NodeId>(v.leaf),
                        *placed.at(static_cast<std::size_t>(v.obstacle)), sc.robot_radius, *points,
                        asked.at(static_cast<std::size_t>(v.obstacle))
                            ? &*asked.at(static_cast<std::size_t>(v.obstacle))
                            : nullptr))
        ++rec.checks.known_misses;
    const auto s1 = Clock::now();
    oracle_s += Seconds(s0, s1);
    report("after event " + std::to_string(event) + " (node id)");
    // The graph: the independent oracle (rows only, its own and the exact LP), then the
    // rebuild through a fresh door builder; an event fails if either finds a difference.
    gopt.sample_salt = rec.checks.checked_events;  // Another exact sample each check.
    const oracle::GraphOracleReport g =
        oracle::CheckGraph(roadmap.hierarchy(), roadmap.graph(), gopt, &graph_memo);
    graph_oracle_s += Seconds(s1, Clock::now());
    graph_stats.pairs += g.pairs;
    graph_stats.exact_lps += g.exact_lps;
    graph_stats.near_threshold += g.near_threshold;
    graph_stats.double_lps += g.double_lps;
    graph_stats.memo_hits += g.memo_hits;
    const GraphDiff d = CompareWithRebuilt(roadmap);
    if (!g.ok() || !d.empty()) {
      ++rec.checks.graph_mismatches;
      std::ostringstream m;
      m << sc.name << ": graph mismatch after event " << event << ": independent oracle "
        << g.Describe() << "; rebuilt graph: " << d.missing_edges << " missing, " << d.extra_edges
        << " extra edges, " << d.door_mismatches << " doors";
      say(m.str());
    }
  };

  // One restoration, decomposition and graph update; each phase is timed on its own and the
  // sum returned (s). Per event (the paper's protocol) `movers` is one obstacle; with
  // batch_ticks it is the whole tick (Restore withdraws all of them first).
  std::vector<int> movers;
  std::vector<std::optional<Obb>> poses;
  // The box the roadmap decomposes by: the true one, or the paper's PCA fit to its surface
  // cloud (outside the timed regions, as a sensor's front end would be).
  // The fit is made to the cloud of the robot-inflated box, then deflated by the robot radius
  // (the roadmap inflates it back): the fit then contains the inflated true box the oracle
  // checks. Fitting the bare box and inflating the fit along its own axes would not: where
  // the fit's axes differ from the box's (a square pillar's PCA axes can be any in its square
  // plane), the true box's inflated corners stick out of it by up to (sqrt(2) - 1) r.
  auto decomposed_box = [&](const Obb& truth) {
    if (cfg.true_obb) return truth;
    const std::vector<Vec3> cloud =
        SurfaceCloud(truth.Inflated(sc.robot_radius), cfg.obstacle_cloud_spacing);
    Obb fit = FitObbPca(cloud);
    fit.half -= Vec3::Constant(sc.robot_radius);  // > 0: the fit spans at least 2 r per axis.
    return fit;
  };
  // With merged_updates, one update after the restoration and decomposition; without, one
  // after each (the paper's protocol), summed into the event's t_g (one sample per event, so
  // the statistics stay per event).
  const auto now = [cpu = cfg.cpu_clock] { return TimedRegionNow(cpu); };
  auto update = [&](double& update_s, bool& updated) {
    if (!roadmap.HasPendingChanges()) return;
    const double a = now();
    roadmap.UpdateGraph();
    update_s += now() - a;
    updated = true;
  };
  auto step = [&]() {
    double spent = 0.0;
    double update_s = 0.0;
    bool updated = false;
    double a = now();
    const std::size_t restored = roadmap.Restore(std::span<const int>(movers));
    const double b = now();
    spent += b - a;
    if (restored > 0) tr.push_back(b - a);
    restored_nodes += roadmap.last_counters().restored;
    if (!cfg.merged_updates) update(update_s, updated);
    std::size_t n = 0;
    double place_s = 0.0;
    for (std::size_t i = 0; i < movers.size(); ++i) {
      placed.at(static_cast<std::size_t>(movers[i])) = poses[i];
      asked.at(static_cast<std::size_t>(movers[i])).reset();
      if (!poses[i]) continue;
      const Obb box = decomposed_box(*poses[i]);
      if (!cfg.true_obb) asked.at(static_cast<std::size_t>(movers[i])) = box;
      a = now();
      n += roadmap.Place(movers[i], box);
      place_s += now() - a;
      decomposed += roadmap.last_counters().decomposed;
      kept += roadmap.last_counters().pieces_kept;
      dropped += roadmap.last_counters().pieces_dropped;
    }
    spent += place_s;
    if (n > 0) td.push_back(place_s);
    update(update_s, updated);
    spent += update_s;
    if (updated) tg.push_back(update_s);
    return spent;
  };

  std::vector<int> ids;
  for (std::size_t o = 0; o < sc.obstacles.size(); ++o) ids.push_back(roadmap.AddObstacle());
  // The host's speed just before the events, in the events' clock (its memory is freed before
  // the real-time memory is set up).
  const HostProbe probe_before = RunHostProbe(&TimedRegionNow, cfg.cpu_clock);
  // The last thing before the timed events: everything built is mapped by now. Its settings
  // last until this run returns (a later run of the process gets glibc's defaults back).
  const RealtimeMemory memory =
      PrepareRealtimeMemory(static_cast<std::size_t>(cfg.prefault_mib) << 20);
  if (memory.report.requested_bytes > 0 && !memory.report.applied)
    rec.parameters["prefault_applied"] = "0";
  say(sc.name + ": " + memory.report.Describe());
  for (int t = 0; t < sc.ticks; ++t) {
    const double time = t / sc.tick_hz;
    double tick_s = 0.0;  // Sum of the timed regions: the checks are not part of a tick.
    if (cfg.batch_ticks) {
      movers = ids;
      poses.clear();
      for (const auto& ob : sc.obstacles) poses.push_back(ob.PlacedAt(time));
      tick_s = step();
      // Checks at the events that end this tick's window, as often as per event.
      const std::size_t before = event;
      event += ids.size();
      const bool due = cfg.check_every > 0 && before / static_cast<std::size_t>(cfg.check_every) !=
                                                  event / static_cast<std::size_t>(cfg.check_every);
      if (due || before == 0 || event == total_events) check(true);
    } else {
      for (std::size_t o = 0; o < sc.obstacles.size(); ++o) {
        movers.assign(1, ids[o]);
        poses.assign(1, sc.obstacles[o].PlacedAt(time));
        tick_s += step();
        ++event;
        check(event == 1 || event == total_events);
      }
    }
    if (!sc.obstacles.empty()) ttick.push_back(tick_s);
    if (cfg.on_tick) cfg.on_tick(t, time, roadmap, placed);
    if ((t + 1) % 50 == 0 || t + 1 == sc.ticks) {
      std::ostringstream s;
      s << sc.name << ": tick " << (t + 1) << "/" << sc.ticks << ", "
        << roadmap.graph().vertex_count() << " leaves, " << roadmap.graph().edge_count()
        << " edges";
      say(s.str());
    }
  }
  // Every obstacle leaves: the roadmap and graph must be the initial ones again.
  if (cfg.batch_ticks) {
    movers = ids;
    poses.assign(ids.size(), std::nullopt);
    step();
  } else {
    for (int id : ids) {
      movers.assign(1, id);
      poses.assign(1, std::nullopt);
      step();
    }
  }
  const HostProbe probe_after = RunHostProbe(&TimedRegionNow, cfg.cpu_clock);
  rec.host_probe = {kHostProbeVersion, probe_before.ms, probe_after.ms};
  say(sc.name + ": " + rec.host_probe.Describe());
  if (cfg.check_every > 0) {
    if (!IsRestoredTo(roadmap, initial)) ++rec.checks.restore_mismatches;
    ++rec.checks.checked_events;
  }
  rec.decomposition = reports::EventStats::FromSeconds(td);
  rec.restoration = reports::EventStats::FromSeconds(tr);
  rec.graph_update = reports::EventStats::FromSeconds(tg);
  rec.tick = reports::EventStats::FromSeconds(ttick);
  const DoorBuilder::Counters& doors1 = roadmap.doors().counters();
  rec.counters = {{"door_pairs", doors1.pairs - doors0.pairs},
                  {"door_lps", doors1.lp_calls - doors0.lp_calls},
                  {"doors", doors1.doors - doors0.doors},
                  {"doors_from_root_graph", doors1.from_roots - doors0.from_roots},
                  {"leaves_decomposed", decomposed},
                  {"pieces_kept", kept},
                  {"pieces_dropped", dropped},
                  {"nodes_restored", restored_nodes}};
  auto ms = [](const std::vector<double>& s) {
    std::vector<double> out(s.size());
    for (std::size_t i = 0; i < s.size(); ++i) out[i] = s[i] * 1e3;
    return out;
  };
  rec.samples_ms = {{"decomposition", ms(td)},
                    {"restoration", ms(tr)},
                    {"graph_update", ms(tg)},
                    {"tick", ms(ttick)}};
  rec.wall_s = Seconds(wall0, Clock::now());
  {
    std::ostringstream s;
    s << sc.name << ": exact safety oracle " << oracle_s << " s of " << rec.wall_s << " s ("
      << oracle_stats.pairs << " pairs, " << oracle_stats.rejected << " by the slab test, "
      << oracle_stats.lps << " exact LPs, " << oracle_stats.unsafe << " unsafe, "
      << rec.checks.known_misses << " known misses of the points query); independent graph "
      << "oracle " << graph_oracle_s << " s (" << graph_stats.pairs << " pairs, "
      << graph_stats.double_lps << " double and " << graph_stats.exact_lps << " exact LPs, "
      << graph_stats.memo_hits << " answers reused, " << graph_stats.near_threshold
      << " near the threshold)";
    say(s.str());
  }
  return rec;
}

}  // namespace dfsr::bench
