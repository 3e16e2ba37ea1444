// The obstacle-track CSV reader: header, fields, per-obstacle time order, the map's frame.
#include "dfsr/datasets/obstacle_csv.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

namespace dfsr::datasets {
namespace {

enum Column { kT, kId, kX, kY, kZ, kQw, kQx, kQy, kQz, kHx, kHy, kHz, kColumnCount };

class CsvReader {
 public:
  CsvReader(std::string path, const ObstacleCsvOptions& options)
      : path_(std::move(path)), options_(options), rotation_(options.rotation) {}

  std::vector<DynamicObstacle> Read() {
    std::ifstream in(path_, std::ios::binary);
    if (!in) Fail(0, "cannot open the file");
    std::string line;
    int number = 0;
    bool header = false;
    while (std::getline(in, line)) {
      ++number;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      const std::string text = Trim(line);
      if (text.empty() || text[0] == '#') continue;  // blank lines and comments
      if (!header) {
        ReadHeader(text, number);
        header = true;
      } else {
        ReadRow(text, number);
      }
    }
    if (!header) Fail(0, "no header line (expected columns such as t,id,x,y,z)");
    if (obstacles_.empty()) Fail(0, "no rows after the header");
    for (const Track& t : obstacles_) {
      if (t.obstacle.track.size() < 2)
        Fail(t.first_line, "obstacle '" + t.id +
                               "' has a single row; a track needs two or more "
                               "(give a still obstacle two rows with the same pose)");
    }
    std::vector<DynamicObstacle> out;
    for (Track& t : obstacles_) out.push_back(std::move(t.obstacle));
    return out;
  }

 private:
  struct Track {
    std::string id;
    int first_line = 0;
    int last_line = 0;
    DynamicObstacle obstacle;
  };

  [[noreturn]] void Fail(int line, const std::string& problem) const {
    throw Error("obstacle CSV '" + path_ + "'" + (line > 0 ? " line " + std::to_string(line) : "") +
                ": " + problem);
  }

  static std::string Trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t");
    if (b == std::string::npos) return "";
    return s.substr(b, s.find_last_not_of(" \t") - b + 1);
  }

  static std::vector<std::string> Split(const std::string& text) {
    std::vector<std::string> fields;
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = text.find(',', start);
      fields.push_back(Trim(text.substr(start, comma - start)));
      if (comma == std::string::npos) return fields;
      start = comma + 1;
    }
  }

  void ReadHeader(const std::string& text, int line) {
    const std::vector<std::string>& known = ObstacleCsvColumns();
    std::string list;
    for (const std::string& k : known) list += (list.empty() ? "" : ",") + k;
    header_ = Split(text);
    field_of_.assign(kColumnCount, -1);
    for (std::size_t f = 0; f < header_.size(); ++f) {
      const auto it = std::find(known.begin(), known.end(), header_[f]);
      if (it == known.end()) Fail(line, "unknown column '" + header_[f] + "'; known: " + list);
      const auto c = static_cast<std::size_t>(it - known.begin());
      if (field_of_[c] >= 0) Fail(line, "column '" + header_[f] + "' appears twice");
      field_of_[c] = static_cast<int>(f);
    }
    for (const Column c : {kT, kId, kX, kY, kZ})
      if (field_of_[c] < 0)
        Fail(line, "no column '" + known[c] + "' (required: t,id,x,y,z; known: " + list + ")");
    RequireAllOrNone(line, {kQw, kQx, kQy, kQz});
    RequireAllOrNone(line, {kHx, kHy, kHz});
    if (field_of_[kHx] < 0 && !options_.default_half)
      Fail(line, "no half-extent columns hx,hy,hz and no default obstacle size given");
  }

  void RequireAllOrNone(int line, const std::vector<Column>& group) {
    const std::vector<std::string>& known = ObstacleCsvColumns();
    std::string names, missing;
    bool any = false;
    for (const Column c : group) {
      names += (names.empty() ? "" : ",") + known[c];
      if (field_of_[c] >= 0)
        any = true;
      else
        missing += (missing.empty() ? "" : ",") + known[c];
    }
    if (any && !missing.empty())
      Fail(line, "columns " + names + " come together; missing " + missing);
  }

