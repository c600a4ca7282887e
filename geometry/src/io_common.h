// Private helpers shared by the format readers and writers.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "crackmesh/geometry/mesh.h"

namespace crackmesh::geometry::io_detail {

// Lower-case extension with the dot, e.g. ".stl".
std::string extension_of(const std::filesystem::path& path);

// "patch_12" -> 12 (also region_12 with prefix "region"); nullopt otherwise.
std::optional<Index> parse_label(std::string_view label, std::string_view prefix);

// Assigns patch ids to group names in order of appearance: "patch_<n>" keeps n, any
// other name gets the smallest id not used so far, and its name is recorded.
class LabelIds {
 public:
  explicit LabelIds(std::string prefix) : prefix_(std::move(prefix)) {}
  Index id_of(const std::string& name, std::map<Index, std::string>& names);

 private:
  std::string prefix_;
  std::map<std::string, Index> ids_;
  std::map<Index, bool> used_;
};

// Throws FileFormat when a surface has no triangles, or a point id is out of range.
void check_indices(const std::string& path, Index nb_points, const std::vector<Triangle>& triangles);

}  // namespace crackmesh::geometry::io_detail
