// Private: the surface stage's size field, with the rule behind each size.
//
// The element size on a CAD face is its target (`--size`, or the face's `face_sizes`)
// wherever the geometry does not need finer, and finer only by stated rules, each of which
// leaves samples (a point and the size it asks there):
//   Curvature   an element spans at most `angle` of the surface's turning: h <= R angle
//   Deflection  a chord of length h sags h^2 / (8 R) from its circle: h <= sqrt(8 R d)
//   Feature     a thin wall (the inner distance to the opposite wall): h <= thickness
// and the user's size function (a crack front) and the face's border edges (short CAD edges
// and small faces) ask for theirs directly. The field at x is the smallest of the samples
// grown by `grading` per unit distance, h_i + grading |x - x_i|: a size asked at one point is
// graded out around it, across faces too, at the scenario's `mesh.grading`.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "crackmesh/geometry/mesh.h"

namespace crackmesh::surface {

// Why a triangle is finer than its face's target, in the order the summary lists them.
enum class SizeRule : std::uint8_t { Size, Curvature, Deflection, Feature, SizeFunction, Border };
inline constexpr int SIZE_RULES = 6;
const char* size_rule_name(SizeRule rule);  // "size", "curvature", "deflection", "feature", ...

struct SizeSample {
  geometry::Vec3 point;
  double size = 0.0;  // model units
  SizeRule rule = SizeRule::Curvature;
};

// The graded minimum of a set of samples, found by a k-d tree whose nodes know the smallest
// size under them (a node whose smallest size, grown over its distance from x, exceeds the
// best so far is not entered): O(log n) a query on the corpus's sample sets.
class GradedSizes {
 public:
  GradedSizes() = default;
  GradedSizes(std::vector<SizeSample> samples, double grading);

  // min_i (size_i + grading |x - x_i|) and the rule of the sample that gives it; (HUGE_VAL,
  // Size) with no samples.
  std::pair<double, SizeRule> at(const geometry::Vec3& x) const;
  bool empty() const { return samples_.empty(); }
  std::size_t nb_samples() const { return samples_.size(); }

 private:
  struct Node {
    geometry::Box3 box;
    double min_size = 0.0;
    std::int32_t first = 0, count = 0;   // samples [first, first + count) under the node
    std::int32_t left = -1, right = -1;  // children (-1: a leaf)
  };
  std::int32_t build(std::int32_t first, std::int32_t count);
  std::vector<SizeSample> samples_;
  std::vector<Node> nodes_;
  double grading_ = 0.3;
};

}  // namespace crackmesh::surface
