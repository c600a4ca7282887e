// samples — closed triangulated surfaces made procedurally (no CAD kernel involved), for
// the volume mesher's tests and benchmarks. All are closed, manifold and wound outward
// (normals out of the solid); patch ids are given per function.
#pragma once

#include "crackmesh/geometry/mesh.h"

namespace crackmesh::samples {

// The box [0, size.x] x [0, size.y] x [0, size.z], each face an n_a by n_b grid of
// squares split into two triangles (cells per axis from `cells`). Patches: 0 x_min,
// 1 x_max, 2 y_min, 3 y_max, 4 z_min, 5 z_max. `grading` > 1 shrinks the cells
// geometrically toward the edge x = 0, y = 0 (ratio of the largest to the smallest cell).
geometry::SurfaceMesh box_surface(const geometry::Vec3& size, int nx, int ny, int nz, double grading = 1.0);

// Sphere of `radius` about `centre`: an icosahedron subdivided `levels` times and
// projected onto the sphere (20 * 4^levels triangles). Patch 0.
geometry::SurfaceMesh sphere_surface(const geometry::Vec3& centre, double radius, int levels);

// Torus about the z axis: tube centre radius R, tube radius r, nu x nv quads. Patch 0.
geometry::SurfaceMesh torus_surface(double R, double r, int nu, int nv);

// Closed cylinder of `radius` and `length` along unit `axis` from `base`, n around,
// rings along the axis chosen for near-equilateral triangles; caps are fans on a polar
// grid. Patches: 0 side, 1 base cap, 2 top cap.
geometry::SurfaceMesh cylinder_surface(const geometry::Vec3& base, const geometry::Vec3& axis, double radius,
                                       double length, int n);

// An open, curved crack surface with an elliptical border: over the disk of semi-axes c
// (along y) and a (along z) about (y0, z0), at x = x0 + bend (y - y0)^2; a polar grid of
// `rings` rings and `sectors` sectors, wound with its normal toward -x. Patch 0.
geometry::SurfaceMesh bent_ellipse_crack(double x0, double bend, double y0, double z0, double c, double a, int rings,
                                         int sectors);

// Reverses every triangle (a solid's surface becomes a void's).
void flip(geometry::SurfaceMesh& mesh);

// Appends `other` to `mesh` (points renumbered, patches shifted by `patch_offset`).
void append(geometry::SurfaceMesh& mesh, const geometry::SurfaceMesh& other, geometry::Index patch_offset = 0);

}  // namespace crackmesh::samples
