#include "dfsr/bench/escape_forecast.hpp"

#include <algorithm>
#include <limits>

#include "dfsr/bench/collision_cause.hpp"
#include "dfsr/bench/navigation.hpp"

namespace dfsr::bench {

void ManoeuvreStateAt(const planning::PiecewiseBezier& m, double since, const Vec3& rest, double t,
                      Vec3& pr, Vec3& vr, Vec3& ar) {
  const double tau = t - since;
  if (tau < m.duration()) {
    pr = m.Evaluate(tau);
    vr = m.Evaluate(tau, 1);
    ar = m.Evaluate(tau, 2);
  } else {
    pr = rest;
    vr = ar = Vec3::Zero();
  }
}

Obb PredictedBox::At(double t) const {
  Obb box = pose;
  box.center += velocity * (t - seen);
  return box;
}

EscapeForecast ForecastTracked(const Tracker& tracker, const Vec3& p, const Vec3& v, double t0,
                               int steps, int horizon_steps, const ReferenceAt& reference,
                               const std::function<bool(const Vec3& x)>& hits_map,
                               const std::vector<PredictedBox>& boxes, double radius) {
  EscapeForecast f;
  f.clear_steps = horizon_steps;
  f.map_clear = true;
  TrackForward(tracker, p, v, t0, steps, reference,
               [&](int j, double at, const Vec3& x, const Vec3& u) {
                 if (hits_map(x)) {
                   f.map_clear = false;
                   if (f.box < 0 && j <= horizon_steps) {
                     f.clear_steps = j - 1;
                     f.closing_speed = std::numeric_limits<double>::infinity();
                   }
                   return false;
                 }
                 if (f.box >= 0 || j > horizon_steps) return true;
                 for (std::size_t i = 0; i < boxes.size(); ++i) {
                   const Obb box = boxes[i].At(at);
                   if (DistanceToBox(box, x) >= radius) continue;
                   f.box = static_cast<int>(i);
                   f.clear_steps = j - 1;
                   Vec3 n, w;
                   ContactKinematics(boxes[i].At(at - tracker.dt), box, tracker.dt, x, n, w);
                   f.closing_speed = w.dot(n) - u.dot(n);
                   break;
                 }
                 return true;
               });
  return f;
}

int ChooseEscape(const std::vector<EscapeForecast>& escapes, const EscapeForecast& current,
                 int full_steps, int tie_steps) {
  auto clear = [&](const EscapeForecast& f) { return std::min(f.clear_steps, full_steps); };
  int best = -1;
  // Clear for the whole horizon: the least along the box.
  for (std::size_t i = 0; i < escapes.size(); ++i) {
    const EscapeForecast& f = escapes[i];
    if (!f.map_clear || clear(f) < full_steps) continue;
    if (best < 0 || f.along < escapes[static_cast<std::size_t>(best)].along)
      best = static_cast<int>(i);
  }
  if (best >= 0 || clear(current) >= full_steps) return best;
  // Contact predicted every way.
  int longest = clear(current);
  for (const EscapeForecast& f : escapes)
    if (f.map_clear) longest = std::max(longest, clear(f));
  const int window = longest - tie_steps;
  const EscapeForecast* chosen = clear(current) >= window ? &current : nullptr;
  for (std::size_t i = 0; i < escapes.size(); ++i) {
    const EscapeForecast& f = escapes[i];
    if (!f.map_clear || clear(f) < window) continue;
    if (chosen && !(f.closing_speed < chosen->closing_speed ||
                    (chosen != &current && f.closing_speed == chosen->closing_speed &&
                     clear(f) > clear(*chosen))))
      continue;
    chosen = &f;
    best = static_cast<int>(i);
  }
  return best;
}

}  // namespace dfsr::bench
