// What the built-in scenarios and the map scenario share (datasets/src only).
#pragma once

#include <map>
#include <string>

#include "dfsr/datasets/scenario.hpp"
#include "dfsr/geometry/rng.hpp"

namespace dfsr::datasets {

/// Throws dfsr::Error naming the option that is out of range.
void ValidateScenarioOptions(const ScenarioOptions& options);

/// The random stream of obstacle i of `sc` (its seed and name): obstacle i depends on
/// (seed, name, i) only, so overriding the count keeps the first obstacles.
Rng ObstacleRng(const Scenario& sc, int i);

/// The parameters every scenario records: scale, obstacles, ticks, tick_hz, robot_radius and
/// obstacle_speed.
std::map<std::string, std::string> ScenarioParameters(const Scenario& sc,
                                                      const ScenarioOptions& options);

/// `v` as an ostream prints it (6 significant digits): the text of a recorded parameter.
std::string NumberText(double v);

}  // namespace dfsr::datasets
