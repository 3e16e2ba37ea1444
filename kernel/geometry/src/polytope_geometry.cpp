// H -> V by clipping: a convex polyhedron kept as face polygons (flat index buffer) is cut by
// one row after another. See polytope_geometry.hpp for the contract.
#include "dfsr/geometry/polytope_geometry.hpp"

#include "dfsr/geometry/pooled_capacity.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

namespace dfsr {

namespace {

struct FaceRef {
  int row;  // Polytope row, or -1 - k for face k of the start box.
  int off;  // First vertex in Shape::idx.
  int cnt;  // Vertex count (>= 3).
  // The face's plane (the row itself), used to place new vertices exactly. Not a copy (the
  // clip copies every face it keeps): a row of the caller's polytope or cuts, or one of
  // Shape::own_planes of the shape a chain of clips started from; valid for the call that
  // made the shape, and read only by a clip within it.
  const Halfspace* plane;
};

// The working polyhedron: vertices and CCW (seen from outside) face loops.
struct Shape {
  std::vector<Vec3> verts;
  std::vector<FaceRef> faces;
  std::vector<int> idx;
  /// Planes the shape's faces point to that are no caller's rows (the start box's, planes
  /// fitted through loops). Set with the shape (MakeBox, ToShape), then left alone: a clip
  /// into this shape keeps them for the faces that still point here.
  std::vector<Halfspace> own_planes;
  /// Every vertex is on some face loop: Finish keeps them all, in order, without renumbering.
  bool all_used = false;
  /// The loops lie one after another from idx[0] and fill it (as Clip and MakeBox lay them).
  bool packed = false;
  /// An upper bound on the distance between two vertices of any clip of this shape (its own
  /// vertices and the crossings placed on its edges), or 0 if unknown; see Clipper::KeepFace.
  double extent = 0.0;
  /// What a clip of this shape reads as its vertices and loops: `verts` and `idx` (View), or
  /// a public geometry's own arrays (ToShape), read where they are rather than copied.
  const Vec3* in_verts = nullptr;
  std::size_t n_verts = 0;
  /// The box of in_verts[0, n_verts) (ToShape): its centre, half size and the largest
  /// |coordinate| per axis; `has_box` false if not known.
  bool has_box = false;
  Vec3 box_center = Vec3::Zero(), box_half = Vec3::Zero(), box_far = Vec3::Zero();
  const int* in_idx = nullptr;
  std::size_t n_idx = 0;

  void View() { ViewOf(verts, idx); }
  void ViewOf(const std::vector<Vec3>& v, const std::vector<int>& loops) {
    in_verts = v.data();
    n_verts = v.size();
    in_idx = loops.data();
    n_idx = loops.size();
  }

