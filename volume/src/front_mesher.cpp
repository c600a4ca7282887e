// Front records and the validity test of a candidate tet (see front_mesher.h).
#include "front_mesher.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/intersect.h"
#include "crackmesh/geometry/predicates.h"
#include "crackmesh/geometry/quality.h"
#include "crackmesh/geometry/surface_check.h"

namespace crackmesh::volume::detail {

FrontMesher::FrontMesher(const geometry::SurfaceMesh& boundary, const geometry::CrackedSurface* cracks,
                         const SizeField& size, const MesherParams& params, MesherStats& stats,
                         AabbTree&& boundary_tree)
    : size_(size), params_(params), stats_(stats), nb_input_points_(boundary.nb_points()) {
  points_.assign(boundary.points.begin(), boundary.points.end());
  if (cracks && cracks->has_cracks()) {
    has_cracks_ = true;
    const Index n = boundary.nb_points();
    canon_.resize(n);
    point_side_ = cracks->point_side;
    for (Index v = 0; v < n; ++v) canon_[v] = cracks->twin[v] == NO_INDEX ? v : std::min(v, cracks->twin[v]);
    on_crack_.assign(n, 0);
    for (std::size_t t = 0; t < boundary.triangles.size(); ++t)
      if (cracks->side[t] != 0)
        for (Index v : boundary.triangles[t]) on_crack_[v] = 1;
    std::vector<Index> count(n + 1, 0);
    for (std::size_t t = 0; t < boundary.triangles.size(); ++t)
      if (cracks->side[t] != 0)
        for (Index v : boundary.triangles[t])
          if (point_side_[v] == cracks->side[t]) ++count[v + 1];
    for (Index v = 0; v < n; ++v) count[v + 1] += count[v];
    crack_adjacency_start_ = count;
    crack_adjacency_.resize(count[n]);
    for (std::size_t t = 0; t < boundary.triangles.size(); ++t)
      if (cracks->side[t] != 0)
        for (Index v : boundary.triangles[t])
          if (point_side_[v] == cracks->side[t]) crack_adjacency_[count[v]++] = boundary.triangles[t];
  }
  const geometry::Box3 box = geometry::bounding_box(boundary.points);
  const Vec3 e = box.extent();
  morton_origin_ = box.min;
  morton_scale_ = 2097151.0 / std::max({e.x, e.y, e.z, std::numeric_limits<double>::min()});
  enclosed_volume_ = geometry::enclosed_volume(boundary);
  // The single-precision quick accept of is_valid_tet needs its products in float's range.
  constexpr double FLOAT_SAFE = 1e12;
  single_precision_accept_ = std::max({std::fabs(box.min.x), std::fabs(box.min.y), std::fabs(box.min.z),
                                       std::fabs(box.max.x), std::fabs(box.max.y), std::fabs(box.max.z)}) < FLOAT_SAFE;
  // Room for what the front will make, from the octree's size (on the corpus, 0.9-2.4
  // tets, 0.2-0.8 face slots and fewer new points than there are cells): reserved, not
  // touched (a page costs only once written), so the arrays do not grow by copying, which
  // writes every page of each larger copy afresh (plate_l: generation -3%).
  const std::size_t cells = size.nb_cells();
  tets_.reserve(3 * cells);
  neighbours_.reserve(3 * cells);
  tet_alive_.reserve(3 * cells);
  points_.reserve(points_.size() + cells);
  const std::size_t faces = std::max(boundary.triangles.size() * 2, cells);
  faces_.reserve(faces);
  heap_.reserve(faces);
  // The boundary's faces (face t: triangle t) enter the tree at once, built top-down, not
  // one by one: the boundary check's tree when there is one (the same boxes).
  for (const Triangle& t : boundary.triangles) new_face(t[0], t[2], t[1], NO_INDEX, -1);
  if (boundary_tree.size() == faces_.size()) {
    face_tree_ = std::move(boundary_tree);
  } else {
    std::vector<Aabb> boxes(faces_.size());
    for (std::size_t f = 0; f < faces_.size(); ++f) boxes[f] = face_box(static_cast<Index>(f));
    face_tree_.assign(boxes);
  }
  face_tree_.reserve(faces);
}

// ---- Front records --------------------------------------------------------------------

Aabb FrontMesher::face_box(Index f) const {
  const FrontFace& face = faces_[f];
  Aabb b = Aabb::of(points_[face.v[0]]);
  b.extend(points_[face.v[1]]);
  b.extend(points_[face.v[2]]);
  return b;
}

std::uint64_t FrontMesher::morton_of(const Vec3& p) const {
  auto spread = [](std::uint64_t x) {  // 21 bits -> every third bit
    x &= 0x1FFFFF;
    x = (x | x << 32) & 0x1F00000000FFFFull;
    x = (x | x << 16) & 0x1F0000FF0000FFull;
    x = (x | x << 8) & 0x100F00F00F00F00Full;
    x = (x | x << 4) & 0x10C30C30C30C30C3ull;
    x = (x | x << 2) & 0x1249249249249249ull;
    return x;
  };
  auto cell = [&](double v, double o) {
    const double t = (v - o) * morton_scale_;
    return static_cast<std::uint64_t>(std::clamp(t, 0.0, 2097151.0));
  };
  return spread(cell(p.x, morton_origin_.x)) | spread(cell(p.y, morton_origin_.y)) << 1 |
         spread(cell(p.z, morton_origin_.z)) << 2;
}

void FrontMesher::push(Index f) { push(f, faces_[f].phase); }

void FrontMesher::push(Index f, std::int8_t priority) {
  const FrontFace& face = faces_[f];
  const Vec3 c = (points_[face.v[0]] + points_[face.v[1]] + points_[face.v[2]]) / 3.0;
  const int area_class = face.area > 0.0 ? std::ilogb(face.area) : INT_MIN / 2;
  // (An entry whose face has gone, or changed since, is dead for good: stamps only grow.)
  heap_.push(HeapEntry::make(priority, area_class, morton_of(c), f, face.stamp), [&](const HeapEntry& e) {
    const FrontFace& g = faces_[e.face()];
    return !g.alive || g.stamp != e.stamp();
  });
}

Index FrontMesher::add_face(Index a, Index b, Index c, Index behind_tet, int behind_local) {
  const Index f = new_face(a, b, c, behind_tet, behind_local);
  face_tree_.insert(f, face_box(f));
  return f;
}

Index FrontMesher::new_face(Index a, Index b, Index c, Index behind_tet, int behind_local) {
  Index f;
  if (!free_faces_.empty()) {
    f = free_faces_.back();
    free_faces_.pop_back();
  } else {
    f = static_cast<Index>(faces_.size());
    faces_.emplace_back();
  }
  FrontFace& face = faces_[f];
  face.v[0] = a;
  face.v[1] = b;
  face.v[2] = c;
  face.behind_tet = behind_tet;
  face.behind_local = static_cast<std::int8_t>(behind_local);
  face.phase = GEOMETRY;
  face.alive = true;
  face.waiting = false;
  face.stamp += 1;
  face.area = 0.5 * geometry::norm(geometry::cross(points_[b] - points_[a], points_[c] - points_[a]));
  ++nb_alive_faces_;
  push(f);
  return f;
}

void FrontMesher::remove_face(Index f) {
  FrontFace& face = faces_[f];
  if (face.waiting) --nb_waiting_;
  face.waiting = false;
  face.alive = false;
  face.stamp += 1;
  face_tree_.remove(f);
  free_faces_.push_back(f);
  --nb_alive_faces_;
}

// Waiting faces near the tet just made go back to the heap: the front there changed.
void FrontMesher::wake_gathered() {
  if (nb_waiting_ == 0) return;
  const Tet& k = tets_.back();
  Aabb box = Aabb::of(points_[k[0]]);
  for (int i = 1; i < 4; ++i) box.extend(points_[k[i]]);
  const Vec3 margin = 0.25 * (box.hi - box.lo);
  box.lo -= margin;
  box.hi += margin;
  const BoxF fbox = BoxF::outward(box);
  for (std::size_t block = 0; block < near_blocks(); ++block)
    for (unsigned m = near_boxes_[block].overlapping(fbox); m != 0; m &= m - 1) {
      const Index id = near_faces_[4 * block + static_cast<std::size_t>(__builtin_ctz(m))].id;
      FrontFace& g = faces_[id];
      if (g.alive && g.waiting) {
        g.waiting = false;
        --nb_waiting_;
        push(id);
      }
    }
}

Index FrontMesher::find_face(Index a, Index b, Index c) const {
  Aabb box = Aabb::of(points_[a]);
  box.extend(points_[b]);
  box.extend(points_[c]);
  const FaceKey key = key_of(a, b, c);
  Index found = NO_INDEX;
  face_tree_.query(box, [&](std::int32_t g) {
    const FrontFace& f = faces_[g];
    if (key_of(f.v[0], f.v[1], f.v[2]) != key) return true;
    found = g;
    return false;
  });
  return found;
}

double FrontMesher::tet_volume(const Tet& k) const {
  return geometry::signed_volume(points_[k[0]], points_[k[1]], points_[k[2]], points_[k[3]]);
}

Index FrontMesher::add_point(const Vec3& p) {
  const Index v = static_cast<Index>(points_.size());
  points_.push_back(p);
  ++stats_.inserted_points;
  return v;
}

// The tet (a, b, c, p) on base face (a, b, c): face 3 is the base, faces 0..2 are new; a
// new face closes the front face wound the other way (facing the tet), if there is one.
Index FrontMesher::make_tet(Index base, Index p) {
  const FrontFace bf = faces_[base];
  Index closed[3];
  const bool known = closed_base_ == base && closed_apex_ == p;  // is_valid_tet found them
  for (int i = 0; i < 3; ++i) {
    const auto& lf = geometry::TET_FACES[i];
    const Index v[4] = {bf.v[0], bf.v[1], bf.v[2], p};
    closed[i] = known ? closed_[i] : find_face(v[lf[0]], v[lf[2]], v[lf[1]]);
  }
  closed_base_ = NO_INDEX;
  const Index t = static_cast<Index>(tets_.size());
  const Tet tet{bf.v[0], bf.v[1], bf.v[2], p};
  tet_volume_ += tet_volume(tet);
  if (tet_volume_ > enclosed_volume_ * (1.0 + 1e-6))
    fail(base, "the tets hold more volume than the boundary encloses (" + std::to_string(tet_volume_) + " > " +
                   std::to_string(enclosed_volume_) + "): the front left the domain");
  tets_.push_back(tet);
  neighbours_.push_back({NO_INDEX, NO_INDEX, NO_INDEX, NO_INDEX});
  tet_alive_.push_back(1);
  auto link = [&](int local, Index other, int other_local) {
    neighbours_[t][local] = other;
    if (other != NO_INDEX) neighbours_[other][other_local] = t;
  };
  link(3, bf.behind_tet, bf.behind_local);
  remove_face(base);
  for (int i = 0; i < 3; ++i) {
    const auto& lf = geometry::TET_FACES[i];
    const Index a = tet[lf[0]], b = tet[lf[1]], c = tet[lf[2]];
    const Index existing = closed[i];
    if (existing != NO_INDEX) {
      link(i, faces_[existing].behind_tet, faces_[existing].behind_local);
      remove_face(existing);
    } else {
      add_face(a, b, c, t, i);
    }
  }
  ++stats_.tets;
  return t;
}

void FrontMesher::delete_tet(Index t) {
  const Tet tet = tets_[t];
  tet_volume_ -= tet_volume(tet);
  tet_alive_[t] = 0;
  for (int i = 0; i < 4; ++i) {
    const auto& lf = geometry::TET_FACES[i];
    const Index a = tet[lf[0]], b = tet[lf[1]], c = tet[lf[2]];
    const Index n = neighbours_[t][i];
    neighbours_[t][i] = NO_INDEX;
    if (n != NO_INDEX) {
      // An interior face: it becomes front, facing into t's old place.
      int j = 0;
      while (neighbours_[n][j] != t) ++j;
      neighbours_[n][j] = NO_INDEX;
      add_face(a, c, b, n, j);
      continue;
    }
    const Index existing = find_face(a, b, c);
    if (existing != NO_INDEX && faces_[existing].behind_tet == t) {
      remove_face(existing);  // t was behind a front face: both sides are open now
    } else {
      add_face(a, c, b, NO_INDEX, -1);  // an original boundary face that t had closed
    }
  }
  --stats_.tets;
  ++stats_.deleted_tets;
}

// ---- Validity -------------------------------------------------------------------------

namespace {

// orient3d(q0, q1, q2, x) for many points x against one plane, with the plane's part of
// the work done once: its cross product, and the absolute values of the cross product's
// terms. The determinant (x - q0) . ((q1 - q0) x (q2 - q0)), expanded along x - q0, has
// the shape of orient3d's own expression (three coordinates of one difference vector
// times 2x2 minors of the other two, every entry a rounded difference), so the same
// forward error bound holds; when the sign is not certain, orient3d decides.
struct TetPlane {
  Vec3 o;  // q0, by value: every test reads it
  Vec3 n, m;  // (q1 - q0) x (q2 - q0); for each coordinate, the sum of its two products' absolute values
  const Vec3* q[3];
  TetPlane() = default;
  TetPlane(const Vec3& q0, const Vec3& q1, const Vec3& q2) : o(q0), q{&q0, &q1, &q2} {
    const Vec3 a = q1 - q0, b = q2 - q0;
    n = {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
    m = {std::fabs(a.y * b.z) + std::fabs(a.z * b.y), std::fabs(a.z * b.x) + std::fabs(a.x * b.z),
         std::fabs(a.x * b.y) + std::fabs(a.y * b.x)};
  }
  int side(const Vec3& x) const {
    const double dx = x.x - o.x, dy = x.y - o.y, dz = x.z - o.z;
    const double det = dx * n.x + dy * n.y + dz * n.z;
    const double permanent = std::fabs(dx) * m.x + std::fabs(dy) * m.y + std::fabs(dz) * m.z;
    constexpr double eps = 0x1p-53;
    constexpr double bound = (7.0 + 56.0 * eps) * eps;
    const double err = bound * permanent;
    if (det > err) return 1;
    if (-det > err) return -1;
    return geometry::orient3d(*q[0], *q[1], *q[2], x);
  }
};

// Whether points lie in a box (bounds included), the box's part of the work done once:
// (x, y) in one compare and z in another whose second lane always passes.
class InBox {
 public:
  explicit InBox(const Aabb& box)
#if defined(__SSE2__)
      : lo_xy_(_mm_set_pd(box.lo.y, box.lo.x)),
        hi_xy_(_mm_set_pd(box.hi.y, box.hi.x)),
        lo_z_(_mm_set_pd(-HUGE_VAL, box.lo.z)),
        hi_z_(_mm_set_pd(HUGE_VAL, box.hi.z)) {
    static_assert(sizeof(Vec3) == 3 * sizeof(double));
  }
#else
      : box_(box) {
  }
#endif
  bool operator()(const Vec3& p) const {
#if defined(__SSE2__)
    const __m128d xy = _mm_loadu_pd(&p.x), z = _mm_load_sd(&p.z);
    const __m128d in = _mm_and_pd(_mm_and_pd(_mm_cmple_pd(lo_xy_, xy), _mm_cmple_pd(xy, hi_xy_)),
                                  _mm_and_pd(_mm_cmple_pd(lo_z_, z), _mm_cmple_pd(z, hi_z_)));
    return _mm_movemask_pd(in) == 3;
#else
    return (box_.lo.x <= p.x) & (p.x <= box_.hi.x) & (box_.lo.y <= p.y) & (p.y <= box_.hi.y) &
           (box_.lo.z <= p.z) & (p.z <= box_.hi.z);
#endif
  }

