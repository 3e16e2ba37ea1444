// Google Benchmark micro-benchmarks of the inner kernels, so that each event's cost can be
// explained as a sum of kernel costs. Inputs are pieces of a real roadmap (the cluster
// scenario at half scale), not synthetic shapes.
//   build/bench/dfsr_micro --benchmark_out=micro.json --benchmark_out_format=json
#include <benchmark/benchmark.h>

#include "dfsr/datasets/scenario.hpp"
#include "dfsr/roadmap/dynamic_roadmap.hpp"
#include "dfsr/roadmap/polyhedronization.hpp"
#include "dfsr/variants/registry.hpp"

namespace {

using namespace dfsr;

// Roots of a roadmap of the cluster map (built once, shared by all benchmarks).
const std::vector<Piece>& Roots() {
  static const std::vector<Piece> roots = [] {
    variants::RegisterBuiltinVariants();
    datasets::ScenarioOptions so;
    so.scale = 0.5;
    const datasets::Scenario sc = datasets::MakeScenario("cluster", 1, so);
    const CspaceMap cs = CspaceMap::Build(sc.map, sc.robot_radius);
    const auto gen = variants::SeedGenerators().Create("rils");
    return Polyhedronize(cs, *gen, PolyhedronizationOptions{}).polytopes;
  }();
  return roots;
}

// Pairs of roots whose AABBs overlap: the inputs of door LPs.
const std::vector<std::pair<int, int>>& OverlappingPairs() {
  static const std::vector<std::pair<int, int>> pairs = [] {
    std::vector<std::pair<int, int>> out;
    const auto& r = Roots();
    for (std::size_t i = 0; i < r.size(); ++i)
      for (std::size_t j = i + 1; j < r.size(); ++j)
        if (r[i].geometry.aabb.Overlaps(r[j].geometry.aabb))
          out.emplace_back(static_cast<int>(i), static_cast<int>(j));
    return out;
  }();
  return pairs;
}

Obb BoxNear(const Piece& p, Rng& rng) {
  return Obb::FromYaw(p.geometry.centroid + Vec3(rng.Uniform(-0.5, 0.5), rng.Uniform(-0.5, 0.5), 0),
                      rng.Uniform(-3.1, 3.1), Vec3(0.7, 0.7, 1.2));
}

void BM_PointInPolytope(benchmark::State& state) {
  const auto& roots = Roots();
  Rng rng(1);
  std::size_t i = 0, inside = 0;
  for (auto _ : state) {
    const Piece& p = roots[i++ % roots.size()];
    inside += p.poly.Contains(p.geometry.centroid + Vec3(0.1, -0.1, 0.05)) ? 1 : 0;
    benchmark::DoNotOptimize(inside);
  }
  state.counters["rows"] = static_cast<double>(roots[0].poly.size());
}
BENCHMARK(BM_PointInPolytope);

// The overlap (door) LP: the Chebyshev ball of two roots' intersection, by the active-set
// method from the AABB overlap's middle (what DoorBuilder runs), and by Seidel's method.
void BM_OverlapLp(benchmark::State& state) {
  const auto& roots = Roots();
  const auto& pairs = OverlappingPairs();
  LpWorkspace ws;
  Rng rng(2);
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& [a, b] = pairs[i++ % pairs.size()];
    const Piece& pa = roots[static_cast<std::size_t>(a)];
    const Piece& pb = roots[static_cast<std::size_t>(b)];
    const Vec3 hint = 0.5 * (pa.geometry.aabb.lo.cwiseMax(pb.geometry.aabb.lo) +
                             pa.geometry.aabb.hi.cwiseMin(pb.geometry.aabb.hi));
    benchmark::DoNotOptimize(ChebyshevOfIntersection(pa.poly, pb.poly, rng, ws, 1e3, hint));
  }
}
BENCHMARK(BM_OverlapLp);

void BM_OverlapLpSeidel(benchmark::State& state) {
  const auto& roots = Roots();
  const auto& pairs = OverlappingPairs();
  LpWorkspace ws;
  std::vector<LpRow> rows;
  Rng rng(2);
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& [a, b] = pairs[i++ % pairs.size()];
    rows.clear();
    for (const Piece* p :
         {&roots[static_cast<std::size_t>(a)], &roots[static_cast<std::size_t>(b)]})
      for (const Halfspace& h : p->poly.rows()) {
        LpRow r;
        r.a << h.n.x(), h.n.y(), h.n.z(), 1.0;
        r.b = h.d;
        rows.push_back(r);
      }
    LpRow top;
    top.a << 0.0, 0.0, 0.0, 1.0;
    top.b = 1e3;
    rows.push_back(top);
    benchmark::DoNotOptimize(SolveLp(4, LpVec(0, 0, 0, -1), rows, rng, ws));
  }
}
BENCHMARK(BM_OverlapLpSeidel);

