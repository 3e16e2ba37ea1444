#include "dfsr/bench/host_probe.hpp"

#include <bit>
#include <cstddef>
#include <utility>
#include <vector>

namespace dfsr::bench {
namespace {

// Sizes of version 1. The rows and the chain together are ~4 MiB: larger than a core's L2,
// as an event's pieces and lists are, smaller than a shared L3.
constexpr std::size_t kRowsPer = 40;      // Rows of a probe "polytope".
constexpr std::size_t kPolytopes = 2400;  // 96 000 rows of 32 bytes: 3 MiB.
constexpr std::size_t kPoints = 64;
constexpr std::size_t kChain = std::size_t{1} << 18;  // 1 MiB of links.
constexpr int kRowScans = 40000;
constexpr int kSolves = 40000;
constexpr int kChainSteps = 200000;

struct Row {
  double nx, ny, nz, d;
};

// splitmix64: the data is a function of the version alone.
std::uint64_t Next(std::uint64_t& s) {
  std::uint64_t z = (s += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
double Uniform(std::uint64_t& s, double lo, double hi) {  // [lo, hi), 53 bits.
  return lo + (hi - lo) * static_cast<double>(Next(s) >> 11) * 0x1.0p-53;
}

struct Data {
  std::vector<Row> rows;
  std::vector<double> points;  // kPoints points of 3 coordinates.
  std::vector<std::uint32_t> chain;
};

Data Make() {
  Data d;
  std::uint64_t s = 0x5EEDF00DULL;
  d.rows.resize(kRowsPer * kPolytopes);
  for (Row& r : d.rows)
    r = {Uniform(s, -1, 1), Uniform(s, -1, 1), Uniform(s, -1, 1), Uniform(s, 0.5, 1.5)};
  d.points.resize(kPoints * 3);
  for (double& x : d.points) x = Uniform(s, -0.45, 0.45);
  // One cycle through every link (Sattolo), so the walk never settles in a short loop.
  d.chain.resize(kChain);
  for (std::size_t i = 0; i < kChain; ++i) d.chain[i] = static_cast<std::uint32_t>(i);
  for (std::size_t i = kChain - 1; i > 0; --i) std::swap(d.chain[i], d.chain[Next(s) % i]);
  return d;
}

std::uint64_t Mix(std::uint64_t h, std::uint64_t v) {
  return (h ^ v) * 0x100000001B3ULL;  // FNV-1a's step on a whole word.
}

// The work: each part's result feeds the checksum, so none is dead code.
std::uint64_t Work(const Data& d) {
  std::uint64_t h = 0xCBF29CE484222325ULL;
  // 1. Row scans with an early exit: the rows a point satisfies before the first it violates.
  std::uint64_t satisfied = 0;
  for (int i = 0; i < kRowScans; ++i) {
    const Row* rows = d.rows.data() + (static_cast<std::size_t>(i) * 7919 % kPolytopes) * kRowsPer;
    const double* p = d.points.data() + static_cast<std::size_t>(i) % kPoints * 3;
    std::size_t k = 0;
    while (k < kRowsPer && rows[k].nx * p[0] + rows[k].ny * p[1] + rows[k].nz * p[2] <= rows[k].d)
      ++k;
    satisfied += k;
  }
  h = Mix(h, satisfied);
  // 2. Small dense solves: the Gram matrix of four rows (plus one), factored L D L^T, solved
  //    for the ones vector.
  double acc = 0.0;
  for (int i = 0; i < kSolves; ++i) {
    const Row* r =
        d.rows.data() + (static_cast<std::size_t>(i) * 104729 % (kRowsPer * kPolytopes - 4));
    double l[4][4] = {};
    double dg[4] = {};
    for (int u = 0; u < 4; ++u)
      for (int v = 0; v <= u; ++v)
        l[u][v] = r[u].nx * r[v].nx + r[u].ny * r[v].ny + r[u].nz * r[v].nz + 1.0;
    for (int j = 0; j < 4; ++j) {
      double dj = l[j][j];
      for (int q = 0; q < j; ++q) dj -= l[j][q] * l[j][q] * dg[q];
      dg[j] = dj > 1e-12 ? dj : 1e-12;
      for (int k = j + 1; k < 4; ++k) {
        double v = l[k][j];
        for (int q = 0; q < j; ++q) v -= l[k][q] * l[j][q] * dg[q];
        l[k][j] = v / dg[j];
      }
    }
    double z[4] = {1.0, 1.0, 1.0, 1.0};
    for (int k = 0; k < 4; ++k)
      for (int q = 0; q < k; ++q) z[k] -= l[k][q] * z[q];
    for (int k = 0; k < 4; ++k) z[k] /= dg[k];
    for (int k = 3; k >= 0; --k)
      for (int q = k + 1; q < 4; ++q) z[k] -= l[q][k] * z[q];
    acc += z[0] + z[1] + z[2] + z[3];
  }
  h = Mix(h, std::bit_cast<std::uint64_t>(acc));
  // 3. Dependent loads: a walk along the chain, reading a row at each link.
  std::uint32_t at = 0;
  double sum = 0.0;
  for (int i = 0; i < kChainSteps; ++i) {
    at = d.chain[at];
    sum += d.rows[at % d.rows.size()].d;
  }
  h = Mix(h, at);
  h = Mix(h, std::bit_cast<std::uint64_t>(sum));
  return h;
}

}  // namespace

HostProbe RunHostProbe(double (*now)(bool cpu), bool cpu) {
  const Data data = Make();
  HostProbe p;
  const double t0 = now(cpu);
  p.checksum = Work(data);
  p.ms = (now(cpu) - t0) * 1e3;
  return p;
}

}  // namespace dfsr::bench
