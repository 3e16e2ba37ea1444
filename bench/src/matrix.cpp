#include "dfsr/bench/matrix.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>
#include <tuple>
#include <utility>

#include <nlohmann/json.hpp>

#include "dfsr/bench/named_configs.hpp"
#include "dfsr/bench/realtime_memory.hpp"
#include "dfsr/bench/switches.hpp"
#include "dfsr/geometry/types.hpp"
#include "dfsr/reports/results_db.hpp"
#include "dfsr/variants/capabilities.hpp"
#include "dfsr/variants/seams.hpp"

namespace dfsr::bench {
namespace {

using Json = nlohmann::json;  // Sorted keys: dump() is canonical.

/// Ranges expand to at most this many values: a typo like step 0.0001 fails loudly.
constexpr std::size_t kMaxRangeValues = 10000;
/// A matrix expands to at most this many cells (as many as the largest seed list): a few bytes
/// of ranges multiply to billions of cells, which would exhaust memory before running any.
constexpr double kMaxCells = 100000;

/// A swept parameter: key, integer or real, valid range and default (the value that means
/// "the scenario's own" where there is one).
struct Param {
  const char* key;
  bool integer;
  double lo, hi;
  bool lo_open;
  double fallback;
};

// Order = expansion order (the last one varies fastest, before the seed).
const std::vector<Param>& Params() {
  static const std::vector<Param> params = {
      {"scale", false, 0.0, 4.0, true, 1.0},
      {"obstacles", true, 0.0, 4096.0, false, -1.0},
      {"ticks", true, 1.0, 1e6, false, 0.0},
      {"robot_radius", false, 0.0, 2.0, true, 0.0},
      {"obstacle_speed", false, 0.0, 10.0, true, 1.0},
      {"coverage", false, 0.0, 1.0, true, 0.9},
      {"batch_ticks", true, 0.0, 1.0, false, 0.0},
      {"cpu_clock", true, 0.0, 1.0, false, 0.0},
      {"prefault_mib", true, 0.0, kMaxPrefaultMib, false,
       static_cast<double>(RunConfig{}.prefault_mib)},
  };
  // Then every switch, 0 or 1 (root_graph first, where it always was).
  static const std::vector<Param> all = [] {
    std::vector<Param> out = params;
    for (const SwitchInfo& s : Switches())
      out.push_back({s.name, true, 0.0, 1.0, false, s.fallback ? 1.0 : 0.0});
    return out;
  }();
  return all;
}

class Parser {
 public:
  explicit Parser(std::string origin) : origin_(std::move(origin)) {}

  [[noreturn]] void Fail(const std::string& path, const std::string& problem) const {
    throw Error(origin_ + ": " + (path.empty() ? "" : "'" + path + "' ") + problem);
  }

  void OnlyKeys(const Json& obj, const std::string& path,
                const std::vector<std::string>& allowed) const {
    for (const auto& [k, v] : obj.items()) {
      if (std::find(allowed.begin(), allowed.end(), k) != allowed.end()) continue;
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      Fail(path.empty() ? k : path + "." + k, "is not a known key; valid: " + list);
    }
  }

  std::string String(const Json& v, const std::string& path) const {
    if (!v.is_string()) Fail(path, "must be a string");
    return v.get<std::string>();
  }

  /// A string or a non-empty list of strings.
  std::vector<std::pair<std::string, std::string>> Strings(const Json& v,
                                                           const std::string& path) const {
    if (v.is_string()) return {{v.get<std::string>(), path}};
    if (!v.is_array()) Fail(path, "must be a string or a list of strings");
    if (v.empty()) Fail(path, "must not be empty");
    std::vector<std::pair<std::string, std::string>> out;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const std::string p = path + "[" + std::to_string(i) + "]";
      out.emplace_back(String(v[i], p), p);
    }
    return out;
  }

  long long Integer(const Json& v, const std::string& path, long long lo, long long hi) const {
    if (!v.is_number_integer()) Fail(path, "must be an integer");
    const long long x = v.get<long long>();
    if (x < lo || x > hi)
      Fail(path, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                     std::to_string(x));
    return x;
  }

