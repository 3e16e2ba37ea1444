#include "dfsr/bench/seed_comparison.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "dfsr/reports/context.hpp"
#include "dfsr/reports/quantile.hpp"
#include "dfsr/roadmap/cspace.hpp"
#include "dfsr/roadmap/piece.hpp"
#include "dfsr/roadmap/polyhedronization.hpp"
#include "dfsr/variants/exact_safety.hpp"
#include "dfsr/variants/registry.hpp"

namespace dfsr::bench {
namespace {

using Clock = std::chrono::steady_clock;
using Json = nlohmann::ordered_json;  // Documented key order, easy to diff.

constexpr const char* kRepairKey = "repair";
constexpr const char* kReference = "rils";  // The volume baseline: the paper's generator.

/// Quantile of unsorted data (EventStats's kind, reports::Quantile); NaN for no data.
double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  return reports::Quantile(v, q);
}

bool HasRepair(const std::string& spec) {
  const auto& entry = variants::SeedGenerators().Find(variants::VariantSpec::Parse(spec).name);
  return std::any_of(entry.params.begin(), entry.params.end(),
                     [](const auto& p) { return p.key == kRepairKey; });
}

std::string WithoutRepair(const std::string& canonical) {
  variants::VariantSpec s = variants::VariantSpec::Parse(canonical);
  s.params[kRepairKey] = "false";
  return s.ToString();
}

/// The seeds: free c-space voxel centres drawn uniformly (with replacement) with dfsr::Rng.
std::vector<Vec3> DrawSeeds(const CspaceMap& map, std::size_t n, std::uint64_t rng_seed,
                            std::size_t& free_voxels) {
  const OccupancyGrid& g = map.grid;
  std::vector<std::uint32_t> free;
  for (std::size_t i = 0; i < g.size(); ++i)
    if (!g.IsBlocked(i)) free.push_back(static_cast<std::uint32_t>(i));
  free_voxels = free.size();
  if (free.empty()) throw Error("CompareSeedGenerators: the map has no free c-space voxel");
  Rng rng(rng_seed);
  std::vector<Vec3> seeds;
  seeds.reserve(n);
  for (std::size_t s = 0; s < n; ++s) seeds.push_back(g.VoxelCenter(free[rng.Below(free.size())]));
  return seeds;
}

void Summarise(GeneratorComparison& g) {
  std::vector<double> seconds, faces, volume;
  std::size_t contained = 0, before = 0;
  for (const SeedSample& s : g.samples) {
    seconds.push_back(s.seconds);
    faces.push_back(static_cast<double>(s.faces));
    volume.push_back(s.volume);
    contained += s.contains_seed ? 1U : 0U;
    g.seeds_with_violations += s.violations > 0 ? 1U : 0U;
    before += s.violations_before_repair > 0 ? 1U : 0U;
  }
  const reports::EventStats t = reports::EventStats::FromSeconds(seconds);
  g.median_ms = t.median_ms;
  g.p95_ms = t.p95_ms;
  g.median_faces = Quantile(faces, 0.5);
  g.median_volume = Quantile(volume, 0.5);
  g.contained_fraction = static_cast<double>(contained) /
                         static_cast<double>(std::max<std::size_t>(1, g.samples.size()));
  g.seeds_with_violations_before_repair = g.has_repair ? static_cast<long>(before) : -1;
}

/// Fraction of seeds where g's volume is at least the reference's (same seed, same box).
void CompareVolumes(std::vector<GeneratorComparison>& gens) {
  const auto ref = std::find_if(gens.begin(), gens.end(), [](const GeneratorComparison& g) {
    return variants::VariantSpec::Parse(g.spec).name == kReference;
  });
  for (GeneratorComparison& g : gens) {
    if (ref == gens.end() || g.samples.empty()) {
      g.volume_ge_rils_fraction = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    std::size_t ge = 0;
    for (std::size_t i = 0; i < g.samples.size(); ++i)
      ge += g.samples[i].volume >= ref->samples[i].volume ? 1U : 0U;
    g.volume_ge_rils_fraction = static_cast<double>(ge) / static_cast<double>(g.samples.size());
  }
}

Json Number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }
Json Point(const Vec3& p) { return Json::array({p.x(), p.y(), p.z()}); }

std::string Fmt(const char* fmt, double v) {
  if (!std::isfinite(v)) return "—";
  std::array<char, 64> buf{};
  std::snprintf(buf.data(), buf.size(), fmt, v);
  return buf.data();
}

}  // namespace

