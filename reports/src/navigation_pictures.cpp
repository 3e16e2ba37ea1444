#include "dfsr/reports/navigation_pictures.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>

#include "dfsr/geometry/polytope_geometry.hpp"
#include "dfsr/reports/table.hpp"
#include "dfsr/viz/corridor_figure.hpp"

namespace dfsr::reports {
namespace {

Vec3 V(const Point3& p) { return {p[0], p[1], p[2]}; }

Obb BoxOf(const SnapshotBox& b) {
  Obb o;
  o.center = V(b.center);
  o.half = V(b.half);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) o.rotation(i, j) = b.rotation[static_cast<std::size_t>(3 * i + j)];
  return o;
}

viz::CorridorPanel PanelOf(const NavigationTrialRecord& r, const NavigationSnapshot& s,
                           viz::Rgb colour, bool track_until_snapshot) {
  viz::CorridorPanel p;
  for (const auto& rows : s.corridor) {
    Polytope poly;
    for (const auto& row : rows) poly.AddRow(Vec3(row[0], row[1], row[2]), row[3]);
    p.corridor.push_back(ComputeGeometry(poly));
  }
  p.corridor_colour = colour;
  for (const Point3& q : s.trajectory) p.trajectory.push_back(V(q));
  for (const Point3& q : s.doors) p.doors.push_back(V(q));
  // The track is sampled at 10 Hz from t = 0.
  const std::size_t until =
      track_until_snapshot
          ? std::min(r.pictures.track.size(), static_cast<std::size_t>(s.time_s * 10.0 + 1e-6) + 1)
          : r.pictures.track.size();
  for (std::size_t i = 0; i < until; ++i) p.track.push_back(V(r.pictures.track[i]));
  p.start = V(r.start);
  p.goal = V(r.goal);
  p.robot = V(s.robot);
  for (const SnapshotBox& b : s.obstacles) p.obstacles.push_back(BoxOf(b));
  for (const SnapshotBox& b : s.inflated) p.inflated.push_back(BoxOf(b));
  return p;
}

std::string FileSafe(std::string s) {
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '-';
  return s;
}

/// The events of a trial to draw, with their snapshots (before, after) or (plan).
std::vector<std::vector<const NavigationSnapshot*>> EventsToDraw(const NavigationTrialRecord& r) {
  std::map<int, std::vector<const NavigationSnapshot*>> events;
  for (const NavigationSnapshot& s : r.pictures.snapshots) events[s.event].push_back(&s);
  for (auto& [e, snaps] : events)  // Before on the left.
    std::stable_sort(snaps.begin(), snaps.end(), [](const auto* a, const auto* b) {
      return a->role == "before" && b->role != "before";
    });
  std::vector<std::vector<const NavigationSnapshot*>> replans, out;
  for (const auto& [e, snaps] : events)
    if (snaps.size() == 2) replans.push_back(snaps);
  if (replans.empty()) {
    if (!events.empty()) out.push_back(events.begin()->second);  // The first plan alone.
    return out;
  }
  if (r.experiment == "blocked") return replans;
  for (const auto& ev : replans)
    if (ev.front()->reason == "last replan before a collision") return {ev};
  return {replans.front()};
}

std::string Caption(const NavigationTrialRecord& r,
                    const std::vector<const NavigationSnapshot*>& ev, bool stacked) {
  const NavigationSnapshot& last = *ev.back();
  std::string c = r.scenario + ", " +
                  (r.experiment == "blocked" ? std::string("blocked-path trial")
                                             : "random trial " + std::to_string(r.index)) +
                  " (" + r.search + ", " + r.linear_solver + ", prediction " +
                  FormatNumber("%g", r.prediction_s) + " s; " +
                  (r.success ? "success" : "FAILED: " + r.failure) + ", " +
                  std::to_string(r.collisions) + " collisions, " + std::to_string(r.replans) +
                  " replans): " + last.reason + " at t = " + FormatNumber("%.1f", last.time_s) +
                  " s. ";
  if (ev.size() == 2)
    c += std::string(stacked ? "Top" : "Left") +
         ": the plan before the replan (corridor blue) and the track flown until then; " +
         (stacked ? "bottom" : "right") +
         ": the replan's plan (corridor green) and the whole flown track. ";
  else
    c += "The plan (corridor blue) and the whole flown track. ";
  c += "Top-down (x-y): grey, the map's occupied voxels between z = " +
       FormatNumber("%.2f", r.pictures.map.z_lo) + " and " +
       FormatNumber("%.2f", r.pictures.map.z_hi) +
       " m (the heights flown, robot radius added); translucent, the corridor polytopes' "
       "shadows (overlaps darker); purple, the planned trajectory; orange, the door polyline; "
       "black line, the flown track; red, the obstacles' true boxes at that time, red outline "
       "the boxes placed in the roadmap (inflated by the robot radius); teal and pink dots, "
       "start and goal; black dot in white, the robot at that time.";
  return c;
}

}  // namespace

std::vector<NavigationPicture> WriteNavigationPictures(
    const std::vector<NavigationTrialRecord>& trials, const std::string& dir,
    const NavigationPictureOptions& options) {
  std::vector<NavigationPicture> out;
  // Random trials per cell: those with a collision first, then by index.
  std::map<std::string, std::vector<const NavigationTrialRecord*>> random;
  std::vector<const NavigationTrialRecord*> chosen;
  for (const NavigationTrialRecord& r : trials) {
    if (r.pictures.empty()) continue;
    if (r.experiment == "blocked")
      chosen.push_back(&r);
    else
      random[r.cell_key].push_back(&r);
  }
  for (auto& [key, list] : random) {
    std::stable_sort(list.begin(), list.end(), [](const auto* a, const auto* b) {
      return (a->collisions > 0) > (b->collisions > 0);
    });
    for (std::size_t i = 0; i < list.size() && static_cast<int>(i) < options.random_per_cell; ++i)
      chosen.push_back(list[i]);
  }
  if (chosen.empty()) return out;
  std::filesystem::create_directories(dir);
  viz::MapProjection map;
  viz::CorridorFigureOptions fo;
  fo.panel_width = options.panel_width;
  for (const NavigationTrialRecord* r : chosen) {
    const NavigationMapSlice& m = r->pictures.map;
    map = {m.x0, m.y0, m.resolution, m.nx, m.ny, m.occupied};
    for (const auto& ev : EventsToDraw(*r)) {
      std::vector<viz::CorridorPanel> panels;
      try {
        for (const NavigationSnapshot* s : ev)
          panels.push_back(
              PanelOf(*r, *s, s->role == "after" ? viz::palette::kPiece : viz::palette::kComplete,
                      ev.size() == 2 && s->role == "before"));
      } catch (const Error& e) {
        throw Error("navigation picture of " + r->scenario + " " + r->experiment + " trial " +
                    std::to_string(r->index) + " (cell " + r->cell_key + "): " + e.what());
      }
      const viz::Image image = viz::RenderCorridorPanels(panels, map, fo);
      NavigationPicture pic;
      pic.path =
          (std::filesystem::path(dir) /
           (FileSafe(r->scenario + "_" + r->experiment + "_" + std::to_string(r->index) + "_event" +
                     std::to_string(ev.front()->event) + "_" + r->cell_key.substr(0, 8)) +
            ".png"))
              .string();
      pic.caption = Caption(*r, ev, viz::LayoutCorridorPanels(panels, fo).stacked);
      pic.width = image.width;
      pic.height = image.height;
      viz::WritePng(pic.path, image);
      out.push_back(std::move(pic));
    }
  }
  return out;
}

}  // namespace dfsr::reports
