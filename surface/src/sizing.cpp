// The surface's graded size field (see sizing.h).
#include "sizing.h"

#include <algorithm>
#include <cmath>

namespace crackmesh::surface {

const char* size_rule_name(SizeRule rule) {
  switch (rule) {
    case SizeRule::Size:
      return "size";
    case SizeRule::Curvature:
      return "curvature";
    case SizeRule::Deflection:
      return "deflection";
    case SizeRule::Feature:
      return "feature";
    case SizeRule::SizeFunction:
      return "size_function";
    case SizeRule::Border:
      return "border";
  }
  return "size";
}

namespace {

constexpr std::int32_t LEAF_SAMPLES = 8;

double box_distance(const geometry::Box3& b, const geometry::Vec3& p) {
  const double dx = std::max({b.min.x - p.x, 0.0, p.x - b.max.x});
  const double dy = std::max({b.min.y - p.y, 0.0, p.y - b.max.y});
  const double dz = std::max({b.min.z - p.z, 0.0, p.z - b.max.z});
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

double coordinate(const geometry::Vec3& p, int axis) { return axis == 0 ? p.x : (axis == 1 ? p.y : p.z); }

}  // namespace

GradedSizes::GradedSizes(std::vector<SizeSample> samples, double grading)
    : samples_(std::move(samples)), grading_(grading) {
  if (samples_.empty()) return;
  nodes_.reserve(2 * samples_.size() / LEAF_SAMPLES + 2);
  build(0, static_cast<std::int32_t>(samples_.size()));
}

// Splits at the median of the box's longest axis; returns the node's index.
std::int32_t GradedSizes::build(std::int32_t first, std::int32_t count) {
  const std::int32_t id = static_cast<std::int32_t>(nodes_.size());
  nodes_.push_back({});
  Node node;
  node.first = first;
  node.count = count;
  node.min_size = HUGE_VAL;
  for (std::int32_t i = first; i < first + count; ++i) {
    node.box.extend(samples_[i].point);
    node.min_size = std::min(node.min_size, samples_[i].size);
  }
  if (count > LEAF_SAMPLES) {
    const geometry::Vec3 e = node.box.extent();
    const int axis = e.x >= e.y && e.x >= e.z ? 0 : (e.y >= e.z ? 1 : 2);
    const std::int32_t half = count / 2;
    // (Ties broken by the sample's size and then its place, so that the tree is one tree.)
    std::nth_element(samples_.begin() + first, samples_.begin() + first + half, samples_.begin() + first + count,
                     [axis](const SizeSample& a, const SizeSample& b) {
                       const double ca = coordinate(a.point, axis), cb = coordinate(b.point, axis);
                       if (ca != cb) return ca < cb;
                       return a.size < b.size;
                     });
    node.left = build(first, half);
    node.right = build(first + half, count - half);
  }
  nodes_[id] = node;
  return id;
}

std::pair<double, SizeRule> GradedSizes::at(const geometry::Vec3& x) const {
  std::pair<double, SizeRule> best{HUGE_VAL, SizeRule::Size};
  if (nodes_.empty()) return best;
  std::int32_t stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (node.min_size + grading_ * box_distance(node.box, x) >= best.first) continue;
    if (node.left < 0) {
      for (std::int32_t i = node.first; i < node.first + node.count; ++i) {
        const double h = samples_[i].size + grading_ * geometry::distance(samples_[i].point, x);
        if (h < best.first) best = {h, samples_[i].rule};
      }
      continue;
    }
    // The nearer child last, so that it is taken first.
    const Node& l = nodes_[node.left];
    const Node& r = nodes_[node.right];
    const double dl = l.min_size + grading_ * box_distance(l.box, x);
    const double dr = r.min_size + grading_ * box_distance(r.box, x);
    if (top + 2 > 64) continue;  // depth is log2(n / 8) < 60 for any n that fits in memory
    if (dl < dr) {
      stack[top++] = node.right;
      stack[top++] = node.left;
    } else {
      stack[top++] = node.left;
      stack[top++] = node.right;
    }
  }
  return best;
}

}  // namespace crackmesh::surface