 private:
#if defined(__SSE2__)
  __m128d lo_xy_, hi_xy_, lo_z_, hi_z_;
#else
  Aabb box_;
#endif
};

#if defined(__SSE2__)
// The four planes of a tet in single precision, for a quick accept that is exact in its
// verdict: separated(x) has bit i set only when orient3d(plane i, x) > 0 for certain.
// Plane i is (x - o_i) . n_i = (x - O) . n_i - c_i with O the tet's centroid and
// c_i = (o_i - O) . n_i. Against the exact determinant, the error of the value computed
// here (x - O rounded to double, then everything rounded to float: the differences, n,
// c, and four products summed) stays below 7 u (|x - O| . m + |o_i - O| . m), u = 2^-24,
// where m bounds the exact normal's coordinates and the double error of n (TetPlane::m);
// 16 u of the computed permanent covers that with room for its own rounding. A floor of
// 2^-100 covers products that underflow (a few 2^-149 each). Inputs stay below 1e12 in
// magnitude (single_precision_accept_), so nothing overflows.
struct FloatPlanes {
  __m128 nx, ny, nz, mx, my, mz, c, cm;
  Vec3 o;

  void set(const TetPlane (&planes)[4], const Vec3& centre) {
    o = centre;
    alignas(16) float v[8][4];
    for (int i = 0; i < 4; ++i) {
      const TetPlane& t = planes[i];
      const Vec3 d = t.o - centre;
      v[0][i] = static_cast<float>(t.n.x);
      v[1][i] = static_cast<float>(t.n.y);
      v[2][i] = static_cast<float>(t.n.z);
      v[3][i] = static_cast<float>(t.m.x);
      v[4][i] = static_cast<float>(t.m.y);
      v[5][i] = static_cast<float>(t.m.z);
      v[6][i] = static_cast<float>(d.x * t.n.x + d.y * t.n.y + d.z * t.n.z);
      v[7][i] = static_cast<float>(std::fabs(d.x) * t.m.x + std::fabs(d.y) * t.m.y + std::fabs(d.z) * t.m.z);
    }
    nx = _mm_load_ps(v[0]);
    ny = _mm_load_ps(v[1]);
    nz = _mm_load_ps(v[2]);
    mx = _mm_load_ps(v[3]);
    my = _mm_load_ps(v[4]);
    mz = _mm_load_ps(v[5]);
    c = _mm_load_ps(v[6]);
    cm = _mm_load_ps(v[7]);
  }
  unsigned separated(const Vec3& x) const {
    const __m128d xy = _mm_sub_pd(_mm_loadu_pd(&x.x), _mm_loadu_pd(&o.x));
    const __m128d zz = _mm_sub_sd(_mm_load_sd(&x.z), _mm_load_sd(&o.z));
    const __m128 d = _mm_movelh_ps(_mm_cvtpd_ps(xy), _mm_cvtpd_ps(zz));  // (dx, dy, dz, 0)
    const __m128 a = _mm_andnot_ps(_mm_set1_ps(-0.0f), d);
    const __m128 dx = _mm_shuffle_ps(d, d, 0x00), dy = _mm_shuffle_ps(d, d, 0x55), dz = _mm_shuffle_ps(d, d, 0xAA);
    const __m128 ax = _mm_shuffle_ps(a, a, 0x00), ay = _mm_shuffle_ps(a, a, 0x55), az = _mm_shuffle_ps(a, a, 0xAA);
    const __m128 det =
        _mm_sub_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, nx), _mm_mul_ps(dy, ny)), _mm_mul_ps(dz, nz)), c);
    const __m128 permanent =
        _mm_add_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(ax, mx), _mm_mul_ps(ay, my)), _mm_mul_ps(az, mz)), cm);
    const __m128 err = _mm_max_ps(_mm_mul_ps(permanent, _mm_set1_ps(0x1p-20f)), _mm_set1_ps(0x1p-100f));
    return static_cast<unsigned>(_mm_movemask_ps(_mm_cmpgt_ps(det, err)));
  }
};
#endif

}  // namespace

