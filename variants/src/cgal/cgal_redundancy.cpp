// All CGAL includes of the "cgal" redundancy check live in this one translation unit.
#include "dfsr/variants/cgal_redundancy.hpp"

#include <CGAL/Gmpzf.h>
#include <CGAL/QP_functions.h>
#include <CGAL/QP_models.h>

namespace dfsr::variants {

bool CgalRedundancy::DoContains(const Piece& a, const Piece& b) const {
  using Exact = CGAL::Gmpzf;  // Exact sums and products of doubles; the solver keeps quotients.
  // a's rows n·x <= d with free variables; only the objective changes between the solves.
  CGAL::Quadratic_program<double> lp(CGAL::SMALLER, false, 0.0, false, 0.0);
  for (std::size_t i = 0; i < a.poly.size(); ++i) {
    const Halfspace& h = a.poly.row(i);
    for (int j = 0; j < 3; ++j) lp.set_a(j, static_cast<int>(i), h.n[j]);
    lp.set_b(static_cast<int>(i), h.d);
  }
  for (const Halfspace& h : b.poly.rows()) {
    for (int j = 0; j < 3; ++j) lp.set_c(j, -h.n[j]);  // min -n·x = -(max n·x); negation is exact.
    const CGAL::Quadratic_program_solution<Exact> s = CGAL::solve_linear_program(lp, Exact());
    if (s.is_infeasible()) return true;  // a is exactly empty: contained in anything.
    if (s.is_unbounded()) return false;  // An unbounded a is in no bounded b.
    // max n·x <= d + tol  <=>  min(-n·x) >= -(d + tol).
    const CGAL::Quotient<Exact> bound(-(Exact(h.d) + Exact(tolerance())));
    if (s.objective_value() < bound) return false;
  }
  return true;
}

}  // namespace dfsr::variants