  double Number(const Json& v, const std::string& path) const {
    if (!v.is_number()) Fail(path, "must be a number");
    const double x = v.get<double>();
    if (!std::isfinite(x)) Fail(path, "must be finite");
    return x;
  }

  /// Seeds: a non-empty list of distinct non-negative integers, or {"from": a, "count": n}.
  std::vector<std::uint64_t> Seeds(const Json& v) const {
    constexpr long long kMaxSeed = (1LL << 62);
    std::vector<std::uint64_t> out;
    if (v.is_object()) {
      OnlyKeys(v, "seeds", {"from", "count"});
      if (!v.contains("from") || !v.contains("count")) Fail("seeds", "needs 'from' and 'count'");
      const long long from = Integer(v["from"], "seeds.from", 0, kMaxSeed);
      const long long count = Integer(v["count"], "seeds.count", 1, 100000);
      for (long long i = 0; i < count; ++i) out.push_back(static_cast<std::uint64_t>(from + i));
      return out;
    }
    if (!v.is_array()) Fail("seeds", "must be a list of integers or {\"from\": A, \"count\": N}");
    if (v.empty()) Fail("seeds", "must not be empty");
    for (std::size_t i = 0; i < v.size(); ++i) {
      const std::string p = "seeds[" + std::to_string(i) + "]";
      const auto s = static_cast<std::uint64_t>(Integer(v[i], p, 0, kMaxSeed));
      if (std::find(out.begin(), out.end(), s) != out.end()) Fail(p, "repeats a seed");
      out.push_back(s);
    }
    return out;
  }

  void CheckValue(const Param& p, double x, const std::string& path) const {
    if (p.integer && x != std::floor(x)) Fail(path, "must be an integer");
    const bool low = p.lo_open ? x <= p.lo : x < p.lo;
    if (low || x > p.hi) {
      std::ostringstream s;
      s << "must be in " << (p.lo_open ? "(" : "[") << p.lo << ", " << p.hi << "], got " << x;
      Fail(path, s.str());
    }
  }

  /// A value, a non-empty list, or a range {"from", "to", "step"} / {"from", "to", "factor"}.
  std::vector<double> Sweep(const Param& p, const Json& v, const std::string& path) const {
    std::vector<double> out;
    if (v.is_number()) {
      out.push_back(Number(v, path));
    } else if (v.is_array()) {
      if (v.empty()) Fail(path, "must not be empty");
      for (std::size_t i = 0; i < v.size(); ++i)
        out.push_back(Number(v[i], path + "[" + std::to_string(i) + "]"));
    } else if (v.is_object()) {
      OnlyKeys(v, path, {"from", "to", "step", "factor"});
      if (!v.contains("from") || !v.contains("to") || v.contains("step") == v.contains("factor"))
        Fail(path, "a range needs 'from', 'to' and exactly one of 'step' or 'factor'");
      const double from = Number(v["from"], path + ".from");
      const double to = Number(v["to"], path + ".to");
      if (to < from) Fail(path, "is an empty range: 'to' < 'from'");
      if (v.contains("step")) {
        const double step = Number(v["step"], path + ".step");
        if (step <= 0) Fail(path + ".step", "must be > 0");
        if ((to - from) / step >= kMaxRangeValues) Fail(path, "has too many values");
        for (std::size_t i = 0;; ++i) {
          const double x = Round(from + static_cast<double>(i) * step);
          if (x > to + 1e-9 * step) break;
          out.push_back(x);
        }
      } else {
        const double factor = Number(v["factor"], path + ".factor");
        if (factor <= 1) Fail(path + ".factor", "must be > 1");
        if (from <= 0) Fail(path + ".from", "must be > 0 for a geometric range");
        for (double x = from; x <= to * (1 + 1e-12); x = Round(x * factor)) {
          out.push_back(x);
          if (out.size() > kMaxRangeValues) Fail(path, "has too many values");
        }
      }
    } else {
      Fail(path, "must be a number, a list of numbers or a range {\"from\", \"to\", \"step\"}");
    }
    for (std::size_t i = 0; i < out.size(); ++i) {
      const std::string at = v.is_number() ? path : path + "[" + std::to_string(i) + "]";
      CheckValue(p, out[i], at);
      if (std::find(out.begin(), out.begin() + static_cast<long>(i), out[i]) !=
          out.begin() + static_cast<long>(i))
        Fail(at, "repeats a value");
    }
    return out;
  }