void FrontMesher::gather(const Aabb& box) {
  blocker_ = SIZE_MAX;
  guards_for_ = NO_INDEX;
  const std::size_t n = face_tree_.collect(box, near_ids_, near_boxes_);
  near_faces_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Index g = near_ids_[k];
    const FrontFace& f = faces_[g];
    near_faces_[k] = {g, {f.v[0], f.v[1], f.v[2]}};
  }
  if (has_cracks_) {
    near_canon_.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      const NearFace& f = near_faces_[k];
      near_canon_[k] = {f.id, {canon(f.v[0]), canon(f.v[1]), canon(f.v[2])}};
    }
  }
  // Every front point is a vertex of a front face, and a face holding a point in `box`
  // overlaps `box`: the points in `box` are among the gathered faces' vertices.
  if (point_mark_.size() < points_.size()) point_mark_.resize(points_.size() + points_.size() / 2 + 16, 0);
  if (++gather_stamp_ == 0) {
    std::fill(point_mark_.begin(), point_mark_.end(), 0);
    gather_stamp_ = 1;
  }
  // (Written without a branch per point: each is stored, and the count moves past it
  // when it is new and inside.)
  if (point_buffer_.size() < 3 * n) point_buffer_.resize(6 * n);
  std::size_t count = 0;
  const InBox in_box(box);
  for (const NearFace& f : near_faces_)
    for (Index v : f.v) {
      const bool fresh = point_mark_[v] != gather_stamp_;
      point_mark_[v] = gather_stamp_;
      point_buffer_[count] = v;
      count += fresh & in_box(points_[v]);
    }
  near_points_.assign(point_buffer_.begin(), point_buffer_.begin() + static_cast<std::ptrdiff_t>(count));
}

