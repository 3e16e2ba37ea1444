// All CGAL includes of the kernel references live in this one translation unit (CGAL headers
// take long to compile).
#include "dfsr/variants/cgal_reference.hpp"

#include <CGAL/Convex_hull_3/dual/halfspace_intersection_3.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Gmpzf.h>
#include <CGAL/Polyhedron_3.h>
#include <CGAL/QP_functions.h>
#include <CGAL/QP_models.h>

#include <cmath>
#include <sstream>

namespace dfsr::cgal {

namespace {

using Kernel = CGAL::Exact_predicates_exact_constructions_kernel;
using Point = Kernel::Point_3;
using Plane = Kernel::Plane_3;
using Polyhedron = CGAL::Polyhedron_3<Kernel>;

// The polyhedron of p; rows n·x <= d are the negative sides of planes n·x - d = 0.
Polyhedron Build(const Polytope& p, const Vec3& interior) {
  if (p.MaxViolation(interior) >= 0.0) {
    std::ostringstream msg;
    msg << "cgal reference: interior point (" << interior.transpose()
        << ") is not strictly inside the polytope";
    throw Error(msg.str());
  }
  std::vector<Plane> planes;
  planes.reserve(p.size());
  for (const Halfspace& h : p.rows()) planes.emplace_back(h.n.x(), h.n.y(), h.n.z(), -h.d);
  Polyhedron poly;
  CGAL::halfspace_intersection_3(planes.begin(), planes.end(), poly,
                                 Point(interior.x(), interior.y(), interior.z()));
  return poly;
}

}  // namespace

std::vector<Vec3> CgalVertices(const Polytope& p, const Vec3& interior_point) {
  const Polyhedron poly = Build(p, interior_point);
  std::vector<Vec3> out;
  out.reserve(poly.size_of_vertices());
  for (auto v = poly.vertices_begin(); v != poly.vertices_end(); ++v) {
    const Point& q = v->point();
    out.emplace_back(CGAL::to_double(q.x()), CGAL::to_double(q.y()), CGAL::to_double(q.z()));
  }
  return out;
}

double CgalVolume(const Polytope& p, const Vec3& interior_point) {
  const Polyhedron poly = Build(p, interior_point);
  // Fan of tetrahedra from the interior point over every facet (facets are convex polygons).
  const Point o(interior_point.x(), interior_point.y(), interior_point.z());
  Kernel::FT six_volume = 0;
  for (auto f = poly.facets_begin(); f != poly.facets_end(); ++f) {
    auto h = f->facet_begin();
    const Point& a = h->vertex()->point();
    ++h;
    for (; std::next(h) != f->facet_begin(); ++h) {
      const Point& b = h->vertex()->point();
      const Point& c = std::next(h)->vertex()->point();
      six_volume += CGAL::determinant(a - o, b - o, c - o);
    }
  }
  return std::abs(CGAL::to_double(six_volume)) / 6.0;
}

CgalLpResult CgalLpMinimum(int dim, const LpVec& c, std::span<const LpRow> rows, double bound) {
  if (dim < 1 || dim > kLpMaxDim) throw Error("CgalLpMinimum: dimension must be in 1..4");
  // All rows A x <= b; variables free unless bounded.
  using Program = CGAL::Quadratic_program<double>;
  const bool boxed = std::isfinite(bound);
  Program lp(CGAL::SMALLER, boxed, -bound, boxed, bound);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (int j = 0; j < dim; ++j) {
      if (rows[i].a[j] != 0.0) lp.set_a(j, static_cast<int>(i), rows[i].a[j]);
    }
    lp.set_b(static_cast<int>(i), rows[i].b);
  }
  for (int j = 0; j < dim; ++j) lp.set_c(j, c[j]);
  // Make sure every variable exists even if no row uses it.
  if (rows.empty()) {
    for (int j = 0; j < dim; ++j) lp.set_a(j, 0, 0.0);
    lp.set_b(0, 0.0);
  }
  const CGAL::Quadratic_program_solution<CGAL::Gmpzf> s =
      CGAL::solve_linear_program(lp, CGAL::Gmpzf());
  CgalLpResult res;
  if (s.is_infeasible()) return res;
  if (s.is_unbounded()) {
    res.status = LpStatus::kUnbounded;
    return res;
  }
  res.status = LpStatus::kOptimal;
  res.value = CGAL::to_double(s.objective_value());
  int j = 0;
  for (auto it = s.variable_values_begin(); it != s.variable_values_end() && j < dim; ++it, ++j) {
    res.x[j] = CGAL::to_double(*it);
  }
  return res;
}

}  // namespace dfsr::cgal
