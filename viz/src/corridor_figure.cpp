#include "dfsr/viz/corridor_figure.hpp"

#include <algorithm>
#include <cmath>

#include "dfsr/viz/mesh.hpp"

namespace dfsr::viz {
namespace {

/// The convex hull of the points' x-y (Andrew's monotone chain), counter-clockwise, at height z.
std::vector<Vec3> ShadowOf(const std::vector<Vec3>& points, double z) {
  std::vector<Vec3> p = points;
  std::sort(p.begin(), p.end(), [](const Vec3& a, const Vec3& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (p.size() < 3) return {};
  auto cross = [](const Vec3& o, const Vec3& a, const Vec3& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Vec3> hull(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, lower = k + 1; i > 0; --i) {
    while (k >= lower && cross(hull[k - 2], hull[k - 1], p[i - 1]) <= 0) --k;
    hull[k++] = p[i - 1];
  }
  hull.resize(k - 1);
  for (Vec3& v : hull) v.z() = z;
  return hull;
}

void Polyline(Canvas& canvas, const std::vector<Vec3>& points, Rgb colour, int width) {
  for (std::size_t i = 0; i + 1 < points.size(); ++i)
    canvas.Line(points[i], points[i + 1], colour, width);
  canvas.ClearDepth();  // What comes next draws over it.
}

void BoxOutline(Canvas& canvas, const Obb& box, Rgb colour, int width) {
  const std::array<Vec3, 8> c = box.Corners();
  for (const auto& e : BoxEdges())
    canvas.Line(c[static_cast<std::size_t>(e[0])], c[static_cast<std::size_t>(e[1])], colour,
                width);
}

}  // namespace

Aabb CorridorFrame(const std::vector<CorridorPanel>& panels, const CorridorFigureOptions& o) {
  Aabb b;
  for (const CorridorPanel& p : panels) {
    for (const PolytopeGeometry& g : p.corridor)
      if (!g.empty()) b.Extend(g.aabb);
    for (const auto* line : {&p.trajectory, &p.doors, &p.track})
      for (const Vec3& v : *line) b.Extend(v);
    for (const Vec3& v : {p.start, p.goal, p.robot}) b.Extend(v);
    for (const Obb& box : p.inflated) b.Extend(box.Bounds());
    for (const Obb& box : p.obstacles) b.Extend(box.Bounds());
  }
  if (b.IsEmpty()) throw Error("a corridor figure needs something to show");
  b.lo -= Vec3(o.margin_m, o.margin_m, 0.0);
  b.hi += Vec3(o.margin_m, o.margin_m, 0.0);
  return b;
}

CorridorLayout LayoutCorridorPanels(const std::vector<CorridorPanel>& panels,
                                    const CorridorFigureOptions& o) {
  const Aabb frame = CorridorFrame(panels, o);
  const Vec3 size = frame.Size();
  CorridorLayout l;
  const int n = static_cast<int>(panels.size());
  l.stacked = n > 1 && size.x() > o.stack_aspect * size.y();
  l.width = l.stacked ? n * o.panel_width + 2 * (n - 1) : o.panel_width;
  l.height = std::clamp(static_cast<int>(std::lround(l.width * size.y() / size.x())), o.min_height,
                        o.max_height);
  l.camera = Camera::Fit(frame, View::TopDown(), l.width, l.height, 0.01);
  return l;
}

Image RenderCorridorPanels(const std::vector<CorridorPanel>& panels, const MapProjection& map,
                           const CorridorFigureOptions& o) {
  if (panels.empty()) throw Error("a corridor figure needs at least one panel");
  const CorridorLayout layout = LayoutCorridorPanels(panels, o);
  const Camera& camera = layout.camera;
  const int w = layout.width, h = layout.height;
  const std::size_t n = panels.size();
  const Aabb frame = CorridorFrame(panels, o);
  const double top = frame.hi.z() + 1.0;  // Everything is drawn flat at this height.
  auto flat = [top](Vec3 v) {
    v.z() = top;
    return v;
  };
  auto flatten = [&](const std::vector<Vec3>& line) {
    std::vector<Vec3> out;
    for (const Vec3& v : line) out.push_back(flat(v));
    return out;
  };
  const int dot = std::max(2, w / 150);
  Image out(layout.X(n - 1) + w, layout.Y(n - 1) + h, palette::kMap);  // Grey between.
  for (std::size_t pi = 0; pi < panels.size(); ++pi) {
    const CorridorPanel& p = panels[pi];
    Canvas canvas(camera, w, h);
    // The map's occupied cells (unshaded, so the grey is exact), those inside the frame.
    const int i0 =
        std::max(0, static_cast<int>(std::floor((frame.lo.x() - map.x0) / map.resolution)));
    const int i1 =
        std::min(map.nx - 1, static_cast<int>(std::ceil((frame.hi.x() - map.x0) / map.resolution)));
    const int j0 =
        std::max(0, static_cast<int>(std::floor((frame.lo.y() - map.y0) / map.resolution)));
    const int j1 =
        std::min(map.ny - 1, static_cast<int>(std::ceil((frame.hi.y() - map.y0) / map.resolution)));
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        if (!map.occupied[static_cast<std::size_t>(j) * static_cast<std::size_t>(map.nx) +
                          static_cast<std::size_t>(i)])
          continue;
        const Vec3 a(map.x0 + i * map.resolution, map.y0 + j * map.resolution, top - 0.5);
        const Vec3 b = a + Vec3(map.resolution, 0, 0),
                   c = a + Vec3(map.resolution, map.resolution, 0),
                   d = a + Vec3(0, map.resolution, 0);
        canvas.Triangle(a, b, c, palette::kMap, false);
        canvas.Triangle(a, c, d, palette::kMap, false);
      }
    canvas.ClearDepth();
    // The corridor: each polytope's shadow, translucent (overlaps darken), then its outline.
    std::vector<std::vector<Vec3>> shadows;
    for (const PolytopeGeometry& g : p.corridor) shadows.push_back(ShadowOf(g.vertices, top));
    for (const auto& s : shadows) canvas.Translucent(s, p.corridor_colour, o.corridor_alpha);
    const Rgb edge = Scaled(p.corridor_colour, 0.6);
    for (const auto& s : shadows)
      for (std::size_t k = 0; k < s.size(); ++k) canvas.Line(s[k], s[(k + 1) % s.size()], edge, 1);
    canvas.ClearDepth();
    // Obstacles: as placed (inflated) outlined, the true box filled.
    for (const Obb& b : p.inflated) {
      Obb f = b;
      f.center.z() = top;
      BoxOutline(canvas, f, palette::kObstacle, 2);
    }
    for (const Obb& b : p.obstacles) {
      Obb f = b;
      f.center.z() = top;
      canvas.Box(f.Corners(), palette::kObstacle, false);
    }
    canvas.ClearDepth();
    Polyline(canvas, flatten(p.doors), palette::kDoor, 2);
    for (const Vec3& v : p.doors) canvas.Dot(flat(v), palette::kDoor, dot / 2 + 1);
    canvas.ClearDepth();
    Polyline(canvas, flatten(p.track), palette::kTrack, 2);
    Polyline(canvas, flatten(p.trajectory), palette::kTrajectory, 3);
    canvas.Dot(flat(p.start), palette::kStart, dot + 1);
    canvas.Dot(flat(p.goal), palette::kGoal, dot + 1);
    canvas.ClearDepth();
    canvas.Dot(flat(p.robot), palette::kBackground, dot + 1);
    canvas.ClearDepth();
    canvas.Dot(flat(p.robot), palette::kTrack, dot - 1);
    out.Paste(canvas.image(), layout.X(pi), layout.Y(pi));
  }
  return out;
}

}  // namespace dfsr::viz
