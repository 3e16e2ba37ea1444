// The dynamic benchmark on a researcher's own map: a map file (datasets::LoadMap) with dynamic
// obstacles placed where they fit in it, or replayed from a CSV of timed poses.
#pragma once

#include <cstdint>
#include <string>

#include "dfsr/datasets/map_loader.hpp"
#include "dfsr/datasets/scenario.hpp"

namespace dfsr::datasets {

/// The dynamic obstacles a map run generates: `count` boxes of one size and speed on seeded
/// waypoint loops that are free of the map's occupied and unknown voxels along their whole
/// motion (PathSpec::free_legs).
struct MapObstacleSpec {
  /// How many; ScenarioOptions::obstacles overrides it. 2: some interaction, still quick.
  int count = 2;
  /// Full box size x, y, z (m). Default: a person, 0.5 x 0.5 x 1.8 m, as in `real`.
  Vec3 size = Vec3(0.5, 0.5, 1.8);
  /// m/s along the loop; ScenarioOptions::obstacle_speed multiplies it. 1 m/s: walking pace.
  double speed = 1.0;
  /// true: stands on a floor level of the map and moves horizontally; false: flies at seeded
  /// heights.
  bool on_ground = true;
};

/// A map run: the map file, how it is read, and its obstacles.
struct MapScenarioSpec {
  std::string path;  ///< The map file (any format LoadMap reads).
  /// The scenario is called "map:<name>" in results; empty: the file's stem.
  std::string name;
  MapLoadOptions load;  ///< load.robot_radius is the run's (ScenarioOptions::robot_radius wins).
  MapObstacleSpec obstacles;
  /// A CSV of timed poses (ReadObstacleCsv, docs/FORMATS.md) replayed instead of generated
  /// obstacles, in the map file's coordinates; obstacles.size is the box of a file without
  /// hx, hy, hz columns. Empty: generated obstacles.
  std::string obstacle_csv;
};

/// "map:<name or file stem>".
std::string MapScenarioName(const MapScenarioSpec& spec);

/// "fnv1a:" and the 16 hex digits of the 64-bit FNV-1a of the file's bytes: what identifies
/// a map's content in results and matrix cells. Throws dfsr::Error naming an unreadable file.
std::string FileHash(const std::string& path);

/// Throws dfsr::Error naming the field: a count outside [0, 4096], a size or speed that is not
/// finite and > 0.
void ValidateMapObstacleSpec(const MapObstacleSpec& spec);

/// The scenario of a map file: the map (LoadMap), robot radius, obstacles and duration
/// (options.ticks, else 300 ticks for generated obstacles and the CSV's time span for
/// replayed ones, at 10 Hz). Obstacle i is drawn from (seed, scenario name, i). Records the
/// common parameters plus map, map_hash, map_resolution, map_unknown_as, map_up_axis and the
/// obstacles' (obstacle_size, obstacle_base_speed, obstacle_motion, or obstacle_csv and
/// obstacle_csv_hash). Throws dfsr::Error naming the file: the map's or the CSV's errors, a
/// bad option (options.scale must be 1: a map file is used whole), or no free place or path
/// for an obstacle ("no free place for a box of half-extents (...) m in map FILE ...").
Scenario MakeMapScenario(const MapScenarioSpec& spec, std::uint64_t seed,
                         const ScenarioOptions& options = {});

}  // namespace dfsr::datasets