std::size_t FrontMesher::near_faces_meeting(const BoxF& box, std::vector<std::int32_t>& out) const {
  if (out.size() < near_faces_.size() + 4) out.resize(near_faces_.size() + 4);
  std::size_t count = 0;
  for (std::size_t block = 0; block < near_blocks(); ++block) {
    const unsigned m = near_boxes_[block].overlapping(box);
    for (unsigned j = 0; j < 4; ++j) {
      out[count] = static_cast<std::int32_t>(4 * block + j);
      count += (m >> j) & 1u;
    }
  }
  return count;
}

void FrontMesher::find_edge_guards(Index base) {
  const Index* bv = faces_[base].v;
  const Index a = bv[0], b = bv[1], c = bv[2];
  int on_edge[3] = {0, 0, 0};  // edge k is (bv[k], bv[k + 1])
  for (Index& g : edge_guard_) g = NO_INDEX;
  guards_for_ = base;
  // Which base points a near face holds, as bits (1 a, 2 b, 4 c).
#if defined(__SSE2__)
  const __m128i va = _mm_set1_epi32(a), vb = _mm_set1_epi32(b), vc = _mm_set1_epi32(c);
  auto held_of = [&](const NearFace& n) {
    // Lanes (id, v0, v1, v2), the id's lane masked out.
    const __m128i lanes = _mm_loadu_si128(reinterpret_cast<const __m128i*>(&n));
    const unsigned ha = static_cast<unsigned>(_mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(lanes, va)))) & 0xEu;
    const unsigned hb = static_cast<unsigned>(_mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(lanes, vb)))) & 0xEu;
    const unsigned hc = static_cast<unsigned>(_mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(lanes, vc)))) & 0xEu;
    return unsigned(ha != 0) | unsigned(hb != 0) << 1 | unsigned(hc != 0) << 2;
  };