  /// 12 significant digits: 0.1 + 2 * 0.1 is 0.3 in a cell, not 0.30000000000000004.
  /// strtod, not stod: stod throws std::out_of_range for a subnormal such as 1e-320.
  static double Round(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.12g", x);
    return std::strtod(buf, nullptr);
  }

 private:
  std::string origin_;
};

/// One configuration before expansion: a label (may be empty), where it was written, and per
/// seam its specs as written with their key paths.
struct ConfigSpec {
  std::string label;
  std::string path;                  ///< "variants" or "configs[i]".
  Json parameters = Json::object();  ///< Its own sweeps, replacing the matrix's (same keys).
  std::string parameters_path;
  std::array<std::vector<std::pair<std::string, std::string>>, variants::kSeamCount> specs;
};

/// A resolved configuration: label and one canonical spec per seam.
struct Config {
  std::string label;
  Json parameters = Json::object();  ///< ConfigSpec::parameters.
  std::string parameters_path;
  variants::SeamSpecs variants;
};

std::vector<Config> ExpandConfigs(const Parser& p, const std::vector<ConfigSpec>& specs) {
  const auto& seams = variants::Seams();
  std::vector<Config> out;
  for (const ConfigSpec& c : specs) {
    // Canonical specs per seam first: a bad spec fails naming its path.
    std::array<std::vector<std::pair<std::string, std::string>>, variants::kSeamCount> canon;
    for (std::size_t s = 0; s < seams.size(); ++s) {
      for (const auto& [spec, path] : c.specs[s]) {
        try {
          canon[s].emplace_back(variants::CanonicalSpec(seams[s].seam, spec), spec);
        } catch (const Error& e) {
          p.Fail(path, e.what());
        }
      }
    }
    // Cartesian product, the last seam fastest.
    std::vector<std::size_t> at(seams.size(), 0);
    while (true) {
      Config cfg;
      std::string auto_label;
      for (std::size_t s = 0; s < seams.size(); ++s) {
        const auto& [canonical, written] = canon[s][at[s]];
        cfg.variants.Set(seams[s].seam, canonical);
        if (canonical != DefaultVariants()[seams[s].seam])
          auto_label += (auto_label.empty() ? "" : ",") + std::string(seams[s].key) + "=" + written;
      }
      cfg.label = !c.label.empty() ? c.label : auto_label.empty() ? "default" : auto_label;
      cfg.parameters = c.parameters;
      cfg.parameters_path = c.parameters_path;
      // A combination a declared capability rules out is refused before any cell runs.
      const std::string why = variants::Incompatibility(cfg.variants);
      if (!why.empty())
        p.Fail(c.path, "configuration " + (auto_label.empty() ? "default" : auto_label) +
                           " cannot run: " + why);
      out.push_back(std::move(cfg));
      std::size_t s = seams.size();
      while (s > 0 && ++at[s - 1] == canon[s - 1].size()) at[--s] = 0;
      if (s == 0) break;
    }
  }
  return out;
}

/// One entry of "scenarios": a built-in scenario or a map file, and what of a map enters the
/// cell's identity.
struct ScenarioEntry {
  std::string name;  ///< The built-in's name or "map:<name>".
  std::string path;  ///< Its key path, for errors.
  std::optional<datasets::MapScenarioSpec> map;
  Json cell_map;  ///< The map's part of the cell JSON (content hashes, not paths).
};

const std::vector<std::string>& MapKeys() {
  static const std::vector<std::string> keys = {"map",     "name",      "res",         "unknown_as",
                                                "up_axis", "obstacles", "obstacle_csv"};
  return keys;
}

/// A map file's path as written, resolved against the matrix file's folder if relative.
std::string Resolve(const std::string& path, const std::string& origin) {
  const std::filesystem::path p(path);
  const std::filesystem::path base = std::filesystem::path(origin).parent_path();
  return p.is_absolute() || base.empty() ? path : (base / p).string();
}

/// A map scenario from "map:FILE" (a string) or {"map": FILE, ...}.
ScenarioEntry ReadMapEntry(const Parser& p, const Json& v, const std::string& path,
                           const std::string& origin) {
  datasets::MapScenarioSpec spec;
  std::string unknown_as = "unknown";
  std::string up_axis = "z";
  if (v.is_string()) {
    spec.path = v.get<std::string>().substr(4);
    if (spec.path.empty()) p.Fail(path, "names no map file (write \"map:FILE\")");
  } else {
    p.OnlyKeys(v, path, MapKeys());
    if (!v.contains("map")) p.Fail(path + ".map", "is missing (the map file)");
    spec.path = p.String(v["map"], path + ".map");
    if (spec.path.empty()) p.Fail(path + ".map", "must not be empty");
    if (v.contains("name")) {
      spec.name = p.String(v["name"], path + ".name");
      if (spec.name.empty() || spec.name.find_first_of(" \t\n/\\") != std::string::npos)
        p.Fail(path + ".name", "must be a non-empty name without spaces or slashes");
    }
    if (v.contains("res")) {
      spec.load.resolution = p.Number(v["res"], path + ".res");
      if (spec.load.resolution < 0 || spec.load.resolution > 10)
        p.Fail(path + ".res", "must be in [0, 10] m (0 = the file's own)");
    }
    if (v.contains("unknown_as")) {
      unknown_as = p.String(v["unknown_as"], path + ".unknown_as");
      if (unknown_as != "unknown" && unknown_as != "occupied" && unknown_as != "free")
        p.Fail(path + ".unknown_as", "must be unknown, occupied or free, got '" + unknown_as + "'");
    }
    if (v.contains("up_axis")) {
      up_axis = p.String(v["up_axis"], path + ".up_axis");
      try {
        spec.load.up_axis = datasets::ParseUpAxis(up_axis);
      } catch (const Error& e) {
        p.Fail(path + ".up_axis", e.what());
      }
    }
    if (v.contains("obstacles")) {
      const Json& o = v["obstacles"];
      const std::string at = path + ".obstacles";
      if (!o.is_object()) p.Fail(at, "must be an object {count, size, speed, motion}");
      p.OnlyKeys(o, at, {"count", "size", "speed", "motion"});
      datasets::MapObstacleSpec& ob = spec.obstacles;
      if (o.contains("count"))
        ob.count = static_cast<int>(p.Integer(o["count"], at + ".count", 0, 4096));
      if (o.contains("size")) {
        const Json& z = o["size"];
        if (!z.is_array() || z.size() != 3) p.Fail(at + ".size", "must be [x, y, z] in m");
        for (int k = 0; k < 3; ++k) {
          ob.size[k] =
              p.Number(z[static_cast<std::size_t>(k)], at + ".size[" + std::to_string(k) + "]");
          if (ob.size[k] <= 0) p.Fail(at + ".size[" + std::to_string(k) + "]", "must be > 0");
        }
      }
      if (o.contains("speed")) {
        ob.speed = p.Number(o["speed"], at + ".speed");
        if (ob.speed <= 0 || ob.speed > 100) p.Fail(at + ".speed", "must be in (0, 100] m/s");
      }
      if (o.contains("motion")) {
        const std::string motion = p.String(o["motion"], at + ".motion");
        if (motion != "ground" && motion != "flying")
          p.Fail(at + ".motion", "must be ground or flying, got '" + motion + "'");
        ob.on_ground = motion == "ground";
      }
    }
    if (v.contains("obstacle_csv"))
      spec.obstacle_csv = Resolve(p.String(v["obstacle_csv"], path + ".obstacle_csv"), origin);
  }
  spec.load.unknown_as = unknown_as == "free"       ? Cell::kFree
                         : unknown_as == "occupied" ? Cell::kOccupied
                                                    : Cell::kUnknown;
  spec.path = Resolve(spec.path, origin);
  ScenarioEntry e;
  e.name = datasets::MapScenarioName(spec);
  e.path = path;
  // The content, not the path, is the map's identity: a changed file is a new cell, a moved
  // one is not.
  auto hash = [&](const std::string& file, const std::string& key) {
    try {
      return datasets::FileHash(file);
    } catch (const Error& err) {
      p.Fail(key, err.what());
    }
  };
  const datasets::MapObstacleSpec& ob = spec.obstacles;
  e.cell_map = {{"hash", hash(spec.path, path)},
                {"res", spec.load.resolution},
                {"unknown_as", unknown_as},
                {"up_axis", up_axis},
                {"obstacles",
                 {{"count", ob.count},
                  {"size", {ob.size.x(), ob.size.y(), ob.size.z()}},
                  {"speed", ob.speed},
                  {"motion", ob.on_ground ? "ground" : "flying"}}}};
  if (!spec.obstacle_csv.empty())
    e.cell_map["obstacle_csv"] = hash(spec.obstacle_csv, path + ".obstacle_csv");
  e.map = std::move(spec);
  return e;
}

/// "scenarios": a built-in name, "map:FILE" or a map object, or a non-empty list of them.
std::vector<ScenarioEntry> ReadScenarios(const Parser& p, const Json& v,
                                         const std::string& origin) {
  std::vector<std::pair<const Json*, std::string>> items;
  if (v.is_array()) {
    if (v.empty()) p.Fail("scenarios", "must not be empty");
    for (std::size_t i = 0; i < v.size(); ++i)
      items.emplace_back(&v[i], "scenarios[" + std::to_string(i) + "]");
  } else {
    items.emplace_back(&v, "scenarios");
  }
  std::vector<ScenarioEntry> out;
  for (const auto& [item, path] : items) {
    ScenarioEntry e;
    if (item->is_object() ||
        (item->is_string() && item->get<std::string>().rfind("map:", 0) == 0)) {
      e = ReadMapEntry(p, *item, path, origin);
    } else if (item->is_string()) {
      e.name = item->get<std::string>();
      e.path = path;
      const auto names = datasets::ScenarioNames();
      if (std::find(names.begin(), names.end(), e.name) == names.end()) {
        std::string list;
        for (const auto& n : names) list += " " + n;
        p.Fail(path, "unknown scenario '" + e.name + "'; valid:" + list +
                         " (or a map file: \"map:FILE\" or {\"map\": FILE, ...})");
      }
    } else {
      p.Fail(path, "must be a scenario name, \"map:FILE\" or {\"map\": FILE, ...}");
    }
    for (const ScenarioEntry& seen : out)
      if (seen.name == e.name)
        p.Fail(path, "repeats scenario '" + e.name + "'" +
                         (e.map ? " (give each map its own \"name\")" : ""));
    out.push_back(std::move(e));
  }
  return out;
}

/// Seam specs of one object: a spec string or list per seam; an absent seam takes the named
/// `default` configuration's spec (DefaultVariants), as RunConfig does.
ConfigSpec ReadSeamSpecs(const Parser& p, const Json& obj, const std::string& path) {
  ConfigSpec c;
  c.path = path;
  for (const variants::SeamInfo& seam : variants::Seams()) {
    const std::string at = path.empty() ? seam.key : path + "." + seam.key;
    auto& specs = c.specs[static_cast<std::size_t>(seam.seam)];
    if (obj.contains(seam.key))
      specs = p.Strings(obj[seam.key], at);
    else
      specs = {{DefaultVariants()[seam.seam], at}};
  }
  return c;
}

/// The run parameters of a cell (every one filled in) into its fields.
void SetRunParameters(const Json& params, MatrixCell& c) {
  datasets::ScenarioOptions& o = c.scenario_options;
  o.scale = params["scale"].get<double>();
  o.obstacles = params["obstacles"].get<int>();
  o.ticks = params["ticks"].get<int>();
  o.robot_radius = params["robot_radius"].get<double>();
  o.obstacle_speed = params["obstacle_speed"].get<double>();
  c.coverage = params["coverage"].get<double>();
  c.batch_ticks = params["batch_ticks"].get<int>() != 0;
  c.cpu_clock = params["cpu_clock"].get<int>() != 0;
  c.prefault_mib = params["prefault_mib"].get<int>();
}

/// Each cell's place in the "rounds" order: its scenario, its seed's position and its
/// configuration's sweep point (the position in the "configs" order).
using RoundKey = std::array<std::size_t, 3>;

/// The cells in rounds: round r runs every configuration with the r-th seed, forward when r is
/// even and backward when odd. A host that drifts during the run (a shared machine) then shifts
/// every row alike instead of the rows that ran in a slow minute, and a steady drift cancels
/// over two rounds. Indexes are renumbered.
std::vector<MatrixCell> InRounds(std::vector<MatrixCell> cells, const std::vector<RoundKey>& keys) {
  std::vector<std::size_t> at(cells.size());
  for (std::size_t i = 0; i < at.size(); ++i) at[i] = i;
  const auto place = [&](std::size_t i) {
    const auto& [scenario, round, position] = keys[i];
    const long long signed_position =
        round % 2 == 0 ? static_cast<long long>(position) : -static_cast<long long>(position);
    return std::tuple{scenario, round, signed_position};
  };
  std::sort(at.begin(), at.end(),
            [&](std::size_t a, std::size_t b) { return place(a) < place(b); });
  std::vector<MatrixCell> out;
  out.reserve(cells.size());
  for (const std::size_t i : at) {
    out.push_back(std::move(cells[i]));
    out.back().index = out.size() - 1;
  }
  return out;
}

}  // namespace

