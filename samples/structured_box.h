// samples — a structured tetrahedral mesh of a box, made without any mesher.
//
// The box [0, size.x] x [0, size.y] x [0, size.z] is cut into nx by ny by nz cells, each
// cell into six tets around its main diagonal (Kuhn's subdivision, conforming because
// every cell uses the same diagonal). Interior points may be moved by a deterministic
// jitter, a fraction of the cell size, to give a mesh of varied quality. Boundary
// triangles carry the box face as patch: 0 x_min, 1 x_max, 2 y_min, 3 y_max, 4 z_min,
// 5 z_max; every tet is region 0.
#pragma once

#include "crackmesh/geometry/mesh.h"

namespace crackmesh::samples {

struct BoxParams {
  geometry::Vec3 size{1.0, 1.0, 1.0};  // box extent, model units
  int nx = 4, ny = 4, nz = 4;           // cells per axis (>= 1)
  double jitter = 0.0;                  // interior point displacement, fraction of the cell size (< 0.15)
  unsigned seed = 1;                    // jitter seed
};

geometry::TetMesh structured_box(const BoxParams& params);

// The boundary of a mesh as a surface (its points and boundary triangles).
geometry::SurfaceMesh boundary_surface(const geometry::TetMesh& mesh);

}  // namespace crackmesh::samples