  void Clear() {
    verts.clear();
    faces.clear();
    idx.clear();
    own_planes.clear();
    all_used = false;
    packed = false;
    extent = 0.0;
    has_box = false;
    View();
  }
};

// to = from as one block of bytes: Vec3 is three doubles and a vector's elements are
// contiguous, but Eigen's copy constructor makes std::vector copy them one by one.
void CopyVertices(const std::vector<Vec3>& from, std::vector<Vec3>& to) {
  static_assert(sizeof(Vec3) == 3 * sizeof(double));
  to.resize(from.size());  // Vec3's default constructor writes nothing.
  if (!from.empty())
    std::memcpy(to.data()->data(), from.data()->data(), from.size() * sizeof(Vec3));
}

// Box [lo, hi] with face k (ordered +x,-x,+y,-y,+z,-z as Polytope::FromAabb) on row row0 + k*step.
// Vertex i takes hi along axis a when bit a of i is set.
void MakeBox(const Vec3& lo, const Vec3& hi, int row0, int step, Shape& s) {
  static constexpr int kLoops[6][4] = {{1, 3, 7, 5}, {0, 4, 6, 2}, {2, 6, 7, 3},
                                       {0, 1, 5, 4}, {4, 5, 7, 6}, {0, 2, 3, 1}};
  s.Clear();
  for (int i = 0; i < 8; ++i) {
    s.verts.emplace_back((i & 1) != 0 ? hi.x() : lo.x(), (i & 2) != 0 ? hi.y() : lo.y(),
                         (i & 4) != 0 ? hi.z() : lo.z());
  }
  s.own_planes.resize(6);  // Sized before the faces point into it.
  for (int k = 0; k < 6; ++k) {
    const int axis = k / 2;
    Halfspace& plane = s.own_planes[static_cast<std::size_t>(k)];
    plane = k % 2 == 0 ? Halfspace{Vec3::Unit(axis), hi[axis]}
                       : Halfspace{-Vec3::Unit(axis), -lo[axis]};
    s.faces.push_back({row0 + k * step, static_cast<int>(s.idx.size()), 4, &plane});
    s.idx.insert(s.idx.end(), kLoops[k], kLoops[k] + 4);
  }
  s.all_used = true;
  s.packed = true;
  s.View();
}

// Twice the area of a loop (the length of its Newell vector, taken about the first vertex so
// that far-away coordinates add no rounding) and its diameter bound max |v - v0|.
double TwiceArea(const std::vector<Vec3>& verts, const int* loop, int cnt, double* diameter) {
  const Vec3& o = verts[static_cast<std::size_t>(loop[0])];
  Vec3 nw = Vec3::Zero();
  double diam2 = 0.0;
  Vec3 p = verts[static_cast<std::size_t>(loop[1])] - o;
  for (int t = 2; t < cnt; ++t) {
    const Vec3 q = verts[static_cast<std::size_t>(loop[t])] - o;
    nw += p.cross(q);
    diam2 = std::max(diam2, q.squaredNorm());
    p = q;
  }
  *diameter =
      std::sqrt(std::max(diam2, (verts[static_cast<std::size_t>(loop[1])] - o).squaredNorm()));
  return nw.norm();
}

// Newell normal of a loop (unit).
Vec3 LoopNormal(const std::vector<Vec3>& verts, const int* loop, int cnt) {
  const Vec3& o = verts[static_cast<std::size_t>(loop[0])];
  Vec3 nw = Vec3::Zero();
  for (int t = 1; t + 1 < cnt; ++t) {
    nw += (verts[static_cast<std::size_t>(loop[t])] - o)
              .cross(verts[static_cast<std::size_t>(loop[t + 1])] - o);
  }
  return nw.normalized();
}

// Monotone in the angle of (x, y) over (-pi, pi], without atan2.
double PseudoAngle(double x, double y) {
  const double s = std::abs(x) + std::abs(y);
  if (s == 0.0) return 0.0;
  const double p = 1.0 - x / s;  // 0 .. 2 as the angle goes 0 .. pi.
  return y < 0.0 ? -p : p;
}

// The common point of three planes, if they are far from degenerate (|det| of the unit
// normals >= 1e-6); used instead of interpolation along a (possibly 1e4 m long) edge, whose
// rounding error would grow with the start box.
bool ThreePlanePoint(const Halfspace& a, const Halfspace& b, const Halfspace& c, Vec3* x) {
  const Vec3 bc = b.n.cross(c.n);
  const double det = a.n.dot(bc);
  if (!(std::abs(det) >= 1e-6)) return false;
  *x = (a.d * bc + b.d * c.n.cross(a.n) + c.d * a.n.cross(b.n)) / det;
  return true;
}

class Clipper {
 public:
  enum class Result { kUnchanged, kClipped, kEmpty };

  Clipper() = default;  // Call Use before Clip.
  explicit Clipper(const GeometryOptions& options) : opt_(&options) {}
  void Use(const GeometryOptions& options) { opt_ = &options; }

  // Clip's verdict when in's box settles it (every vertex beyond h, or none), else kClipped:
  // the same verdict as the distance pass, without it (most cuts that leave a piece empty).
  // Over the box n·x - d spans mid ± half, which bounds every vertex's n·v - d; the rounding
  // of the box's centre and half size, of mid and half, and of each vertex's distance is
  // below ~20 ulp of 1 + |d| + |n|·far, which the margin exceeds some 200-fold.
  Result SettledByBox(const Shape& in, const Halfspace& h) const {
    if (!in.has_box || opt_->always_distance_pass) return Result::kClipped;
    const double tol = opt_->plane_tol;
    const Vec3 an = h.n.cwiseAbs();
    const double mid = h.n.dot(in.box_center) - h.d;  // n·x - d over the box: mid ± half.
    const double half = an.dot(in.box_half);
    const double margin = 1e-12 * (1.0 + std::abs(h.d) + an.dot(in.box_far));
    if (mid + half + margin < tol) return Result::kUnchanged;  // No vertex beyond.
    if (mid - half - margin > tol) return Result::kEmpty;      // Every vertex beyond.
    return Result::kClipped;
  }

