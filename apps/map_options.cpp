#include "map_options.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

#include "dfsr/datasets/map_preparation.hpp"
#include "validators.hpp"

namespace dfsr::apps {
namespace {

constexpr const char* kMapGroup = "Map file";

Cell CellNamed(const std::string& name) {
  if (name == "occupied") return Cell::kOccupied;
  if (name == "free") return Cell::kFree;
  return Cell::kUnknown;
}

std::string Extensions() {
  std::string s;
  for (const datasets::MapFormat& f : datasets::MapFormats())
    for (const std::string& e : f.extensions) s += (s.empty() ? "" : ", ") + e;
  return s;
}

/// "X,Y,Z": three finite lengths > 0 (m).
CLI::Validator BoxSize() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        std::vector<double> v;
        std::stringstream s(text);
        std::string part;
        while (std::getline(s, part, ',')) {
          char* end = nullptr;
          const double x = std::strtod(part.c_str(), &end);
          if (part.empty() || *end != '\0' || !std::isfinite(x) || x <= 0.0)
            return "expected X,Y,Z: three lengths > 0 m, got '" + text + "'";
          v.push_back(x);
        }
        if (v.size() != 3) return "expected X,Y,Z: three lengths > 0 m, got '" + text + "'";
        return "";
      },
      "X,Y,Z");
}

}  // namespace

Aabb ParseCropBox(const std::string& text) {
  std::vector<double> v;
  std::stringstream s(text);
  std::string part;
  while (std::getline(s, part, ',')) {
    char* end = nullptr;
    const double x = std::strtod(part.c_str(), &end);
    if (part.empty() || *end != '\0') break;
    v.push_back(x);
  }
  if (v.size() != 6 || !s.eof())
    throw Error("crop box '" + text + "': expected X0,Y0,Z0,X1,Y1,Z1, six numbers (m)");
  return Aabb{Vec3(v[0], v[1], v[2]), Vec3(v[3], v[4], v[5])};
}

datasets::MapLoadOptions MapChoice::LoadOptions() const {
  datasets::MapLoadOptions o;
  o.resolution = resolution;
  o.robot_radius = radius.value_or(o.robot_radius);
  o.unknown_as = CellNamed(unknown_as);
  o.up_axis = datasets::ParseUpAxis(up_axis);
  o.crop = crop;
  o.min_occupied_neighbours = min_occupied_neighbours;
  o.ground_z = ground_z;
  o.ceiling_z = ceiling_z;
  return o;
}

