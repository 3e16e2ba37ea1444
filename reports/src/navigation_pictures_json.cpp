// The JSON form of a trial's pictures (navigation_record.hpp): the "pictures" key of a
// navigation.jsonl line and the data columns of navigation_snapshots / navigation_tracks.
#include <cmath>
#include <nlohmann/json.hpp>

#include "dfsr/geometry/types.hpp"
#include "dfsr/reports/navigation_record.hpp"

namespace dfsr::reports {
namespace {

using Json = nlohmann::json;

// Bounds on what a reader accepts (a picture needs far less; a corrupt or hostile file must
// not make the reader allocate without limit).
constexpr std::size_t kMaxMapCells = 16'000'000;
constexpr std::size_t kMaxItems = 1'000'000;

// Rounded to 1 / per_unit; a value too large to scale stays as it is (never infinity).
double Round(double x, double per_unit) {
  return std::abs(x) < 1e12 ? std::round(x * per_unit) / per_unit : x;
}

Json PointJson(const Point3& p) {
  return Json::array({Round(p[0], 1e4), Round(p[1], 1e4), Round(p[2], 1e4)});
}

double Number(const Json& j, const char* what) {
  if (!j.is_number()) throw Error(std::string(what) + " is not a number");
  const double x = j.get<double>();
  if (!std::isfinite(x)) throw Error(std::string(what) + " is not finite");
  return x;
}

long long Integer(const Json& j, const char* what, long long lo, long long hi) {
  if (!j.is_number_integer()) throw Error(std::string(what) + " is not an integer");
  if (j.is_number_unsigned() && j.get<unsigned long long>() > static_cast<unsigned long long>(hi))
    throw Error(std::string(what) + " is out of range");
  const long long v = j.get<long long>();
  if (v < lo || v > hi) throw Error(std::string(what) + " is out of range");
  return v;
}

const Json& Array(const Json& j, const char* what, std::size_t size = 0) {
  if (!j.is_array()) throw Error(std::string(what) + " is not an array");
  if (size > 0 && j.size() != size)
    throw Error(std::string(what) + " has " + std::to_string(j.size()) + " entries, not " +
                std::to_string(size));
  if (j.size() > kMaxItems) throw Error(std::string(what) + " has too many entries");
  return j;
}

Point3 PointOf(const Json& j, const char* what) {
  Array(j, what, 3);
  return {Number(j[0], what), Number(j[1], what), Number(j[2], what)};
}

std::vector<Point3> PointsOf(const Json& j, const char* what) {
  std::vector<Point3> out;
  for (const Json& p : Array(j, what)) out.push_back(PointOf(p, what));
  return out;
}

Json PointsJson(const std::vector<Point3>& points) {
  Json a = Json::array();
  for (const Point3& p : points) a.push_back(PointJson(p));
  return a;
}

Json BoxJson(const SnapshotBox& b) {
  Json r = Json::array();
  for (double x : b.rotation) r.push_back(Round(x, 1e7));
  return {{"center", PointJson(b.center)}, {"half", PointJson(b.half)}, {"rotation", r}};
}

SnapshotBox BoxOf(const Json& j) {
  SnapshotBox b;
  b.center = PointOf(j.at("center"), "box centre");
  b.half = PointOf(j.at("half"), "box half extents");
  for (double h : b.half)
    if (!(h > 0)) throw Error("box half extents must be positive");
  const Json& r = Array(j.at("rotation"), "box rotation", 9);
  for (std::size_t i = 0; i < 9; ++i) b.rotation[i] = Number(r[i], "box rotation");
  return b;
}

Json SnapshotJsonOf(const NavigationSnapshot& s) {
  Json corridor = Json::array();
  for (const auto& poly : s.corridor) {
    Json rows = Json::array();
    for (const auto& row : poly)
      rows.push_back(
          {Round(row[0], 1e7), Round(row[1], 1e7), Round(row[2], 1e7), Round(row[3], 1e7)});
    corridor.push_back(rows);
  }
  Json obstacles = Json::array(), inflated = Json::array();
  for (const SnapshotBox& b : s.obstacles) obstacles.push_back(BoxJson(b));
  for (const SnapshotBox& b : s.inflated) inflated.push_back(BoxJson(b));
  return {{"event", s.event},
          {"role", s.role},
          {"reason", s.reason},
          {"time_s", Round(s.time_s, 1e4)},
          {"robot", PointJson(s.robot)},
          {"corridor", corridor},
          {"trajectory", PointsJson(s.trajectory)},
          {"doors", PointsJson(s.doors)},
          {"obstacles", obstacles},
          {"inflated", inflated}};
}

NavigationSnapshot SnapshotOf(const Json& j) {
  NavigationSnapshot s;
  if (!j.is_object()) throw Error("a snapshot is not an object");
  s.event = static_cast<int>(Integer(j.at("event"), "snapshot event", 0, 1'000'000));
  s.role = j.at("role").get<std::string>();
  if (s.role != "plan" && s.role != "before" && s.role != "after")
    throw Error("snapshot role '" + s.role + "' is not plan, before or after");
  s.reason = j.at("reason").get<std::string>();
  s.time_s = Number(j.at("time_s"), "snapshot time_s");
  s.robot = PointOf(j.at("robot"), "snapshot robot");
  for (const Json& poly : Array(j.at("corridor"), "snapshot corridor")) {
    std::vector<std::array<double, 4>> rows;
    for (const Json& row : Array(poly, "corridor polytope")) {
      Array(row, "corridor row", 4);
      rows.push_back({Number(row[0], "corridor row"), Number(row[1], "corridor row"),
                      Number(row[2], "corridor row"), Number(row[3], "corridor row")});
    }
    s.corridor.push_back(std::move(rows));
  }
  s.trajectory = PointsOf(j.at("trajectory"), "snapshot trajectory");
  s.doors = PointsOf(j.at("doors"), "snapshot doors");
  for (const Json& b : Array(j.at("obstacles"), "snapshot obstacles"))
    s.obstacles.push_back(BoxOf(b));
  for (const Json& b : Array(j.at("inflated"), "snapshot inflated")) s.inflated.push_back(BoxOf(b));
  return s;
}

Json MapJsonOf(const NavigationMapSlice& m) {
  // Run lengths, alternately free and occupied, starting with free.
  Json runs = Json::array();
  std::uint8_t value = 0;
  std::size_t run = 0;
  for (std::uint8_t c : m.occupied) {
    if ((c != 0) != (value != 0)) {
      runs.push_back(run);
      run = 0;
      value = value ? 0 : 1;
    }
    ++run;
  }
  runs.push_back(run);
  return {{"x0", m.x0},     {"y0", m.y0},     {"resolution", m.resolution},
          {"z_lo", m.z_lo}, {"z_hi", m.z_hi}, {"nx", m.nx},
          {"ny", m.ny},     {"runs", runs}};
}

NavigationMapSlice MapOf(const Json& j) {
  NavigationMapSlice m;
  if (!j.is_object()) throw Error("the map slice is not an object");
  m.x0 = Number(j.at("x0"), "map x0");
  m.y0 = Number(j.at("y0"), "map y0");
  m.resolution = Number(j.at("resolution"), "map resolution");
  m.z_lo = Number(j.at("z_lo"), "map z_lo");
  m.z_hi = Number(j.at("z_hi"), "map z_hi");
  m.nx = static_cast<int>(Integer(j.at("nx"), "map nx", 0, 1'000'000'000));
  m.ny = static_cast<int>(Integer(j.at("ny"), "map ny", 0, 1'000'000'000));
  if (!(m.resolution > 0)) throw Error("map resolution must be positive");
  if (static_cast<std::size_t>(m.nx) * static_cast<std::size_t>(m.ny) > kMaxMapCells)
    throw Error("map size " + std::to_string(m.nx) + " x " + std::to_string(m.ny) +
                " is too large");
  const std::size_t cells = static_cast<std::size_t>(m.nx) * static_cast<std::size_t>(m.ny);
  m.occupied.reserve(cells);
  std::uint8_t value = 0;
  for (const Json& r : Array(j.at("runs"), "map runs")) {
    const long long n = Integer(r, "map run", 0, static_cast<long long>(kMaxMapCells));
    if (static_cast<std::size_t>(n) > cells - m.occupied.size())
      throw Error("map runs do not add up to nx * ny");
    m.occupied.insert(m.occupied.end(), static_cast<std::size_t>(n), value);
    value = value ? 0 : 1;
  }
  if (m.occupied.size() != cells) throw Error("map runs do not add up to nx * ny");
  return m;
}

// nlohmann's errors and ours, as one dfsr::Error naming what was being read.
template <class F>
auto Reading(const char* what, const std::string& text, F&& f) {
  try {
    return f(Json::parse(text));
  } catch (const Json::exception& e) {
    throw Error(std::string(what) + ": " + e.what());
  } catch (const Error& e) {
    throw Error(std::string(what) + ": " + e.what());
  }
}

}  // namespace

std::string SnapshotToJson(const NavigationSnapshot& s) { return SnapshotJsonOf(s).dump(); }
NavigationSnapshot SnapshotFromJson(const std::string& text) {
  return Reading("navigation snapshot", text, [](const Json& j) { return SnapshotOf(j); });
}
std::string TrackToJson(const std::vector<Point3>& track) { return PointsJson(track).dump(); }
std::vector<Point3> TrackFromJson(const std::string& text) {
  return Reading("navigation track", text, [](const Json& j) { return PointsOf(j, "track"); });
}
std::string MapSliceToJson(const NavigationMapSlice& m) { return MapJsonOf(m).dump(); }
NavigationMapSlice MapSliceFromJson(const std::string& text) {
  return Reading("navigation map slice", text, [](const Json& j) { return MapOf(j); });
}

std::string PicturesToJson(const NavigationPictures& p) {
  Json snaps = Json::array();
  for (const NavigationSnapshot& s : p.snapshots) snaps.push_back(SnapshotJsonOf(s));
  return Json{{"track", PointsJson(p.track)}, {"map", MapJsonOf(p.map)}, {"snapshots", snaps}}
      .dump();
}

NavigationPictures PicturesFromJson(const std::string& text) {
  return Reading("navigation pictures", text, [](const Json& j) {
    NavigationPictures p;
    if (!j.is_object()) throw Error("not an object");
    p.track = PointsOf(j.at("track"), "track");
    p.map = MapOf(j.at("map"));
    for (const Json& s : Array(j.at("snapshots"), "snapshots"))
      p.snapshots.push_back(SnapshotOf(s));
    return p;
  });
}

}  // namespace dfsr::reports
