#include "crackmesh/geometry/mesh.h"

#include "crackmesh/geometry/error.h"

namespace crackmesh::geometry {

Box3 bounding_box(const std::vector<Vec3>& points) {
  Box3 box;
  for (const Vec3& p : points) box.extend(p);
  return box;
}

void erase_triangles(SurfaceMesh& mesh, const std::vector<char>& erase) {
  std::size_t kept = 0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    if (!erase[t]) {
      mesh.triangles[kept] = mesh.triangles[t];
      if (!mesh.patch.empty()) mesh.patch[kept] = mesh.patch[t];
      ++kept;
    }
  mesh.triangles.resize(kept);
  if (!mesh.patch.empty()) mesh.patch.resize(kept);
}

void drop_unused_points(SurfaceMesh& mesh) {
  std::vector<Index> id(mesh.points.size(), NO_INDEX);
  for (const Triangle& f : mesh.triangles)
    for (Index v : f) id[v] = 0;
  Index n = 0;
  for (std::size_t v = 0; v < mesh.points.size(); ++v)
    if (id[v] == 0) {
      id[v] = n;
      mesh.points[n++] = mesh.points[v];
    }
  mesh.points.resize(n);
  for (Triangle& f : mesh.triangles)
    for (Index& v : f) v = id[v];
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
    case ErrorCode::Stopped:
      return "stopped";
  }
  return "error";
}

}  // namespace crackmesh::geometry
