#include "dfsr/bench/navigation.hpp"

#include "dfsr/bench/escape_forecast.hpp"
#include "dfsr/bench/straight_escape.hpp"
#include "dfsr/bench/tracker.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <queue>

#include "dfsr/variants/capabilities.hpp"
#include "dfsr/variants/registry.hpp"

namespace dfsr::bench {
namespace {

using Clock = std::chrono::steady_clock;
double Ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}
constexpr double kInf = std::numeric_limits<double>::infinity();

// Distance from p to an axis-aligned box.
double DistanceToAabb(const Aabb& b, const Vec3& p) {
  return (p - p.cwiseMax(b.lo).cwiseMin(b.hi)).norm();
}

// A plan being flown: the corridor's polytopes as they were when it was planned (a leaf id
// can be recycled, so validity is "still a complete leaf with the same rows").
struct Plan {
  planning::Corridor corridor;
  std::vector<Polytope> polys;
  planning::PiecewiseBezier trajectory;
  double t_start = 0.0;
};

// The same box, bit for bit (a parked obstacle reports the same pose every tick).
bool SamePose(const Obb& x, const Obb& y) {
  return x.center == y.center && x.rotation == y.rotation && x.half == y.half;
}

}  // namespace

Obb SweptBox(const Obb& box, const Vec3& displacement) {
  Obb out = box;
  out.center += 0.5 * displacement;
  out.half += 0.5 * (box.rotation.transpose() * displacement).cwiseAbs();
  return out;
}

Obb PlacedBox(const Obb& pose, const std::optional<Obb>& before, double tick_s,
              const NavigationConfig& cfg) {
  if (!before) return pose;  // Seen once: no motion known yet.
  Obb box = pose;
  if (cfg.prediction_horizon_s > 0) {
    const Vec3 velocity = (pose.center - before->center) / tick_s;
    box = SweptBox(pose, velocity * cfg.prediction_horizon_s);
  }
  if (cfg.tick_margin) {
    // Corners() lists the corners in the same order for both poses.
    const std::array<Vec3, 8> now = pose.Corners(), last = before->Corners();
    double margin = 0.0;
    for (std::size_t c = 0; c < now.size(); ++c)
      margin = std::max(margin, (now[c] - last[c]).norm());
    box = box.Inflated(margin);
  }
  return box;
}

std::optional<Obb> BoxToPlace(const Obb& pose, const std::optional<Obb>& before, bool grown,
                              double tick_s, const NavigationConfig& cfg) {
  if (!before || !SamePose(*before, pose)) return PlacedBox(pose, before, tick_s, cfg);
  if (grown) return pose;
  return std::nullopt;
}

planning::PiecewiseBezier StraightBrake(const Vec3& p, const Vec3& v, double deceleration) {
  if (!(deceleration > 0) || !std::isfinite(deceleration))
    throw Error("navigate: a brake's deceleration must be positive and finite");
  if (!p.allFinite() || !v.allFinite())
    throw Error("navigate: a brake's position and velocity must be finite");
  const double speed = v.norm();
  if (speed == 0.0) return {};
  // Quadratic Bezier on [0, T], T = |v| / a: c1 - c0 = v T / 2 (velocity v at 0), c2 = c1
  // (rest at T), second derivative 2 (c2 - 2 c1 + c0) / T^2 = -a v / |v|.
  const double duration = speed / deceleration;
  const Vec3 stop = p + v * (0.5 * duration);
  return planning::PiecewiseBezier({planning::BezierPiece{duration, {p, stop, stop}}});
}

double DistanceToBox(const Obb& box, const Vec3& p) {
  const Vec3 local = box.rotation.transpose() * (p - box.center);
  return (local - local.cwiseMax(-box.half).cwiseMin(box.half)).norm();
}

const char* ToString(ReplanTrigger t) {
  return t == ReplanTrigger::kCorridorChanged ? "corridor_changed" : "trajectory_invalid";
}

ReplanTrigger ParseReplanTrigger(const std::string& s) {
  if (s == "corridor_changed") return ReplanTrigger::kCorridorChanged;
  if (s == "trajectory_invalid") return ReplanTrigger::kTrajectoryInvalid;
  throw Error("navigation: unknown replan trigger '" + s +
              "' (corridor_changed, trajectory_invalid)");
}

std::size_t FlightResult::navigation_collisions() const {
  std::size_t n = 0;
  for (const CollisionEpisode& e : episodes) n += CausedByNavigation(e.cause);
  return n;
}