SeedComparisonResult CompareSeedGenerators(const datasets::Scenario& sc,
                                           const SeedComparisonOptions& o) {
  if (o.seeds == 0) throw Error("CompareSeedGenerators: seeds must be > 0");
  if (!o.box_half.allFinite() || (o.box_half.array() <= 0.0).any())
    throw Error("CompareSeedGenerators: box_half must be finite and positive");
  variants::RegisterBuiltinVariants();
  auto& registry = variants::SeedGenerators();
  const std::vector<std::string> specs = o.generators.empty() ? registry.names() : o.generators;

  // Create every generator first, so a bad spec fails before any work.
  struct Contender {
    std::unique_ptr<SeedGenerator> repaired, unrepaired;
    GeneratorComparison row;
  };
  std::vector<Contender> contenders;
  for (const std::string& spec : specs) {
    Contender c;
    c.row.spec = registry.Canonical(spec);
    c.row.has_repair = HasRepair(c.row.spec);
    c.repaired = registry.Create(c.row.spec);
    if (c.row.has_repair) c.unrepaired = registry.Create(WithoutRepair(c.row.spec));
    contenders.push_back(std::move(c));
  }

  SeedComparisonResult out;
  out.scenario = sc.name;
  out.box_half = o.box_half;
  out.rng_seed = o.rng_seed;
  out.context = reports::CaptureContext(1);
  const CspaceMap map = CspaceMap::Build(sc.map, sc.robot_radius);
  out.seeds = DrawSeeds(map, o.seeds, o.rng_seed, out.free_voxels);
  const Aabb bounds = map.grid.bounds();

  for (Contender& c : contenders) {
    if (o.progress) o.progress(c.row.spec + ": " + std::to_string(o.seeds) + " seeds");
    for (std::size_t i = 0; i < out.seeds.size(); ++i) {
      SeedSample s;
      s.seed = out.seeds[i];
      SeedRequest req;
      req.seed = s.seed;
      req.box = Aabb::Centered(s.seed, o.box_half).Intersection(bounds);
      // Same Rng state per seed for every generator (and for the un-repaired twin).
      const std::uint64_t state = HashCombine(o.rng_seed, i);
      Rng rng(state);
      const auto t0 = Clock::now();
      const std::optional<Polytope> poly = c.repaired->Generate(req, map, rng);
      s.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
      if (poly) {
        const Piece piece = Piece::FromPolytope(*poly);
        s.produced = true;
        s.faces = piece.poly.size();
        s.volume = piece.empty() ? 0.0 : piece.geometry.volume;
        s.contains_seed = !piece.empty() && piece.poly.Contains(s.seed);
        s.violations = piece.empty() ? 0 : oracle::ExactStaticViolations(piece, map);
      }
      if (c.unrepaired) {
        Rng twin(state);
        const std::optional<Polytope> raw = c.unrepaired->Generate(req, map, twin);
        s.violations_before_repair = 0;
        if (raw) {
          const Piece piece = Piece::FromPolytope(*raw);
          if (!piece.empty())
            s.violations_before_repair =
                static_cast<long>(oracle::ExactStaticViolations(piece, map));
        }
      }
      c.row.samples.push_back(s);
    }
    Summarise(c.row);
    if (o.polyhedronize) {
      for (const int threads : o.polyhedronize_threads) {
        if (o.progress)
          o.progress(c.row.spec + ": whole-map polyhedronization, " + std::to_string(threads) +
                     " thread(s)");
        PolyhedronizationOptions po;
        po.threads = threads;
        const PolyhedronizationResult p = Polyhedronize(map, *c.repaired, po);
        GeneratorComparison::WholeMapRun run;
        run.threads = threads;
        run.seconds = p.seconds;
        run.polytopes = p.polytopes.size();
        run.coverage = p.coverage;
        if (c.row.whole_map.empty()) {
          c.row.polytopes = run.polytopes;
          c.row.coverage = run.coverage;
          c.row.polyhedronize_samples = p.samples;
          c.row.polyhedronize_s = run.seconds;
        } else if (run.polytopes != c.row.polytopes || run.coverage != c.row.coverage) {
          c.row.whole_map_identical = false;
        }
        c.row.whole_map.push_back(run);
      }
    }
    out.generators.push_back(std::move(c.row));
  }
  CompareVolumes(out.generators);
  return out;
}

