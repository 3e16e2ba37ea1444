#include "dfsr/reports/results_json.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <utility>

#include <nlohmann/json.hpp>

#include "dfsr/geometry/atomic_file.hpp"
#include "dfsr/geometry/types.hpp"

namespace dfsr::reports {
namespace {

// ordered_json keeps the documented key order, so lines are easy to read and diff.
using Json = nlohmann::ordered_json;

Json Number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json ToJson(const EventStats& e) {
  return Json{{"count", e.count},
              {"total_s", Number(e.total_s)},
              {"mean_ms", Number(e.mean_ms)},
              {"median_ms", Number(e.median_ms)},
              {"p95_ms", Number(e.p95_ms)},
              {"max_ms", Number(e.max_ms)}};
}

/// Typed access to a JSON object that reports problems by dotted key path.
class Reader {
 public:
  Reader(const Json& object, std::string path) : object_(object), path_(std::move(path)) {
    if (!object_.is_object()) {
      if (path_.empty()) throw Error("results JSON: the line must be a JSON object");
      Fail(path_, "must be an object");
    }
  }

  Reader Object(const char* key) const { return {At(key), PathOf(key)}; }

  std::string String(const char* key) const {
    const Json& v = At(key);
    if (!v.is_string()) Fail(PathOf(key), "must be a string");
    return v.get<std::string>();
  }

  double Double(const char* key) const {
    const Json& v = At(key);
    if (v.is_null()) return std::numeric_limits<double>::quiet_NaN();
    if (!v.is_number()) Fail(PathOf(key), "must be a number");
    return v.get<double>();
  }

  std::uint64_t Unsigned(const char* key) const {
    const Json& v = At(key);
    // nlohmann stores non-negative literals as unsigned, negative ones as integer.
    if (!v.is_number_unsigned()) Fail(PathOf(key), "must be a non-negative integer");
    return v.get<std::uint64_t>();
  }

  std::size_t Count(const char* key) const { return static_cast<std::size_t>(Unsigned(key)); }

  std::map<std::string, std::string> StringMap(const char* key) const {
    Reader r = Object(key);
    std::map<std::string, std::string> out;
    for (const auto& [k, v] : r.object_.items()) {
      if (!v.is_string()) Fail(r.PathOf(k.c_str()), "must be a string");
      out.emplace(k, v.get<std::string>());
    }
    return out;
  }

  bool Has(const char* key) const { return object_.contains(key); }

  /// An array of numbers (null = NaN).
  std::vector<double> Doubles(const Json& v, const std::string& path) const {
    if (!v.is_array()) Fail(path, "must be an array");
    std::vector<double> out;
    out.reserve(v.size());
    for (const Json& x : v) {
      if (x.is_null())
        out.push_back(std::numeric_limits<double>::quiet_NaN());
      else if (x.is_number())
        out.push_back(x.get<double>());
      else
        Fail(path, "must hold numbers");
    }
    return out;
  }

  std::map<std::string, std::vector<double>> DoublesMap(const char* key) const {
    const Reader r = Object(key);
    std::map<std::string, std::vector<double>> out;
    for (const auto& [k, v] : r.object_.items()) out.emplace(k, Doubles(v, r.PathOf(k.c_str())));
    return out;
  }

  std::vector<CoveragePoint> Trace(const char* key) const {
    const Json& v = At(key);
    if (!v.is_array()) Fail(PathOf(key), "must be an array");
    std::vector<CoveragePoint> out;
    for (const Json& p : v) {
      const std::vector<double> x = Doubles(p, PathOf(key));
      if (x.size() != 3 || !(x[0] >= 0)) Fail(PathOf(key), "must hold [polytopes, s, rho]");
      out.push_back({static_cast<std::size_t>(x[0]), x[1], x[2]});
    }
    return out;
  }

