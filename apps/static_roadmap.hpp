// The static roadmap of a map file or a built-in scenario's map, as `dfsr roadmap` and `dfsr
// render` build it (apps/roadmap_command.cpp): the same options, the same roadmap.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "dfsr/datasets/roadmap_file.hpp"
#include "dfsr/datasets/scenario.hpp"
#include "dfsr/roadmap/dynamic_roadmap.hpp"
#include "dfsr/roadmap/polyhedronization.hpp"
#include "map_options.hpp"
#include "run_options.hpp"

namespace dfsr::apps {

/// The map and how its roadmap is built.
struct StaticRoadmapArgs {
  MapChoice map_file;  ///< --map and how to read it; an empty path: --scenario.
  std::string scenario;
  std::uint64_t seed = 1;
  RunOverrides overrides;
};

/// The map and robot radius a command works on, and what it is called in the file.
struct MapInput {
  OccupancyGrid grid;
  double robot_radius = 0.2;
  std::string source;
  Vec3 world_offset = Vec3::Zero();   ///< World = grid frame + this (datasets::MapLoadInfo).
  std::string preparation;            ///< datasets::DescribePreparation; empty for a scenario.
  datasets::ScenarioRoadmap roadmap;  ///< A scenario's own coverage and local box.
};

/// The built roadmap and how it went.
struct StaticRoadmap {
  MapInput input;
  std::unique_ptr<DynamicRoadmap> roadmap;  ///< Graph built, no obstacle.
  datasets::RoadmapFile file;               ///< Its file model, with statistics.
  PolyhedronizationResult poly_stats;       ///< Coverage, samples, times (polytopes moved out).
  std::size_t polytopes = 0;
  std::size_t violations = 0;  ///< Exact static check: blocked c-space voxels in polytopes.
  double target_coverage = 0.0;
  double dilation_s = 0.0, graph_s = 0.0;
};

/// Adds --map, --scenario, the map options (AddMapOptions: --res, --radius, --unknown-as,
/// --up-axis, --crop, --outlier-neighbours, --ground, --ceiling), --seed, the build's seam
/// options, --coverage and --threads.
void AddStaticRoadmapOptions(CLI::App& command, StaticRoadmapArgs& args);
/// CLI::RequiredError unless --map or --scenario was given.
void RequireMapOrScenario(const StaticRoadmapArgs& args);
/// Reads the map (a file through datasets::LoadMap, or the scenario's).
MapInput ReadInput(const StaticRoadmapArgs& args);
/// Reads the map and builds its static roadmap with the default configuration and the
/// overrides; `say` gets progress lines.
StaticRoadmap BuildStaticRoadmap(const StaticRoadmapArgs& args,
                                 const std::function<void(const std::string&)>& say);

}  // namespace dfsr::apps
