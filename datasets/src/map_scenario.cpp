// A map file as a scenario: LoadMap, then obstacles placed where they fit or replayed.
#include "dfsr/datasets/map_scenario.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "dfsr/datasets/obstacle_csv.hpp"
#include "dfsr/geometry/fnv1a.hpp"
#include "obstacle_paths.hpp"
#include "scenario_internal.hpp"

namespace dfsr::datasets {
namespace {

constexpr double kTickHz = 10.0;
constexpr int kGeneratedTicks = 300;  // As the simulated scenarios: 30 s at 10 Hz.

std::string CellName(Cell c) {
  switch (c) {
    case Cell::kFree:
      return "free";
    case Cell::kOccupied:
      return "occupied";
    default:
      return "unknown";
  }
}

std::string UpAxisName(UpAxis a) {
  switch (a) {
    case UpAxis::kZ:
      return "z";
    case UpAxis::kMinusZ:
      return "-z";
    case UpAxis::kY:
      return "y";
    case UpAxis::kMinusY:
      return "-y";
    case UpAxis::kX:
      return "x";
    case UpAxis::kMinusX:
      return "-x";
  }
  return "z";
}

std::string SizeText(const Vec3& v) {
  return NumberText(v.x()) + "x" + NumberText(v.y()) + "x" + NumberText(v.z());
}

/// Seeded loops free along their whole motion. Legs are at least min(2 m, 0.3 x the footprint's
/// diagonal) and at most min(15 m, the diagonal) long (our choice: half the built-in scenarios'
/// 4 m minimum, since a real scan's fully observed free space is fragmented; geb079 has no free
/// 3 m leg for a person; and scaled down so a room gets loops too).
void AddGeneratedObstacles(Scenario& sc, const MapObstacleSpec& spec, int count,
                           double speed_factor, const std::string& where) {
  const double diagonal = sc.map.bounds().Size().head<2>().norm();
  PathSpec path;
  path.half = spec.size / 2;
  path.on_ground = spec.on_ground;
  path.free_legs = true;
  path.min_leg = std::min(2.0, 0.3 * diagonal);
  path.max_leg = std::max(path.min_leg, std::min(15.0, diagonal));
  path.where = where;
  for (int i = 0; i < count; ++i) {
    Rng rng = ObstacleRng(sc, i);
    DynamicObstacle ob;
    ob.kind = "box";
    ob.half = path.half;
    ob.speed = spec.speed * speed_factor;
    ob.waypoints = PickWaypoints(sc.map, path, rng);
    sc.obstacles.push_back(std::move(ob));
  }
}

}  // namespace

std::string MapScenarioName(const MapScenarioSpec& spec) {
  return "map:" +
         (spec.name.empty() ? std::filesystem::path(spec.path).stem().string() : spec.name);
}

std::string FileHash(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot read '" + path + "' (to hash it)");
  Fnv1a h;
  char buf[1 << 16];
  while (in) {
    in.read(buf, sizeof buf);
    h.AddBytes(buf, static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw Error("cannot read '" + path + "' (to hash it)");
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h.value()));
  return std::string("fnv1a:") + hex;
}

void ValidateMapObstacleSpec(const MapObstacleSpec& o) {
  if (o.count < 0 || o.count > 4096)
    throw Error("map obstacles: count must be in [0, 4096], got " + std::to_string(o.count));
  if (!o.size.allFinite() || (o.size.array() <= 0.0).any())
    throw Error("map obstacles: size must be three finite lengths > 0 m, got " + SizeText(o.size));
  if (!std::isfinite(o.speed) || o.speed <= 0.0 || o.speed > 100.0)
    throw Error("map obstacles: speed must be finite and in (0, 100] m/s, got " +
                NumberText(o.speed));
}

Scenario MakeMapScenario(const MapScenarioSpec& spec, std::uint64_t seed,
                         const ScenarioOptions& options) {
  ValidateScenarioOptions(options);
  ValidateMapObstacleSpec(spec.obstacles);
  if (options.scale != 1.0)
    throw Error("map '" + spec.path + "': scale must be 1 (a map file is used whole), got " +
                NumberText(options.scale));
  if (spec.path.empty()) throw Error("map scenario: no map file given");
  Scenario sc;
  sc.name = MapScenarioName(spec);
  sc.seed = seed;
  sc.tick_hz = kTickHz;
  MapLoadInfo loaded;
  sc.map = LoadMap(spec.path, spec.load, &loaded);
  sc.robot_radius = options.robot_radius > 0.0 ? options.robot_radius : spec.load.robot_radius;
  if (!std::isfinite(sc.robot_radius) || sc.robot_radius < 0.0 || sc.robot_radius > 2.0)
    throw Error("map '" + spec.path + "': robot radius must be in [0, 2] m, got " +
                NumberText(sc.robot_radius));
  const std::string where = "map " + spec.path;
  int ticks = kGeneratedTicks;
  if (spec.obstacle_csv.empty()) {
    const int count = options.obstacles >= 0 ? options.obstacles : spec.obstacles.count;
    AddGeneratedObstacles(sc, spec.obstacles, count, options.obstacle_speed, where);
  } else {
    if (options.obstacle_speed != 1.0)
      throw Error("obstacle CSV '" + spec.obstacle_csv +
                  "': a replayed track has its own timing; obstacle_speed must be 1");
    ObstacleCsvOptions csv;
    csv.rotation = loaded.rotation;
    csv.shift = loaded.shift;
    csv.default_half = spec.obstacles.size / 2;
    sc.obstacles = ReadObstacleCsv(spec.obstacle_csv, csv);
    // --obstacles keeps the first N tracks (in the order of their first rows).
    if (options.obstacles >= 0 && static_cast<std::size_t>(options.obstacles) < sc.obstacles.size())
      sc.obstacles.resize(static_cast<std::size_t>(options.obstacles));
    double end = 0.0;
    for (const DynamicObstacle& ob : sc.obstacles) end = std::max(end, ob.track.back().t);
    ticks = static_cast<int>(std::floor(end * sc.tick_hz + 1e-9)) + 1;  // up to the last pose
  }
  sc.ticks = options.ticks > 0 ? options.ticks : ticks;

  const Index3& d = sc.map.dims();
  std::ostringstream desc;
  desc << sc.name << ": " << spec.path << ", grid " << d.x() << "x" << d.y() << "x" << d.z()
       << " at " << sc.map.resolution() << " m, unknown " << CellName(spec.load.unknown_as) << ", ";
  if (spec.obstacle_csv.empty()) {
    desc << sc.obstacles.size() << " " << (spec.obstacles.on_ground ? "ground" : "flying")
         << " boxes " << SizeText(spec.obstacles.size) << " m at "
         << NumberText(spec.obstacles.speed * options.obstacle_speed) << " m/s";
  } else {
    desc << sc.obstacles.size() << " tracks from " << spec.obstacle_csv;
  }
  const std::string prepared = DescribePreparation(spec.load, loaded);
  if (!prepared.empty()) desc << "; " << prepared;
  sc.description = desc.str();

  sc.parameters = ScenarioParameters(sc, options);
  sc.parameters["map"] = spec.path;
  sc.parameters["map_hash"] = FileHash(spec.path);
  sc.parameters["map_resolution"] = NumberText(sc.map.resolution());
  sc.parameters["map_unknown_as"] = CellName(spec.load.unknown_as);
  sc.parameters["map_up_axis"] = UpAxisName(spec.load.up_axis);
  // The preparation options only when given, so earlier records keep their parameters.
  if (spec.load.crop) {
    const Aabb& c = *spec.load.crop;
    sc.parameters["map_crop"] = NumberText(c.lo.x()) + "," + NumberText(c.lo.y()) + "," +
                                NumberText(c.lo.z()) + "," + NumberText(c.hi.x()) + "," +
                                NumberText(c.hi.y()) + "," + NumberText(c.hi.z());
  }
  if (spec.load.min_occupied_neighbours)
    sc.parameters["map_outlier_neighbours"] = std::to_string(*spec.load.min_occupied_neighbours);
  if (spec.load.ground_z) sc.parameters["map_ground"] = NumberText(*spec.load.ground_z);
  if (spec.load.ceiling_z) sc.parameters["map_ceiling"] = NumberText(*spec.load.ceiling_z);
  if (spec.obstacle_csv.empty()) {
    sc.parameters["obstacle_size"] = SizeText(spec.obstacles.size);
    sc.parameters["obstacle_base_speed"] = NumberText(spec.obstacles.speed);
    sc.parameters["obstacle_motion"] = spec.obstacles.on_ground ? "ground" : "flying";
  } else {
    sc.parameters["obstacle_csv"] = spec.obstacle_csv;
    sc.parameters["obstacle_csv_hash"] = FileHash(spec.obstacle_csv);
  }
  return sc;
}

}  // namespace dfsr::datasets