NavigationWorld::NavigationWorld(const datasets::Scenario& scenario, NavigationConfig config)
    : scenario_(scenario), config_(std::move(config)) {
  variants::RegisterBuiltinVariants();
  planning::RegisterNavigationVariants();
  const RunConfig& rc = config_.roadmap;
  using variants::Seam;
  variants::RequireCompatible(rc.variants);
  if (!(config_.sim_hz >= scenario.tick_hz) || !(config_.max_replan_hz > 0) ||
      !(config_.replan_window_s > 0))
    throw Error(
        "navigation: sim_hz must be at least the tick rate, max_replan_hz and "
        "replan_window_s positive");
  search_ = planning::PathSearches().Create(config_.nav[planning::NavSeam::kSearch]);
  solver_ = planning::LinearSolvers().Create(config_.nav[planning::NavSeam::kLinearSolver]);
  cspace_ = CspaceMap::Build(scenario.map, scenario.robot_radius);
  auto generator = variants::SeedGenerators().Create(rc.variants[Seam::kSeedGenerator]);
  PolyhedronizationOptions popt = rc.polyhedronization;
  popt.seed = HashCombine(scenario.seed, popt.seed);
  popt.threads = rc.threads;
  PolyhedronizationResult poly = Polyhedronize(cspace_, *generator, popt);
  RoadmapOptions ropt = rc.roadmap;
  ropt.robot_radius = scenario.robot_radius;
  ropt.query = variants::StabbingQueries().Create(rc.variants[Seam::kQuery]);
  ropt.doors.point = variants::DoorPoints().Create(rc.variants[Seam::kDoor]);
  ropt.doors.threads = rc.threads;
  roadmap_ = std::make_unique<DynamicRoadmap>(
      std::move(poly.polytopes), variants::StabbingIndexes().Create(rc.variants[Seam::kStabbing]),
      variants::RedundancyChecks().Create(rc.variants[Seam::kRedundancy]),
      variants::GraphUpdaters().Create(rc.variants[Seam::kGraphUpdate]), ropt);
  roadmap_->BuildGraph();
}

NavigationWorld::~NavigationWorld() = default;

void NavigationWorld::Reconfigure(const planning::NavSpecs& nav, double prediction_horizon_s,
                                  bool warm_start) {
  if (!(prediction_horizon_s >= 0) || !std::isfinite(prediction_horizon_s))
    throw Error("navigation: the prediction horizon must be finite and >= 0");
  search_ = planning::PathSearches().Create(nav[planning::NavSeam::kSearch]);
  solver_ = planning::LinearSolvers().Create(nav[planning::NavSeam::kLinearSolver]);
  config_.nav = nav;
  config_.prediction_horizon_s = prediction_horizon_s;
  config_.warm_start = warm_start;
}

void NavigationWorld::SetReplanning(ReplanTrigger trigger, bool tick_margin, bool evade,
                                    bool evade_against_sweep, bool evade_predicted) {
  if (evade_predicted && (!evade || evade_against_sweep))
    throw Error("navigate: predictive evasion needs evade on, without the sweep");
  config_.replan_trigger = trigger;
  config_.tick_margin = tick_margin;
  config_.evade = evade;
  config_.evade_against_sweep = evade_against_sweep;
  config_.evade_predicted = evade_predicted;
}

bool NavigationWorld::HitsStatic(const Vec3& p) const {
  const OccupancyGrid& g = scenario_.map;
  if (!g.bounds().Contains(p)) return true;
  const double r = scenario_.robot_radius;
  const Index3 lo = g.VoxelOf(p - Vec3::Constant(r)), hi = g.VoxelOf(p + Vec3::Constant(r));
  for (int k = std::max(lo.z(), 0); k <= std::min(hi.z(), g.dims().z() - 1); ++k)
    for (int j = std::max(lo.y(), 0); j <= std::min(hi.y(), g.dims().y() - 1); ++j)
      for (int i = std::max(lo.x(), 0); i <= std::min(hi.x(), g.dims().x() - 1); ++i)
        if (g.IsBlocked(i, j, k) && DistanceToAabb(g.VoxelBox(i, j, k), p) < r) return true;
  return false;
}

double NavigationWorld::ShortestFreePath(const Vec3& start, const Vec3& goal,
                                         const std::vector<Obb>& boxes) const {
  const OccupancyGrid& g = cspace_.grid;
  std::vector<std::uint8_t> blocked(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) blocked[i] = g.IsBlocked(i) ? 1 : 0;
  for (const Obb& box : boxes) {
    const Obb inflated = box.Inflated(scenario_.robot_radius);
    Index3 lo, hi;
    if (!cspace_.VoxelRange(inflated.Bounds(), lo, hi)) continue;
    for (int k = lo.z(); k <= hi.z(); ++k)
      for (int j = lo.y(); j <= hi.y(); ++j)
        for (int i = lo.x(); i <= hi.x(); ++i)
          if (inflated.Contains(g.VoxelCenter(i, j, k))) blocked[g.Index(i, j, k)] = 1;
  }
  const Index3 s = g.VoxelOf(start), t = g.VoxelOf(goal);
  if (!g.InBounds(s.x(), s.y(), s.z()) || !g.InBounds(t.x(), t.y(), t.z())) return kInf;
  const std::size_t si = g.Index(s.x(), s.y(), s.z()), ti = g.Index(t.x(), t.y(), t.z());
  if (blocked[si] || blocked[ti]) return kInf;
  const Vec3 goal_c = g.VoxelCenter(ti);
  std::vector<double> dist(g.size(), kInf);
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  dist[si] = 0.0;
  open.emplace((g.VoxelCenter(si) - goal_c).norm(), si);
  const double res = g.resolution();
  while (!open.empty()) {
    const auto [f, u] = open.top();
    open.pop();
    const Vec3 cu = g.VoxelCenter(u);
    if (f > dist[u] + (cu - goal_c).norm() + 1e-12) continue;  // Stale entry.
    if (u == ti) break;
    const Index3 iu = g.Unindex(u);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          const int x = iu.x() + dx, y = iu.y() + dy, z = iu.z() + dz;
          if (!g.InBounds(x, y, z)) continue;
          const std::size_t v = g.Index(x, y, z);
          if (blocked[v]) continue;
          const double d = dist[u] + res * std::sqrt(dx * dx + dy * dy + dz * dz);
          if (d < dist[v]) {
            dist[v] = d;
            open.emplace(d + (g.VoxelCenter(v) - goal_c).norm(), v);
          }
        }
  }
  if (dist[ti] == kInf) return kInf;
  return dist[ti] + (start - g.VoxelCenter(si)).norm() + (goal - goal_c).norm();
}