#else
  auto held_of = [&](const NearFace& n) {
    unsigned held = 0;
    for (const Index v : n.v) held |= unsigned(v == a) | unsigned(v == b) << 1 | unsigned(v == c) << 2;
    return held;
  };
#endif
  // The faces with two base points or three, picked out without a branch per face, of
  // those whose boxes meet the base's (as a face on a base edge does).
  std::vector<std::int32_t>& on_base_edges = meeting_;
  Aabb base_box = Aabb::of(points_[a]);
  base_box.extend(points_[b]);
  base_box.extend(points_[c]);
  std::size_t count = near_faces_meeting(BoxF::outward(base_box), on_base_edges);
  std::size_t kept = 0;
  constexpr unsigned TWO_OR_MORE = 0xE8u;  // bit h set when h has two bits set or three
  for (std::size_t i = 0; i < count; ++i) {
    const std::int32_t k = on_base_edges[i];
    on_base_edges[kept] = k;
    kept += (TWO_OR_MORE >> held_of(near_faces_[static_cast<std::size_t>(k)])) & 1u;
  }
  count = kept;
  for (std::size_t j = 0; j < count; ++j) {
    const NearFace& n = near_faces_[static_cast<std::size_t>(on_base_edges[j])];
    if (n.id == base) continue;
    const unsigned held = held_of(n);
    for (int k = 0; k < 3; ++k) {
      const int k1 = (k + 1) % 3;
      if (!((held >> k) & 1) || !((held >> k1) & 1)) continue;
      ++on_edge[k];
      // Wound the other way along the edge: bv[k1] right before bv[k].
      int i = 0;
      while (n.v[i] != bv[k1]) ++i;
      edge_guard_[k] = n.v[(i + 1) % 3] == bv[k] ? n.id : NO_INDEX;
    }
  }
  for (int k = 0; k < 3; ++k) {
    const Index g = edge_guard_[k];
    if (g == NO_INDEX) continue;
    const Index* gv = faces_[g].v;
    const Index third = gv[0] != bv[k] && gv[0] != bv[(k + 1) % 3] ? gv[0]
                        : gv[1] != bv[k] && gv[1] != bv[(k + 1) % 3] ? gv[1]
                                                                     : gv[2];
    if (on_edge[k] != 1 || geometry::orient3d(points_[a], points_[b], points_[c], points_[third]) <= 0)
      edge_guard_[k] = NO_INDEX;
  }
}

bool FrontMesher::behind_guard(Index q) const {
  for (const Index g : edge_guard_)
    if (g != NO_INDEX) {
      const Index* gv = faces_[g].v;
      // (A point of the guard lies on its plane: no orient3d, whose exact path that zero takes.)
      if (q == gv[0] || q == gv[1] || q == gv[2]) continue;
      if (geometry::orient3d(points_[gv[0]], points_[gv[1]], points_[gv[2]], points_[q]) < 0) return true;
    }
  return false;
}

bool FrontMesher::is_valid_tet(Index base, Index p) const {
  closed_base_ = NO_INDEX;
  const FrontFace& bf = faces_[base];
  const Index a = bf.v[0], b = bf.v[1], c = bf.v[2];
  if (p == a || p == b || p == c) return false;
  const auto& P = points_;
  if (geometry::orient3d(P[a], P[b], P[c], P[p]) <= 0) return false;
  ++stats_.candidate_tests;
  const Triangle fresh[3] = {{b, c, p}, {a, p, c}, {a, b, p}};  // faces 0..2, opposite a, b, c
  const Index opposite[3] = {a, b, c};
  // The front faces the new faces would close: the same points, wound the other way.
  const FaceKey closed_key[3] = {key_of(b, p, c), key_of(a, c, p), key_of(a, p, b)};
  Aabb box = Aabb::of(P[a]);
  box.extend(P[b]);
  box.extend(P[c]);
  box.extend(P[p]);

  const BoxF fbox = BoxF::outward(box);
  const Index tv[4] = {a, b, c, p};
  if (has_cracks_ && !on_crack_sides(tv)) return false;
  const Index ctv[4] = {canon(a), canon(b), canon(c), canon(p)};
  Index closed[3] = {NO_INDEX, NO_INDEX, NO_INDEX};
  // A new face of three crack points must be one the tet closes: any other lies along the
  // crack and leaves a sliver between itself and the crack's faces that only a flat tet of
  // crack points could fill. Such a face clears the crack's faces where a crack is curved
  // (in its hollows), and where rounding puts a point a hair off a planar crack (a front
  // point 1e-16 off the plane), so the crossing tests alone do not refuse it.
  int must_close = 0;
  if (has_cracks_ && on_crack(p))
    for (int i = 0; i < 3; ++i)
      if (on_crack(fresh[i][0]) && on_crack(fresh[i][1]) && on_crack(fresh[i][2])) must_close |= 1 << i;
  // The tet's face planes, for the quick accept below (most of the orient3d tests).
  TetPlane planes[4];
  for (int i = 0; i < 4; ++i) {
    const auto& lf = geometry::TET_FACES[i];
    planes[i] = TetPlane(P[tv[lf[0]]], P[tv[lf[1]]], P[tv[lf[2]]]);
  }
#if defined(__SSE2__)
  FloatPlanes single;
  single.set(planes, 0.25 * (P[a] + P[b] + P[c] + P[p]));
#endif
  // Which points of front face f are tet vertices (by canonical id): `shared` has bit j
  // for point j, `holds` bit i for tet vertex i.
  struct Match {
    unsigned holds, shared;
  };
#if defined(__SSE2__)
  const __m128i tet_id[4] = {_mm_set1_epi32(ctv[0]), _mm_set1_epi32(ctv[1]), _mm_set1_epi32(ctv[2]),
                             _mm_set1_epi32(ctv[3])};
#endif
  auto tet_vertices = [&](std::size_t k) -> Match {
    const NearFace& f = has_cracks_ ? near_canon_[k] : near_faces_[k];
#if defined(__SSE2__)
    // Lanes (id, v0, v1, v2) against each tet vertex; byte 4 i + l of the packed result is
    // lane l's match with tet vertex i (lane 0, the face's id, masked out).
    static_assert(sizeof(NearFace) == 16);
    const __m128i lanes = _mm_loadu_si128(reinterpret_cast<const __m128i*>(&f));
    const __m128i e01 = _mm_packs_epi32(_mm_cmpeq_epi32(lanes, tet_id[0]), _mm_cmpeq_epi32(lanes, tet_id[1]));
    const __m128i e23 = _mm_packs_epi32(_mm_cmpeq_epi32(lanes, tet_id[2]), _mm_cmpeq_epi32(lanes, tet_id[3]));
    const unsigned bits = static_cast<unsigned>(_mm_movemask_epi8(_mm_packs_epi16(e01, e23))) & 0xEEEEu;
    // Tet vertex i is held when nibble i is not zero: its bits 1..3 ORed into bit 1, and
    // bits 1, 5, 9, 13 gathered into 10..13 by one product (its terms fall on distinct
    // bits: no carries).
    const unsigned any = (bits | bits >> 1 | bits >> 2) & 0x2222u;
    const unsigned holds = (any * 0x249u >> 10) & 0xFu;
    return {holds, ((bits | bits >> 4 | bits >> 8 | bits >> 12) >> 1) & 7u};
#else
    Match m{0, 0};
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 4; ++i)
        if (f.v[j] == ctv[i]) {
          m.holds |= 1u << i;
          m.shared |= 1u << j;
        }
    return m;
#endif
  };