  // Clips `in` by h into `out` (untouched unless kClipped).
  Result Clip(const Shape& in, const Halfspace& h, int row, Shape& out) {
    const double tol = opt_->plane_tol;
    const std::size_t nv = in.n_verts;
    dist_.resize(nv);
    side_.resize(nv);
    // Raw pointers and sizes taken once: the writes below (through `out`) could otherwise
    // alias `in`'s vector headers, and the compiler reloads them per element.
    const Vec3* const iv = in.in_verts;
    const Halfspace plane = h;  // A local: the stores to side[] (chars) may alias h.
    double* const dist = dist_.data();
    signed char* const side = side_.data();
    int n_out = 0, n_in = 0;
    for (std::size_t v = 0; v < nv; ++v) {
      const double s = plane.n.dot(iv[v]) - plane.d;
      dist[v] = s;
      // -1 inside, 0 on the plane (within tol), +1 beyond: the loop below tests these.
      const signed char sv = s > tol ? 1 : (s < -tol ? -1 : 0);
      side[v] = sv;
      n_out += sv > 0 ? 1 : 0;
      n_in += sv < 0 ? 1 : 0;
    }
    if (n_out == 0) return Result::kUnchanged;
    if (n_in == 0) return Result::kEmpty;

    // `out`'s arrays are resized, not cleared: every entry read below is written first, and
    // a resize that does not grow writes nothing.
    out.all_used = false;
    out.packed = false;
    out.extent = 0.0;
    cut_.clear();
    cross_.clear();
    remap_.resize(nv);
    cross_head_.resize(nv);
    int* const remap = remap_.data();
    // The output's vertices: the kept ones, then at most one crossing per loop entry (an
    // edge is two entries), written through a pointer into a buffer sized once, trimmed after.
    out.verts.resize(nv + in.n_idx);
    out_verts_ = out.verts.data();
    n_out_verts_ = 0;
    for (std::size_t v = 0; v < nv; ++v) {
      if (side[v] > 0) {
        remap[v] = -1;
        cross_head_[v] = -1;  // No crossing found on this beyond vertex's edges yet.
        continue;
      }
      remap[v] = n_out_verts_;
      if (side[v] == 0) cut_.push_back(n_out_verts_);
      out_verts_[n_out_verts_++] = iv[v];
    }

    // Sutherland-Hodgman on every face, into raw loops (crossings not yet merged). An edge
    // emits at most its first vertex and a crossing, so the loops fit in twice the input's;
    // they are written through a pointer and the buffer trimmed after. The faces and their
    // touched flags likewise (one slot per input face, and one for the cut face).
    const std::size_t nf = in.faces.size();
    out.idx.resize(2 * in.n_idx);
    out.faces.resize(nf + 1);
    touched_.resize(nf);
    int* const base = out.idx.data();
    int* w = base;
    const FaceRef* const in_faces = in.faces.data();
    const int* const in_idx = in.in_idx;
    FaceRef* const out_faces = out.faces.data();
    char* const touched_of = touched_.data();
    for (std::size_t fi = 0; fi < nf; ++fi) {
      const FaceRef& f = in_faces[fi];
      int* const start = w;
      const int* const loop = in_idx + f.off;
      const int cnt = f.cnt;
      int touched = 0;
      int last = -1;  // The loop's last vertex: a vertex is not emitted twice in a row.
      auto emit = [&](int v) {
        if (v == last) return;
        *w++ = v;
        last = v;
      };
      // Edge (p, q): p if not beyond, then the crossing if the edge crosses. The side of q
      // is carried to the next edge; the closing edge (last, first) is taken after the loop.
      auto edge = [&](int p, int sp, int q, int sq) {
        if (sp <= 0) emit(remap[p]);
        touched |= sp >= 0 ? 1 : 0;
        if (sp * sq < 0) emit(Crossing(in, p, q, static_cast<int>(fi)));
      };
      int p = loop[0];
      int sp = side[p];
      for (int t = 1; t < cnt; ++t) {
        const int q = loop[t];
        const int sq = side[q];
        edge(p, sp, q, sq);
        p = q;
        sp = sq;
      }
      edge(p, sp, loop[0], side[loop[0]]);
      out_faces[fi] = {f.row, static_cast<int>(start - base), static_cast<int>(w - start), f.plane};
      touched_of[fi] = static_cast<char>(touched);
    }
    out.idx.resize(static_cast<std::size_t>(w - base));
    out.verts.resize(static_cast<std::size_t>(n_out_verts_));
    const bool merged = PlaceAndMergeCrossings(in, h, out);
    // The first-triangle bound of KeepFace, for loops that are convex and planar to rounding:
    // not after a merge (a vertex moved by up to merge_tol) and not without the extent.
    double sure_width = 0.0;
    if (!merged && in.extent > 0.0 && !opt_->always_twice_area)
      sure_width = kSureFactor * 2.0 * opt_->merge_tol * in.extent;
    sure_area2_ = sure_width * sure_width;

    // Compact the loops in place through the merge map, dropping degenerate faces. Without a
    // merge every loop is already free of repeats (each vertex and each crossing is emitted
    // once per face), so it only moves down. A face keeps its slot's plane and row; only its
    // loop's place and length change, and it moves down only after a face was dropped.
    int* const idx = out.idx.data();
    int write = 0;
    std::size_t kept = 0;
    bool lost_vertices = false;  // A face with vertices was dropped.
    for (std::size_t k = 0; k < nf; ++k) {
      const int off = out_faces[k].off;
      const int cnt = out_faces[k].cnt;
      const int start = write;
      if (!merged) {
        if (off != write) std::copy_n(idx + off, cnt, idx + write);
        write += cnt;
      } else {
        for (int t = 0; t < cnt; ++t) {
          const int v = alias_[static_cast<std::size_t>(idx[off + t])];
          if (write > start && idx[write - 1] == v) continue;
          idx[write++] = v;
        }
        if (write - start >= 2 && idx[write - 1] == idx[start]) --write;
      }
      if (KeepFace(out, start, write - start, touched_of[k] != 0)) {
        if (kept != k) out_faces[kept] = out_faces[k];
        out_faces[kept].off = start;
        out_faces[kept].cnt = write - start;
        ++kept;
      } else {
        lost_vertices = lost_vertices || write > start;
        write = start;
      }
    }
    out.faces.resize(kept);
    out.idx.resize(static_cast<std::size_t>(write));

    MakeCutFace(out, h, row);
    // Every kept vertex of `in` is on a face it kept, and every unmerged crossing on the face
    // that found it: all are used unless a face was dropped or a crossing merged.
    out.all_used = in.all_used && !merged && !lost_vertices && !opt_->always_renumber;
    out.packed = true;  // Compacted from idx[0] above, the cut face's loop appended.
    out.View();         // A further clip (ComputeGeometry's chain) reads out's own arrays.
    if (out.faces.size() < 4) return Result::kEmpty;
    return Result::kClipped;
  }

