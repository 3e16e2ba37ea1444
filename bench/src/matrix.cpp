#include "dfsr/bench/matrix.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string_view>
#include <utility>

#include <nlohmann/json.hpp>

#include "dfsr/bench/named_configs.hpp"
#include "dfsr/geometry/types.hpp"
#include "dfsr/reports/results_db.hpp"
#include "dfsr/variants/capabilities.hpp"
#include "dfsr/variants/seams.hpp"

namespace dfsr::bench {
namespace {

using Json = nlohmann::json;  // Sorted keys: dump() is canonical.

/// Ranges expand to at most this many values: a typo like step 0.0001 fails loudly.
constexpr std::size_t kMaxRangeValues = 10000;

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
      {"root_graph", true, 0.0, 1.0, false, 1.0},
  };
  return params;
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
  static double Round(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.12g", x);
    return std::stod(buf);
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

}  // namespace

RunConfig MatrixCell::ToRunConfig() const {
  RunConfig c;
  c.config = config;
  c.variants = variants;
  c.polyhedronization.target_coverage = coverage;
  c.coverage = coverage;  // The cell's, also over a scenario's own.
  c.check_every = check_every;
  c.threads = threads;
  c.batch_ticks = batch_ticks;
  c.roadmap.doors.root_graph = root_graph;
  return c;
}

Matrix ParseMatrix(const std::string& text, const std::string& origin) {
  const Parser p(origin);
  Json j;
  try {
    j = Json::parse(text, nullptr, true, /*ignore_comments=*/true);
  } catch (const Json::parse_error& e) {
    p.Fail("", std::string("is not valid JSON: ") + e.what());
  }
  if (!j.is_object()) p.Fail("", "must be a JSON object");
  p.OnlyKeys(j, "",
             {"name", "description", "scenarios", "seeds", "variants", "configs", "parameters",
              "check_every", "threads", "real_map"});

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
  std::vector<std::string> scenarios;
  for (const auto& [name, path] : p.Strings(j["scenarios"], "scenarios")) {
    const auto names = datasets::ScenarioNames();
    if (std::find(names.begin(), names.end(), name) == names.end()) {
      std::string list;
      for (const auto& n : names) list += " " + n;
      p.Fail(path, "unknown scenario '" + name + "'; valid:" + list);
    }
    if (std::find(scenarios.begin(), scenarios.end(), name) != scenarios.end())
      p.Fail(path, "repeats scenario '" + name + "'");
    scenarios.push_back(name);
  }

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

  const int check_every =
      j.contains("check_every")
          ? static_cast<int>(p.Integer(j["check_every"], "check_every", 0, 1000000))
          : RunConfig{}.check_every;
  const int threads =
      j.contains("threads") ? static_cast<int>(p.Integer(j["threads"], "threads", 0, 1024)) : 1;
  const std::string real_map = j.contains("real_map") ? p.String(j["real_map"], "real_map") : "";

  m.json = j.dump();
  std::set<std::string> keys;
  for (const std::string& scenario : scenarios) {
    for (std::size_t ci = 0; ci < configs.size(); ++ci) {
      const Config& cfg = configs[ci];
      const std::vector<std::vector<double>>& sweeps = config_sweeps[ci];
      std::vector<std::size_t> at(sweeps.size(), 0);
      while (true) {
        for (const std::uint64_t seed : seeds) {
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
            // Not given: a scenario's own coverage (the paper-scale ones) is the cell's, so the
            // cell says what runs.
            if (std::isnan(x))
              x = datasets::ScenarioRoadmapOf(scenario).target_coverage.value_or(q.fallback);
            if (q.integer)
              params[q.key] = static_cast<long long>(x);
            else
              params[q.key] = x;
          }
          datasets::ScenarioOptions& o = c.scenario_options;
          o.scale = params["scale"].get<double>();
          o.obstacles = params["obstacles"].get<int>();
          o.ticks = params["ticks"].get<int>();
          o.robot_radius = params["robot_radius"].get<double>();
          o.obstacle_speed = params["obstacle_speed"].get<double>();
          c.coverage = params["coverage"].get<double>();
          c.batch_ticks = params["batch_ticks"].get<int>() != 0;
          // Only when on: cells that do not use it keep their keys (and stored results).
          if (!c.batch_ticks) params.erase("batch_ticks");
          c.root_graph = params["root_graph"].get<int>() != 0;
          if (c.root_graph) params.erase("root_graph");  // Only when off, as batch_ticks.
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
          c.group = reports::CellKeyOf(cell.dump());
          cell["seed"] = seed;
          c.json = cell.dump();
          c.key = reports::CellKeyOf(c.json);
          if (!keys.insert(c.key).second) continue;  // The same run twice: kept once.
          c.index = m.cells.size();
          m.cells.push_back(std::move(c));
        }
        std::size_t k = sweeps.size();
        while (k > 0 && ++at[k - 1] == sweeps[k - 1].size()) at[--k] = 0;
        if (k == 0) break;
      }
    }
  }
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
