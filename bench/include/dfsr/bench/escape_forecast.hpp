// Judging an escape by the tracked robot (NavigationConfig::evade_predicted): the robot
// lags its reference, so an escape is forecast by flying the simulation's tracker from the
// robot's measured state along the escape's reference, against the map and the boxes as the
// robot predicts them (constant velocity from their last observation); the forecasts then
// choose the escape.
#pragma once

#include <functional>
#include <vector>

#include "dfsr/bench/tracker.hpp"
#include "dfsr/geometry/obb.hpp"
#include "dfsr/geometry/types.hpp"
#include "dfsr/planning/bezier.hpp"

namespace dfsr::bench {

/// A manoeuvre's reference state at time t (s): `m` flown from `since`, then at rest at
/// `rest` (a stop's brake, an evasion: the flight and its forecasts read it alike).
void ManoeuvreStateAt(const planning::PiecewiseBezier& m, double since, const Vec3& rest, double t,
                      Vec3& pr, Vec3& vr, Vec3& ar);

/// What the forecast of the tracked robot flying one escape gives (the predictive evasion,
/// NavigationConfig::evade_predicted).
struct EscapeForecast {
  /// Simulation steps before the tracked robot first meets a predicted box or the map (the
  /// horizon's steps if it meets none within it).
  int clear_steps = 0;
  /// The tracked robot meets the map nowhere until it rests at the escape's end.
  bool map_clear = false;
  /// At the first predicted contact with a box: the box's speed along the contact normal
  /// minus the robot's (m/s, > 0: closing); 0 if none; infinity if the map came first
  /// within the horizon (a static hit is always the robot's).
  double closing_speed = 0.0;
  /// |direction · the threatening box's direction of motion| (0 for a standing box); the
  /// caller's (ForecastTracked leaves it 0).
  double along = 0.0;
  int box = -1;  ///< The box met first (an index of the boxes forecast against; -1: none).
};

/// A box as the robot predicts it: its last observed pose, moving on at constant velocity
/// from time `seen`.
struct PredictedBox {
  Obb pose;
  Vec3 velocity = Vec3::Zero();
  double seen = 0.0;
  Obb At(double t) const;
};

/// The tracked robot from its measured state (p, v) at t0 along `reference`, `steps` steps
/// of the tracker (TrackForward): clear until the first step whose position hits the map
/// (`hits_map`) or comes within `radius` of a box (box contacts looked for within
/// `horizon_steps` only: beyond, constant velocity is a guess), the map checked at every step.
/// Its closing speed uses the contact normal and the box's point velocity as the collision
/// classifier does (ContactKinematics).
EscapeForecast ForecastTracked(const Tracker& tracker, const Vec3& p, const Vec3& v, double t0,
                               int steps, int horizon_steps, const ReferenceAt& reference,
                               const std::function<bool(const Vec3& x)>& hits_map,
                               const std::vector<PredictedBox>& boxes, double radius);

/// The escape to fly (an index of `escapes`), or -1 to go on with the current reference
/// (forecast as `current`). Escapes that meet the map are never flown. If some stay clear
/// for all `full_steps`: among them the one moving least along the box. Otherwise contact is
/// predicted every way: among the current reference and the escapes within `tie_steps` of the
/// longest clear of them all, the least closing speed at the contact (fleeing lessens an
/// impact it cannot avoid; a current reference that meets the map closes at infinity), the
/// current reference on a tie, then the longest clear, then the first.
int ChooseEscape(const std::vector<EscapeForecast>& escapes, const EscapeForecast& current,
                 int full_steps, int tie_steps);

}  // namespace dfsr::bench
