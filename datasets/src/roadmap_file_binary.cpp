// The binary form of roadmap files: little-endian whatever the machine, sections with their
// lengths, and a trailing FNV-1a checksum of every byte before it (docs/FORMATS.md).
#include <bit>
#include <cerrno>
#include <cstring>
#include <fstream>

#include "dfsr/datasets/roadmap_file.hpp"
#include "dfsr/geometry/atomic_file.hpp"
#include "dfsr/geometry/fnv1a.hpp"
#include "roadmap_file_internal.hpp"

namespace dfsr::datasets {
namespace {

/// Section tags: four ASCII characters, read as a little-endian u32.
constexpr std::uint32_t Tag(const char (&s)[5]) {
  return static_cast<std::uint32_t>(static_cast<unsigned char>(s[0])) |
         static_cast<std::uint32_t>(static_cast<unsigned char>(s[1])) << 8U |
         static_cast<std::uint32_t>(static_cast<unsigned char>(s[2])) << 16U |
         static_cast<std::uint32_t>(static_cast<unsigned char>(s[3])) << 24U;
}
constexpr std::uint32_t kMeta = Tag("META");
constexpr std::uint32_t kVars = Tag("VARS");
constexpr std::uint32_t kStat = Tag("STAT");
constexpr std::uint32_t kNode = Tag("NODE");
constexpr std::uint32_t kEdge = Tag("EDGE");
constexpr std::size_t kHeaderBytes = 8 + 4 + 4;  // magic, version, section count
constexpr std::size_t kSectionHeaderBytes = 4 + 8;

class ByteWriter {
 public:
  void U8(std::uint8_t v) { bytes_.push_back(static_cast<char>(v)); }
  void U32(std::uint32_t v) { Le(v, 4); }
  void I32(std::int32_t v) { Le(static_cast<std::uint32_t>(v), 4); }
  void U64(std::uint64_t v) { Le(v, 8); }
  void F64(double v) { Le(std::bit_cast<std::uint64_t>(v), 8); }
  void Str(const std::string& s) {
    U32(static_cast<std::uint32_t>(s.size()));
    bytes_ += s;
  }
  void Raw(const std::string& s) { bytes_ += s; }
  const std::string& bytes() const { return bytes_; }

