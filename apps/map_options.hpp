// The options that read a researcher's own map file, one definition for `dfsr roadmap`, `dfsr
// run` and `dfsr render`: --map, --res, --radius, --unknown-as, --up-axis and the preparation
// (--crop, --outlier-neighbours, --ground, --ceiling); and `dfsr run`'s obstacles on such a map
// (--obstacle-size, --obstacle-speed, --obstacle-motion, --obstacle-csv).
#pragma once

#include <CLI/CLI.hpp>

#include <optional>
#include <string>

#include "dfsr/datasets/map_loader.hpp"
#include "dfsr/datasets/map_scenario.hpp"

namespace dfsr::apps {

/// A map file and how to read it, as given on the command line.
struct MapChoice {
  std::string path;  ///< --map; empty: a built-in scenario.
  double resolution = 0.0;
  std::optional<double> radius;  ///< --radius; unset: 0.2 m (a built-in scenario: its own).
  std::string unknown_as = "unknown";
  std::string up_axis = "z";
  std::optional<Aabb> crop;                    ///< --crop; unset: the whole map.
  std::optional<int> min_occupied_neighbours;  ///< --outlier-neighbours; unset: the format's.
  std::optional<double> ground_z, ceiling_z;   ///< --ground, --ceiling (m); unset: none.

  /// datasets::LoadMap's options (robot_radius: --radius or 0.2 m).
  datasets::MapLoadOptions LoadOptions() const;
};

/// "X0,Y0,Z0,X1,Y1,Z1" (m) as a box; throws dfsr::Error naming the text unless it is six
/// numbers (a NaN or an inverted box parses: datasets::CheckCropBox judges those).
Aabb ParseCropBox(const std::string& text);

/// Adds --map, --res, --radius, --unknown-as, --up-axis, --crop, --outlier-neighbours, --ground
/// and --ceiling, writing into `choice`; all but --radius exclude `scenario` (the command's
/// built-in scenario option), and the preparation options need --map. Returns --map.
CLI::Option* AddMapOptions(CLI::App& command, MapChoice& choice, CLI::Option* scenario);

/// The dynamic obstacles of a run on a map file, as given on the command line (the count is
/// --obstacles, ScenarioOptions::obstacles).
struct MapObstacleChoice {
  datasets::MapObstacleSpec spec;
  std::string csv;  ///< --obstacle-csv; empty: generated obstacles.
};

/// Adds --obstacle-size, --obstacle-speed, --obstacle-motion and --obstacle-csv, writing into
/// `choice`; each needs `map` (the --map option), and the CSV excludes speed and motion.
void AddMapObstacleOptions(CLI::App& command, MapObstacleChoice& choice, CLI::Option* map);

/// The map run the options describe.
datasets::MapScenarioSpec MapScenarioOf(const MapChoice& map, const MapObstacleChoice& obstacles);

}  // namespace dfsr::apps