#if defined(__SSE2__)
  // The planes (bits) that certainly separate f's points that are not tet vertices from
  // the tet, of those whose opposite vertex f does not hold: a quick accept, as in clears.
  auto quick_accept = [&](const NearFace& f, Match match) {
    unsigned sep = ~match.holds & 0xFu;
    for (int j = 0; j < 3; ++j) sep &= single.separated(P[f.v[j]]) | (0u - ((match.shared >> j) & 1u));
    // (At most two of the four bits: a table in a constant, where __builtin_popcount would
    // be a library call on the baseline x86-64.)
    constexpr unsigned AT_MOST_TWO = 0x177Fu;  // bit h set when h has at most two bits set
    return single_precision_accept_ & (sep != 0) & ((AT_MOST_TWO >> match.holds) & 1u);
  };
#endif
  // Whether front face f leaves the tet valid (updating must_close).
  auto clears = [&](const NearFace& f, Match match) {
    // Only a face through p can be one the tet closes (all three new faces hold p; a
    // face through p's crack twin holds p by canonical id, and fails the key test).
    int closing = -1;
    if (match.holds & 8u) {
      const FaceKey k = key_of(f.v[0], f.v[1], f.v[2]);
      for (int i = 0; i < 3; ++i)
        if (k == closed_key[i]) closing = i;
    }
    if (closing >= 0) {
      // A face the tet would close: the tet must lie on its open side.
      if (geometry::orient3d(P[f.v[0]], P[f.v[1]], P[f.v[2]], P[opposite[closing]]) <= 0) return false;
      must_close &= ~(1 << closing);
      closed[closing] = f.id;
      return true;
    }
    // Quick accept: a plane of the tet with every point of f that is not a tet vertex
    // strictly outside, and no point of f at the tet vertex opposite the plane; then f
    // meets the tet only in the vertices it shares with it. Plane i (opposite tet vertex
    // i) holds every tet vertex but i: so the planes to try are those whose opposite
    // vertex f does not hold. (The same test in single precision, quick_accept, settles
    // most faces before they come here; this one, in double and exact when in doubt,
    // decides what that left.)
    auto separates = [&](int i) {
      for (int j = 0; j < 3; ++j)
        if (((match.shared >> j) & 1u) == 0 && planes[i].side(P[f.v[j]]) <= 0) return false;
      return true;
    };
    const unsigned allowed = ~match.holds & 0xFu;
    for (unsigned tried = allowed; tried != 0; tried &= tried - 1)
      if (separates(__builtin_ctz(tried))) return true;
    // Then f's own plane: with every tet vertex that f does not hold strictly on one side
    // of it, the tet meets that plane only in the vertices f holds, so f meets the tet only
    // there, which is no crossing. (Of the faces no tet plane separates, 44% on
    // cube_void_l; it decides none of those the crossing tests refuse, by its nature.)
    {
      unsigned sides = 0;
      for (unsigned rest = allowed; rest != 0; rest &= rest - 1) {
        const int o = geometry::orient3d(P[f.v[0]], P[f.v[1]], P[f.v[2]], P[tv[__builtin_ctz(rest)]]);
        sides |= o > 0 ? 1u : (o < 0 ? 2u : 3u);
      }
      if (sides == 1u || sides == 2u) return true;
    }
    if (!has_cracks_) {
      const Triangle other{f.v[0], f.v[1], f.v[2]};
      for (const Triangle& t : fresh)
        if (geometry::triangles_cross(P, t, other)) return false;
      return true;
    }
    // With cracks, by canonical ids: a face at the same place as a crack face of the other
    // side (the same canonical triple) only touches it.
    const Triangle other = canon(Triangle{f.v[0], f.v[1], f.v[2]});
    auto sorted = [](Triangle t) {
      std::sort(t.begin(), t.end());
      return t;
    };
    for (const Triangle& t : fresh) {
      const Triangle ct = canon(t);
      if (sorted(ct) == sorted(other)) continue;
      if (geometry::triangles_cross(P, ct, other)) return false;
    }
    return true;
  };
  // The faces that share a point with the tet first: they are the ones that most often
  // cross it (the base face's neighbours across its edges above all), and one crossing
  // face decides. The order changes nothing but the time. The others share none.
  constexpr Match NONE_SHARED{0, 0};
  // The face that refused the last candidate on this neighbourhood first: it refuses the
  // next one, too, more often than not.
  if (blocker_ < near_faces_.size() && near_faces_[blocker_].id != base && near_box(blocker_).overlaps(fbox) &&
      !clears(near_faces_[blocker_], tet_vertices(blocker_)))
    return false;
  // The near faces whose boxes meet the tet's, and of those the ones the quick accept
  // leaves (all of them without SSE2), written out without a branch per face.
  std::vector<std::int32_t>& meeting = meeting_;
  const std::size_t nb_meeting = near_faces_meeting(fbox, meeting);
  std::size_t nb_left = 0;
  for (std::size_t i = 0; i < nb_meeting; ++i) {
    const std::size_t k = static_cast<std::size_t>(meeting[i]);
    const NearFace& f = near_faces_[k];
#if defined(__SSE2__)
    const bool left = (f.id != base) & !quick_accept(has_cracks_ ? near_canon_[k] : f, tet_vertices(k));
#else
    const bool left = f.id != base;
#endif
    meeting[nb_left] = static_cast<std::int32_t>(k);
    nb_left += left;
  }
  // The faces that share a point with the tet first (see above), then the others.
  std::size_t nb_deferred = 0;
  for (std::size_t i = 0; i < nb_left; ++i) {
    const std::size_t k = static_cast<std::size_t>(meeting[i]);
    if (const Match match = tet_vertices(k); match.holds != 0) {
      if (!clears(near_faces_[k], match)) {
        blocker_ = k;
        return false;
      }
    } else {
      meeting[nb_deferred++] = static_cast<std::int32_t>(k);  // (behind i: nothing unread is overwritten)
    }
  }
  for (std::size_t i = 0; i < nb_deferred; ++i)
    if (!clears(near_faces_[meeting[i]], NONE_SHARED)) {
      blocker_ = static_cast<std::size_t>(meeting[i]);
      return false;
    }
  if (must_close != 0) return false;
  // No front point in the tet: of the near points, those in its box (picked out without a
  // branch per point) are located.
  std::vector<std::int32_t>& inside = meeting_;
  if (inside.size() < near_points_.size()) inside.resize(near_points_.size());
  std::size_t nb_inside = 0;
  const InBox in_box(box);
  for (const Index q : near_points_) {
    inside[nb_inside] = q;
    nb_inside += in_box(P[q]) & (q != a) & (q != b) & (q != c) & (q != p);
  }
  for (std::size_t i = 0; i < nb_inside; ++i) {
    const Index q = inside[i];
    if (has_cracks_) {
      const Index cq = canon(q);
      if (cq == ctv[0] || cq == ctv[1] || cq == ctv[2] || cq == ctv[3]) continue;
    }
    if (geometry::locate_in_tet(P[q], P[a], P[b], P[c], P[p]) != geometry::TetLocation::Outside) return false;
  }
  closed_base_ = base;
  closed_apex_ = p;
  for (int i = 0; i < 3; ++i) closed_[i] = closed[i];
  return true;
}

