#include "crackmesh/surface/surface.h"

#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/io.h"

namespace crackmesh::surface {

geometry::SurfaceCheck check(const geometry::SurfaceMesh& mesh) { return geometry::check_closed_surface(mesh); }

geometry::SurfaceMesh read_closed_surface(const std::filesystem::path& path) {
  geometry::SurfaceMesh mesh = geometry::read_surface(path);
  const geometry::SurfaceCheck c = check(mesh);
  if (!c.ok())
    throw geometry::Error(geometry::ErrorCode::InvalidMesh,
                          path.string() + ": not the closed boundary of a solid:\n" + c.describe());
  return mesh;
}

}  // namespace crackmesh::surface
