#include "dfsr/variants/embree_stabbing.hpp"

#include <cmath>
#include <limits>
#include <mutex>

#include <embree3/rtcore.h>

namespace dfsr::variants {

/// One device per index (no global state); errors are collected by the device's error
/// callback and thrown as dfsr::Error at the boundary of the call that caused them.
struct EmbreeStabbing::Embree {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::mutex mutex;
  std::string message;

  Embree() {
    device = rtcNewDevice(nullptr);
    if (!device)
      throw Error("embree_bvh: rtcNewDevice failed: " + ErrorName(rtcGetDeviceError(nullptr)));
    rtcSetDeviceErrorFunction(device, &OnError, this);
  }
  ~Embree() {
    if (scene) rtcReleaseScene(scene);
    rtcReleaseDevice(device);
  }
  Embree(const Embree&) = delete;
  Embree& operator=(const Embree&) = delete;

  static void OnError(void* self, RTCError code, const char* str) {
    auto* e = static_cast<Embree*>(self);
    const std::lock_guard<std::mutex> lock(e->mutex);
    if (e->message.empty()) e->message = ErrorName(code) + (str ? std::string(": ") + str : "");
  }
  static std::string ErrorName(RTCError code) {
    switch (code) {
      case RTC_ERROR_NONE:
        return "no error";
      case RTC_ERROR_INVALID_ARGUMENT:
        return "invalid argument";
      case RTC_ERROR_INVALID_OPERATION:
        return "invalid operation";
      case RTC_ERROR_OUT_OF_MEMORY:
        return "out of memory";
      case RTC_ERROR_UNSUPPORTED_CPU:
        return "unsupported CPU";
      case RTC_ERROR_CANCELLED:
        return "cancelled";
      default:
        return "unknown error";
    }
  }
  /// Throws if Embree reported an error since the last check.
  void Check(const char* what) {
    const RTCError code = rtcGetDeviceError(device);
    const std::lock_guard<std::mutex> lock(mutex);
    if (code == RTC_ERROR_NONE && message.empty()) return;
    const std::string text = message.empty() ? ErrorName(code) : message;
    message.clear();
    throw Error(std::string("embree_bvh: ") + what + ": " + text);
  }
};

namespace {

float PadDown(double v) {
  const double padded =
      v - (EmbreeStabbing::kRelativePad * std::abs(v) + EmbreeStabbing::kAbsolutePad);
  return std::nextafter(static_cast<float>(padded), -std::numeric_limits<float>::infinity());
}
float PadUp(double v) {
  const double padded =
      v + (EmbreeStabbing::kRelativePad * std::abs(v) + EmbreeStabbing::kAbsolutePad);
  return std::nextafter(static_cast<float>(padded), std::numeric_limits<float>::infinity());
}

void Bounds(const RTCBoundsFunctionArguments* args) {
  const auto& boxes = *static_cast<const std::vector<Aabb>*>(args->geometryUserPtr);
  const Aabb& b = boxes[args->primID];
  RTCBounds* o = args->bounds_o;
  o->lower_x = PadDown(b.lo.x());
  o->lower_y = PadDown(b.lo.y());
  o->lower_z = PadDown(b.lo.z());
  o->upper_x = PadUp(b.hi.x());
  o->upper_y = PadUp(b.hi.y());
  o->upper_z = PadUp(b.hi.z());
}

/// Per-query state: the exact test to apply to each candidate primitive.
template <class Shape>
struct Visit {
  const std::vector<Aabb>* boxes;
  const Shape* shape;
  std::vector<int>* out;
};

bool Hit(const Aabb& b, const Vec3& p) { return b.Contains(p); }
bool Hit(const Aabb& b, const Aabb& q) { return b.Overlaps(q); }

template <class Shape>
bool OnCandidate(RTCPointQueryFunctionArguments* args) {
  auto* v = static_cast<Visit<Shape>*>(args->userPtr);
  if (Hit((*v->boxes)[args->primID], *v->shape)) v->out->push_back(static_cast<int>(args->primID));
  return false;  // The query radius is unchanged.
}

template <class Shape>
void Query(RTCScene scene, const std::vector<Aabb>& boxes, const Vec3& centre, double radius,
           const Shape& shape, std::vector<int>& out) {
  RTCPointQuery query;
  query.x = static_cast<float>(centre.x());
  query.y = static_cast<float>(centre.y());
  query.z = static_cast<float>(centre.z());
  query.time = 0.0f;
  query.radius = static_cast<float>(radius);
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  Visit<Shape> visit{&boxes, &shape, &out};
  rtcPointQuery(scene, &query, &context, &OnCandidate<Shape>, &visit);
}

}  // namespace

EmbreeStabbing::EmbreeStabbing(Quality quality) : quality_(quality) {}

EmbreeStabbing::~EmbreeStabbing() = default;

EmbreeStabbing::Quality EmbreeStabbing::ParseQuality(const std::string& name) {
  if (name == "low") return Quality::kLow;
  if (name == "medium") return Quality::kMedium;
  if (name == "high") return Quality::kHigh;
  throw Error("embree_bvh: quality must be low, medium or high, not '" + name + "'");
}

void EmbreeStabbing::DoBuild(std::span<const Aabb> boxes) {
  boxes_.assign(boxes.begin(), boxes.end());
  if (!embree_) embree_ = std::make_unique<Embree>();
  Embree& e = *embree_;
  if (e.scene) {
    rtcReleaseScene(e.scene);
    e.scene = nullptr;
  }
  if (boxes_.empty()) return;
  const RTCBuildQuality quality = quality_ == Quality::kLow      ? RTC_BUILD_QUALITY_LOW
                                  : quality_ == Quality::kMedium ? RTC_BUILD_QUALITY_MEDIUM
                                                                 : RTC_BUILD_QUALITY_HIGH;
  RTCScene scene = rtcNewScene(e.device);
  e.Check("rtcNewScene");
  e.scene = scene;  // Released by ~Embree even if a later call throws.
  rtcSetSceneBuildQuality(scene, quality);
  RTCGeometry geometry = rtcNewGeometry(e.device, RTC_GEOMETRY_TYPE_USER);
  e.Check("rtcNewGeometry");
  rtcSetGeometryBuildQuality(geometry, quality);
  rtcSetGeometryUserPrimitiveCount(geometry, static_cast<unsigned int>(boxes_.size()));
  rtcSetGeometryUserData(geometry, &boxes_);
  rtcSetGeometryBoundsFunction(geometry, &Bounds, &boxes_);
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(scene, geometry);
  rtcReleaseGeometry(geometry);  // The scene holds it now.
  e.Check("building the geometry");
  rtcCommitScene(scene);
  e.Check("rtcCommitScene");
}

void EmbreeStabbing::DoQueryPoint(const Vec3& p, std::vector<int>& out) const {
  if (!embree_ || !embree_->scene) return;
  Query(embree_->scene, boxes_, p, 0.0, p, out);
  embree_->Check("rtcPointQuery");
}

void EmbreeStabbing::DoQueryBox(const Aabb& q, std::vector<int>& out) const {
  if (!embree_ || !embree_->scene) return;
  // The sphere through q's corners contains q; pad it like the bounds for float rounding.
  const Vec3 c = q.Center();
  const double r = 0.5 * q.Size().norm();
  const double pad = kRelativePad * (c.cwiseAbs().maxCoeff() + r) + kAbsolutePad;
  Query(embree_->scene, boxes_, c, r + pad, q, out);
  embree_->Check("rtcPointQuery");
}

}  // namespace dfsr::variants