 private:
  struct Cross {
    int a, b;    // Edge endpoints in `in`, a < b.
    int v;       // Vertex in `out`.
    int f1, f2;  // The edge's faces in `in` (f2 = -1 until the second face is seen).
    int next;    // The previous crossing on an edge of the same beyond vertex, or -1.
  };

  // The vertex where edge (p, q) of face `face` crosses the plane, shared by both faces of the
  // edge. Placed by interpolation here; PlaceAndMergeCrossings refines it. Looked up among
  // the crossings on the edges of the edge's beyond vertex (a handful), numbered in the order
  // first found.
  int Crossing(const Shape& in, int p, int q, int face) {
    const int a = std::min(p, q), b = std::max(p, q);
    // Interpolate from the inside endpoint, so the result does not depend on the direction.
    const int i = dist_[static_cast<std::size_t>(a)] < 0.0 ? a : b;
    const int o = i == a ? b : a;
    int& head = cross_head_[static_cast<std::size_t>(o)];
    for (int c = head; c >= 0; c = cross_[static_cast<std::size_t>(c)].next) {
      Cross& x = cross_[static_cast<std::size_t>(c)];
      if (x.a == a && x.b == b) {
        x.f2 = face;
        return x.v;
      }
    }
    const double si = dist_[static_cast<std::size_t>(i)];
    const double so = dist_[static_cast<std::size_t>(o)];
    const Vec3& vi = in.in_verts[i];
    const int v = n_out_verts_++;
    out_verts_[v] = vi + (si / (si - so)) * (in.in_verts[o] - vi);
    cross_.push_back({a, b, v, face, -1, head});
    head = static_cast<int>(cross_.size()) - 1;
    return v;
  }

  // Puts every crossing on the common point of its two face planes and the clip plane (when
  // well conditioned and consistent with the interpolation), then merges crossings within
  // merge_tol of an on-plane vertex or of an earlier crossing. cut_ ends as the distinct
  // on-plane vertices; alias_ maps every out vertex to its representative (made only when a
  // crossing is merged). True if any crossing was merged.
  bool PlaceAndMergeCrossings(const Shape& in, const Halfspace& h, Shape& out) {
    bool merged = false;
    const double merge2 = opt_->merge_tol * opt_->merge_tol;
    Vec3* const ov = out.verts.data();
    for (const Cross& c : cross_) {
      Vec3& pt = ov[c.v];
      Vec3 exact;
      if (c.f2 >= 0 &&
          ThreePlanePoint(*in.faces[static_cast<std::size_t>(c.f1)].plane,
                          *in.faces[static_cast<std::size_t>(c.f2)].plane, h, &exact) &&
          (exact - pt).squaredNorm() <= 1e-12 * (1.0 + pt.squaredNorm())) {
        pt = exact;
      }
      int rep = c.v;
      for (int k : cut_) {
        if ((ov[k] - pt).squaredNorm() <= merge2) {
          rep = k;
          break;
        }
      }
      if (rep == c.v) {
        cut_.push_back(c.v);
        continue;
      }
      // The merge map is read only after a merge: made (the identity) at the first one.
      if (!merged) {
        alias_.resize(out.verts.size());
        for (std::size_t v = 0; v < alias_.size(); ++v) alias_[v] = static_cast<int>(v);
        merged = true;
      }
      alias_[static_cast<std::size_t>(c.v)] = rep;
    }
    return merged;
  }

