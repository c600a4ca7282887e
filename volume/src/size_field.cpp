// Octree size function (paper 2.1). Cells are addressed by integer coordinates: the root
// spans [0, 2^DEPTH)^3 and a cell of level l has integer edge 2^(DEPTH - l), so point
// location and neighbour finding are exact.
#include "crackmesh/volume/size_field.h"

#include <algorithm>
#include <cmath>
#include <queue>
#include <vector>

#include "crackmesh/geometry/error.h"
#include "huge_pages.h"

namespace crackmesh::volume {

using geometry::Vec3;
using detail::BigVector;

namespace {
constexpr int DEPTH = 30;
constexpr std::int64_t SPAN = std::int64_t{1} << DEPTH;

// 8 bytes a cell: its coordinates follow from the path to it.
struct Cell {
  std::int32_t child = -1;  // first of eight consecutive children, -1 for a leaf
  std::int32_t level = 0;
};

// A cell with its integer corner (coordinates below SPAN = 2^30: 16 bytes, which halves
// the memory the leaf lists and the searches walk through).
struct Located {
  std::int32_t cell;
  std::int32_t ix, iy, iz;
  Located() = default;
  Located(std::int32_t c, std::int64_t x, std::int64_t y, std::int64_t z)
      : cell(c), ix(static_cast<std::int32_t>(x)), iy(static_cast<std::int32_t>(y)), iz(static_cast<std::int32_t>(z)) {}
};
static_assert(DEPTH < 31, "cell coordinates fit in 32 bits");
}  // namespace

struct SizeField::Impl {
  BigVector<Cell> cells;
  BigVector<std::int32_t> parent;  // per cell; -1 for the root
  Vec3 origin;
  double root_edge = 1.0;
  double scale = 1.0;            // target size = scale x leaf edge, for leaves no triangle refined
  BigVector<float> leaf_size;  // per cell: the target size of a leaf (model units)
  SizeFieldParams params;
  std::size_t leaves = 1;
  int max_level = 0;

  double edges[DEPTH + 1] = {};  // edge(level), computed once: the searches ask for it per cell
  double edge(int level) const { return edges[level]; }

  std::int64_t to_int(double v, double o) const {
    const double t = (v - o) / root_edge * static_cast<double>(SPAN);
    if (!(t > 0.0)) return 0;
    if (t >= static_cast<double>(SPAN - 1)) return SPAN - 1;
    return static_cast<std::int64_t>(t);
  }

  // Descends from `at` toward (x, y, z) down to a leaf or to `level`, whichever first.
  Located descend(Located at, std::int64_t x, std::int64_t y, std::int64_t z, int level) const {
    while (cells[at.cell].child >= 0 && cells[at.cell].level < level) {
      const std::int64_t half = std::int64_t{1} << (DEPTH - cells[at.cell].level - 1);
      const bool bx = x >= at.ix + half, by = y >= at.iy + half, bz = z >= at.iz + half;
      at.ix += bx ? half : 0;
      at.iy += by ? half : 0;
      at.iz += bz ? half : 0;
      at.cell = cells[at.cell].child + (bx ? 1 : 0) + (by ? 2 : 0) + (bz ? 4 : 0);
    }
    return at;
  }

  // As descend() from the root, but from cell `at` up through the parents to the lowest
  // cell holding both `at` and (x, y, z), then down: cheap for a point near `at`.
  Located descend_near(const Located& at, std::int64_t x, std::int64_t y, std::int64_t z, int level) const {
    const auto diff = static_cast<std::uint64_t>((at.ix ^ x) | (at.iy ^ y) | (at.iz ^ z));
    const int common = diff == 0 ? DEPTH : DEPTH - 1 - (63 - __builtin_clzll(diff));
    std::int32_t c = at.cell;
    while (cells[c].level > common) c = parent[c];
    const int shift = DEPTH - cells[c].level;
    const Located ancestor{c, (at.ix >> shift) << shift, (at.iy >> shift) << shift, (at.iz >> shift) << shift};
    return descend(ancestor, x, y, z, level);
  }

