// 3-D gradient (Perlin) noise on the voxel lattice, in exact integer arithmetic.
#pragma once

#include <array>
#include <cstdint>

namespace dfsr::datasets {

/// One-octave Perlin noise sampled at integer voxel indices. The lattice spacing is an integer
/// number of voxels (frequency 1/period per voxel index), so the fractional positions, the fade
/// weights and the interpolation are all integers: the value is bit-identical on every
/// platform and compiler (floating point with FMA contraction or another libm could reorder
/// near-ties, and thresholding to an exact fill fraction would then change the map).
class PerlinNoise3 {
 public:
  /// Fade weights are quantised to this many steps (2^16): fine enough for smooth blobs,
  /// small enough that the three nested interpolations fit in 64 bits.
  static constexpr std::int64_t kWeightOne = 1 << 16;

  /// period: lattice spacing in voxels, in [2, 1024] (0.03 per voxel index ~ 33). The seed
  /// shuffles the gradient table and shifts the lattice, so maps of different seeds differ
  /// everywhere. Throws dfsr::Error on a bad period.
  PerlinNoise3(std::uint64_t seed, int period);

  int period() const { return period_; }

  /// Noise at voxel (i, j, k) in units of 1 / Scale(): |value| <= Scale() (roughly; Perlin
  /// noise of this gradient set stays within about +-1 after normalisation).
  std::int64_t At(int i, int j, int k) const;
  /// The unit of At(): period * kWeightOne^3.
  double Scale() const;

 private:
  int Gradient(std::int64_t x, std::int64_t y, std::int64_t z) const;

  int period_;
  std::array<std::int64_t, 3> offset_{};  ///< Lattice shift (voxels), from the seed.
  std::array<std::uint8_t, 256> perm_{};
  std::array<std::int64_t, 1025> fade_{};  ///< fade_[m]: weight of step m of period, 0..kWeightOne.
};

}  // namespace dfsr::datasets
