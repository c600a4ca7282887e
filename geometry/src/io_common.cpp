#include "io_common.h"

#include <algorithm>
#include <cctype>
#include <charconv>

#include "crackmesh/geometry/error.h"

namespace crackmesh::geometry::io_detail {

std::string extension_of(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

std::optional<Index> parse_label(std::string_view label, std::string_view prefix) {
  if (label.size() <= prefix.size() + 1 || label.substr(0, prefix.size()) != prefix || label[prefix.size()] != '_')
    return std::nullopt;
  const std::string_view digits = label.substr(prefix.size() + 1);
  Index value = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (ec != std::errc() || end != digits.data() + digits.size() || value < 0) return std::nullopt;
  return value;
}

Index LabelIds::id_of(const std::string& name, std::map<Index, std::string>& names) {
  if (const auto it = ids_.find(name); it != ids_.end()) return it->second;
  Index id;
  if (const auto parsed = parse_label(name, prefix_)) {
    id = *parsed;
  } else {
    id = 0;
    while (used_.count(id)) ++id;
    if (!name.empty()) names[id] = name;
  }
  used_[id] = true;
  ids_[name] = id;
  return id;
}

void check_indices(const std::string& path, Index nb_points, const std::vector<Triangle>& triangles) {
  if (triangles.empty()) throw Error(ErrorCode::FileFormat, path + ": contains no triangles");
  for (std::size_t t = 0; t < triangles.size(); ++t)
    for (Index v : triangles[t])
      if (v < 0 || v >= nb_points)
        throw Error(ErrorCode::FileFormat, path + ": triangle " + std::to_string(t) + " uses point " +
                                               std::to_string(v) + ", out of range [0, " +
                                               std::to_string(nb_points - 1) + "]");
}

}  // namespace crackmesh::geometry::io_detail