  Located locate(std::int64_t x, std::int64_t y, std::int64_t z) const { return descend({0, 0, 0, 0}, x, y, z, DEPTH); }
  std::int32_t locate(const Vec3& p) const {
    return locate(to_int(p.x, origin.x), to_int(p.y, origin.y), to_int(p.z, origin.z)).cell;
  }

  void split(std::int32_t c) {
    const std::int32_t first = static_cast<std::int32_t>(cells.size());
    const std::int32_t level = cells[c].level + 1;
    cells.resize(cells.size() + 8, Cell{-1, level});
    parent.resize(cells.size(), c);
    cells[c].child = first;
    leaves += 7;
    max_level = std::max(max_level, level);
  }

  // Children of a split cell with their corners.
  static void push_children(const BigVector<Cell>& cells, const Located& at, BigVector<Located>& out) {
    const std::int64_t half = std::int64_t{1} << (DEPTH - cells[at.cell].level - 1);
    for (int k = 0; k < 8; ++k)
      out.push_back({cells[at.cell].child + k, at.ix + ((k & 1) ? half : 0), at.iy + ((k & 2) ? half : 0),
                     at.iz + ((k & 4) ? half : 0)});
  }

  // All leaves with their corners.
  BigVector<Located> all_leaves() const {
    BigVector<Located> out, stack{{0, 0, 0, 0}};
    out.reserve(leaves);
    while (!stack.empty()) {
      const Located at = stack.back();
      stack.pop_back();
      if (cells[at.cell].child < 0)
        out.push_back(at);
      else
        push_children(cells, at, stack);
    }
    return out;
  }

  // Calls visit(n) for every leaf n across a face of leaf `at`: the cell across each face
  // is found from the leaf's lowest common ancestor with a point just across it
  // (descend_near), not from the root; when it is split, its leaves that touch the shared
  // face are the neighbours.
  template <class Visit>
  void for_each_face_neighbour(const Located& at, BigVector<Located>& finer, Visit&& visit) const {
    const int level = cells[at.cell].level;
    const std::int64_t s = std::int64_t{1} << (DEPTH - level);
    const std::int64_t corner[3] = {at.ix, at.iy, at.iz};
    for (int axis = 0; axis < 3; ++axis)
      for (int side = 0; side < 2; ++side) {
        // A point just across the face, at its centre.
        std::int64_t q[3] = {at.ix + s / 2, at.iy + s / 2, at.iz + s / 2};
        q[axis] = side ? corner[axis] + s : corner[axis] - 1;
        if (q[axis] < 0 || q[axis] >= SPAN) continue;
        finer.assign(1, descend_near(at, q[0], q[1], q[2], level));
        while (!finer.empty()) {
          const Located f = finer.back();
          finer.pop_back();
          if (cells[f.cell].child < 0) {
            visit(f);
            continue;
          }
          const std::int64_t half = std::int64_t{1} << (DEPTH - cells[f.cell].level - 1);
          for (int c = 0; c < 8; ++c) {
            if (((c >> axis) & 1) == side) continue;  // the far half from the leaf
            finer.push_back({cells[f.cell].child + c, f.ix + ((c & 1) ? half : 0), f.iy + ((c & 2) ? half : 0),
                             f.iz + ((c & 4) ? half : 0)});
          }
        }
      }
  }

