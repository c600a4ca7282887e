#include "crackmesh/geometry/mesh.h"

#include "crackmesh/geometry/error.h"

namespace crackmesh::geometry {

Box3 bounding_box(const std::vector<Vec3>& points) {
  Box3 box;
  for (const Vec3& p : points) box.extend(p);
  return box;
}

std::string patch_name(const std::map<Index, std::string>& names, Index id, const char* prefix) {
  const auto it = names.find(id);
  if (it != names.end() && !it->second.empty()) return it->second;
  return std::string(prefix) + "_" + std::to_string(id);
}

const char* error_code_name(ErrorCode code) {
  switch (code) {
    case ErrorCode::FileNotFound:
      return "file not found";
    case ErrorCode::FileFormat:
      return "file format error";
    case ErrorCode::UnsupportedFormat:
      return "unsupported format";
    case ErrorCode::FileWrite:
      return "write error";
    case ErrorCode::InvalidMesh:
      return "invalid mesh";
    case ErrorCode::InvalidArgument:
      return "invalid argument";
    case ErrorCode::MeshingFailed:
      return "meshing failed";
  }
  return "error";
}

}  // namespace crackmesh::geometry
