// The options that read a researcher's own map file, one definition for `dfsr roadmap` and
// `dfsr run`: --map, --res, --radius, --unknown-as, --up-axis; and `dfsr run`'s obstacles on
// such a map (--obstacle-size, --obstacle-speed, --obstacle-motion, --obstacle-csv).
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

  /// datasets::LoadMap's options (robot_radius: --radius or 0.2 m).
  datasets::MapLoadOptions LoadOptions() const;
};

/// Adds --map, --res, --radius, --unknown-as and --up-axis, writing into `choice`; all but
/// --radius exclude `scenario` (the command's built-in scenario option). Returns --map.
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