// A whole door test of two overlapping roots, as an updater asks for it: the AABB and
// row-scan filters, the trimmed rows, the LP (DoorBuilder::Compute).
void BM_DoorOfPair(benchmark::State& state) {
  const auto& pairs = OverlappingPairs();
  Hierarchy h;
  for (const Piece& p : Roots()) h.AddRoot(p);
  DoorBuilder doors;
  GraphEdge e;
  std::size_t i = 0, found = 0;
  for (auto _ : state) {
    const auto& [a, b] = pairs[i++ % pairs.size()];
    found += doors.Compute(h, a, b, e) ? 1 : 0;
  }
  state.counters["adjacent"] =
      benchmark::Counter(static_cast<double>(found), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_DoorOfPair);

void BM_ChebyshevOfPiece(benchmark::State& state) {
  const auto& roots = Roots();
  LpWorkspace ws;
  Rng rng(3);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(Chebyshev(roots[i++ % roots.size()].poly, rng, ws));
}
BENCHMARK(BM_ChebyshevOfPiece);

void BM_PolytopeObbMeets(benchmark::State& state) {
  variants::RegisterBuiltinVariants();
  const auto& roots = Roots();
  std::vector<Piece> copy = roots;
  DynamicRoadmap rm(std::move(copy), variants::StabbingIndexes().Create("brute"),
                    variants::RedundancyChecks().Create("vertex"),
                    variants::GraphUpdaters().Create("prior"));
  Rng rng(4);
  std::vector<Obb> boxes;
  for (std::size_t k = 0; k < 256; ++k) boxes.push_back(BoxNear(roots[k % roots.size()], rng));
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++;
    benchmark::DoNotOptimize(rm.Meets(roots[k % roots.size()], boxes[k % boxes.size()]));
  }
}
BENCHMARK(BM_PolytopeObbMeets);

// One obstacle event without its graph update: Algorithm 2 for a box near a root (stabbing,
// Meets down the tree, decomposition of the leaves) and Algorithm 3 (restoration).
void BM_PlaceAndRestore(benchmark::State& state) {
  variants::RegisterBuiltinVariants();
  std::vector<Piece> copy = Roots();
  DynamicRoadmap rm(std::move(copy), variants::StabbingIndexes().Create("embree_bvh"),
                    variants::RedundancyChecks().Create("vertex"),
                    variants::GraphUpdaters().Create("prior"));
  rm.BuildGraph();
  const int o = rm.AddObstacle();
  Rng rng(7);
  std::vector<Obb> boxes;
  for (std::size_t k = 0; k < 64; ++k)
    boxes.push_back(BoxNear(Roots()[(k * 37) % Roots().size()], rng));
  std::size_t i = 0, decomposed = 0;
  for (auto _ : state) {
    decomposed += rm.Place(o, boxes[i++ % boxes.size()]);
    rm.Restore(o);
    state.PauseTiming();
    rm.UpdateGraph();  // Not timed; recycles the ids.
    state.ResumeTiming();
  }
  state.counters["leaves"] =
      benchmark::Counter(static_cast<double>(decomposed), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_PlaceAndRestore);

void BM_ClipByHalfspace(benchmark::State& state) {
  const auto& roots = Roots();
  Rng rng(5);
  std::vector<Halfspace> cuts;
  for (std::size_t k = 0; k < 256; ++k) {
    const Piece& p = roots[k % roots.size()];
    cuts.push_back(BoxNear(p, rng).Faces()[k % 6].Flipped());
  }
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++;
    benchmark::DoNotOptimize(roots[k % roots.size()].Clipped(cuts[k % cuts.size()]));
  }
}
BENCHMARK(BM_ClipByHalfspace);

void BM_VertexEnumeration(benchmark::State& state) {
  const auto& roots = Roots();
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(ComputeGeometry(roots[i++ % roots.size()].poly));
}
BENCHMARK(BM_VertexEnumeration);

// One stabbing query per registered index at 1e3, 1e4, 1e5 boxes (map-like random boxes).
void BM_Stabbing(benchmark::State& state, const std::string& spec, bool points) {
  variants::RegisterBuiltinVariants();
  const auto n = static_cast<std::size_t>(state.range(0));
  const double side = 50.0 * std::sqrt(static_cast<double>(n) / 1000.0);  // Constant density.
  Rng rng(6);
  std::vector<Aabb> boxes;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3 c(rng.Uniform(0, side), rng.Uniform(0, side), rng.Uniform(0, 5));
    boxes.push_back(Aabb::Centered(
        c, Vec3(rng.Uniform(0.3, 2.5), rng.Uniform(0.3, 2.5), rng.Uniform(0.3, 2.5))));
  }
  const auto index = variants::StabbingIndexes().Create(spec);
  index->Build(boxes);
  std::vector<int> out;
  std::size_t found = 0;
  for (auto _ : state) {
    out.clear();
    const Vec3 p(rng.Uniform(0, side), rng.Uniform(0, side), rng.Uniform(0, 5));
    if (points)
      index->QueryPoint(p, out);
    else
      index->QueryBox(Aabb::Centered(p, Vec3(0.9, 0.9, 1.4)), out);
    found += out.size();
  }
  state.counters["hits"] =
      benchmark::Counter(static_cast<double>(found), benchmark::Counter::kAvgIterations);
}

[[maybe_unused]] const bool kRegistered = [] {
  variants::RegisterBuiltinVariants();
  for (const auto& name : variants::StabbingIndexes().names())
    for (const bool points : {true, false})
      benchmark::RegisterBenchmark(
          ("BM_Stabbing/" + name + (points ? "/point" : "/box")).c_str(),
          [name, points](benchmark::State& s) { BM_Stabbing(s, name, points); })
          ->Arg(1000)
          ->Arg(10000)
          ->Arg(100000);
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