bool FrontMesher::on_crack_sides(const Index (&tv)[4]) const {
  int sides = 0;
  for (Index v : tv) sides |= side(v) > 0 ? 1 : (side(v) < 0 ? 2 : 0);
  if (sides == 3) return false;  // points of both sides of a crack
  if (sides == 0) return true;
  // Each crack point's other points must lie on its side of the crack. Points on the crack
  // itself are not tested: rounding leaves an inclined crack's points a little off each
  // other's planes.
  for (Index v : tv) {
    if (side(v) == 0) continue;
    for (Index w : tv)
      if (w != v && canon(w) != canon(v) && !on_crack(w) && !on_material_side(v, w)) return false;
  }
  return true;
}

// Whether w lies on the material side of the crack faces of crack point v's side around v
// (the material lies on the negative side of an input, outward, crack face). Where the
// faces around v are convex toward the material, that is the negative side of every one
// of them; where the crack bends (a kinked or curved crack), the material side is concave
// on one of its sides and w may be on the positive side of a face it does not face: then
// the face whose sector, seen along the faces' mean normal, holds w's direction decides.
bool FrontMesher::on_material_side(Index v, Index w) const {
  const Vec3& p = points_[v];
  const Vec3& q = points_[w];
  const Index begin = crack_adjacency_start_[v], end = crack_adjacency_start_[v + 1];
  bool all_negative = true;
  for (Index k = begin; k < end && all_negative; ++k) {
    const Triangle& t = crack_adjacency_[k];
    all_negative = geometry::orient3d(points_[t[0]], points_[t[1]], points_[t[2]], q) <= 0;
  }
  if (all_negative) return true;
  Vec3 n{0, 0, 0};
  for (Index k = begin; k < end; ++k) {
    const Triangle& t = crack_adjacency_[k];
    n += geometry::cross(points_[t[1]] - points_[t[0]], points_[t[2]] - points_[t[0]]);
  }
  if (!(geometry::norm(n) > 0)) return false;
  n = geometry::normalized(n);
  auto flat = [&](const Vec3& d) { return d - geometry::dot(d, n) * n; };
  const Vec3 d = flat(q - p);
  if (!(geometry::norm(d) > 1e-12 * geometry::norm(q - p))) return geometry::dot(q - p, n) < 0;
  for (Index k = begin; k < end; ++k) {
    const Triangle& t = crack_adjacency_[k];
    const int i = t[0] == v ? 0 : (t[1] == v ? 1 : 2);
    const Vec3 ea = flat(points_[t[(i + 1) % 3]] - p), eb = flat(points_[t[(i + 2) % 3]] - p);
    if (geometry::dot(geometry::cross(ea, d), n) >= 0 && geometry::dot(geometry::cross(d, eb), n) >= 0 &&
        geometry::dot(geometry::cross(ea, eb), n) > 0)
      return geometry::orient3d(points_[t[0]], points_[t[1]], points_[t[2]], q) <= 0;
  }
  return false;
}