  // Step c: neighbours across a face differ by at most one level. One sweep from the
  // finest level down: the leaves of level L need every face neighbour at level L - 1 or
  // finer. Across a face of their parent (level L - 1) that is one cell of the parent's
  // size, the same for every child on that face, and across the other faces lie siblings;
  // so each parent of a level-L leaf splits the cells across its six faces down to L - 1.
  // The cells this creates are coarser than L, so the sweep reaches them.
  void balance() {
    std::vector<BigVector<Located>> by_level(DEPTH + 1);
    for (const Located& at : all_leaves()) by_level[cells[at.cell].level].push_back(at);
    BigVector<Located> children;
    BigVector<char> done(cells.size(), 0);  // parents already treated
    for (int level = max_level; level >= 2; --level) {
      const std::int64_t s = std::int64_t{1} << (DEPTH - level + 1);  // the parents' edge
      const std::int64_t h = s / 2;
      for (std::size_t k = 0; k < by_level[level].size(); ++k) {
        const Located child = by_level[level][k];
        const std::int32_t pc = parent[child.cell];
        if (static_cast<std::size_t>(pc) >= done.size()) done.resize(cells.size(), 0);
        if (done[pc]) continue;
        done[pc] = 1;
        const Located at{pc, child.ix & ~(s - 1), child.iy & ~(s - 1), child.iz & ~(s - 1)};
        const std::int64_t probes[6][3] = {{at.ix - 1, at.iy + h, at.iz + h}, {at.ix + s, at.iy + h, at.iz + h},
                                           {at.ix + h, at.iy - 1, at.iz + h}, {at.ix + h, at.iy + s, at.iz + h},
                                           {at.ix + h, at.iy + h, at.iz - 1}, {at.ix + h, at.iy + h, at.iz + s}};
        for (const auto& q : probes) {
          if (q[0] < 0 || q[1] < 0 || q[2] < 0 || q[0] >= SPAN || q[1] >= SPAN || q[2] >= SPAN) continue;
          Located n = descend_near(at, q[0], q[1], q[2], level - 1);
          while (cells[n.cell].level < level - 1) {
            split(n.cell);
            children.clear();
            push_children(cells, n, children);
            for (const Located& c : children) by_level[cells[c.cell].level].push_back(c);
            n = descend(n, q[0], q[1], q[2], level - 1);
          }
        }
      }
    }
  }
  // Renumbers the cells in depth-first order (every cell's eight children stay
  // consecutive), so that cells near each other in space are mostly near each other in
  // memory: refinement appended them in the order it split them, and the grade's search
  // walks from cells to their neighbours.
  void renumber_depth_first() {
    const std::size_t n = cells.size();
    BigVector<Cell> renumbered(n);
    BigVector<std::int32_t> renumbered_parent(n);
    renumbered_parent[0] = -1;
    std::int32_t next = 1;
    std::vector<std::pair<std::int32_t, std::int32_t>> stack{{0, 0}};  // (old id, new id)
    while (!stack.empty()) {
      const auto [old_id, new_id] = stack.back();
      stack.pop_back();
      const Cell& c = cells[old_id];
      renumbered[new_id] = {-1, c.level};
      if (c.child < 0) continue;
      const std::int32_t first = next;
      next += 8;
      renumbered[new_id].child = first;
      for (int k = 7; k >= 0; --k) {
        renumbered_parent[first + k] = new_id;
        stack.push_back({c.child + k, first + k});
      }
    }
    cells.swap(renumbered);
    parent.swap(renumbered_parent);
  }