  // A face needs 3 vertices and (when the clip touched it) a width above merge_tol: area
  // above merge_tol times its diameter.
  //
  // Most faces are far wider, and one cross product settles them with the same verdict: for
  // a convex planar loop the Newell vector that TwiceArea measures is the sum of its fan's
  // triangles from the first vertex, all pointing one way, so it is at least as long as the
  // first, (v1 - v0) x (v2 - v0); and the diameter TwiceArea takes is at most the extent of
  // the clipped shape. A first triangle kSureFactor times above the bound for that extent
  // passes. The loops are convex and planar only to within rounding and the on-plane
  // tolerance (~1e-10 m a vertex, without merges), which moves the Newell vector by some
  // 1e-10 m times the extent a vertex: far inside the factor.
  bool KeepFace(const Shape& out, int start, int cnt, bool check_area) const {
    if (cnt < 3) return false;
    if (!check_area) return true;
    if (sure_area2_ > 0.0) {
      const int* loop = out.idx.data() + start;
      const Vec3& o = out.verts[static_cast<std::size_t>(loop[0])];
      const Vec3 first = (out.verts[static_cast<std::size_t>(loop[1])] - o)
                             .cross(out.verts[static_cast<std::size_t>(loop[2])] - o);
      if (first.squaredNorm() > sure_area2_) return true;
    }
    double diameter = 0.0;
    const double twice_area = TwiceArea(out.verts, out.idx.data() + start, cnt, &diameter);
    return twice_area > 2.0 * opt_->merge_tol * diameter;
  }

  // The new face on the clip plane: the on-plane points, ordered CCW around h.n.
  void MakeCutFace(Shape& out, const Halfspace& h, int row) {
    if (cut_.size() < 3) return;
    Vec3 mid = Vec3::Zero();
    for (int c : cut_) mid += out.verts[static_cast<std::size_t>(c)];
    mid /= static_cast<double>(cut_.size());
    const Vec3 u = h.n.unitOrthogonal();
    const Vec3 w = h.n.cross(u);  // u x w = n: increasing angle is CCW seen from outside.
    sort_.clear();
    for (int c : cut_) {
      const Vec3 r = out.verts[static_cast<std::size_t>(c)] - mid;
      sort_.emplace_back(PseudoAngle(r.dot(u), r.dot(w)), c);
    }
    // Insertion sort: the cut has a handful of points.
    for (std::size_t i = 1; i < sort_.size(); ++i) {
      const auto key = sort_[i];
      std::size_t j = i;
      for (; j > 0 && sort_[j - 1].first > key.first; --j) sort_[j] = sort_[j - 1];
      sort_[j] = key;
    }
    const int start = static_cast<int>(out.idx.size());
    for (const auto& [angle, c] : sort_) out.idx.push_back(c);
    if (KeepFace(out, start, static_cast<int>(sort_.size()), true)) {
      out.faces.push_back({row, start, static_cast<int>(sort_.size()), &h});
    } else {
      out.idx.resize(static_cast<std::size_t>(start));
    }
  }

  // How far above the area bound a first triangle must be to settle a face without TwiceArea.
  static constexpr double kSureFactor = 1e4;