// ---- Result ---------------------------------------------------------------------------

geometry::TetMesh FrontMesher::result(const geometry::SurfaceMesh& boundary) const {
  geometry::TetMesh mesh;
  // Keep the input points as they are; number inserted points still used in order.
  std::vector<Index> new_id(points_.size(), NO_INDEX);
  for (Index v = 0; v < nb_input_points_; ++v) new_id[v] = v;
  std::vector<char> used(points_.size(), 0);
  std::size_t nb_alive = 0;
  for (std::size_t t = 0; t < tets_.size(); ++t)
    if (tet_alive_[t]) {
      ++nb_alive;
      for (Index v : tets_[t]) used[v] = 1;
    }
  mesh.points.reserve(static_cast<std::size_t>(nb_input_points_) +
                      static_cast<std::size_t>(std::count(used.begin() + nb_input_points_, used.end(), 1)));
  mesh.tets.reserve(nb_alive);
  advise_huge_pages(mesh.tets);
  mesh.points.assign(points_.begin(), points_.begin() + nb_input_points_);
  for (Index v = nb_input_points_; v < static_cast<Index>(points_.size()); ++v)
    if (used[v]) {
      new_id[v] = mesh.nb_points();
      mesh.points.push_back(points_[v]);
    }
  // Regions: connected sets of tets across interior faces (first found by first tet).
  BigVector<Index> alive_index(tets_.size(), NO_INDEX);
  for (std::size_t t = 0; t < tets_.size(); ++t)
    if (tet_alive_[t]) {
      alive_index[t] = mesh.nb_tets();
      const Tet& k = tets_[t];
      mesh.tets.push_back({new_id[k[0]], new_id[k[1]], new_id[k[2]], new_id[k[3]]});
    }
  // (Found by union-find over the tets in the order they were made, each set's root its
  // first tet, so that regions are numbered as a flood fill from each first tet would: a
  // tet's neighbours were mostly made shortly before it, and this walk stays in the cache
  // where the flood fill's jumped around.)
  BigVector<Index> root(tets_.size());
  for (std::size_t t = 0; t < tets_.size(); ++t) root[t] = static_cast<Index>(t);
  auto find = [&](Index x) {
    while (root[x] != x) x = root[x] = root[root[x]];
    return x;
  };
  for (std::size_t t = 0; t < tets_.size(); ++t) {
    if (!tet_alive_[t]) continue;
    for (Index n : neighbours_[t])  // (links are two-way: each pair once, from the later tet)
      if (n != NO_INDEX && static_cast<std::size_t>(n) < t && tet_alive_[n]) {
        const Index a = find(static_cast<Index>(t)), b = find(n);
        root[std::max(a, b)] = std::min(a, b);
      }
  }
  mesh.region.reserve(mesh.tets.size());
  advise_huge_pages(mesh.region);
  mesh.region.resize(mesh.tets.size());
  Index region = 0;
  for (std::size_t t = 0; t < tets_.size(); ++t) {
    if (!tet_alive_[t]) continue;
    const Index r = find(static_cast<Index>(t));
    mesh.region[alive_index[t]] = r == static_cast<Index>(t) ? region++ : mesh.region[alive_index[r]];
  }
  // Numbered in the order of the first input triangle that bounds each (a solid's shell
  // bounds its region: an assembly's regions follow its solids when the surface lists
  // them solid by solid).
  FaceTable input(boundary.triangles.size());
  for (std::size_t b = 0; b < boundary.triangles.size(); ++b) {
    const Triangle& f = boundary.triangles[b];
    input.insert(key_of(f[0], f[1], f[2]), static_cast<Index>(b));
  }
  // (A tet face on an input triangle has no neighbour across it: the tet that closed the
  // boundary face was linked to nothing there, an interface's other side included.)
  std::vector<Index> first_triangle(region, std::numeric_limits<Index>::max());
  for (std::size_t t = 0; t < tets_.size(); ++t) {
    if (!tet_alive_[t]) continue;
    const Index r = mesh.region[alive_index[t]];
    const Tet& k = tets_[t];
    for (int i = 0; i < 4; ++i) {
      if (neighbours_[t][i] != NO_INDEX) continue;
      const auto& lf = geometry::TET_FACES[i];
      const Index b = input.find(key_of(k[lf[0]], k[lf[1]], k[lf[2]]));
      if (b != NO_INDEX) first_triangle[r] = std::min(first_triangle[r], b);
    }
  }
  std::vector<Index> order(region);
  for (Index r = 0; r < region; ++r) order[r] = r;
  std::sort(order.begin(), order.end(), [&](Index x, Index y) {
    return first_triangle[x] != first_triangle[y] ? first_triangle[x] < first_triangle[y] : x < y;
  });
  std::vector<Index> number(region);
  for (Index r = 0; r < region; ++r) number[order[r]] = r;
  for (Index& r : mesh.region) r = number[r];
  mesh.boundary = boundary.triangles;
  mesh.boundary_patch = boundary.patch.empty() ? std::vector<Index>(boundary.triangles.size(), 0) : boundary.patch;
  mesh.patch_names = boundary.patch_names;
  return mesh;
}

}  // namespace crackmesh::volume::detail