  // Sizes per leaf from the (leaf, mean edge) of every boundary triangle: see the constructor.
  void grade(const std::vector<std::pair<std::int32_t, double>>& leaf_of_face) {
    const BigVector<Located> leaves = all_leaves();
    double cap = 0.0;
    for (const auto& entry : leaf_of_face) cap = std::max(cap, entry.second);
    // The triangles' edges summed per leaf (in `size`, in the triangles' order), then
    // their mean; HUGE_VAL where no centroid lies.
    BigVector<double> size(cells.size(), 0.0);
    BigVector<std::int32_t> count(cells.size(), 0);
    for (const auto& [cell, edge] : leaf_of_face) {
      size[cell] += edge;
      count[cell] += 1;
    }
    // The search enumerates a leaf's face neighbours when it settles it (each once); an
    // entry carries the leaf's corner for that. Ordered by (size, cell).
    struct Entry {
      double size;
      Located at;
      bool operator>(const Entry& o) const { return size != o.size ? size > o.size : at.cell > o.at.cell; }
    };
    BigVector<Entry> seeds;
    for (const Located& at : leaves) {
      if (count[at.cell] == 0) {
        size[at.cell] = HUGE_VAL;
        continue;
      }
      size[at.cell] = std::min(cap, size[at.cell] / count[at.cell]);
      seeds.push_back({size[at.cell], at});
    }
    std::priority_queue<Entry, BigVector<Entry>, std::greater<Entry>> queue(std::greater<Entry>(), std::move(seeds));
    const double unit = root_edge / static_cast<double>(SPAN);
    auto cell_centre = [&](const Located& at) {
      const double half = 0.5 * edge(cells[at.cell].level);
      return origin + unit * Vec3{double(at.ix), double(at.iy), double(at.iz)} + Vec3{half, half, half};
    };
    BigVector<Located> finer;
    while (!queue.empty()) {
      // (Copies, not a structured binding: the lambda below takes h, which clang 14 cannot.)
      const double h = queue.top().size;
      const Located at = queue.top().at;
      queue.pop();
      if (h > size[at.cell]) continue;
      const Vec3 c0 = cell_centre(at);
      for_each_face_neighbour(at, finer, [&](const Located& n) {
        const double candidate = std::min(cap, h + params.grading * distance(c0, cell_centre(n)));
        if (candidate < size[n.cell]) {
          size[n.cell] = candidate;
          // A leaf at the cap lowers no neighbour below it: nothing to search from there.
          if (candidate < cap) queue.push({candidate, n});
        }
      });
    }
    leaf_size.assign(cells.size(), 0.0f);
    for (const Located& at : leaves)
      leaf_size[at.cell] = static_cast<float>(size[at.cell] == HUGE_VAL ? cap : size[at.cell]);
  }

};

SizeField::SizeField(const geometry::SurfaceMesh& boundary, const SizeFieldParams& params)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.params = params;
  if (boundary.triangles.empty())
    throw geometry::Error(geometry::ErrorCode::InvalidArgument, "size field: the boundary has no triangles");
  if (!(params.boundary_factor > 0.0) || params.max_size < 0.0 || params.min_size < 0.0)
    throw geometry::Error(geometry::ErrorCode::InvalidArgument, "size field: factors and sizes must be positive");
  const auto& P = boundary.points;
  geometry::Box3 box;
  for (const auto& t : boundary.triangles)
    for (auto v : t) box.extend(P[v]);
  const Vec3 e = box.extent();
  const double range = std::max({e.x, e.y, e.z});
  // A margin so that boundary points never sit on the root's faces.
  m.root_edge = range * 1.0625 + std::numeric_limits<double>::min();
  for (int level = 0; level <= DEPTH; ++level) m.edges[level] = std::ldexp(m.root_edge, -level);
  const Vec3 centre = (box.min + box.max) / 2.0;
  m.origin = centre - Vec3{m.root_edge / 2, m.root_edge / 2, m.root_edge / 2};
  // (Room reserved, not touched, for the cells to come: 3-8 a triangle on the corpus. The
  // arrays then do not grow by copying, which writes every page of each copy afresh.)
  m.cells.reserve(8 * boundary.triangles.size() + 1);
  m.parent.reserve(8 * boundary.triangles.size() + 1);
  m.cells.push_back(Cell{});
  m.parent.push_back(-1);

