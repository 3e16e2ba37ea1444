// The built-in scenarios: cluster (Perlin blobs), sparse (garage), real (geb079 scan), and the
// paper-scale variants cluster_paper (random field) and sparse_paper (garage with beams).
#include "dfsr/datasets/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "dfsr/datasets/cluster_map.hpp"
#include "dfsr/datasets/garage_map.hpp"
#include "dfsr/datasets/octomap_loader.hpp"
#include "dfsr/datasets/random_field_map.hpp"
#include "dfsr/geometry/fnv1a.hpp"
#include "obstacle_paths.hpp"
#include "scenario_internal.hpp"

#ifndef DFSR_DEFAULT_GEB079
#define DFSR_DEFAULT_GEB079 "/usr/share/doc/liboctomap-dev/examples/data/geb079.bt"
#endif

namespace dfsr::datasets {
namespace {

// Independent streams per part, so changing the obstacles never changes the map.
constexpr std::uint64_t kMapStream = 1;
constexpr std::uint64_t kObstacleStream = 2;

// Durations at 10 Hz: one decomposition event per obstacle per tick gives ~1000-1200 events,
// the paper's order (853-1140 decompositions per scenario).
constexpr int kSimTicks = 300;    // 4 obstacles
constexpr int kRealTicks = 1000;  // 1 obstacle

// The real map's grid: 0.1 m keeps the corridor's known box (39 x 15 x 3.1 m) at 1.87 M
// voxels; the native 0.08 m would be 3.55 M.
constexpr double kRealResolution = 0.1;

struct ObstacleKind {
  const char* kind;
  Vec3 half;
  bool on_ground;
  double min_speed;  // m/s
  double max_speed;
};

// A 1 x 1 x 2 m pillar (a walking group / moving shelf), a 0.6 x 0.5 x 0.4 m robot, a
// 0.5 x 0.5 x 1.8 m person.
const ObstacleKind kPillar{"pillar", Vec3(0.5, 0.5, 1.0), true, 0.5, 1.5};
const ObstacleKind kFlyer{"vehicle", Vec3(0.3, 0.25, 0.2), false, 0.5, 2.0};
const ObstacleKind kGroundRobot{"vehicle", Vec3(0.3, 0.25, 0.2), true, 0.5, 2.0};
const ObstacleKind kPerson{"person", Vec3(0.25, 0.25, 0.9), true, 0.5, 1.5};

}  // namespace

void ValidateScenarioOptions(const ScenarioOptions& o) {
  if (!std::isfinite(o.scale) || o.scale <= 0.0 || o.scale > 4.0) {
    throw Error("scenario option scale must be finite and in (0, 4], got " +
                std::to_string(o.scale));
  }
  if (o.ticks < 0) {
    throw Error("scenario option ticks must be >= 0, got " + std::to_string(o.ticks));
  }
  if (!std::isfinite(o.robot_radius) || o.robot_radius < 0.0 || o.robot_radius > 2.0) {
    throw Error("scenario option robot_radius must be finite and in [0, 2] m (0 = default), got " +
                std::to_string(o.robot_radius));
  }
  if (!std::isfinite(o.obstacle_speed) || o.obstacle_speed <= 0.0 || o.obstacle_speed > 10.0) {
    throw Error("scenario option obstacle_speed must be finite and in (0, 10], got " +
                std::to_string(o.obstacle_speed));
  }
  if (o.obstacles < -1) {
    throw Error("scenario option obstacles must be >= 0 (or -1 for the default), got " +
                std::to_string(o.obstacles));
  }
}

Rng ObstacleRng(const Scenario& sc, int i) {
  const std::uint64_t name_hash = Fnv1aOf(sc.name);  // Scenarios get unrelated paths.
  const std::uint64_t base = HashCombine(HashCombine(sc.seed, kObstacleStream), name_hash);
  return Rng(HashCombine(base, static_cast<std::uint64_t>(i)));
}

std::map<std::string, std::string> ScenarioParameters(const Scenario& sc,
                                                      const ScenarioOptions& options) {
  std::map<std::string, std::string> p = {{"scale", NumberText(options.scale)},
                                          {"obstacles", std::to_string(sc.obstacles.size())},
                                          {"ticks", std::to_string(sc.ticks)},
                                          {"tick_hz", NumberText(sc.tick_hz)},
                                          {"robot_radius", NumberText(sc.robot_radius)}};
  p["obstacle_speed"] = NumberText(options.obstacle_speed);
  return p;
}

std::string NumberText(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

namespace {

void AddObstacles(Scenario& sc, const std::vector<ObstacleKind>& cycle, int count,
                  double speed_factor, const std::string& where) {
  for (int i = 0; i < count; ++i) {
    // Obstacle i depends only on (seed, i): overriding the count keeps the first ones.
    const ObstacleKind& k = cycle[static_cast<std::size_t>(i) % cycle.size()];
    Rng rng = ObstacleRng(sc, i);
    DynamicObstacle ob;
    ob.kind = k.kind;
    ob.half = k.half;
    // The draw comes first and is always made, so the speed factor never changes the path.
    ob.speed = rng.Uniform(k.min_speed, k.max_speed) * speed_factor;
    PathSpec spec;
    spec.half = k.half;
    spec.on_ground = k.on_ground;
    spec.where = where;
    ob.waypoints = PickWaypoints(sc.map, spec, rng);
    sc.obstacles.push_back(std::move(ob));
  }
}

/// The central `scale` part of the grid's x-y footprint (full height); scale >= 1 keeps all.
OccupancyGrid CropFootprint(const OccupancyGrid& g, double scale) {
  if (scale >= 1.0) return g;
  const Index3& d = g.dims();
  Index3 size(std::max(1, static_cast<int>(std::lround(d.x() * scale))),
              std::max(1, static_cast<int>(std::lround(d.y() * scale))), d.z());
  const Index3 lo((d.x() - size.x()) / 2, (d.y() - size.y()) / 2, 0);
  OccupancyGrid out(size, g.origin() + g.resolution() * lo.cast<double>(), g.resolution());
  for (int k = 0; k < size.z(); ++k) {
    for (int j = 0; j < size.y(); ++j) {
      for (int i = 0; i < size.x(); ++i) out.set(i, j, k, g.at(lo.x() + i, lo.y() + j, k));
    }
  }
  return out;
}

OccupancyGrid ClusterMap(std::uint64_t seed, const ScenarioOptions& o) {
  ClusterMapOptions m;
  m.size = Vec3(50.0 * o.scale, 50.0 * o.scale, 5.0);
  return MakeClusterMap(m, seed);
}

OccupancyGrid GarageMap(std::uint64_t seed, const ScenarioOptions& o) {
  GarageMapOptions m;
  m.size = Vec3(50.0 * o.scale, 50.0 * o.scale, 5.0);
  return MakeGarageMap(m, seed);
}

std::string RealMapPath(const ScenarioOptions& o) {
  return o.real_map_path.empty() ? DFSR_DEFAULT_GEB079 : o.real_map_path;
}

OccupancyGrid RealMap(std::uint64_t /*seed: a scan has none*/, const ScenarioOptions& o) {
  LoadOptions load;
  load.resolution = kRealResolution;
  return CropFootprint(LoadOctomap(RealMapPath(o), load), o.scale);
}

// The paper-scale variants (DESIGN.md "Scenarios"): the paper's cluster map is "randomly
// generated", so many small obstacles at random places and orientations; its garage is
// today's with downstand beams. Coverage and local box are the scenario's own: with these the
// initial roadmap has the paper's polytope and edge counts within 10 % (MEASUREMENTS.md).
constexpr double kClusterPaperCoverage = 0.975;
constexpr double kSparsePaperCoverage = 0.97;
const Vec3 kPaperBoxHalf = Vec3::Constant(2.5);  // DESIGN.md §5's ±2.5 m, as today's.

OccupancyGrid RandomFieldPaperMap(std::uint64_t seed, const ScenarioOptions& o) {
  RandomFieldMapOptions m;
  m.size = Vec3(50.0 * o.scale, 50.0 * o.scale, 5.0);
  const double area = o.scale * o.scale;  // The obstacle density, not the count, is the map's.
  m.pillars = static_cast<int>(std::lround(m.pillars * area));
  m.boxes = static_cast<int>(std::lround(m.boxes * area));
  return MakeRandomFieldMap(m, seed);
}

OccupancyGrid GaragePaperMap(std::uint64_t seed, const ScenarioOptions& o) {
  GarageMapOptions m;
  m.size = Vec3(50.0 * o.scale, 50.0 * o.scale, 5.0);
  m.beam_depth = 0.6;  // A beam-and-slab garage's downstand beams, 0.4 m wide.
  return MakeGarageMap(m, seed);
}

struct ScenarioDef {
  const char* name;
  OccupancyGrid (*map)(std::uint64_t, const ScenarioOptions&);
  std::vector<ObstacleKind> cycle;  ///< Obstacle i has kind cycle[i % size].
  int obstacles;
  int ticks;
  const char* description;
  ScenarioRoadmap roadmap = {};
};

const std::vector<ScenarioDef>& Defs() {
  static const std::vector<ScenarioDef> defs = {
      {"cluster",
       ClusterMap,
       {kPillar, kFlyer},
       4,
       kSimTicks,
       "cluster: Perlin blobs (fill 0.3, period 33 voxels), 50x50x5 m at 0.2 m, 2 pillars and "
       "2 flying robots"},
      {"sparse",
       GarageMap,
       {kGroundRobot},
       4,
       kSimTicks,
       "sparse: underground garage (8 m column grid, parked cars), 50x50x5 m at 0.2 m, 4 ground "
       "robots"},
      {"real",
       RealMap,
       {kPerson},
       1,
       kRealTicks,
       "real: geb079 corridor scan (OctoMap 0.08 m) at 0.1 m, unknown blocked, 1 person"},
      {"cluster_paper",
       RandomFieldPaperMap,
       {kPillar, kFlyer},
       4,
       kSimTicks,
       "cluster_paper: the paper's cluster at its scale: a random field of 250 floor-to-ceiling "
       "cylinders (0.4-1.2 m) and 250 floating boxes (0.4-1.6 m, random yaw), 50x50x5 m at 0.2 "
       "m; coverage 0.975, box +-2.5 m; 2 pillars and 2 flying robots",
       {kClusterPaperCoverage, kPaperBoxHalf}},
      {"sparse_paper",
       GaragePaperMap,
       {kGroundRobot},
       4,
       kSimTicks,
       "sparse_paper: the paper's sparse at its scale: the sparse garage with 0.6 m downstand "
       "beams on every column line, 50x50x5 m at 0.2 m; coverage 0.97, box +-2.5 m; 4 ground "
       "robots",
       {kSparsePaperCoverage, kPaperBoxHalf}},
  };
  return defs;
}

const ScenarioDef& DefNamed(const std::string& name) {
  for (const auto& d : Defs())
    if (name == d.name) return d;
  std::ostringstream msg;
  msg << "unknown scenario '" << name << "'; valid:";
  for (const auto& d : Defs()) msg << ' ' << d.name;
  throw Error(msg.str());
}

}  // namespace

std::string ScenarioDescription(const std::string& name) { return DefNamed(name).description; }

ScenarioRoadmap ScenarioRoadmapOf(const std::string& name) { return DefNamed(name).roadmap; }

std::vector<std::string> ScenarioNames() {
  std::vector<std::string> names;
  for (const auto& d : Defs()) names.emplace_back(d.name);
  return names;
}

Scenario MakeScenario(const std::string& name, std::uint64_t seed, const ScenarioOptions& options) {
  ValidateScenarioOptions(options);
  const ScenarioDef& d = DefNamed(name);
  Scenario sc;
  sc.name = name;
  sc.seed = seed;
  sc.map = d.map(HashCombine(seed, kMapStream), options);
  sc.ticks = options.ticks > 0 ? options.ticks : d.ticks;
  sc.description = d.description;
  sc.roadmap = d.roadmap;
  if (options.robot_radius > 0.0) sc.robot_radius = options.robot_radius;
  const std::string where = name == "real" ? "map " + RealMapPath(options) : "the " + name + " map";
  AddObstacles(sc, d.cycle, options.obstacles >= 0 ? options.obstacles : d.obstacles,
               options.obstacle_speed, where);
  sc.parameters = ScenarioParameters(sc, options);
  return sc;
}

}  // namespace dfsr::datasets