  EventStats Event(const char* key) const {
    const Reader r = Object(key);
    EventStats e;
    e.count = r.Count("count");
    e.total_s = r.Double("total_s");
    e.mean_ms = r.Double("mean_ms");
    e.median_ms = r.Double("median_ms");
    e.p95_ms = r.Double("p95_ms");
    e.max_ms = r.Double("max_ms");
    return e;
  }

 private:
  const Json& At(const char* key) const {
    const auto it = object_.find(key);
    if (it == object_.end()) Fail(PathOf(key), "is missing");
    return *it;
  }

  std::string PathOf(const char* key) const { return path_.empty() ? key : path_ + "." + key; }

  [[noreturn]] static void Fail(const std::string& what, const char* problem) {
    throw Error("results JSON: key '" + what + "' " + problem);
  }

  const Json& object_;
  std::string path_;
};

}  // namespace

std::string ToJsonLine(const RunRecord& r) {
  Json variants = Json::object();
  for (const auto& [seam, spec] : r.variants) variants[seam] = spec;
  const Json j = {
      {"scenario", r.scenario},
      {"config", r.config},
      {"seed", r.seed},
      {"variants", variants},
      {"map",
       {{"description", r.map_description},
        {"dynamic_obstacles", r.dynamic_obstacles},
        {"ticks", r.ticks}}},
      {"roadmap",
       {{"polytopes", r.roadmap.polytopes},
        {"edges", r.roadmap.edges},
        {"coverage", Number(r.roadmap.coverage)},
        {"build_s", Number(r.roadmap.build_s)},
        {"samples", r.roadmap.samples},
        {"rejected", r.roadmap.rejected},
        {"graph_build_s", Number(r.roadmap.graph_build_s)}}},
      {"events",
       {{"decomposition", ToJson(r.decomposition)},
        {"restoration", ToJson(r.restoration)},
        {"graph_update", ToJson(r.graph_update)},
        {"tick", ToJson(r.tick)}}},
      {"checks",
       {{"checked_events", r.checks.checked_events},
        {"safety_violations", r.checks.safety_violations},
        {"known_misses", r.checks.known_misses},
        {"graph_mismatches", r.checks.graph_mismatches},
        {"restore_mismatches", r.checks.restore_mismatches}}},
      {"context",
       {{"commit", r.context.commit},
        {"compiler", r.context.compiler},
        {"flags", r.context.flags},
        {"cpu", r.context.cpu},
        {"threads", r.context.threads},
        {"date", r.context.date},
        {"host", r.context.host}}},
      {"wall_s", Number(r.wall_s)},
  };
  Json out = j;
  Json samples = Json::object();
  for (const auto& [kind, v] : r.samples_ms) {
    Json a = Json::array();
    for (double x : v) a.push_back(Number(x));
    samples[kind] = a;
  }
  out["samples_ms"] = samples;
  Json trace = Json::array();
  for (const CoveragePoint& c : r.coverage_trace)
    trace.push_back(Json::array({c.polytopes, Number(c.seconds), Number(c.coverage)}));
  out["coverage_trace"] = trace;
  Json params = Json::object();
  for (const auto& [k, v] : r.parameters) params[k] = v;
  out["parameters"] = params;
  Json counters = Json::object();
  for (const auto& [k, v] : r.counters) counters[k] = v;
  out["counters"] = counters;
  if (r.host_probe.version > 0)
    out["host_probe"] = {{"version", r.host_probe.version},
                         {"before_ms", Number(r.host_probe.before_ms)},
                         {"after_ms", Number(r.host_probe.after_ms)}};
  // Replace invalid UTF-8 (a CPU or host string from a strange machine) instead of throwing.
  return out.dump(-1, ' ', false, Json::error_handler_t::replace);
}

RunRecord FromJsonLine(const std::string& line) {
  Json j;
  try {
    j = Json::parse(line);
  } catch (const Json::exception& e) {  // parse_error, and out_of_range for a number like 1e9999.
    throw Error(std::string("results JSON: ") + e.what());
  }
  const Reader top(j, "");
  RunRecord r;
  r.scenario = top.String("scenario");
  r.config = top.String("config");
  r.seed = top.Unsigned("seed");
  r.variants = top.StringMap("variants");

  const Reader map = top.Object("map");
  r.map_description = map.String("description");
  r.dynamic_obstacles = map.Count("dynamic_obstacles");
  r.ticks = map.Count("ticks");

  const Reader roadmap = top.Object("roadmap");
  r.roadmap.polytopes = roadmap.Count("polytopes");
  r.roadmap.edges = roadmap.Count("edges");
  r.roadmap.coverage = roadmap.Double("coverage");
  r.roadmap.build_s = roadmap.Double("build_s");
  r.roadmap.samples = roadmap.Count("samples");
  r.roadmap.rejected = roadmap.Count("rejected");
  r.roadmap.graph_build_s = roadmap.Double("graph_build_s");

  const Reader events = top.Object("events");
  r.decomposition = events.Event("decomposition");
  r.restoration = events.Event("restoration");
  r.graph_update = events.Event("graph_update");
  // Keys added after the first release are optional, so older files stay readable.
  if (events.Has("tick")) r.tick = events.Event("tick");
  if (top.Has("samples_ms")) r.samples_ms = top.DoublesMap("samples_ms");
  if (top.Has("coverage_trace")) r.coverage_trace = top.Trace("coverage_trace");
  if (top.Has("parameters")) r.parameters = top.StringMap("parameters");
  if (top.Has("counters")) {
    const Reader c = top.Object("counters");
    for (const auto& [k, v] : j.at("counters").items()) {
      (void)v;
      r.counters[k] = c.Unsigned(k.c_str());
    }
  }

  const Reader checks = top.Object("checks");
  r.checks.checked_events = checks.Count("checked_events");
  r.checks.safety_violations = checks.Count("safety_violations");
  if (checks.Has("known_misses")) r.checks.known_misses = checks.Count("known_misses");
  if (r.checks.known_misses > r.checks.safety_violations)
    throw Error("results JSON: 'checks.known_misses' exceeds 'checks.safety_violations'");
  r.checks.graph_mismatches = checks.Count("graph_mismatches");
  r.checks.restore_mismatches = checks.Count("restore_mismatches");

  const Reader context = top.Object("context");
  r.context.commit = context.String("commit");
  r.context.compiler = context.String("compiler");
  r.context.flags = context.String("flags");
  r.context.cpu = context.String("cpu");
  const std::uint64_t threads = context.Unsigned("threads");
  if (threads > static_cast<std::uint64_t>(std::numeric_limits<int>::max())) {
    throw Error("results JSON: key 'context.threads' is out of range");
  }
  r.context.threads = static_cast<int>(threads);
  r.context.date = context.String("date");
  r.context.host = context.String("host");

  r.wall_s = top.Double("wall_s");
  if (top.Has("host_probe")) {  // Since session 27.
    const Reader probe = top.Object("host_probe");
    const std::uint64_t version = probe.Unsigned("version");
    if (version < 1 || version > static_cast<std::uint64_t>(std::numeric_limits<int>::max()))
      throw Error("results JSON: key 'host_probe.version' must be a positive integer");
    r.host_probe.version = static_cast<int>(version);
    r.host_probe.before_ms = probe.Double("before_ms");
    r.host_probe.after_ms = probe.Double("after_ms");
  }
  return r;
}

void AppendJsonLine(const std::string& path, const RunRecord& record) {
  const std::filesystem::path p(path);
  std::error_code ec;
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path(), ec);
  if (ec) throw Error("cannot create directory for " + path + ": " + ec.message());

  AppendToFile(path, ToJsonLine(record) + "\n");
}

std::vector<RunRecord> ReadJsonLines(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error("cannot open results file " + path);
  std::vector<RunRecord> records;
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    try {
      records.push_back(FromJsonLine(line));
    } catch (const Error& e) {
      throw Error(path + ":" + std::to_string(number) + ": " + e.what());
    }
  }
  return records;
}

}  // namespace dfsr::reports
