#include "dfsr/reports/navigation_record.hpp"

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "dfsr/geometry/types.hpp"
#include "dfsr/reports/results_db.hpp"

namespace dfsr::reports {

bool CausedByNavigation(const std::string& cause) {
  return cause != "obstacle_overtook_robot" && cause != "start_in_collision";
}

NavigationTrialRecord NavigationTrialFromJson(const std::string& line) {
  NavigationTrialRecord r;
  try {
    const nlohmann::json j = nlohmann::json::parse(line);
    const nlohmann::json& cell = j.at("cell");
    r.cell = cell.dump();
    r.cell_key = CellKeyOf(r.cell);
    if (j.contains("cell_key") && j.at("cell_key").get<std::string>() != r.cell_key)
      throw Error("cell_key is not the key of its cell");
    const nlohmann::json& c = j.at("context");
    r.context.commit = c.at("commit").get<std::string>();
    r.context.compiler = c.at("compiler").get<std::string>();
    r.context.flags = c.at("flags").get<std::string>();
    r.context.cpu = c.at("cpu").get<std::string>();
    r.context.threads = c.at("threads").get<int>();
    r.context.date = c.at("date").get<std::string>();
    r.context.host = c.at("host").get<std::string>();
    r.scenario = cell.at("scenario").get<std::string>();
    r.config = cell.at("config").get<std::string>();
    r.experiment = cell.at("experiment").get<std::string>();
    r.search = cell.at("search").get<std::string>();
    r.linear_solver = cell.at("linear_solver").get<std::string>();
    r.seed = cell.at("seed").get<long long>();
    r.prediction_s = cell.at("prediction").get<double>();
    r.warm_start = cell.at("warm_start").get<bool>();
    r.replan_trigger = cell.value("replan_trigger", std::string("corridor_changed"));
    r.tick_margin = cell.value("tick_margin", false);
    r.evade = cell.value("evade", false);
    r.evade_sweep = cell.value("evade_sweep", false);
    r.evade_predicted = cell.value("evade_predicted", false);
    r.index = j.at("index").get<int>();
    for (int a = 0; a < 3; ++a) {
      r.start[static_cast<std::size_t>(a)] = j.at("start").at(a).get<double>();
      r.goal[static_cast<std::size_t>(a)] = j.at("goal").at(a).get<double>();
    }
    r.reached = j.at("reached").get<bool>();
    r.success = j.at("success").get<bool>();
    r.collisions = j.at("collisions").get<long long>();
    r.static_collisions = j.at("static_collisions").get<long long>();
    r.obstacle_collisions = j.at("obstacle_collisions").get<long long>();
    r.time_s = j.at("time_s").get<double>();
    r.flown_m = j.at("flown_m").get<double>();
    r.shortest_m = j.at("shortest_m").is_null() ? std::numeric_limits<double>::quiet_NaN()
                                                : j.at("shortest_m").get<double>();
    r.initial_corridor_m = j.at("initial_corridor_m").get<double>();
    r.replans = j.at("replans").get<long long>();
    r.replan_failures = j.at("replan_failures").get<long long>();
    r.stops = j.at("stops").get<long long>();
    r.fallbacks = j.at("fallbacks").get<long long>();
    r.failure = j.at("failure").get<std::string>();
    const auto& u = j.at("update_ms");
    const auto& s = j.at("search_ms");
    const auto& t = j.at("trajectory_ms");
    if (u.size() != s.size() || u.size() != t.size())
      throw Error("update_ms, search_ms and trajectory_ms differ in length");
    const bool has_qp = j.contains("qp_iterations") && j.at("qp_iterations").size() == u.size() &&
                        j.contains("qp_attempts") && j.at("qp_attempts").size() == u.size();
    for (std::size_t i = 0; i < u.size(); ++i) {
      NavigationReplan p;
      p.update_ms = u.at(i).get<double>();
      p.search_ms = s.at(i).get<double>();
      p.trajectory_ms = t.at(i).get<double>();
      if (has_qp) {
        p.qp_iterations = j.at("qp_iterations").at(i).get<long long>();
        p.qp_attempts = j.at("qp_attempts").at(i).get<long long>();
      }
      r.replan_samples.push_back(p);
    }
    if (j.contains("pictures")) r.pictures = PicturesFromJson(j.at("pictures").dump());
    if (j.contains("collision_episodes"))
      for (const nlohmann::json& e : j.at("collision_episodes")) {
        NavigationCollision hit;
        hit.t = e.at("t").get<double>();
        hit.cause = e.at("cause").get<std::string>();
        hit.obstacle = e.at("obstacle").get<int>();
        for (int a = 0; a < 3; ++a) {
          hit.position[static_cast<std::size_t>(a)] = e.at("position").at(a).get<double>();
          hit.velocity[static_cast<std::size_t>(a)] = e.at("velocity").at(a).get<double>();
        }
        hit.since_tick_s = e.at("since_tick_s").get<double>();
        hit.since_replan_s = e.at("since_replan_s").is_null()
                                 ? std::numeric_limits<double>::quiet_NaN()
                                 : e.at("since_replan_s").get<double>();
        hit.closing_speed = e.at("closing_speed").get<double>();
        hit.obstacle_normal_speed = e.at("obstacle_normal_speed").get<double>();
        hit.robot_normal_speed = e.at("robot_normal_speed").get<double>();
        hit.in_roadmap_leaf = e.at("in_roadmap_leaf").get<bool>();
        hit.in_corridor = e.at("in_corridor").get<bool>();
        hit.holding = e.at("holding").get<bool>();
        hit.covered_at_tick = e.at("covered_at_tick").get<bool>();
        hit.unavoidable_from_s = e.contains("unavoidable_from_s")
                                     ? e.at("unavoidable_from_s").get<double>()
                                     : std::numeric_limits<double>::quiet_NaN();
        r.collision_episodes.push_back(hit);
      }
  } catch (const nlohmann::json::exception& e) {
    throw Error(std::string("navigation record: ") + e.what());
  } catch (const Error& e) {
    throw Error(std::string("navigation record: ") + e.what());
  }
  return r;
}

}  // namespace dfsr::reports