planning::Corridor NavigationWorld::PlanStatic(const Vec3& start, const Vec3& goal) {
  return planning::FindCorridor(*roadmap_, *search_, start, goal);
}

FlightResult NavigationWorld::Fly(const Vec3& start, const Vec3& goal,
                                  const std::vector<FlightObstacle>& obstacles, bool keep_track) {
  if (!start.allFinite() || !goal.allFinite())
    throw Error("navigate: the start or the goal is not finite");
  const Aabb bounds = scenario_.map.bounds();
  if (!bounds.Contains(start)) throw Error("navigate: the start lies outside the map");
  if (!bounds.Contains(goal)) throw Error("navigate: the goal lies outside the map");
  const NavigationConfig& cfg = config_;
  DynamicRoadmap& rm = *roadmap_;
  // A flight starts from a fresh world's state: the door-LP warm-start memory holds the last
  // flight's LPs (restoring every obstacle leaves it), and a warm start from them moves door
  // points at rounding level, so a flight would depend on the flights before it.
  rm.ForgetWarmStarts();
  while (obstacle_ids_.size() < obstacles.size()) obstacle_ids_.push_back(rm.AddObstacle());
  const std::vector<int> ids(obstacle_ids_.begin(),
                             obstacle_ids_.begin() + static_cast<std::ptrdiff_t>(obstacles.size()));
  FlightResult res;
  // A tick moves the obstacles whose pose changed, and those that stopped while placed grown
  // (BoxToPlace; a parked one stays placed, its pieces untouched): all movers withdrawn,
  // placed again, one graph update.
  std::vector<std::optional<Obb>> placed(obstacles.size());  // Observed poses.
  // The boxes as placed in the roadmap (prediction and tick margin applied), inflated by the
  // robot radius: what the roadmap's leaves avoid.
  std::vector<std::optional<Obb>> in_roadmap(obstacles.size());
  std::vector<Vec3> observed_velocity(obstacles.size(), Vec3::Zero());  // Last two poses.
  std::vector<char> moved(obstacles.size(), 0);  // The pose changed at the last tick.
  // Placed larger than its pose (the prediction's sweep, the tick margin: both from motion).
  std::vector<char> grown(obstacles.size(), 0);
  std::vector<int> movers;
  const double tick_s = 1.0 / scenario_.tick_hz;
  auto place_all = [&](double t) {
    movers.clear();
    std::vector<Obb> poses;
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      const Obb pose = obstacles[i].PoseAt(t);
      moved[i] = !(placed[i] && SamePose(*placed[i], pose));
      const std::optional<Obb> to_place = BoxToPlace(pose, placed[i], grown[i], tick_s, cfg);
      if (!to_place) continue;
      movers.push_back(ids[i]);
      const Obb& box = *to_place;
      grown[i] = !SamePose(box, pose);
      poses.push_back(box);
      in_roadmap[i] = box.Inflated(scenario_.robot_radius);
      if (placed[i]) observed_velocity[i] = (pose.center - placed[i]->center) / tick_s;
      placed[i] = pose;
    }
    rm.Restore(std::span<const int>(movers));
    for (std::size_t i = 0; i < movers.size(); ++i) rm.Place(movers[i], poses[i]);
    if (rm.HasPendingChanges()) rm.UpdateGraph();
  };
  // The remaining trajectory from tau0 meets a box as the last tick placed it.
  const double sample_s = 0.02 / std::max(cfg.trajectory.max_velocity, 1e-3);
  auto trajectory_blocked = [&](const planning::PiecewiseBezier& traj, double tau0) {
    const double end = traj.duration();
    for (double tau = std::min(tau0, end);; tau = std::min(tau + sample_s, end)) {
      const Vec3 x = traj.Evaluate(tau);
      for (const std::optional<Obb>& box : in_roadmap)
        if (box && box->Contains(x)) return true;
      if (tau >= end) return false;
    }
  };
  // The evasion's exit (NavigationConfig::evade): p is inside boxes as the roadmap placed them
  // (inflated); the nearest point beyond a face of one of them, 5 cm out, that lies in no
  // placed box and is reached by a straight move clear of the map (checked exactly, not by the
  // leaves: they need not cover all free space), preferring moves not along the box's
  // observed velocity. None if p is in no box or no exit qualifies.
  auto in_a_box = [&](const Vec3& x) {
    for (const std::optional<Obb>& box : in_roadmap)
      if (box && box->Contains(x)) return true;
    return false;
  };
  auto escape = [&](const Vec3& p) -> std::optional<Vec3> {
    std::optional<Vec3> best;
    double best_cost = kInf;
    for (std::size_t i = 0; i < in_roadmap.size(); ++i) {
      if (!in_roadmap[i] || !in_roadmap[i]->Contains(p)) continue;
      const Obb& box = *in_roadmap[i];
      const Vec3 local = box.rotation.transpose() * (p - box.center);
      for (int axis = 0; axis < 3; ++axis)
        for (double sign : {-1.0, 1.0}) {
          double beyond = 0.05;  // Past the face.
          double cost = 0.0;
          if (cfg.evade_against_sweep) {
            // The face moves along its normal at the box's observed velocity: the exit lies
            // beyond where the face will be when the robot arrives, and a tick later (the
            // replan's chance). A face that outruns the move (along a fast box's motion) has
            // no such exit. Cost: the move's duration.
            const double vn =
                std::max(0.0, sign * observed_velocity[i].dot(box.rotation.col(axis)));
            double need = beyond;
            for (int iter = 0; iter < 8; ++iter) {
              beyond = need;
              const double out = sign * (box.half[axis] + beyond) - local[axis];
              const std::array<Vec3, 2> m = {p, p + box.rotation.col(axis) * out};
              cost = planning::PolylineTrajectory(m, cfg.trajectory).duration();
              need = 0.05 + vn * (cost + tick_s);
            }
            if (need > beyond + 1e-3) continue;  // Not converged: the face outruns the robot.
          }
          const double out = sign * (box.half[axis] + beyond) - local[axis];
          const Vec3 move = box.rotation.col(axis) * out;
          const Vec3 exit = p + move;
          if (!bounds.Contains(exit) || in_a_box(exit)) continue;
          const int steps = static_cast<int>(std::ceil(move.norm() / 0.05));
          bool clear = true;
          for (int k = 1; k <= steps && clear; ++k)
            clear = !HitsStatic(p + move * (static_cast<double>(k) / steps));
          if (!clear) continue;
          // Running ahead of the box only buys time; across its motion gets out of its way.
          if (!cfg.evade_against_sweep)
            cost = move.norm() * (move.dot(observed_velocity[i]) > 0 ? 3.0 : 1.0);
          if (cost < best_cost) {
            best_cost = cost;
            best = exit;
          }
        }
    }
    return best;
  };
  auto clear_all = [&] {
    rm.Restore(std::span<const int>(ids));
    if (rm.HasPendingChanges()) rm.UpdateGraph();
  };
  place_all(0.0);
  {
    std::vector<Obb> at_start;
    for (const FlightObstacle& o : obstacles) at_start.push_back(o.PoseAt(0.0));
    res.shortest_m = ShortestFreePath(start, goal, at_start);
  }

  std::string why;
  double search_ms = 0.0, trajectory_ms = 0.0;
  int qp_iterations = 0, qp_attempts = 0;
  double last_stretch = 1.0;
  // The warm start of a plan from the one it replaces: the pieces of polytopes both share.
  auto warm_from = [&](const std::optional<Plan>& old, const planning::Corridor& c,
                       const std::vector<Polytope>& polys) {
    planning::TrajectoryWarmStart warm;
    if (!cfg.warm_start || !old) return warm;
    // The last plan's stretch, bounded by two retime steps: a replan rarely needs less than
    // its predecessor (starting lower costs a failed attempt, ~4000 ADMM iterations, on every
    // replan), and an unbounded carry only ever grows (slower and slower flights: a cluster
    // trial ran into its time limit that way).
    const double cap = cfg.trajectory.retime_factor * cfg.trajectory.retime_factor;
    warm.stretch = std::clamp(last_stretch, 1.0, cap);
    warm.control.resize(c.leaves.size());
    for (std::size_t i = 0; i < c.leaves.size(); ++i)
      for (std::size_t j = 0; j < old->corridor.leaves.size(); ++j)
        if (old->corridor.leaves[j] == c.leaves[i] && old->polys[j] == polys[i]) {
          warm.control[i] = old->trajectory.pieces()[j].control;
          break;
        }
    return warm;
  };
  std::optional<Plan> current;
  auto plan = [&](const Vec3& from, const planning::StartState& st) -> std::optional<Plan> {
    auto a = Clock::now();
    Plan p;
    p.corridor = planning::FindCorridor(rm, *search_, from, goal);
    auto b = Clock::now();
    search_ms = Ms(a, b);
    trajectory_ms = 0.0;
    if (!p.corridor.ok()) {
      why = std::string("no corridor: ") + planning::ToString(p.corridor.status);
      return std::nullopt;
    }
    for (NodeId leaf : p.corridor.leaves) p.polys.push_back(rm.hierarchy()[leaf].piece.poly);
    a = Clock::now();
    const planning::TrajectoryWarmStart warm = warm_from(current, p.corridor, p.polys);
    planning::TrajectoryResult tr = planning::PlanCorridorTrajectory(
        p.polys, p.corridor.waypoints, *solver_, cfg.trajectory, st, warm);
    trajectory_ms = Ms(a, Clock::now());
    qp_iterations = tr.qp_iterations;
    qp_attempts = tr.attempts;
    if (tr.source == planning::TrajectorySource::kOptimised) last_stretch = tr.stretch;
    if (!tr.certificate.ok) {
      why = "no trajectory: " + tr.certificate.why;
      return std::nullopt;
    }
    if (tr.source == planning::TrajectorySource::kPolyline) ++res.fallbacks;
    p.trajectory = std::move(tr.trajectory);
    if (keep_track) res.plans.push_back(p.corridor.waypoints);
    return p;
  };

  // No plan at the start (a moving obstacle on the only way, or the start inside an
  // obstacle's box): the robot waits at the start and tries again every tick, as after a
  // failed replan.
  current = plan(start, {});
  // Pictures (keep_track): snapshots of chosen plans (flight_pictures.hpp).
  FlightPictureRecorder pictures;
  auto snapshot = [&](double t, const Vec3& at, const Plan* before, const Plan& after) {
    std::vector<Obb> truth, inflated;
    bool parked = false;
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      truth.push_back(obstacles[i].PoseAt(t));
      if (rm.InflatedPose(ids[i])) inflated.push_back(*rm.InflatedPose(ids[i]));
      parked |= t >= obstacles[i].stop_after;
    }
    auto view = [](const Plan& x) {
      return PlanView{&x.polys, &x.trajectory, &x.corridor.waypoints};
    };
    const PlanView a = view(after);
    const std::optional<PlanView> b = before ? std::optional(view(*before)) : std::nullopt;
    pictures.OnPlan(t, at, b ? &*b : nullptr, a, truth, inflated, parked);
  };
  if (keep_track && current) snapshot(0.0, start, nullptr, *current);
  std::optional<Vec3> hold;  // Stopped, or stopping, at this point (no valid plan).
  // The reference that takes the robot to *hold, flown from `manoeuvre_since` (at rest at
  // *hold after it): the brake of a stop, or an evasion (NavigationConfig::evade), the
  // straight move to the exit flown rest to rest within the limits.
  planning::PiecewiseBezier manoeuvre;
  double manoeuvre_since = 0.0;
  bool evading = false;  // The manoeuvre is an evasion.
  // Where the current stop began and its braking distance (FlightResult::stop_overrun_m).
  Vec3 stopped_at = start;
  double braking_m = 0.0;
  std::string initial_why;
  double base_s = 0.0;
  if (current) {
    res.initial_corridor_m = current->corridor.length;
    base_s = planning::PolylineTrajectory(current->corridor.waypoints, cfg.trajectory).duration();
  } else {
    initial_why = why;
    hold = start;
    ++res.stops;
    base_s = (goal - start).norm() / (cfg.trajectory.cruise * cfg.trajectory.max_velocity);
  }
  const double limit = base_s * cfg.time_limit_factor + 20.0;
  const double dt = 1.0 / cfg.sim_hz, tick = 1.0 / scenario_.tick_hz;
  const double min_gap = 1.0 / cfg.max_replan_hz;
  const double r = scenario_.robot_radius;
  const double a_cap = 2.0 * cfg.trajectory.max_acceleration;  // The tracker's authority.
  const int track_every = std::max(1, static_cast<int>(std::lround(cfg.sim_hz / 10.0)));
  Vec3 p = start, v = Vec3::Zero();
  double next_tick = tick, invalidated_at = -kInf, last_replan = -kInf, last_tick = 0.0;
  bool in_collision = false;
  // The robot's last positions, one per step (the newest is p): the certificate's look-back.
  double look_back_s = 0.0;
  for (double T : cfg.unavoidable.ladder_s) look_back_s = std::max(look_back_s, T);
  const std::size_t keep = static_cast<std::size_t>(std::ceil(look_back_s / dt)) + 2;
  std::deque<RobotState> recent{RobotState{start, Vec3::Zero()}};
  const ContactGeometry contact{&scenario_.map, r, cfg.trajectory.max_velocity,
                                [&](double at, std::vector<Obb>& boxes) {
                                  boxes.clear();
                                  for (const FlightObstacle& o : obstacles)
                                    boxes.push_back(o.PoseAt(at));
                                }};
  const Tracker tracker{cfg.kp, cfg.kd, a_cap, dt};
  // The true contact at x and time `at`: the map, and the obstacle x is deepest in (-1: none).
  struct Contact {
    bool static_hit = false;
    int obstacle = -1;
    bool any() const { return static_hit || obstacle >= 0; }
  };
  auto true_contact = [&](const Vec3& x, double at) {
    Contact c;
    c.static_hit = HitsStatic(x);
    double nearest = r;
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      const double d = DistanceToBox(obstacles[i].PoseAt(at), x);
      if (d < nearest) {
        nearest = d;
        c.obstacle = static_cast<int>(i);
      }
    }
    return c;
  };
  // The predictive evasion (NavigationConfig::evade_predicted): only what the robot knows,
  // the boxes as last observed, moved on at their observed velocity (a box that did not move
  // over the last tick stands), and the tracked robot forecast by the flight's own tracker
  // from its measured state (the reference alone hides the tracker's lag: real pair 38 met
  // a wall at 1.01 m/s while its escape's reference stayed clear).
  const double horizon_s = cfg.evade_horizon_s;
  const int horizon_steps = std::max(1, static_cast<int>(std::lround(horizon_s / dt)));
  // After a reference ends the tracked robot still settles (critically damped at sqrt(kp)):
  // its map check runs this much longer.
  const int settle_steps = static_cast<int>(std::ceil(0.5 / dt));
  // Clear times within a tick (the prediction is renewed then) count as equally long.
  const int tie_steps = static_cast<int>(std::lround(tick / dt));
  std::vector<std::size_t> near;  // Boxes that can reach the robot within the horizon.
  int kept = 0;  // Steps the current reference stays clear, at the last predictive evasion.
  std::vector<PredictedBox> near_boxes;  // Their predictions, in the same order.
  auto forecast = [&](const ReferenceAt& reference, double now, int steps) {
    return ForecastTracked(
        tracker, p, v, now, steps, horizon_steps, reference,
        [&](const Vec3& x) { return HitsStatic(x); }, near_boxes, r);
  };
  // Replaces the manoeuvre by the best straight escape if the tracked robot, flying the
  // current reference, meets a predicted box or the map within the horizon; true if it did.
  // Called at every failed replan, so a running escape is judged against each new tick's
  // prediction.
  auto evade_predicted = [&](double now) {
    near.clear();
    near_boxes.clear();
    const double reach = r + (cfg.trajectory.max_velocity + 1.0) * horizon_s + 1.0;
    int threat = -1;  // The box the current reference meets first (-1: none or the map).
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      if (!placed[i]) continue;
      const double speed = moved[i] ? observed_velocity[i].norm() : 0.0;
      if (DistanceToBox(*placed[i], p) > reach + speed * horizon_s) continue;
      near.push_back(i);
      near_boxes.push_back({*placed[i], moved[i] ? observed_velocity[i] : Vec3(Vec3::Zero()), now});
    }
    const EscapeForecast now_f = forecast(
        [&](double at, Vec3& pr, Vec3& vr, Vec3& ar) {
          ManoeuvreStateAt(manoeuvre, manoeuvre_since, *hold, at, pr, vr, ar);
        },
        now, horizon_steps);
    kept = now_f.clear_steps;
    if (now_f.box >= 0) threat = static_cast<int>(near[static_cast<std::size_t>(now_f.box)]);
    if (kept >= horizon_steps) return false;
    const Vec3 along = threat >= 0 && moved[static_cast<std::size_t>(threat)]
                           ? observed_velocity[static_cast<std::size_t>(threat)].normalized()
                           : Vec3::Zero();
    const std::vector<Vec3> dirs = FibonacciDirections(64);
    std::vector<EscapeForecast> forecasts(dirs.size());
    std::vector<planning::PiecewiseBezier> references(dirs.size());
    // The escape ends at rest where the roadmap can plan from: in a leaf, or in a placed box
    // (its leaves come back when it moves on). A stop elsewhere (free c-space the leaves do
    // not cover) held a robot with no corridor for minutes (cluster pairs 13, 39, 90).
    for (std::size_t di = 0; di < dirs.size(); ++di) {
      const Vec3& d = dirs[di];
      const StraightEscape e = StraightEscape::Toward(p, v, d, cfg.trajectory.max_velocity,
                                                      cfg.trajectory.max_acceleration);
      const planning::PiecewiseBezier ref = e.Reference(horizon_s, cfg.trajectory.max_acceleration);
      if (ref.empty()) continue;
      const Vec3 end = ref.Evaluate(ref.duration());
      if (planning::LocateLeaf(rm, end) == kNoNode && !in_a_box(end)) continue;
      // The tracked robot clear of the map until it rests: the longest-clear rule alone took
      // escapes into a wall when every way met something (real, 3 static collisions).
      const int steps = static_cast<int>(std::ceil(ref.duration() / dt)) + settle_steps;
      forecasts[di] = forecast([&](double at, Vec3& pr, Vec3& vr,
                                   Vec3& ar) { ManoeuvreStateAt(ref, now, end, at, pr, vr, ar); },
                               now, std::max(steps, horizon_steps));
      forecasts[di].along = std::abs(d.dot(along));
      references[di] = ref;
    }
    const int chosen = ChooseEscape(forecasts, now_f, horizon_steps, tie_steps);
    if (chosen < 0) return false;  // Going on is as good as any escape.
    manoeuvre = references[static_cast<std::size_t>(chosen)];
    manoeuvre_since = now;
    evading = true;
    hold = manoeuvre.Evaluate(manoeuvre.duration());
    ++res.evasions;
    return true;
  };
  // The evasion's exit judged by the forecast (after evade_predicted at the same tick).
  auto exit_clears = [&](const planning::PiecewiseBezier& move, const Vec3& exit, double now) {
    const int steps = static_cast<int>(std::ceil(move.duration() / dt)) + settle_steps;
    const EscapeForecast f =
        forecast([&](double at, Vec3& pr, Vec3& vr,
                     Vec3& ar) { ManoeuvreStateAt(move, now, exit, at, pr, vr, ar); },
                 now, std::max(steps, horizon_steps));
    return f.map_clear && f.clear_steps >= std::min(kept + 1, horizon_steps);
  };
  // A collision episode's facts at its first sample, and their cause.
  auto episode = [&](double t, bool hit_static, int obstacle) {
    CollisionEpisode e;
    e.t = t;
    e.position = p;
    e.velocity = v;
    e.obstacle = obstacle;
    e.since_tick_s = t - last_tick;
    e.since_replan_s = current ? t - current->t_start : kInf;
    e.in_roadmap_leaf = planning::LocateLeaf(rm, p) != kNoNode;
    CollisionFacts& f = e.facts;
    f.at_start = t <= dt + 1e-12;
    f.static_hit = hit_static;
    f.holding = hold.has_value();
    if (current && !hold)
      for (const Polytope& poly : current->polys) f.in_corridor |= poly.Contains(p, 1e-6);
    if (obstacle >= 0) {
      const FlightObstacle& o = obstacles[static_cast<std::size_t>(obstacle)];
      e.obstacle_pose = o.PoseAt(t);
      Vec3 n;
      ContactKinematics(o.PoseAt(t - dt), e.obstacle_pose, dt, p, n, e.obstacle_velocity);
      e.obstacle_speed = e.obstacle_velocity.norm();
      f.obstacle_normal_speed = e.obstacle_velocity.dot(n);
      f.robot_normal_speed = v.dot(n);
      e.closing_speed = f.obstacle_normal_speed - f.robot_normal_speed;
      const std::optional<Obb>& box = in_roadmap[static_cast<std::size_t>(obstacle)];
      f.covered_at_tick = box && box->Contains(p);
    }
    e.cause = ClassifyCollision(f);
    // Robot positions by step (a time not held reads as outside the map: no claim).
    const long now = std::lround(t / dt);
    auto state_at = [&](double at) {
      const long back = now - std::lround(at / dt);
      if (back < 0 || static_cast<std::size_t>(back) >= recent.size())
        return RobotState{Vec3::Constant(std::numeric_limits<double>::quiet_NaN()), Vec3::Zero()};
      return recent[recent.size() - 1 - static_cast<std::size_t>(back)];
    };
    auto robot_at = [&](double at) { return state_at(at).position; };
    const auto c0 = Clock::now();
    e.unavoidable_from_s = UnavoidableFrom(contact, robot_at, t, cfg.unavoidable);
    if (e.unavoidable_from_s == 0.0 && !cfg.unavoidable.ladder_s.empty()) {
      auto in_contact = [&](const Vec3& x, double at) { return true_contact(x, at).any(); };
      e.escapable_from_s =
          EscapableFrom(in_contact, contact.max_speed, cfg.trajectory.max_acceleration, state_at, t,
                        cfg.unavoidable);
    }
    e.certificate_ms = Ms(c0, Clock::now());
    return e;
  };
  if (keep_track) res.track.push_back(p);
  for (long k = 1;; ++k) {
    const double t = static_cast<double>(k) * dt;
    Vec3 pr, vr, ar;
    if (hold) {
      ManoeuvreStateAt(manoeuvre, manoeuvre_since, *hold, t, pr, vr, ar);
    } else {
      const double tau = t - current->t_start;
      pr = current->trajectory.Evaluate(tau);
      vr = current->trajectory.Evaluate(tau, 1);
      ar = current->trajectory.Evaluate(tau, 2);
    }
    const Vec3 before = p;
    tracker.Step(pr, vr, ar, p, v);
    res.flown_m += (p - before).norm();
    recent.push_back({p, v});
    if (recent.size() > keep) recent.pop_front();
    // Exact collision checks against the true geometry.
    const Contact contact_now = true_contact(p, t);
    const bool hit_static = contact_now.static_hit;
    const int hit_index = contact_now.obstacle;  // The obstacle the robot is deepest in.
    const bool hit_obstacle = hit_index >= 0;
    const bool hit = contact_now.any();
    if (hit && !in_collision) {
      ++res.collisions;
      res.static_collisions += hit_static;
      res.obstacle_collisions += hit_obstacle && !hit_static;
      if (keep_track) pictures.OnCollision();
      res.episodes.push_back(episode(t, hit_static, hit_static ? -1 : hit_index));
    }
    in_collision = hit;
    if (hold && !evading)
      res.stop_overrun_m = std::max(res.stop_overrun_m, (p - stopped_at).norm() - braking_m);
    if (keep_track && k % track_every == 0) res.track.push_back(p);
    if ((p - goal).norm() < cfg.goal_tolerance && v.norm() < 0.1) {
      res.reached = true;
      res.time_s = t;
      break;
    }
    if (t > limit) {
      res.time_s = t;
      res.failure = "time limit";
      break;
    }
    if (t + 1e-9 < next_tick) continue;
    next_tick += tick;
    // The roadmap tick: every obstacle withdrawn, placed at its pose now, one graph update.
    const auto u0 = Clock::now();
    place_all(t);
    last_tick = t;
    const double update_ms = Ms(u0, Clock::now());
    if (hold) {
      invalidated_at = t;
    } else if (cfg.replan_trigger == ReplanTrigger::kTrajectoryInvalid) {
      if (trajectory_blocked(current->trajectory, t - current->t_start)) invalidated_at = t;
    } else {
      double local = 0.0;
      const std::size_t from = current->trajectory.PieceAt(t - current->t_start, &local);
      const Hierarchy& h = rm.hierarchy();
      for (std::size_t j = from; j < current->polys.size(); ++j) {
        const NodeId leaf = current->corridor.leaves[j];
        const bool same = h.Readable(leaf) && h[leaf].alive &&
                          h[leaf].state == NodeState::kComplete &&
                          h[leaf].piece.poly == current->polys[j];
        if (!same) {
          invalidated_at = t;
          break;
        }
      }
    }
    if (t - invalidated_at > cfg.replan_window_s + 1e-9 || t - last_replan < min_gap - 1e-9)
      continue;
    ++res.replans;
    last_replan = t;
    planning::StartState st;
    st.velocity = vr;
    // Within the plans' limit: a stop's brake decelerates at the tracker's authority, beyond
    // it (a plan's start acceleration over the limit is never certified); elsewhere ar is a
    // certified plan's or an evasion's, within it, and unchanged.
    const double a_max = cfg.trajectory.max_acceleration;
    st.acceleration = ar.norm() > a_max ? Vec3(ar * (a_max / ar.norm())) : ar;
    std::optional<Plan> next_plan = plan(pr, st);
    // A plan starts at the reference, which the robot tracks with a lag: after a stop's
    // overshoot or during an evasion (the reference out of the box, the robot still in it) the
    // reference's first polytope need not hold the robot, and the robot would fly outside the
    // corridor (cluster pair 90's `left_corridor`). Then the plan is made from the robot's
    // measured state (position, velocity within v_max), or fails as the robot's would.
    if (next_plan && !next_plan->polys.front().Contains(p, 1e-6)) {
      ++res.plans_from_robot;
      planning::StartState measured;
      const double vmax = cfg.trajectory.max_velocity;
      measured.velocity = v.norm() > vmax ? Vec3(v * (vmax / v.norm())) : v;
      next_plan = plan(p, measured);
    }
    if (next_plan) {
      res.plans_not_holding_robot += !next_plan->polys.front().Contains(p, 1e-6);
      if (!current) res.initial_corridor_m = next_plan->corridor.length;
      next_plan->t_start = t;
      if (keep_track) snapshot(t, p, hold ? nullptr : &*current, *next_plan);
      current = std::move(next_plan);
      hold.reset();
      evading = false;
      invalidated_at = -kInf;
      res.update_ms.push_back(update_ms);
      res.search_ms.push_back(search_ms);
      res.trajectory_ms.push_back(trajectory_ms);
      res.qp_iterations.push_back(qp_iterations);
      res.qp_attempts.push_back(qp_attempts);
    } else {
      ++res.replan_failures;
      if (!hold) {
        // Stop from the robot's measured state, not at the reference: the robot lags it, and
        // the reference's point is often toward the obstacle that blocked the plan (a robot
        // held there drifted into the box: cluster pair 90, real pair 44). The brake is
        // straight, at the tracker's authority (the shortest stop physics allows), and holds
        // at its stopping point; then replan every tick.
        manoeuvre = StraightBrake(p, v, a_cap);
        manoeuvre_since = t;
        evading = false;
        hold = manoeuvre.empty() ? p : manoeuvre.Evaluate(manoeuvre.duration());
        stopped_at = p;
        braking_m = v.squaredNorm() / (2.0 * a_cap);
        ++res.stops;
      }
      // An evasion whose exit is still free goes on (a new one would start from rest).
      const bool fled = cfg.evade && cfg.evade_predicted && evade_predicted(t);
      if (cfg.evade && !fled && !(evading && !in_a_box(*hold))) {
        if (const std::optional<Vec3> exit = escape(p)) {
          const std::array<Vec3, 2> move = {p, *exit};
          planning::PiecewiseBezier to_exit = planning::PolylineTrajectory(move, cfg.trajectory);
          // With the predictive evasion the exit is judged as its escapes are: the tracked
          // robot (the move is rest to rest, the robot may be moving) clear of the map until
          // it rests, and of the predicted boxes as long as holding on, longer if that meets
          // one. Blind to the prediction, it took robots back toward a person sweeping over
          // them (real, prediction 1 s: pairs 38, 42, 45, `no_plan`).
          if (!cfg.evade_predicted || exit_clears(to_exit, *exit, t)) {
            manoeuvre = std::move(to_exit);
            manoeuvre_since = t;
            evading = true;
            hold = *exit;
            ++res.evasions;
          }
        }
      }
    }
  }
  if (!res.reached && res.failure.empty()) res.failure = "not reached";
  if (!res.reached && !initial_why.empty() && res.initial_corridor_m == 0.0)
    res.failure += " (never planned: " + initial_why + ")";
  if (keep_track) res.pictures = pictures.Finish(scenario_.map, res.track, r);
  clear_all();
  return res;
}

}  // namespace dfsr::bench