datasets::Scenario MatrixCell::MakeScenario() const {
  if (map) return datasets::MakeMapScenario(*map, seed, scenario_options);
  return datasets::MakeScenario(scenario, seed, scenario_options);
}

RunConfig MatrixCell::ToRunConfig() const {
  RunConfig c;
  c.config = config;
  c.variants = variants;
  c.polyhedronization.target_coverage = coverage;
  c.coverage = coverage;  // The cell's, also over a scenario's own.
  c.check_every = check_every;
  c.threads = threads;
  c.batch_ticks = batch_ticks;
  c.cpu_clock = cpu_clock;
  c.prefault_mib = prefault_mib;
  for (const SwitchInfo& s : Switches()) s.set(c, Switch(s.name));
  return c;
}

bool MatrixCell::Switch(const std::string& name) const {
  const auto it = switches.find(name);
  return it != switches.end() ? it->second : SwitchNamed(name).fallback;
}

Matrix ParseMatrix(const std::string& text, const std::string& origin) {
  const Parser p(origin);
  Json j;
  try {
    j = Json::parse(text, nullptr, true, /*ignore_comments=*/true);
  } catch (const Json::exception& e) {  // parse_error, and out_of_range for a number like 1e9999.
    p.Fail("", std::string("is not valid JSON: ") + e.what());
  }
  if (!j.is_object()) p.Fail("", "must be a JSON object");
  p.OnlyKeys(j, "",
             {"name", "description", "scenarios", "seeds", "variants", "configs", "parameters",
              "check_every", "threads", "real_map", "order"});

  Matrix m;
  if (!j.contains("name")) p.Fail("name", "is missing");
  m.name = p.String(j["name"], "name");
  if (m.name.empty() ||
      m.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                               "0123456789_.-") != std::string::npos ||
      m.name[0] == '.')
    p.Fail("name", "must be a non-empty file name of letters, digits, '_', '-' and '.'");
  if (j.contains("description")) m.description = p.String(j["description"], "description");

  if (!j.contains("scenarios")) p.Fail("scenarios", "is missing");
  const std::vector<ScenarioEntry> scenarios = ReadScenarios(p, j["scenarios"], origin);

  const std::vector<std::uint64_t> seeds =
      j.contains("seeds") ? p.Seeds(j["seeds"]) : std::vector<std::uint64_t>{1};

  std::vector<std::string> seam_keys;
  for (const variants::SeamInfo& s : variants::Seams()) seam_keys.emplace_back(s.key);
  std::vector<ConfigSpec> config_specs;
  if (j.contains("variants") && j.contains("configs"))
    p.Fail("configs", "cannot be combined with 'variants' (give one of them)");
  if (j.contains("variants")) {
    const Json& v = j["variants"];
    if (!v.is_object()) p.Fail("variants", "must be an object of seam: spec or [specs]");
    p.OnlyKeys(v, "variants", seam_keys);
    config_specs.push_back(ReadSeamSpecs(p, v, "variants"));
  } else if (j.contains("configs")) {
    const Json& v = j["configs"];
    if (!v.is_array()) p.Fail("configs", "must be a list of configuration objects");
    if (v.empty()) p.Fail("configs", "must not be empty");
    std::vector<std::string> allowed = seam_keys;
    allowed.emplace_back("name");
    allowed.emplace_back("parameters");
    for (std::size_t i = 0; i < v.size(); ++i) {
      const std::string path = "configs[" + std::to_string(i) + "]";
      if (!v[i].is_object()) p.Fail(path, "must be an object");
      p.OnlyKeys(v[i], path, allowed);
      ConfigSpec c = ReadSeamSpecs(p, v[i], path);
      if (v[i].contains("name")) c.label = p.String(v[i]["name"], path + ".name");
      if (v[i].contains("parameters")) {
        c.parameters = v[i]["parameters"];
        c.parameters_path = path + ".parameters";
      }
      config_specs.push_back(std::move(c));
    }
  } else {
    config_specs.push_back(ReadSeamSpecs(p, Json::object(), "variants"));
  }
  const std::vector<Config> configs = ExpandConfigs(p, config_specs);

  // Parameter sweeps per configuration: its own, else the matrix's, else the single
  // "scenario's own" value.
  const Json parameters = j.contains("parameters") ? j["parameters"] : Json::object();
  std::vector<std::string> param_keys;
  for (const Param& q : Params()) param_keys.emplace_back(q.key);
  auto sweeps_of = [&](const Config& cfg) {
    for (const auto& [obj, path] : {std::pair{&parameters, std::string("parameters")},
                                    std::pair{&cfg.parameters, cfg.parameters_path}}) {
      if (!obj->is_object()) p.Fail(path, "must be an object of parameter: values");
      p.OnlyKeys(*obj, path, param_keys);
    }
    std::vector<std::vector<double>> sweeps;
    for (const Param& q : Params()) {
      const bool own = cfg.parameters.contains(q.key);
      const Json* from = own ? &cfg.parameters : parameters.contains(q.key) ? &parameters : nullptr;
      sweeps.push_back(
          from ? p.Sweep(q, (*from)[q.key],
                         (own ? cfg.parameters_path : std::string("parameters")) + "." + q.key)
               : std::vector<double>{std::string_view(q.key) == "coverage"
                                         ? std::numeric_limits<double>::quiet_NaN()
                                         : q.fallback});
    }
    return sweeps;
  };
  std::vector<std::vector<std::vector<double>>> config_sweeps;
  for (const Config& cfg : configs) config_sweeps.push_back(sweeps_of(cfg));
  double cell_count = 0;  // Before duplicates are merged; a double cannot overflow here.
  for (const auto& sweeps : config_sweeps) {
    double n = static_cast<double>(scenarios.size() * seeds.size());
    for (const std::vector<double>& values : sweeps) n *= static_cast<double>(values.size());
    cell_count += n;
  }
  if (cell_count > kMaxCells)
    p.Fail("", "expands to " + std::to_string(static_cast<long long>(cell_count)) +
                   " cells, more than the limit of " +
                   std::to_string(static_cast<long long>(kMaxCells)) +
                   ": split it into smaller matrices");

  const int check_every =
      j.contains("check_every")
          ? static_cast<int>(p.Integer(j["check_every"], "check_every", 0, 1000000))
          : RunConfig{}.check_every;
  const int threads =
      j.contains("threads") ? static_cast<int>(p.Integer(j["threads"], "threads", 0, 1024)) : 1;
  const std::string real_map = j.contains("real_map") ? p.String(j["real_map"], "real_map") : "";
  const std::string order = j.contains("order") ? p.String(j["order"], "order") : "configs";
  if (order != "configs" && order != "rounds")
    p.Fail("order", "unknown order '" + order + "'; valid: configs, rounds");

  m.json = j.dump();
  std::set<std::string> keys;
  std::vector<RoundKey> round_keys;  // Beside m.cells: each one's place in the "rounds" order.
  std::size_t combo = 0;  // A configuration's sweep point: its position in the configs order.
  for (std::size_t si = 0; si < scenarios.size(); ++si) {
    const ScenarioEntry& entry = scenarios[si];
    const std::string& scenario = entry.name;
    for (std::size_t ci = 0; ci < configs.size(); ++ci) {
      const Config& cfg = configs[ci];
      const std::vector<std::vector<double>>& sweeps = config_sweeps[ci];
      std::vector<std::size_t> at(sweeps.size(), 0);
      while (true) {
        for (std::size_t seed_at = 0; seed_at < seeds.size(); ++seed_at) {
          const std::uint64_t seed = seeds[seed_at];
          MatrixCell c;
          c.scenario = scenario;
          c.seed = seed;
          c.config = cfg.label;
          c.variants = cfg.variants;
          c.check_every = check_every;
          c.threads = threads;
          Json params = Json::object();
          for (std::size_t k = 0; k < sweeps.size(); ++k) {
            const Param& q = Params()[k];
            double x = sweeps[k][at[k]];
            // Not given: a built-in scenario's own coverage (the paper-scale ones) is the
            // cell's, so the cell says what runs; a map file has none.
            if (std::isnan(x))
              x = entry.map
                      ? q.fallback
                      : datasets::ScenarioRoadmapOf(scenario).target_coverage.value_or(q.fallback);
            if (q.integer)
              params[q.key] = static_cast<long long>(x);
            else
              params[q.key] = x;
          }
          SetRunParameters(params, c);
          datasets::ScenarioOptions& o = c.scenario_options;
          // Only when on: cells that do not use them keep their keys (and stored results).
          if (!c.batch_ticks) params.erase("batch_ticks");
          if (!c.cpu_clock) params.erase("cpu_clock");
          if (c.prefault_mib == RunConfig{}.prefault_mib) params.erase("prefault_mib");
          for (const SwitchInfo& sw : Switches()) {
            const bool on = params[sw.name].get<int>() != 0;
            c.switches[sw.name] = on;
            if (on == sw.fallback) params.erase(sw.name);  // Only when not default, as above.
          }
          Json cell_variants = Json::object();
          for (const variants::SeamInfo& seam : variants::Seams())
            cell_variants[seam.key] = c.variants[seam.seam];
          Json cell = {{"scenario", scenario},
                       {"variants", cell_variants},
                       {"parameters", params},
                       {"check_every", check_every},
                       {"threads", threads}};
          if (scenario == "real" && !real_map.empty()) {
            cell["real_map"] = real_map;
            o.real_map_path = real_map;
          }
          if (entry.map) {
            // Refused here, not when the cell runs: a map file is used whole, and a replayed
            // track keeps its own timing.
            if (o.scale != 1.0)
              p.Fail(entry.path, "is a map: parameter scale must be 1 (a map file is used whole)");
            if (!entry.map->obstacle_csv.empty() && o.obstacle_speed != 1.0)
              p.Fail(entry.path, "replays an obstacle CSV: parameter obstacle_speed must be 1");
            cell["map"] = entry.cell_map;
            c.map = entry.map;
          }
          c.group = reports::CellKeyOf(cell.dump());
          cell["seed"] = seed;
          c.json = cell.dump();
          c.key = reports::CellKeyOf(c.json);
          if (!keys.insert(c.key).second) continue;  // The same run twice: kept once.
          c.index = m.cells.size();
          m.cells.push_back(std::move(c));
          round_keys.push_back({si, seed_at, combo});
        }
        ++combo;
        std::size_t k = sweeps.size();
        while (k > 0 && ++at[k - 1] == sweeps[k - 1].size()) at[--k] = 0;
        if (k == 0) break;
      }
    }
  }
  if (order == "rounds") m.cells = InRounds(std::move(m.cells), round_keys);
  return m;
}

Matrix LoadMatrix(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error("cannot open matrix file " + path);
  std::stringstream text;
  text << in.rdbuf();
  return ParseMatrix(text.str(), path);
}

std::vector<std::size_t> ShardCells(std::size_t cell_count, std::size_t k, std::size_t n) {
  if (n == 0 || k >= n)
    throw Error("shard " + std::to_string(k) + "/" + std::to_string(n) +
                ": need 0 <= K < N (shards are numbered from 0)");
  std::vector<std::size_t> out;
  for (std::size_t i = k; i < cell_count; i += n) out.push_back(i);
  return out;
}

}  // namespace dfsr::bench
