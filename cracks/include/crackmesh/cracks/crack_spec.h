// crackmesh::cracks — crack specifications, as authored in scenario files.
//
// One struct per crack type of shared/SCENARIO.md ("cracks:"). Lengths are in the model's
// units; direction vectors need not be unit length. Insertion into a surface comes with
// the crack insertion stage; this header fixes the data and its validation.
#pragma once

#include <string>
#include <variant>
#include <vector>

#include "crackmesh/geometry/vec3.h"

namespace crackmesh::cracks {

using geometry::Vec3;

struct PennyCrack {  // embedded circular crack
  Vec3 center, normal;
  double radius = 0.0;
};
struct EllipticalCrack {  // embedded elliptical crack
  Vec3 center, normal, major_axis;  // major_axis: direction of c, projected onto the plane
  double a = 0.0, c = 0.0;          // semi-minor, semi-major
};
struct SemiEllipticalCrack {  // surface-breaking, centre on a free surface
  Vec3 center, normal, depth_dir;
  double a = 0.0, c = 0.0;  // depth, half length along the surface
};
struct QuarterEllipticalCrack {  // corner crack, centre on an edge
  Vec3 center, normal, axis_a, axis_c;
  double a = 0.0, c = 0.0;
};
struct ThroughCrack {  // straight front through the thickness
  Vec3 start, normal, direction;
  double length = 0.0;
};
struct SurfaceCrack {  // any open triangulated surface from a file
  std::string file;
};

using CrackShape =
    std::variant<PennyCrack, EllipticalCrack, SemiEllipticalCrack, QuarterEllipticalCrack, ThroughCrack, SurfaceCrack>;

struct CrackSpec {
  std::string name;         // unique within a scenario
  CrackShape shape;
  double front_size = 0.0;  // element size at the crack front (> 0)
};

// The scenario type name of a shape ("penny", "ellipse", ...).
const char* type_name(const CrackShape& shape);

// Problems with a spec, one message per problem naming the crack and the field
// (e.g. "crack penny1: radius must be positive"); empty when the spec is valid.
std::vector<std::string> check(const CrackSpec& spec);

}  // namespace crackmesh::cracks
