#include "dfsr/variants/rtree_stabbing.hpp"

#include <iterator>
#include <string>
#include <utility>

#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <boost/iterator/function_output_iterator.hpp>

namespace dfsr::variants {

namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;

using BgPoint = bg::model::point<double, 3, bg::cs::cartesian>;
using BgBox = bg::model::box<BgPoint>;
using BgValue = std::pair<BgBox, int>;

struct RtreeStabbing::Tree {
  using Rtree = bgi::rtree<BgValue, bgi::dynamic_rstar>;
  Tree(std::vector<BgValue> values, int max_elements)
      : rtree(values, bgi::dynamic_rstar(static_cast<std::size_t>(max_elements))) {}
  Rtree rtree;
};

namespace {

BgPoint ToBoost(const Vec3& p) { return {p.x(), p.y(), p.z()}; }
BgBox ToBoost(const Aabb& b) { return {ToBoost(b.lo), ToBoost(b.hi)}; }

}  // namespace

RtreeStabbing::RtreeStabbing(int max_elements) : max_elements_(max_elements) {
  if (max_elements_ < 4) throw Error("rtree: max_elements must be at least 4");
}

RtreeStabbing::~RtreeStabbing() = default;

void RtreeStabbing::DoBuild(std::span<const Aabb> boxes) {
  boxes_.assign(boxes.begin(), boxes.end());
  std::vector<BgValue> values;
  values.reserve(boxes_.size());
  for (std::size_t i = 0; i < boxes_.size(); ++i)
    values.emplace_back(ToBoost(boxes_[i]), static_cast<int>(i));
  tree_ = std::make_unique<Tree>(std::move(values), max_elements_);  // Packing constructor.
}

void RtreeStabbing::DoQueryPoint(const Vec3& p, std::vector<int>& out) const {
  if (!tree_) return;
  tree_->rtree.query(bgi::intersects(ToBoost(p)),
                     boost::make_function_output_iterator([&](const BgValue& v) {
                       if (boxes_[v.second].Contains(p)) out.push_back(v.second);
                     }));
}

void RtreeStabbing::DoQueryBox(const Aabb& q, std::vector<int>& out) const {
  if (!tree_) return;
  tree_->rtree.query(bgi::intersects(ToBoost(q)),
                     boost::make_function_output_iterator([&](const BgValue& v) {
                       if (boxes_[v.second].Overlaps(q)) out.push_back(v.second);
                     }));
}

}  // namespace dfsr::variants
