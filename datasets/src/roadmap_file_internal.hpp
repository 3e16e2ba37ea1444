// What the roadmap file readers share: the binary magic and the consistency check.
#pragma once

#include <string>

#include "dfsr/datasets/roadmap_file.hpp"

namespace dfsr::datasets::internal {

/// The binary form's first 8 bytes.
inline constexpr char kRoadmapMagic[8] = {'D', 'F', 'S', 'R', 'M', 'A', 'P', '\0'};

/// Throws dfsr::Error "roadmap file 'PATH': PROBLEM".
[[noreturn]] void FailRoadmap(const std::string& path, const std::string& problem);

/// Checks a read file's contents (finite numbers, references, leaves); throws via FailRoadmap.
void ValidateRoadmapFile(const std::string& path, const RoadmapFile& file);

/// The JSON reader, on the file's bytes.
RoadmapFile ParseRoadmapJson(const std::string& path, const std::string& bytes);
/// The binary reader, on the file's bytes (which start with kRoadmapMagic).
RoadmapFile ParseRoadmapBinary(const std::string& path, const std::string& bytes);

}  // namespace dfsr::datasets::internal
