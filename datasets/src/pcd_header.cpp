// PCD header validation (format: pointclouds.org/documentation/tutorials/pcd_file_format).
#include "pcd_header.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include "dfsr/geometry/types.hpp"

namespace dfsr::datasets::detail {
namespace {

[[noreturn]] void Fail(const std::string& path, const std::string& problem) {
  throw Error("LoadPointCloudMap: '" + path + "': " + problem);
}

std::vector<std::string> Words(std::istringstream& fields) {
  std::vector<std::string> out;
  for (std::string w; fields >> w;) out.push_back(w);
  return out;
}

long long ToCount(const std::string& path, const std::string& key, const std::string& word) {
  try {
    std::size_t used = 0;
    const long long n = std::stoll(word, &used);
    if (used == word.size() && n >= 0) return n;
  } catch (const std::exception&) {
  }
  Fail(path, "header field " + key + " '" + word + "' is not a non-negative integer");
}

/// a * b, or an error naming `what` when it overflows (header numbers are the file's own).
long long Product(const std::string& path, long long a, long long b, const std::string& what) {
  long long out = 0;
  if (__builtin_mul_overflow(a, b, &out)) Fail(path, what + " is too large");
  return out;
}

std::uint32_t ReadU32(const std::string& bytes, std::size_t at) {
  std::uint32_t v = 0;
  std::memcpy(&v, bytes.data() + at, sizeof v);  // PCD binary data is little-endian
  return v;
}

}  // namespace

long long CheckPcdHeader(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, std::string("cannot open: ") + std::strerror(errno));
  std::ostringstream buf;
  buf << in.rdbuf();
  const std::string bytes = buf.str();
  if (bytes.empty()) Fail(path, "the file is empty");

  std::vector<std::string> fields;
  std::vector<long long> sizes;
  std::vector<long long> counts;
  std::size_t types = 0;
  long long width = -1;
  long long height = -1;
  long long points = -1;
  std::string data;
  std::size_t pos = 0;
  while (data.empty()) {
    const std::size_t end = bytes.find('\n', pos);
    if (end == std::string::npos)
      Fail(path, "header has no DATA line (not a PCD file, or truncated)");
    std::string line = bytes.substr(pos, end - pos);
    pos = end + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream s(line);
    std::string key;
    if (!(s >> key) || key[0] == '#') continue;
    const std::vector<std::string> words = Words(s);
    if (key == "VERSION" || key == "VIEWPOINT") continue;
    if (key == "FIELDS") {
      fields = words;
    } else if (key == "SIZE") {
      for (const auto& w : words) sizes.push_back(ToCount(path, key, w));
    } else if (key == "TYPE") {
      types = words.size();
    } else if (key == "COUNT") {
      for (const auto& w : words) counts.push_back(ToCount(path, key, w));
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      if (words.size() != 1) Fail(path, "header field " + key + " needs one value");
      const long long n = ToCount(path, key, words[0]);
      (key == "WIDTH" ? width : key == "HEIGHT" ? height : points) = n;
    } else if (key == "DATA") {
      if (words.size() != 1) Fail(path, "header field DATA needs one value");
      data = words[0];
    } else {
      Fail(path, "not a PCD file (unknown header line '" + line.substr(0, 40) + "')");
    }
  }
  for (const char* axis : {"x", "y", "z"}) {
    if (std::find(fields.begin(), fields.end(), axis) == fields.end()) {
      Fail(path, std::string("FIELDS has no '") + axis + "'");
    }
  }
  if (counts.empty()) counts.assign(fields.size(), 1);
  if (sizes.size() != fields.size() || types != fields.size() || counts.size() != fields.size()) {
    Fail(path, "SIZE, TYPE and COUNT must have one entry per FIELDS entry (" +
                   std::to_string(fields.size()) + ")");
  }
  const long long grid = Product(path, width, std::max(1LL, height), "WIDTH x HEIGHT");
  if (points < 0) {
    if (width < 0) Fail(path, "header has neither POINTS nor WIDTH");
    points = grid;
  }
  if (width >= 0 && grid != points) {
    Fail(path, "header says POINTS " + std::to_string(points) +
                   " but WIDTH x HEIGHT = " + std::to_string(grid));
  }
  long long point_bytes = 0;
  for (std::size_t f = 0; f < fields.size(); ++f) {
    const long long field_bytes = Product(path, sizes[f], counts[f], "SIZE x COUNT");
    if (__builtin_add_overflow(point_bytes, field_bytes, &point_bytes))
      Fail(path, "the bytes per point are too many");
  }
  const std::size_t available = bytes.size() - pos;
  const auto held = [&](long long n) {
    return "header says " + std::to_string(points) + " points, the data holds " +
           std::to_string(n) + " (truncated file or lying header)";
  };
  if (data == "ascii") {
    long long lines = 0;
    std::istringstream rest(bytes.substr(pos));
    for (std::string line; std::getline(rest, line);) {
      if (line.find_first_not_of(" \t\r") != std::string::npos) ++lines;
    }
    if (lines < points) Fail(path, held(lines));
  } else if (data == "binary") {
    const long long whole = point_bytes > 0 ? static_cast<long long>(available) / point_bytes : 0;
    if (whole < points) Fail(path, held(whole));
  } else if (data == "binary_compressed") {
    if (points == 0) return 0;
    if (available < 8) Fail(path, "binary_compressed data truncated (no size words)");
    const std::uint32_t compressed = ReadU32(bytes, pos);
    const std::uint32_t uncompressed = ReadU32(bytes, pos + 4);
    if (static_cast<long long>(uncompressed) !=
        Product(path, points, point_bytes, "POINTS x bytes per point")) {
      Fail(path, "header says " + std::to_string(points) + " points of " +
                     std::to_string(point_bytes) + " bytes, the compressed block unpacks to " +
                     std::to_string(uncompressed) + " bytes (corrupt file or lying header)");
    }
    if (available - 8 < compressed) {
      Fail(path, "binary_compressed data truncated (" + std::to_string(available - 8) + " of " +
                     std::to_string(compressed) + " bytes)");
    }
  } else {
    Fail(path, "DATA '" + data + "' is none of ascii, binary, binary_compressed");
  }
  return points;
}

}  // namespace dfsr::datasets::detail