  // Step a: refine at each triangle's centroid.
  int deepest_touched = 0;
  double largest_boundary_edge = 0.0;
  std::vector<double> ratios;
  ratios.reserve(boundary.triangles.size());
  std::vector<Vec3> centroids;
  std::vector<double> mean_edges;
  centroids.reserve(boundary.triangles.size());
  mean_edges.reserve(boundary.triangles.size());
  for (const auto& t : boundary.triangles) {
    const Vec3 a = P[t[0]], b = P[t[1]], c = P[t[2]];
    const double area = 0.5 * geometry::norm(geometry::cross(b - a, c - a));
    const Vec3 g = (a + b + c) / 3.0;
    const std::int64_t gx = m.to_int(g.x, m.origin.x), gy = m.to_int(g.y, m.origin.y), gz = m.to_int(g.z, m.origin.z);
    Located at = m.locate(gx, gy, gz);
    while (m.cells[at.cell].level < DEPTH - 1 &&
           std::pow(m.edge(m.cells[at.cell].level), 2) * params.boundary_factor >= area) {
      m.split(at.cell);
      at = m.descend(at, gx, gy, gz, m.cells[at.cell].level + 1);
    }
    const std::int32_t cell = at.cell;
    const double leaf_edge = m.edge(m.cells[cell].level);
    largest_boundary_edge = std::max(largest_boundary_edge, leaf_edge);
    deepest_touched = std::max(deepest_touched, m.cells[cell].level);
    const double mean_edge = (geometry::distance(a, b) + geometry::distance(b, c) + geometry::distance(c, a)) / 3.0;
    ratios.push_back(mean_edge / leaf_edge);
    centroids.push_back(g);
    mean_edges.push_back(mean_edge);
  }
  // Step b: no cell larger than the largest boundary cell, in the material. Cells outside
  // the boundary's bounding box, and leaves outside the boundary, hold no element and stay
  // as they are: those reached from the root's faces without crossing a leaf that meets a
  // boundary triangle's box (such leaves wall the surface in: every leaf the surface passes
  // through meets the box of a triangle through it).
  BigVector<char> outside(m.cells.size(), 0);
  {
    BigVector<char> wall(m.cells.size(), 0);
    BigVector<Located> stack;
    for (const auto& t : boundary.triangles) {
      geometry::Box3 tb;
      for (auto v : t) tb.extend(P[v]);
      const std::int64_t lo[3] = {m.to_int(tb.min.x, m.origin.x) - 1, m.to_int(tb.min.y, m.origin.y) - 1,
                                  m.to_int(tb.min.z, m.origin.z) - 1};
      const std::int64_t hi[3] = {m.to_int(tb.max.x, m.origin.x) + 1, m.to_int(tb.max.y, m.origin.y) + 1,
                                  m.to_int(tb.max.z, m.origin.z) + 1};
      // The cells met are those whose integer points reach [lo - 1, hi] on every axis: all
      // inside the lowest cell holding both ends of that range, where the search starts.
      std::int64_t first[3], last[3];
      for (int k = 0; k < 3; ++k) {
        first[k] = std::max<std::int64_t>(lo[k] - 1, 0);
        last[k] = std::min<std::int64_t>(hi[k], SPAN - 1);
      }
      const auto diff = static_cast<std::uint64_t>((first[0] ^ last[0]) | (first[1] ^ last[1]) | (first[2] ^ last[2]));
      const int common = diff == 0 ? DEPTH : DEPTH - 1 - (63 - __builtin_clzll(diff));
      stack.assign(1, m.descend({0, 0, 0, 0}, first[0], first[1], first[2], common));
      while (!stack.empty()) {
        const Located at = stack.back();
        stack.pop_back();
        const std::int64_t size = std::int64_t{1} << (DEPTH - m.cells[at.cell].level);
        if (at.ix > hi[0] || at.ix + size < lo[0] || at.iy > hi[1] || at.iy + size < lo[1] || at.iz > hi[2] ||
            at.iz + size < lo[2])
          continue;
        if (m.cells[at.cell].child < 0)
          wall[at.cell] = 1;
        else
          Impl::push_children(m.cells, at, stack);
      }
    }
    // A flood from the root's faces through the face neighbours of the leaves it reaches.
    BigVector<Located> front, finer;
    for (const Located& at : m.all_leaves()) {
      const std::int64_t size = std::int64_t{1} << (DEPTH - m.cells[at.cell].level);
      const bool on_root = at.ix == 0 || at.iy == 0 || at.iz == 0 || at.ix + size == SPAN || at.iy + size == SPAN ||
                           at.iz + size == SPAN;
      if (on_root && !wall[at.cell]) {
        outside[at.cell] = 1;
        front.push_back(at);
      }
    }
    while (!front.empty()) {
      const Located at = front.back();
      front.pop_back();
      m.for_each_face_neighbour(at, finer, [&](const Located& n) {
        if (wall[n.cell] || outside[n.cell]) return;
        outside[n.cell] = 1;
        front.push_back(n);
      });
    }
  }
  auto meets_box = [&](const Located& at) {
    const double s = m.edge(m.cells[at.cell].level);
    const double unit = m.root_edge / static_cast<double>(SPAN);
    const Vec3 lo = m.origin + unit * Vec3{double(at.ix), double(at.iy), double(at.iz)};
    return lo.x <= box.max.x && lo.y <= box.max.y && lo.z <= box.max.z && lo.x + s >= box.min.x &&
           lo.y + s >= box.min.y && lo.z + s >= box.min.z;
  };
  for (BigVector<Located> work = m.all_leaves(); !work.empty();) {
    const Located at = work.back();
    work.pop_back();
    if (m.edge(m.cells[at.cell].level) > largest_boundary_edge * (1 + 1e-12) &&
        !(at.cell < static_cast<std::int32_t>(outside.size()) && outside[at.cell]) && meets_box(at)) {
      m.split(at.cell);
      Impl::push_children(m.cells, at, work);
    }
  }
  // Step c.
  m.balance();
  std::nth_element(ratios.begin(), ratios.begin() + ratios.size() / 2, ratios.end());
  m.scale = ratios[ratios.size() / 2];
  // Sizes per leaf. Leaves holding triangle centroids take the triangles' mean edge, so
  // the size at the boundary is the boundary's own rather than a power of two; from them
  // the size grows by at most `grading` per unit distance (Dijkstra over face-adjacent
  // leaves), up to the paper's interior limit: the calibrated size of the largest
  // boundary cell (step b).
  // The paper's interior limit is the largest boundary cell; a cell's edge is a power of
  // two, so the limit is taken as the size of the largest triangle rather than the
  // calibrated size of its (up to twice too large) cell.
  // Each triangle's size goes to the leaf that holds its centroid once the refinement is
  // done (steps b and c split some of the leaves that step a ended in).
  m.renumber_depth_first();
  std::vector<std::pair<std::int32_t, double>> leaf_of_face(centroids.size());
  for (std::size_t k = 0; k < centroids.size(); ++k) leaf_of_face[k] = {m.locate(centroids[k]), mean_edges[k]};
  m.grade(leaf_of_face);
}

SizeField::~SizeField() = default;
SizeField::SizeField(SizeField&&) noexcept = default;
SizeField& SizeField::operator=(SizeField&&) noexcept = default;

double SizeField::size(const Vec3& p) const {
  const Impl& m = *impl_;
  double h = m.leaf_size[m.locate(p)];
  if (m.params.size_function) h = std::min(h, m.params.size_function(p));
  if (m.params.max_size > 0.0) h = std::min(h, m.params.max_size);
  if (m.params.min_size > 0.0) h = std::max(h, m.params.min_size);
  return h;
}

std::size_t SizeField::nb_cells() const { return impl_->cells.size(); }
std::size_t SizeField::nb_leaves() const { return impl_->leaves; }
int SizeField::max_level() const { return impl_->max_level; }
double SizeField::calibration() const { return impl_->scale; }

}  // namespace crackmesh::volume
