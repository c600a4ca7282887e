// crackmesh::fracture — stress-intensity factors along the crack fronts of a mesh, from a
// linear-elastic CalculiX solution on its quadratic (quarter-point) tets, by displacement
// correlation. A stage of its own: a FE code that computes K on a crackmesh mesh needs
// only this and the geometry types.
#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "crackmesh/geometry/mesh.h"

namespace crackmesh::fracture {

// A cracked mesh and the names of its CAD faces (by patch id; primitives name theirs).
struct Model {
  geometry::TetMesh mesh;
  geometry::CrackedSurface cracked;  // the boundary with its cracks, on the mesh's first points
  std::map<int, std::string> face_names;
};

// A uniform traction on faces, and a support of faces. A face is a CAD face id (as text),
// a face name or a patch name; `label` names the entry in messages ("analysis.loads[0]").
struct FaceLoad {
  std::vector<std::string> faces;
  geometry::Vec3 traction;
  std::string label;
};
struct FaceSupport {
  std::vector<std::string> faces;
  std::array<bool, 3> fix{false, false, false};
  std::string label;
};
struct Analysis {
  double young = 0.0, poisson = 0.0;
  std::vector<FaceLoad> loads;
  std::vector<FaceSupport> supports;  // none: six rigid-body constraints
};

struct FrontPointSif {
  geometry::Index point = geometry::NO_INDEX;
  geometry::Vec3 at;
  double s = 0.0;  // arc length along the front from its first point
  // The point's frame: the crack's normal (toward its upper side), the direction ahead of
  // the front in the crack's plane, and the tangent along the front (ahead = normal x tangent).
  geometry::Vec3 normal, ahead, tangent;
  double k1 = 0.0, k2 = 0.0, k3 = 0.0;
  int edges = 0;  // crack-face node pairs the value is extrapolated from
  // At the free-surface ends of an open front: K extrapolated along the front from the
  // interior (see displacement_correlation); raw_k* keep the point's own values.
  bool extrapolated = false;
  double raw_k1 = 0.0, raw_k2 = 0.0, raw_k3 = 0.0;
};

struct FrontSif {
  std::string crack;
  bool closed = true;
  std::vector<FrontPointSif> points;
};

// The CalculiX deck of a quadratic cracked mesh: C3D10 elements, the material, the loads
// of `analysis` as consistent nodal forces on the named faces' 6-node triangles, its
// supports (or, when it has none, the six rigid-body constraints on three far-apart
// boundary points), and the displacements of the crack faces' nodes printed. Throws
// geometry::Error{InvalidArgument} for a mesh that is not quadratic or a face that names
// nothing.
std::string calculix_deck(const Model& model, const Analysis& analysis);

// K_I, K_II, K_III at every front point by displacement correlation (extrapolation): for
// each pair of crack-face nodes (corners and edge points, upper and lower copies) in a band
// behind the point (r, the distance to the front, from 1.5 to 6 front edge lengths; within
// one edge length of the point along the front), the apparent values K_I = E / (8 (1 - nu^2)) sqrt(2 pi / r) d_n,
// K_II likewise from the sliding d_b and K_III = E / (8 (1 + nu)) sqrt(2 pi / r) d_t, where
// d is the upper minus the lower node's displacement in the front's frame (n the crack
// normal, b ahead of the front in the crack plane, t along it); then a least-squares line
// in r extrapolated to r = 0. `u` holds the displacement of every mesh point (NaN where
// unknown); a point without samples gets NaN. An open front ends on the free surface, where
// the crack tip's sqrt(r) field gives way to the surface's vertex singularity within about
// a front edge: the points closer to an end than 1.5 front edges take the value of the least-
// squares line through the next four front edge lengths of points, along the front
// (`extrapolated`, their own values in raw_k*).
std::vector<FrontSif> displacement_correlation(const Model& model, const std::vector<geometry::Vec3>& u, double young,
                                               double poisson);

struct CalculixJob {
  std::filesystem::path work_dir;  // the job's folder (made if needed); required
  std::string name;                // the job: <work_dir>/<name>.inp, .dat, .log
  std::string ccx = "ccx";         // the solver
};

struct CalculixSolution {
  std::vector<geometry::Vec3> u;  // per mesh point; NaN where not printed (off the crack faces)
  double seconds = 0.0;           // the solver's
  std::filesystem::path deck, log;
};

// Whether the solver of `job` is on PATH and its folder exists (made); throws
// geometry::Error{MeshingFailed} when CalculiX is missing, {FileWrite} when the folder
// cannot be made, {InvalidArgument} without a folder.
void check_calculix(const CalculixJob& job);

// Writes the deck, runs CalculiX in job.work_dir and reads the crack faces' displacements.
// Throws geometry::Error{MeshingFailed} naming the log when CalculiX fails or prints none.
CalculixSolution run_calculix(const Model& model, const Analysis& analysis, const CalculixJob& job);

}  // namespace crackmesh::fracture
