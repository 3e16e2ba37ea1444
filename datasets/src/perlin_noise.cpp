// Integer Perlin noise: fade 6t^5 - 15t^4 + 10t^3 and the 12 edge gradients of Perlin (2002).
#include "dfsr/datasets/perlin_noise.hpp"

#include <cmath>
#include <string>

#include "dfsr/geometry/rng.hpp"
#include "dfsr/geometry/types.hpp"

namespace dfsr::datasets {
namespace {

// Perlin's improved-noise gradients: the 12 edge midpoints of the cube.
constexpr int kGrad[12][3] = {{1, 1, 0}, {-1, 1, 0}, {1, -1, 0}, {-1, -1, 0},
                              {1, 0, 1}, {-1, 0, 1}, {1, 0, -1}, {-1, 0, -1},
                              {0, 1, 1}, {0, -1, 1}, {0, 1, -1}, {0, -1, -1}};

std::int64_t FloorDiv(std::int64_t a, std::int64_t b) {
  const std::int64_t q = a / b;
  return (a % b != 0 && (a < 0) != (b < 0)) ? q - 1 : q;
}

std::int64_t Lerp(std::int64_t a, std::int64_t b, std::int64_t w) {
  return a * (PerlinNoise3::kWeightOne - w) + b * w;
}

}  // namespace

PerlinNoise3::PerlinNoise3(std::uint64_t seed, int period) : period_(period) {
  if (period < 2 || period > 1024) {
    throw Error("PerlinNoise3: period must be in [2, 1024] voxels, got " + std::to_string(period));
  }
  Rng rng(seed);
  for (int i = 0; i < 256; ++i) perm_[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(i);
  for (int i = 255; i > 0; --i) {  // Fisher-Yates with dfsr::Rng (no std distributions)
    const auto j = static_cast<std::size_t>(rng.Below(static_cast<std::uint64_t>(i) + 1));
    std::swap(perm_[static_cast<std::size_t>(i)], perm_[j]);
  }
  for (auto& o : offset_) o = static_cast<std::int64_t>(rng.Below(256ULL * period));
  // fade(m / P) * 2^16, rounded. The numerator is an exact integer below 2^53, and IEEE
  // division and llround are correctly rounded, so this is the same everywhere.
  const std::int64_t p = period;
  const double p5 = static_cast<double>(p * p * p * p * p);
  for (std::int64_t m = 0; m <= p; ++m) {
    const std::int64_t num = m * m * m * (6 * m * m - 15 * m * p + 10 * p * p);
    fade_[static_cast<std::size_t>(m)] =
        std::llround(static_cast<double>(num) / p5 * static_cast<double>(kWeightOne));
  }
}

int PerlinNoise3::Gradient(std::int64_t x, std::int64_t y, std::int64_t z) const {
  const auto h = [&](std::int64_t v) { return perm_[static_cast<std::size_t>(v & 255)]; };
  return h(h(h(x) + y) + z) % 12;
}

std::int64_t PerlinNoise3::At(int i, int j, int k) const {
  const std::int64_t p = period_;
  const std::int64_t pos[3] = {i + offset_[0], j + offset_[1], k + offset_[2]};
  std::int64_t cell[3];
  std::int64_t frac[3];  // position inside the lattice cell, in voxels: 0..P-1
  for (int a = 0; a < 3; ++a) {
    cell[a] = FloorDiv(pos[a], p);
    frac[a] = pos[a] - cell[a] * p;
  }
  // Dot products of the 8 corner gradients with the offset to the point (in voxels).
  std::int64_t corner[2][2][2];
  for (int cz = 0; cz < 2; ++cz) {
    for (int cy = 0; cy < 2; ++cy) {
      for (int cx = 0; cx < 2; ++cx) {
        const int* g = kGrad[Gradient(cell[0] + cx, cell[1] + cy, cell[2] + cz)];
        corner[cz][cy][cx] =
            g[0] * (frac[0] - cx * p) + g[1] * (frac[1] - cy * p) + g[2] * (frac[2] - cz * p);
      }
    }
  }
  const std::int64_t wx = fade_[static_cast<std::size_t>(frac[0])];
  const std::int64_t wy = fade_[static_cast<std::size_t>(frac[1])];
  const std::int64_t wz = fade_[static_cast<std::size_t>(frac[2])];
  // |corner| <= 2P; three lerps multiply by 2^48: |result| <= P * 2^49 < 2^63 for P <= 1024.
  std::int64_t yz[2];
  for (int cz = 0; cz < 2; ++cz) {
    yz[cz] = Lerp(Lerp(corner[cz][0][0], corner[cz][0][1], wx),
                  Lerp(corner[cz][1][0], corner[cz][1][1], wx), wy);
  }
  return Lerp(yz[0], yz[1], wz);
}

double PerlinNoise3::Scale() const {
  const double w = static_cast<double>(kWeightOne);
  return static_cast<double>(period_) * w * w * w;
}

}  // namespace dfsr::datasets