CLI::Option* AddMapOptions(CLI::App& command, MapChoice& choice, CLI::Option* scenario) {
  CLI::Option* map = command.add_option("--map", choice.path, "a map file: " + Extensions())
                         ->type_name("FILE")
                         ->group(kMapGroup);
  command
      .add_option("--res", choice.resolution, "grid voxel size of the map file (m); 0 = its own")
      ->type_name("R")
      ->check(NumberIn(0.0, 10.0, false))
      ->capture_default_str()
      ->group(kMapGroup);
  command
      .add_option("--radius", choice.radius,
                  "robot radius (m) the c-space is dilated by; default 0.2 (a scenario: its own)")
      ->type_name("r")
      ->check(NumberIn(0.0, 2.0, false))
      ->group(kMapGroup);
  command
      .add_option("--unknown-as", choice.unknown_as,
                  "what unobserved space of a map file becomes (unknown is blocked like occupied; "
                  "free is unsafe)")
      ->type_name("CELL")
      ->check(OneOf("cell", {"unknown", "occupied", "free"}))
      ->capture_default_str()
      ->group(kMapGroup);
  command
      .add_option("--up-axis", choice.up_axis,
                  "point clouds and meshes: the file's axis that points up (a camera-frame "
                  "scan: -y)")
      ->type_name("AXIS")
      ->check(OneOf("axis", {"z", "-z", "y", "-y", "x", "-x"}))
      ->capture_default_str()
      ->group(kMapGroup);
  CLI::Option* crop =
      command
          .add_option_function<std::string>(
              "--crop", [&choice](const std::string& text) { choice.crop = ParseCropBox(text); },
              "keep only this box of the map (m, low and high corners, in the map's upright "
              "frame: after --up-axis, before any local shift)")
          ->type_name("X0,Y0,Z0,X1,Y1,Z1")
          ->check(AcceptedBy(
              "X0,Y0,Z0,X1,Y1,Z1",
              [](const std::string& text) { datasets::CheckCropBox(ParseCropBox(text), ""); }))
          ->group(kMapGroup);
  CLI::Option* outliers =
      command
          .add_option("--outlier-neighbours", choice.min_occupied_neighbours,
                      "drop occupied voxels with fewer occupied voxels than this among their 26 "
                      "neighbours (0: off); default 1 for point clouds, 0 for other maps")
          ->type_name("K")
          ->check(IntegerIn(0, 26))
          ->group(kMapGroup);
  CLI::Option* ground =
      command
          .add_option("--ground", choice.ground_z,
                      "add a solid floor: voxel layers below this height become occupied (m, "
                      "upright frame; at least one layer)")
          ->type_name("Z")
          ->check(NumberIn(-1e7, 1e7, false))
          ->group(kMapGroup);
  CLI::Option* ceiling =
      command
          .add_option("--ceiling", choice.ceiling_z,
                      "add a solid ceiling: voxel layers above this height become occupied (m, "
                      "upright frame; at least one layer)")
          ->type_name("Z")
          ->check(NumberIn(-1e7, 1e7, false))
          ->group(kMapGroup);
  for (CLI::Option* o : {crop, outliers, ground, ceiling}) o->needs(map);
  if (scenario) {
    map->excludes(scenario);
    for (const char* name : {"--res", "--unknown-as", "--up-axis"})
      command.get_option(name)->excludes(scenario);
  }
  return map;
}

void AddMapObstacleOptions(CLI::App& command, MapObstacleChoice& choice, CLI::Option* map) {
  const datasets::MapObstacleSpec d;
  std::ostringstream size;
  size << d.size.x() << "," << d.size.y() << "," << d.size.z();
  CLI::Option* box =
      command
          .add_option_function<std::string>(
              "--obstacle-size",
              [&choice](const std::string& text) {
                std::stringstream s(text);
                std::string part;
                for (int k = 0; k < 3 && std::getline(s, part, ','); ++k)
                  choice.spec.size[k] = std::stod(part);
              },
              "size of each dynamic obstacle's box on a map file (m); a CSV without hx,hy,hz "
              "uses it too")
          ->type_name("X,Y,Z")
          ->check(BoxSize())
          ->default_str(size.str())
          ->group(kMapGroup);
  CLI::Option* speed =
      command.add_option("--obstacle-speed", choice.spec.speed, "their speed on a map file (m/s)")
          ->type_name("V")
          ->check(NumberIn(0.0, 100.0, true))
          ->capture_default_str()
          ->group(kMapGroup);
  CLI::Option* motion =
      command
          .add_option_function<std::string>(
              "--obstacle-motion",
              [&choice](const std::string& m) { choice.spec.on_ground = m == "ground"; },
              "ground: they stand on the map's floor and move horizontally; flying: at seeded "
              "heights")
          ->type_name("MOTION")
          ->check(OneOf("motion", {"ground", "flying"}))
          ->default_str("ground")
          ->group(kMapGroup);
  CLI::Option* csv =
      command
          .add_option("--obstacle-csv", choice.csv,
                      "replay the obstacles of a CSV of timed poses in the map file's "
                      "coordinates (docs/FORMATS.md) instead of generating them")
          ->type_name("FILE")
          ->group(kMapGroup);
  for (CLI::Option* o : {box, speed, motion, csv}) o->needs(map);
  csv->excludes(speed);
  csv->excludes(motion);
}

datasets::MapScenarioSpec MapScenarioOf(const MapChoice& map, const MapObstacleChoice& obstacles) {
  datasets::MapScenarioSpec spec;
  spec.path = map.path;
  spec.load = map.LoadOptions();
  spec.obstacles = obstacles.spec;
  spec.obstacle_csv = obstacles.csv;
  return spec;
}

}  // namespace dfsr::apps