std::string SeedComparisonJson(const SeedComparisonResult& r) {
  const reports::RunContext& c = r.context;
  Json seeds = Json::array();
  for (const Vec3& p : r.seeds) seeds.push_back(Point(p));
  Json gens = Json::array();
  for (const GeneratorComparison& g : r.generators) {
    Json ms = Json::array(), faces = Json::array(), volume = Json::array(),
         contained = Json::array(), violations = Json::array(), before = Json::array();
    for (const SeedSample& s : g.samples) {
      ms.push_back(Number(1e3 * s.seconds));
      faces.push_back(s.faces);
      volume.push_back(Number(s.volume));
      contained.push_back(s.contains_seed);
      violations.push_back(s.violations);
      before.push_back(s.violations_before_repair < 0 ? Json(nullptr)
                                                      : Json(s.violations_before_repair));
    }
    Json runs = Json::array();
    for (const auto& w : g.whole_map)
      runs.push_back(Json{{"threads", w.threads},
                          {"seconds", Number(w.seconds)},
                          {"polytopes", w.polytopes},
                          {"coverage", Number(w.coverage)}});
    const Json before_total = g.seeds_with_violations_before_repair < 0
                                  ? Json(nullptr)
                                  : Json(g.seeds_with_violations_before_repair);
    gens.push_back(Json{{"spec", g.spec},
                        {"has_repair", g.has_repair},
                        {"summary",
                         {{"median_ms", Number(g.median_ms)},
                          {"p95_ms", Number(g.p95_ms)},
                          {"median_faces", Number(g.median_faces)},
                          {"median_volume", Number(g.median_volume)},
                          {"contained_fraction", Number(g.contained_fraction)},
                          {"seeds_with_violations", g.seeds_with_violations},
                          {"seeds_with_violations_before_repair", before_total},
                          {"volume_ge_rils_fraction", Number(g.volume_ge_rils_fraction)}}},
                        {"polyhedronization",
                         {{"polytopes", g.polytopes},
                          {"coverage", Number(g.coverage)},
                          {"samples", g.polyhedronize_samples},
                          {"seconds", Number(g.polyhedronize_s)},
                          {"identical_across_threads", g.whole_map_identical},
                          {"runs", runs}}},
                        {"samples",
                         {{"ms", ms},
                          {"faces", faces},
                          {"volume", volume},
                          {"contains_seed", contained},
                          {"violations", violations},
                          {"violations_before_repair", before}}}});
  }
  const Json doc{{"scenario", r.scenario},
                 {"free_voxels", r.free_voxels},
                 {"box_half", Point(r.box_half)},
                 {"rng_seed", r.rng_seed},
                 {"seeds", seeds},
                 {"context",
                  {{"commit", c.commit},
                   {"compiler", c.compiler},
                   {"flags", c.flags},
                   {"cpu", c.cpu},
                   {"threads", c.threads},
                   {"date", c.date},
                   {"host", c.host}}},
                 {"generators", gens}};
  return doc.dump(1);
}

std::string SeedComparisonMarkdown(const SeedComparisonResult& r) {
  std::ostringstream md;
  md << "Scenario `" << r.scenario << "`: " << r.seeds.size()
     << " seeds (free c-space voxel centres, "
     << "the same for every generator), box ±" << Fmt("%g", r.box_half.x()) << " m.\n\n";
  md << "| generator | median ms | p95 ms | median faces | median volume (m³) | seed contained | "
        "seeds with violations | before repair | volume ≥ rils | polytopes | coverage | "
        "polyhedronize (s) |\n";
  md << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const GeneratorComparison& g : r.generators) {
    md << "| `" << g.spec << "` | " << Fmt("%.3f", g.median_ms) << " | " << Fmt("%.3f", g.p95_ms)
       << " | " << Fmt("%.1f", g.median_faces) << " | " << Fmt("%.3f", g.median_volume) << " | "
       << Fmt("%.3f", g.contained_fraction) << " | " << g.seeds_with_violations << " | "
       << (g.seeds_with_violations_before_repair < 0
               ? std::string("—")
               : std::to_string(g.seeds_with_violations_before_repair))
       << " | " << Fmt("%.3f", g.volume_ge_rils_fraction) << " | " << g.polytopes << " | "
       << Fmt("%.3f", g.coverage) << " | " << Fmt("%.2f", g.polyhedronize_s) << " |\n";
  }
  // Whole-map polyhedronization per thread count (the target: ρ >= 0.9 within 10 s on
  // 2 threads for the fastest generator).
  std::vector<int> threads;
  for (const GeneratorComparison& g : r.generators)
    for (const auto& w : g.whole_map)
      if (std::find(threads.begin(), threads.end(), w.threads) == threads.end())
        threads.push_back(w.threads);
  if (threads.empty()) return md.str();
  md << "\nWhole-map polyhedronization (Algorithm 1, default options: ρ target 0.9, box ±2.5 m, "
        "batch 16; the result is the same for every thread count):\n\n";
  md << "| generator | polytopes | coverage ρ | samples | identical across threads |";
  for (const int t : threads) md << " " << t << (t == 1 ? " thread (s)" : " threads (s)") << " |";
  md << "\n|---|---:|---:|---:|---|";
  for (std::size_t i = 0; i < threads.size(); ++i) md << "---:|";
  md << "\n";
  for (const GeneratorComparison& g : r.generators) {
    md << "| `" << g.spec << "` | " << g.polytopes << " | " << Fmt("%.3f", g.coverage) << " | "
       << g.polyhedronize_samples << " | " << (g.whole_map_identical ? "yes" : "NO") << " |";
    for (const int t : threads) {
      const auto w = std::find_if(g.whole_map.begin(), g.whole_map.end(),
                                  [t](const auto& x) { return x.threads == t; });
      md << " " << (w == g.whole_map.end() ? std::string("—") : Fmt("%.2f", w->seconds)) << " |";
    }
    md << "\n";
  }
  return md.str();
}

}  // namespace dfsr::bench