  const GeometryOptions* opt_ = nullptr;
  double sure_area2_ = 0.0;  // The squared first-triangle bound of this clip, 0 = none.
  std::vector<double> dist_;
  std::vector<signed char> side_;
  std::vector<int> remap_;
  std::vector<int> cut_;
  std::vector<int> alias_;
  std::vector<char> touched_;
  std::vector<Cross> cross_;
  std::vector<int> cross_head_;  // Per beyond vertex of `in`: its latest crossing, or -1.
  Vec3* out_verts_ = nullptr;    // The output's vertex buffer during a clip, and its fill.
  int n_out_verts_ = 0;
  std::vector<std::pair<double, int>> sort_;
};

// Storage of geometries given back (RecycleGeometryStorage), for Finish's results: a piece
// kept by a decomposition is written into the arrays of one its roadmap released.
struct StoragePool {
  static constexpr std::size_t kMaxEntries = 4096;  // A bound on the memory held.
  std::vector<PolytopeGeometry> entries;
};
thread_local StoragePool storage_pool;

// An empty geometry with the arrays of the pool's latest entry, if there is one: the most
// recently given back, the likeliest still in cache. Returned by value and inlined, so the
// compiler knows the arrays it swaps with are null (nothing to free in the entry popped).
inline PolytopeGeometry PooledGeometry() {
  PolytopeGeometry g;
  if (storage_pool.entries.empty()) return g;
  PolytopeGeometry& spare = storage_pool.entries.back();  // Emptied by RecycleGeometryStorage.
  g.vertices.swap(spare.vertices);
  g.faces.swap(spare.faces);
  g.loops.swap(spare.loops);
  storage_pool.entries.pop_back();
  return g;
}

// g, copied into pooled storage (a clip that leaves its input unchanged).
PolytopeGeometry PooledCopy(const PolytopeGeometry& g) {
  PolytopeGeometry c = PooledGeometry();
  ReservePooled(c.vertices, g.vertices.size());
  ReservePooled(c.faces, g.faces.size());
  ReservePooled(c.loops, g.loops.size());
  c = g;  // Copy assignment: each array into the storage it has.
  return c;
}

// Builds the public geometry from a shape: drops vertices no face uses, then AABB, volume and
// centroid (tetrahedron fan from the vertex mean). Lower-dimensional results become empty.
PolytopeGeometry Finish(const Shape& s, const GeometryOptions& options) {
  if (s.faces.size() < 4) return {};
  PolytopeGeometry g = PooledGeometry();
  const std::size_t nf = s.faces.size();
  const FaceRef* const faces = s.faces.data();
  bool packed = s.packed;  // Else: do the loops lie one after another from idx[0]?
  std::size_t loop_size = s.idx.size();
  if (!packed) {
    loop_size = 0;
    packed = true;
    for (std::size_t k = 0; k < nf; ++k) {
      packed = packed && static_cast<std::size_t>(faces[k].off) == loop_size;
      loop_size += static_cast<std::size_t>(faces[k].cnt);
    }
    packed = packed && loop_size == s.idx.size();
  }
  // Pooled capacities: the arrays go back to the pool and hold the next pieces too.
  ReservePooled(g.faces, nf);
  ReservePooled(g.vertices, s.verts.size());
  ReservePooled(g.loops, loop_size);
  g.faces.resize(nf);
  if (s.all_used && packed) {  // Nothing to drop or renumber: the shape's own arrays.
    CopyVertices(s.verts, g.vertices);
    g.loops = s.idx;
    PolytopeFace* const out_faces = g.faces.data();
    for (std::size_t k = 0; k < nf; ++k) out_faces[k] = {faces[k].row, faces[k].off, faces[k].cnt};
  } else {
    thread_local std::vector<int> remap;
    remap.assign(s.verts.size(), -1);
    for (const FaceRef& f : s.faces) {
      for (int t = 0; t < f.cnt; ++t) {
        int& r = remap[static_cast<std::size_t>(s.idx[static_cast<std::size_t>(f.off + t)])];
        if (r == -1) r = -2;  // Used; numbered below, in vertex order.
      }
    }
    for (std::size_t v = 0; v < s.verts.size(); ++v) {
      if (remap[v] == -2) {
        remap[v] = static_cast<int>(g.vertices.size());
        g.vertices.push_back(s.verts[v]);
      }
    }
    g.loops.resize(loop_size);
    int first = 0;
    for (std::size_t k = 0; k < s.faces.size(); ++k) {
      const FaceRef& f = s.faces[k];
      g.faces[k] = {f.row, first, f.cnt};
      int* loop = g.loops.data() + first;
      for (int t = 0; t < f.cnt; ++t)
        loop[t] = remap[static_cast<std::size_t>(s.idx[static_cast<std::size_t>(f.off + t)])];
      first += f.cnt;
    }
  }
  // The box in locals, stored once: stores into g (the returned object) stayed in the loop.
  Vec3 p = Vec3::Zero();
  Vec3 lo = g.aabb.lo, hi = g.aabb.hi;
  for (const Vec3& v : g.vertices) {
    p += v;
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  g.aabb.lo = lo;
  g.aabb.hi = hi;
  p /= static_cast<double>(g.vertices.size());
  // The vertices about p, once (the fan below took each difference once per triangle).
  thread_local std::vector<Vec3> rel;
  rel.resize(g.vertices.size());
  {  // Through local pointers: a store into rel could alias its own (thread_local) vector.
    const Vec3* const from = g.vertices.data();
    Vec3* const to = rel.data();
    const std::size_t nv = g.vertices.size();
    for (std::size_t v = 0; v < nv; ++v) to[v] = from[v] - p;
  }

  // The fan of every face from its first vertex: volume and moment, and (on demand) area.
  auto fan = [&](auto&& triangle) {
    for (const PolytopeFace& face : g.faces) {
      const int* loop = g.loops.data() + face.first;
      const Vec3& a = rel[static_cast<std::size_t>(loop[0])];
      for (int t = 1; t + 1 < face.count; ++t)
        triangle(a, rel[static_cast<std::size_t>(loop[t])],
                 rel[static_cast<std::size_t>(loop[t + 1])]);
    }
  };
  double volume = 0.0;
  Vec3 moment = Vec3::Zero();
  fan([&](const Vec3& a, const Vec3& b, const Vec3& c) {
    const double v6 = a.dot(b.cross(c));
    volume += v6;
    moment += v6 * (a + b + c);
  });
  volume /= 6.0;
  // A slab thinner than merge_tol / 2 (volume ~ thickness * area / 2) is flat: empty. The
  // surface of a convex solid is at most that of its AABB, so a volume above twice the bound
  // for the AABB's surface passes without the area (the same verdict: the area's rounding is
  // far below the factor 2).
  const Vec3 e = g.aabb.hi - g.aabb.lo;
  const double box_surface = 2.0 * (e.x() * e.y() + e.y() * e.z() + e.z() * e.x());
  if (!(volume > 0.5 * options.merge_tol * box_surface)) {
    double area = 0.0;
    fan([&](const Vec3& a, const Vec3& b, const Vec3& c) { area += (b - a).cross(c - a).norm(); });
    area *= 0.5;
    if (!(volume > 0.25 * options.merge_tol * area)) {
      RecycleGeometryStorage(std::move(g));
      return {};
    }
  }
  g.volume = volume;
  g.centroid = p + moment / (24.0 * volume);
  // One square root: sqrt is correctly rounded and monotone, so the root of the largest
  // square is the largest root, bit for bit.
  double radius2 = 0.0;
  for (const Vec3& v : g.vertices) radius2 = std::max(radius2, (v - g.centroid).squaredNorm());
  g.radius = std::sqrt(radius2);
  return g;
}

// The clip needs each face's plane: a public geometry only has loops, so take the plane
// through the loop's mean along its Newell normal.
// With `rows`, face f's plane is rows[f.row].
void ToShape(const PolytopeGeometry& g, std::span<const Halfspace> rows, Shape& s) {
  s.Clear();
  s.ViewOf(g.vertices, g.loops);  // The clip reads g's arrays: no copy into s.
  if (rows.empty()) s.own_planes.resize(g.faces.size());  // Sized before faces point into it.
  for (std::size_t k = 0; k < g.faces.size(); ++k) {
    const PolytopeFace& f = g.faces[k];
    if (!rows.empty()) {
      if (f.row < 0 || static_cast<std::size_t>(f.row) >= rows.size())
        throw Error("Clip: a face's row is not among the given rows");
      s.faces.push_back({f.row, f.first, f.count, &rows[static_cast<std::size_t>(f.row)]});
      continue;
    }
    const Vec3 n = LoopNormal(g.vertices, g.loops.data() + f.first, f.count);
    Vec3 mid = Vec3::Zero();
    for (int v : g.Loop(f)) mid += g.vertices[static_cast<std::size_t>(v)];
    mid /= static_cast<double>(f.count);
    s.own_planes[k] = {n, n.dot(mid)};
    s.faces.push_back({f.row, f.first, f.count, &s.own_planes[k]});
  }
  // Every clip of the shape lies in its vertices' box, but for the crossings: placed on an
  // edge (within rounding) or moved by at most 1e-6 (1 + |x|) onto the three planes' common
  // point. The box of the vertices themselves, not g.aabb: a caller's geometry may not match.
  Aabb box;
  for (const Vec3& v : g.vertices) box.Extend(v);
  const Vec3 far = box.lo.cwiseAbs().cwiseMax(box.hi.cwiseAbs());
  s.extent = (box.hi - box.lo).norm() + 8e-6 * (1.0 + far.norm());
  s.has_box = !box.IsEmpty();
  s.box_center = 0.5 * (box.lo + box.hi);
  s.box_half = 0.5 * (box.hi - box.lo);
  s.box_far = far;
  // A geometry from Finish uses every vertex, but one given to Clip need not.
  thread_local std::vector<char> used;
  used.assign(g.vertices.size(), 0);
  char* const mark = used.data();  // Locals: a char store may alias anything else.
  const int* const idx = g.loops.data();
  for (const FaceRef& f : s.faces) {
    const int* const loop = idx + f.off;
    const int cnt = f.cnt;
    for (int t = 0; t < cnt; ++t) mark[loop[t]] = 1;
  }
  // memchr, not std::find: the library's scans a block at a time (the same answer).
  s.all_used = std::memchr(used.data(), 0, used.size()) == nullptr;
}

}  // namespace

PolytopeGeometry ComputeGeometry(const Polytope& p, const GeometryOptions& options) {
  Shape a, b;
  a.verts.reserve(64);
  a.faces.reserve(32);
  a.idx.reserve(256);
  b.verts.reserve(64);
  b.faces.reserve(32);
  b.idx.reserve(256);
  const double s = options.start_half_size;
  MakeBox(Vec3::Constant(-s), Vec3::Constant(s), -1, -1, a);

  Clipper clipper(options);
  Shape* cur = &a;
  Shape* next = &b;
  for (std::size_t i = 0; i < p.size(); ++i) {
    switch (clipper.Clip(*cur, p.row(i), static_cast<int>(i), *next)) {
      case Clipper::Result::kUnchanged:
        break;
      case Clipper::Result::kClipped:
        std::swap(cur, next);
        break;
      case Clipper::Result::kEmpty:
        return {};
    }
  }
  PolytopeGeometry g = Finish(*cur, options);
  for (const PolytopeFace& f : g.faces) {
    if (f.row < 0) {
      std::ostringstream msg;
      msg << "ComputeGeometry: unbounded polytope (" << p.size()
          << " rows; a face of the start box |x|_inf <= " << s << " m survives)";
      throw Error(msg.str());
    }
  }
  return g;
}

Polytope RemoveRedundantRows(const Polytope& p, const GeometryOptions& options) {
  const PolytopeGeometry g = ComputeGeometry(p, options);
  if (g.empty()) return p;  // Keep an empty polytope empty (no rows would mean all of R^3).
  std::vector<int> keep;
  keep.reserve(g.faces.size());
  for (const PolytopeFace& f : g.faces) keep.push_back(f.row);
  std::sort(keep.begin(), keep.end());
  return p.Subset(keep);
}

PolytopeGeometry Clip(const PolytopeGeometry& g, const Halfspace& h, int row_index,
                      const GeometryOptions& options) {
  return Clip(g, {}, h, row_index, options);
}

namespace {

// Per-thread buffers: decompositions clip thousands of pieces a second, and fresh shapes and
// clipper buffers made a quarter of their time allocation.
struct ClipScratch {
  Shape in, out;
  Clipper clipper;
};

// Clips the shape in scratch.in (the geometry g) by h.
PolytopeGeometry ClipShape(const PolytopeGeometry& g, ClipScratch& scratch, const Halfspace& h,
                           int row_index, const GeometryOptions& options) {
  Clipper::Result r = scratch.clipper.SettledByBox(scratch.in, h);
  if (r == Clipper::Result::kClipped)
    r = scratch.clipper.Clip(scratch.in, h, row_index, scratch.out);
  switch (r) {
    case Clipper::Result::kUnchanged:
      return PooledCopy(g);
    case Clipper::Result::kEmpty:
      return {};
    case Clipper::Result::kClipped:
      break;
  }
  return Finish(scratch.out, options);
}

}  // namespace

PolytopeGeometry Clip(const PolytopeGeometry& g, std::span<const Halfspace> rows,
                      const Halfspace& h, int row_index, const GeometryOptions& options) {
  if (g.empty()) return g;
  thread_local ClipScratch scratch;
  scratch.clipper.Use(options);
  ToShape(g, rows, scratch.in);
  return ClipShape(g, scratch, h, row_index, options);
}

void ClipEach(const PolytopeGeometry& g, std::span<const Halfspace> rows,
              std::span<const Halfspace> cuts, int row_index, std::vector<PolytopeGeometry>& out,
              const GeometryOptions& options) {
  out.clear();
  if (g.empty()) {
    out.resize(cuts.size());
    return;
  }
  thread_local ClipScratch scratch;
  scratch.clipper.Use(options);
  ToShape(g, rows, scratch.in);  // Once for all the cuts: the clip leaves its input as it was.
  out.reserve(cuts.size());
  for (const Halfspace& h : cuts) out.push_back(ClipShape(g, scratch, h, row_index, options));
}

void RecycleGeometryStorage(PolytopeGeometry&& g) {
  if (g.vertices.capacity() == 0 || storage_pool.entries.size() >= StoragePool::kMaxEntries) return;
  g.vertices.clear();
  g.faces.clear();
  g.loops.clear();
  storage_pool.entries.push_back(std::move(g));
}

PolytopeGeometry BoxGeometry(const Aabb& box) {
  if (!(box.lo.array() < box.hi.array()).all()) return {};
  Shape s;
  MakeBox(box.lo, box.hi, 0, 1, s);
  return Finish(s, GeometryOptions{});
}

}  // namespace dfsr