 private:
  void Le(std::uint64_t v, int n) {
    for (int b = 0; b < n; ++b) bytes_.push_back(static_cast<char>((v >> (8 * b)) & 0xFFU));
  }
  std::string bytes_;
};

/// A bounds-checked cursor over [begin, end) of the file's bytes.
class ByteReader {
 public:
  ByteReader(const std::string& path, const std::string& bytes, std::size_t begin, std::size_t end,
             const char* where)
      : path_(path), bytes_(bytes), pos_(begin), end_(end), where_(where) {}
  std::uint8_t U8() { return static_cast<std::uint8_t>(Le(1)); }
  std::uint32_t U32() { return static_cast<std::uint32_t>(Le(4)); }
  std::int32_t I32() { return static_cast<std::int32_t>(static_cast<std::uint32_t>(Le(4))); }
  std::uint64_t U64() { return Le(8); }
  double F64() { return std::bit_cast<double>(Le(8)); }
  std::string Str() {
    const std::uint32_t n = U32();
    Need(n);
    std::string s = bytes_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  /// A count of items of at least `item_bytes` each: refused if they cannot fit.
  std::uint32_t Count(std::size_t item_bytes) {
    const std::uint32_t n = U32();
    if (static_cast<std::uint64_t>(n) * item_bytes > end_ - pos_) Short();
    return n;
  }
  void RequireEnd() const {
    if (pos_ != end_) {
      internal::FailRoadmap(path_, std::string("section ") + where_ + " has " +
                                       std::to_string(end_ - pos_) + " unread bytes");
    }
  }

 private:
  [[noreturn]] void Short() const {
    internal::FailRoadmap(
        path_, std::string("section ") + where_ + " is shorter than its contents (corrupt)");
  }
  void Need(std::size_t n) const {
    if (n > end_ - pos_) Short();
  }
  std::uint64_t Le(int n) {
    Need(static_cast<std::size_t>(n));
    std::uint64_t v = 0;
    for (int b = 0; b < n; ++b)
      v |= static_cast<std::uint64_t>(static_cast<unsigned char>(bytes_[pos_ + b])) << (8 * b);
    pos_ += static_cast<std::size_t>(n);
    return v;
  }
  const std::string& path_;
  const std::string& bytes_;
  std::size_t pos_;
  std::size_t end_;
  const char* where_;
};

void Section(ByteWriter& out, std::uint32_t tag, const ByteWriter& payload) {
  out.U32(tag);
  out.U64(payload.bytes().size());
  out.Raw(payload.bytes());
}

}  // namespace

void WriteRoadmapBinary(const std::string& path, const RoadmapFile& file) {
  ByteWriter meta;
  const RoadmapMapInfo& m = file.map;
  meta.Str(m.source);
  meta.Str(m.frame);
  meta.F64(m.resolution);
  for (const int d : m.dims) meta.I32(d);
  for (const double o : m.origin) meta.F64(o);
  for (const double o : m.world_offset) meta.F64(o);
  meta.F64(m.robot_radius);
  meta.U64(m.checksum);
  ByteWriter vars;
  vars.U32(static_cast<std::uint32_t>(file.variants.size()));
  for (const auto& [seam, spec] : file.variants) {
    vars.Str(seam);
    vars.Str(spec);
  }
  ByteWriter stat;
  stat.U32(static_cast<std::uint32_t>(file.statistics.size()));
  for (const auto& [key, value] : file.statistics) {
    stat.Str(key);
    stat.F64(value);
  }
  ByteWriter nodes;
  nodes.U32(static_cast<std::uint32_t>(file.nodes.size()));
  for (const RoadmapFileNode& n : file.nodes) {
    nodes.I32(n.id);
    nodes.I32(n.parent);
    nodes.I32(n.root);
    nodes.U8(n.leaf ? 1 : 0);
    nodes.U32(static_cast<std::uint32_t>(n.rows.size()));
    for (const HRow& r : n.rows)
      for (const double v : r) nodes.F64(v);
  }
  ByteWriter edges;
  edges.U32(static_cast<std::uint32_t>(file.edges.size()));
  for (const RoadmapFileEdge& e : file.edges) {
    edges.I32(e.a);
    edges.I32(e.b);
    for (const double v : e.door) edges.F64(v);
    edges.F64(e.width);
    edges.F64(e.cost);
  }
  ByteWriter out;
  out.Raw(std::string(internal::kRoadmapMagic, 8));
  out.U32(static_cast<std::uint32_t>(file.version));
  out.U32(5);
  Section(out, kMeta, meta);
  Section(out, kVars, vars);
  Section(out, kStat, stat);
  Section(out, kNode, nodes);
  Section(out, kEdge, edges);
  Fnv1a h;
  h.AddString(out.bytes());
  out.U64(h.value());
  WriteFileAtomically(path, out.bytes());
}

namespace internal {

RoadmapFile ParseRoadmapBinary(const std::string& path, const std::string& bytes) {
  if (bytes.size() < kHeaderBytes + 8) FailRoadmap(path, "truncated (shorter than a header)");
  if (bytes.compare(0, 8, kRoadmapMagic, 8) != 0) FailRoadmap(path, "wrong magic");
  ByteReader head(path, bytes, 8, kHeaderBytes, "header");
  RoadmapFile f;
  f.version = static_cast<int>(head.U32());
  if (f.version != kRoadmapFileVersion) {
    FailRoadmap(path, "version " + std::to_string(f.version) +
                          " is not supported (this dfsr reads " +
                          std::to_string(kRoadmapFileVersion) + ")");
  }
  const std::uint32_t sections = head.U32();
  // Walk the section table first: a truncated file is named as such, not as a bad checksum.
  struct Span {
    std::uint32_t tag;
    std::size_t begin, end;
  };
  std::vector<Span> spans;
  std::size_t pos = kHeaderBytes;
  for (std::uint32_t s = 0; s < sections; ++s) {
    if (bytes.size() - pos < kSectionHeaderBytes + 8)
      FailRoadmap(path, "truncated (ends in section " + std::to_string(s) + "'s header)");
    ByteReader sh(path, bytes, pos, pos + kSectionHeaderBytes, "table");
    const std::uint32_t tag = sh.U32();
    const std::uint64_t length = sh.U64();
    pos += kSectionHeaderBytes;
    if (length > bytes.size() - pos - 8) {
      FailRoadmap(path, "truncated (section " + std::to_string(s) + " announces " +
                            std::to_string(length) + " bytes, " +
                            std::to_string(bytes.size() - pos - 8) + " remain)");
    }
    spans.push_back({tag, pos, pos + static_cast<std::size_t>(length)});
    pos += static_cast<std::size_t>(length);
  }
  if (pos + 8 != bytes.size()) {
    FailRoadmap(path, std::to_string(bytes.size() - pos - 8) +
                          " bytes between the last section and the checksum (corrupt)");
  }
  ByteReader tail(path, bytes, pos, pos + 8, "checksum");
  const std::uint64_t stored = tail.U64();
  const std::uint64_t actual = Fnv1a().AddString(std::string_view(bytes).substr(0, pos)).value();
  if (stored != actual) FailRoadmap(path, "checksum mismatch (the file is corrupt)");

  bool seen[5] = {false, false, false, false, false};
  for (const Span& s : spans) {
    if (s.tag == kMeta) {
      ByteReader r(path, bytes, s.begin, s.end, "META");
      f.map.source = r.Str();
      f.map.frame = r.Str();
      f.map.resolution = r.F64();
      for (int& d : f.map.dims) d = r.I32();
      for (double& o : f.map.origin) o = r.F64();
      for (double& o : f.map.world_offset) o = r.F64();
      f.map.robot_radius = r.F64();
      f.map.checksum = r.U64();
      r.RequireEnd();
      seen[0] = true;
    } else if (s.tag == kVars) {
      ByteReader r(path, bytes, s.begin, s.end, "VARS");
      for (std::uint32_t n = r.Count(8); n > 0; --n) {
        std::string seam = r.Str();
        f.variants[seam] = r.Str();
      }
      r.RequireEnd();
      seen[1] = true;
    } else if (s.tag == kStat) {
      ByteReader r(path, bytes, s.begin, s.end, "STAT");
      for (std::uint32_t n = r.Count(12); n > 0; --n) {
        std::string key = r.Str();
        f.statistics[key] = r.F64();
      }
      r.RequireEnd();
      seen[2] = true;
    } else if (s.tag == kNode) {
      ByteReader r(path, bytes, s.begin, s.end, "NODE");
      const std::uint32_t n = r.Count(17);
      f.nodes.reserve(n);
      for (std::uint32_t i = 0; i < n; ++i) {
        RoadmapFileNode node;
        node.id = r.I32();
        node.parent = r.I32();
        node.root = r.I32();
        const std::uint8_t leaf = r.U8();
        if (leaf > 1) FailRoadmap(path, "node " + std::to_string(node.id) + ": bad leaf flag");
        node.leaf = leaf == 1;
        node.rows.resize(r.Count(32));
        for (HRow& row : node.rows)
          for (double& v : row) v = r.F64();
        f.nodes.push_back(std::move(node));
      }
      r.RequireEnd();
      seen[3] = true;
    } else if (s.tag == kEdge) {
      ByteReader r(path, bytes, s.begin, s.end, "EDGE");
      const std::uint32_t n = r.Count(48);
      f.edges.resize(n);
      for (RoadmapFileEdge& e : f.edges) {
        e.a = r.I32();
        e.b = r.I32();
        for (double& v : e.door) v = r.F64();
        e.width = r.F64();
        e.cost = r.F64();
      }
      r.RequireEnd();
      seen[4] = true;
    }  // Other tags: sections of later minor additions, skipped.
  }
  const char* names[5] = {"META", "VARS", "STAT", "NODE", "EDGE"};
  for (int i = 0; i < 5; ++i)
    if (!seen[i]) FailRoadmap(path, std::string("missing section ") + names[i]);
  return f;
}

}  // namespace internal
}  // namespace dfsr::datasets
