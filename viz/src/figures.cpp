#include "dfsr/viz/figures.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

#include "dfsr/viz/mesh.hpp"

namespace dfsr::viz {
namespace {

Aabb PolytopeBounds(const Scene& scene) {
  Aabb b;
  for (const ScenePolytope& p : scene.polytopes)
    if (!p.geometry.empty()) b.Extend(p.geometry.aabb);
  return b;
}

Aabb VoxelBounds(const Scene& scene) {
  Aabb b;
  for (const Aabb& v : scene.voxels) b.Extend(v);
  return b;
}

/// The map's bounds if it has voxels, else the scene's.
Aabb FrameOf(const Scene& scene) {
  const Aabb v = VoxelBounds(scene);
  return v.IsEmpty() ? scene.Bounds() : v;
}

/// `inside`: only the faces turned away from the eye, so that the polytope shows as an open
/// box and what lies inside it (an obstacle) stays in view.
void DrawGeometry(Canvas& canvas, const PolytopeGeometry& g, Rgb colour, bool shade, bool outline,
                  bool inside = false) {
  auto vertex = [&g](int i) -> const Vec3& { return g.vertices[static_cast<std::size_t>(i)]; };
  for (const PolytopeFace& f : g.faces) {
    const auto loop = g.Loop(f);
    for (std::size_t k = 1; k + 1 < loop.size(); ++k) {
      const Vec3& a = vertex(loop[0]);
      const Vec3& b = vertex(loop[k]);
      const Vec3& c = vertex(loop[k + 1]);
      if (inside && (b - a).cross(c - a).dot(canvas.camera().forward()) < 0.0) continue;
      canvas.Triangle(a, b, c, colour, shade);
    }
  }
  if (!outline) return;
  const Rgb dark = Scaled(colour, 0.45);
  for (const PolytopeFace& f : g.faces) {
    const auto loop = g.Loop(f);
    for (std::size_t k = 0; k < loop.size(); ++k)
      canvas.Line(vertex(loop[k]), vertex(loop[(k + 1) % loop.size()]), dark);
  }
}

void DrawBox(Canvas& canvas, const std::array<Vec3, 8>& c, Rgb colour, bool shade) {
  canvas.Box(c, colour, shade);
}

/// The polytope cut to the slab |z - z0| <= h (empty if it misses it).
PolytopeGeometry Slab(const PolytopeGeometry& g, double z0, double h) {
  if (g.empty() || g.aabb.lo.z() > z0 + h || g.aabb.hi.z() < z0 - h) return {};
  PolytopeGeometry s = Clip(g, Halfspace{Vec3::UnitZ(), z0 + h}, -1);
  return Clip(s, Halfspace{-Vec3::UnitZ(), -(z0 - h)}, -2);
}

/// A height colour ramp (dark blue, teal, yellow) for the map figure.
Rgb HeightColour(double t) {
  t = std::clamp(t, 0.0, 1.0);
  const double stops[3][3] = {{40, 60, 140}, {40, 160, 140}, {240, 210, 60}};
  const int i = t < 0.5 ? 0 : 1;
  const double u = t < 0.5 ? 2 * t : 2 * t - 1;
  auto mix = [&](int k) {
    return static_cast<std::uint8_t>(
        std::lround(stops[i][k] + u * (stops[i + 1][k] - stops[i][k])));
  };
  return {mix(0), mix(1), mix(2)};
}

}  // namespace

const std::vector<std::string>& FigureNames() {
  static const std::vector<std::string> kNames = {"map", "slice", "roadmap", "graph",
                                                  "decomposition"};
  return kNames;
}

double SliceHeight(const Scene& scene, const FigureOptions& options) {
  if (std::isfinite(options.slice_z)) return options.slice_z;
  const Aabb b = PolytopeBounds(scene);
  if (b.IsEmpty()) throw Error("no polytopes to slice");
  return b.Center().z();
}

Image RenderMap(const Scene& scene, const FigureOptions& o) {
  if (scene.voxels.empty()) throw Error("the map figure needs the map's voxels");
  const Aabb b = VoxelBounds(scene);
  Canvas canvas(Camera::Fit(b, o.view, o.width, o.height), o.width, o.height);
  const double span = std::max(b.Size().z(), 1e-9);
  for (const Aabb& v : scene.voxels)
    DrawBox(canvas, CornersOf(v), HeightColour((v.Center().z() - b.lo.z()) / span), true);
  return canvas.image();
}

Image RenderSlice(const Scene& scene, const FigureOptions& o) {
  const double z = SliceHeight(scene, o);
  Aabb frame = FrameOf(scene);
  Canvas canvas(Camera::Fit(frame, View::TopDown(), o.width, o.height), o.width, o.height);
  for (const Aabb& v : scene.voxels)
    if (v.lo.z() <= z && z <= v.hi.z()) DrawBox(canvas, CornersOf(v), palette::kMap, false);
  for (const ScenePolytope& p : scene.polytopes) {
    if (p.state == PolytopeState::kDecomposed) continue;  // Its pieces show its free space.
    const PolytopeGeometry s = Slab(p.geometry, z, o.slice_half_thickness);
    if (!s.empty()) DrawGeometry(canvas, s, ColourOf(p.state), false, o.outlines);
  }
  return canvas.image();
}

Image RenderRoadmap(const Scene& scene, const FigureOptions& o) {
  const double z = SliceHeight(scene, o);
  Aabb frame = PolytopeBounds(scene);
  if (frame.IsEmpty()) throw Error("no polytopes to draw");
  frame.hi.z() = std::min(frame.hi.z(), z);
  const Aabb map = VoxelBounds(scene);
  if (!map.IsEmpty()) frame.Extend(Aabb{map.lo, Vec3(map.hi.x(), map.hi.y(), z)});
  Canvas canvas(Camera::Fit(frame, o.view, o.width, o.height), o.width, o.height);
  for (const Aabb& v : scene.voxels)
    if (v.Center().z() < z) DrawBox(canvas, CornersOf(v), palette::kMap, true);
  for (const ScenePolytope& p : scene.polytopes) {
    if (p.state == PolytopeState::kDecomposed || p.geometry.empty()) continue;
    const PolytopeGeometry g =
        p.geometry.aabb.hi.z() > z ? Clip(p.geometry, Halfspace{Vec3::UnitZ(), z}, -1) : p.geometry;
    if (!g.empty()) DrawGeometry(canvas, g, ColourOf(p.state), true, o.outlines);
  }
  for (const Obb& b : scene.obstacles) DrawBox(canvas, b.Corners(), palette::kObstacle, true);
  return canvas.image();
}

Image RenderGraph(const Scene& scene, const FigureOptions& o) {
  if (scene.graph.empty()) throw Error("the roadmap's graph has no edges to draw");
  const double z = SliceHeight(scene, o);
  Canvas canvas(Camera::Fit(FrameOf(scene), View::TopDown(), o.width, o.height), o.width, o.height);
  const Rgb light{215, 215, 215};
  for (const Aabb& v : scene.voxels)
    if (v.Center().z() < z) DrawBox(canvas, CornersOf(v), light, false);
  const int dot = std::max(1, o.width / 400);
  for (const GraphSegment& s : scene.graph) canvas.Line(s.a, s.b, palette::kGraph, dot);
  for (std::size_t i = 0; i + 1 < scene.graph.size(); i += 2) {
    canvas.Dot(scene.graph[i].a, palette::kComplete, 2 * dot);  // Room a.
    canvas.Dot(scene.graph[i].b, palette::kDecomposed, dot);    // The door.
    canvas.Dot(scene.graph[i + 1].b, palette::kComplete, 2 * dot);
  }
  return canvas.image();
}

Image RenderDecomposition(const Scene& before, const Scene& after, const FigureOptions& o) {
  if (before.polytopes.empty() || after.polytopes.empty())
    throw Error("the decomposition figure needs the hit polytope and its pieces");
  Aabb frame = before.Bounds();
  frame.Extend(after.Bounds());
  const int panel = o.width / 2;
  const Camera camera = Camera::Fit(frame, o.view, panel, o.height);
  auto draw = [&](const Scene& s, bool pieces) {
    Canvas canvas(camera, panel, o.height);
    // Polytopes seen from inside (their far faces), then the obstacle X-rayed over them: it
    // lies inside the polytope, and its pieces surround it.
    for (const ScenePolytope& p : s.polytopes)
      DrawGeometry(canvas, p.geometry, pieces ? ColourOf(p.state) : palette::kComplete, true,
                   o.outlines, true);
    canvas.ClearDepth();
    for (const Obb& b : s.obstacles) DrawBox(canvas, b.Corners(), palette::kObstacle, true);
    return canvas.image();
  };
  Image out(2 * panel, o.height, palette::kBackground);
  out.Paste(draw(before, false), 0, 0);
  out.Paste(draw(after, true), panel, 0);
  for (int y = 0; y < o.height; ++y) out.Set(panel, y, palette::kMap);  // The panels' border.
  return out;
}

}  // namespace dfsr::viz
