#include "dfsr/planning/nav_seams.hpp"

#include <mutex>
#include <sstream>

#include "best_first_search.hpp"
#include "dfsr/variants/registry_impl.hpp"
#include "sparse_solvers.hpp"

namespace dfsr::variants {
template class Registry<planning::PathSearch>;
template class Registry<planning::LinearSolver>;
}  // namespace dfsr::variants

namespace dfsr::planning {

using variants::ParamDecl;
using variants::ParamValues;

const std::array<NavSeamInfo, kNavSeamCount>& NavSeams() {
  static const std::array<NavSeamInfo, kNavSeamCount> table = {{
      {NavSeam::kSearch, "search", "path search",
       "search over the navigation graph's rooms and doors (astar, dijkstra)", "astar"},
      {NavSeam::kLinearSolver, "linear_solver", "QP linear solver",
       "SPD solver of the trajectory QP's ADMM steps (cholmod, eigen_ldlt)", "cholmod"},
  }};
  return table;
}

const NavSeamInfo& InfoOf(NavSeam s) { return NavSeams()[static_cast<std::size_t>(s)]; }

NavSeam NavSeamFromKey(std::string_view key) {
  std::string valid;
  for (const NavSeamInfo& i : NavSeams()) {
    if (key == i.key) return i.seam;
    valid += (valid.empty() ? "" : ", ") + std::string(i.key);
  }
  throw Error("unknown navigation seam '" + std::string(key) + "'; valid: " + valid);
}

variants::Registry<PathSearch>& PathSearches() {
  static variants::Registry<PathSearch> r(InfoOf(NavSeam::kSearch).key);
  return r;
}
variants::Registry<LinearSolver>& LinearSolvers() {
  static variants::Registry<LinearSolver> r(InfoOf(NavSeam::kLinearSolver).key);
  return r;
}

void RegisterNavigationVariants() {
  static std::once_flag once;
  std::call_once(once, [] {
    PathSearches().Register(
        {"astar",
         "A* with the Euclidean distance to the goal as heuristic (optimal)",
         {ParamDecl::Double("weight", 1.0, 0.0, 10.0,
                            "heuristic weight; 1 = A* (optimal), > 1 = weighted A* (faster, "
                            "up to `weight` times the optimum)")},
         [](const ParamValues& v) {
           return std::make_unique<BestFirstSearch>(v.GetDouble("weight"));
         }});
    PathSearches().Register(
        {"dijkstra",
         "Dijkstra's algorithm (no heuristic; the reference)",
         {},
         [](const ParamValues&) { return std::make_unique<BestFirstSearch>(0.0); }});
    LinearSolvers().Register(
        {"cholmod",
         "SuiteSparse CHOLMOD Cholesky (Eigen's CholmodSupport)",
         {ParamDecl::Choice("mode", "auto", {"auto", "simplicial", "supernodal"},
                            "CHOLMOD's factorisation: its own choice, simplicial or supernodal")},
         [](const ParamValues& v) { return MakeCholmodSolver(v.GetChoice("mode")); }});
    LinearSolvers().Register(
        {"eigen_ldlt", "Eigen's SimplicialLDLT (AMD ordering)", {}, [](const ParamValues&) {
           return MakeEigenLdltSolver();
         }});
  });
}

std::string CanonicalNavSpec(NavSeam s, const std::string& text) {
  RegisterNavigationVariants();
  switch (s) {
    case NavSeam::kSearch:
      return PathSearches().Canonical(text);
    case NavSeam::kLinearSolver:
      return LinearSolvers().Canonical(text);
  }
  throw Error("CanonicalNavSpec: no such seam");
}

std::string DescribeNavigationVariants() {
  RegisterNavigationVariants();
  std::ostringstream s;
  variants::AppendDescription(s, PathSearches());
  variants::AppendDescription(s, LinearSolvers());
  return s.str();
}

NavSpecs::NavSpecs() {
  for (const NavSeamInfo& i : NavSeams()) Set(i.seam, i.fallback);
}

NavSpecs& NavSpecs::Set(NavSeam s, const std::string& text) {
  specs_[static_cast<std::size_t>(s)] = CanonicalNavSpec(s, text);
  return *this;
}

std::map<std::string, std::string> NavSpecs::ToRecordMap() const {
  std::map<std::string, std::string> out;
  for (const NavSeamInfo& i : NavSeams()) out[i.key] = (*this)[i.seam];
  return out;
}

}  // namespace dfsr::planning