  double Number(const std::vector<std::string>& fields, Column c, int line) const {
    const std::string& s = fields[static_cast<std::size_t>(field_of_[c])];
    const std::string& name = ObstacleCsvColumns()[c];
    if (s.empty()) Fail(line, "column '" + name + "' is empty");
    char* end = nullptr;
    const double x = std::strtod(s.c_str(), &end);
    if (end != s.c_str() + s.size())
      Fail(line, "column '" + name + "': '" + s + "' is not a number");
    if (!std::isfinite(x)) Fail(line, "column '" + name + "': '" + s + "' is not a finite number");
    return x;
  }

  void ReadRow(const std::string& text, int line) {
    const std::vector<std::string> fields = Split(text);
    if (fields.size() != header_.size()) {
      Fail(line, std::to_string(fields.size()) + " fields, the header has " +
                     std::to_string(header_.size()) +
                     (fields.size() < header_.size() ? " (a truncated line?)" : ""));
    }
    const std::string& id = fields[static_cast<std::size_t>(field_of_[kId])];
    if (id.empty()) Fail(line, "column 'id' is empty");
    TrackPose pose;
    pose.t = Number(fields, kT, line);
    if (pose.t < 0.0)
      Fail(line, "time " + fields[static_cast<std::size_t>(field_of_[kT])] +
                     " s is negative (times count from the start of the run)");
    const Vec3 file_center(Number(fields, kX, line), Number(fields, kY, line),
                           Number(fields, kZ, line));
    pose.center = options_.rotation * file_center - options_.shift;
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    if (field_of_[kQw] >= 0) {
      q = Eigen::Quaterniond(Number(fields, kQw, line), Number(fields, kQx, line),
                             Number(fields, kQy, line), Number(fields, kQz, line));
      const double norm = q.norm();
      if (!(std::abs(norm - 1.0) <= options_.quaternion_tolerance)) {
        std::ostringstream s;
        s << "quaternion (qw,qx,qy,qz) has norm " << norm << "; a unit quaternion is needed "
          << "(within " << options_.quaternion_tolerance << ")";
        Fail(line, s.str());
      }
      q.normalize();
    }
    pose.rotation = (rotation_ * q).normalized();
    if (field_of_[kHx] >= 0) {
      pose.half =
          Vec3(Number(fields, kHx, line), Number(fields, kHy, line), Number(fields, kHz, line));
      if ((pose.half.array() <= 0.0).any()) Fail(line, "half-extents hx,hy,hz must be > 0");
    } else {
      pose.half = *options_.default_half;
    }

    auto [it, fresh] = index_of_.try_emplace(id, obstacles_.size());
    if (fresh) {
      Track t;
      t.id = id;
      t.first_line = line;
      t.obstacle.kind = "track";
      t.obstacle.half = pose.half;
      obstacles_.push_back(std::move(t));
    }
    Track& t = obstacles_[it->second];
    if (!t.obstacle.track.empty() && !(pose.t > t.obstacle.track.back().t)) {
      std::ostringstream s;
      s << "time " << pose.t << " s of obstacle '" << id << "' is not after its previous row's "
        << t.obstacle.track.back().t << " s (line " << t.last_line
        << "); an obstacle's rows must be in increasing time order";
      Fail(line, s.str());
    }
    t.last_line = line;
    t.obstacle.track.push_back(pose);
  }

  std::string path_;
  const ObstacleCsvOptions& options_;
  Eigen::Quaterniond rotation_;  ///< options_.rotation as a quaternion.
  std::vector<std::string> header_;
  std::vector<int> field_of_;  ///< Column -> field index, -1 if absent.
  std::map<std::string, std::size_t> index_of_;
  std::vector<Track> obstacles_;
};

}  // namespace

const std::vector<std::string>& ObstacleCsvColumns() {
  static const std::vector<std::string> columns = {"t",  "id", "x",  "y",  "z",  "qw",
                                                   "qx", "qy", "qz", "hx", "hy", "hz"};
  return columns;
}

std::vector<DynamicObstacle> ReadObstacleCsv(const std::string& path,
                                             const ObstacleCsvOptions& options) {
  if (!options.rotation.allFinite() || !options.shift.allFinite() ||
      (options.default_half &&
       (!options.default_half->allFinite() || (options.default_half->array() <= 0.0).any())))
    throw Error("obstacle CSV '" + path + "': bad options (frame or default size)");
  return CsvReader(path, options).Read();
}

}  // namespace dfsr::datasets
