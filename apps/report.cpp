// The HTML report of a run (see report.h).
#include "report.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "crackmesh/geometry/quality.h"

namespace crackmesh::app {
namespace {

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string num(double v, const char* format = "%.4g") {
  char b[64];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

double percent(std::int64_t count, std::int64_t total) {
  return total > 0 ? 100.0 * static_cast<double>(count) / static_cast<double>(total) : 0.0;
}

// Red (alpha 0) through yellow (0.5) to green (1).
std::string alpha_colour(double a) {
  a = std::clamp(a, 0.0, 1.0);
  const int r = a < 0.5 ? 220 : static_cast<int>(220 - 180 * (a - 0.5) * 2);
  const int g = a < 0.5 ? static_cast<int>(40 + 160 * a * 2) : 200;
  char b[16];
  std::snprintf(b, sizeof b, "#%02x%02x%02x", r, g, 60);
  return b;
}

// The paper's Table 1: element count and alpha statistics.
void table_one(std::ostringstream& h, const RunSummary& s) {
  h << "<table><tr><th></th><th>elements</th><th>&alpha; mean</th><th>&alpha; min</th><th>&alpha; max</th>"
       "<th>&alpha; &lt; 0.1</th><th>&alpha; &lt; 0.2</th><th>dihedral min</th><th>dihedral max</th></tr>";
  auto row = [&](const char* label, const geometry::QualityStats& q) {
    h << "<tr><td>" << label << "</td><td>" << q.tets << "</td><td>" << num(q.alpha_mean, "%.4f") << "</td><td>"
      << num(q.alpha_min, "%.4f") << "</td><td>" << num(q.alpha_max, "%.4f") << "</td><td>"
      << num(percent(q.alpha_below_01, q.tets), "%.3f") << "%</td><td>"
      << num(percent(q.alpha_below_02, q.tets), "%.3f") << "%</td><td>" << num(q.dihedral_min, "%.2f")
      << "&deg;</td><td>" << num(q.dihedral_max, "%.2f") << "&deg;</td></tr>";
  };
  row("generated", s.generated);
  if (s.improve) row("improved", s.improved);
  h << "</table>\n";
}

// Alpha histograms (the paper's Figs 16-18): percent of elements per bin of 0.1.
void histogram_svg(std::ostringstream& h, const RunSummary& s) {
  const int W = 640, H = 260, left = 50, bottom = 30, top = 10;
  double peak = 1.0;
  for (int b = 0; b < 10; ++b)
    peak = std::max({peak, percent(s.generated.alpha_histogram[b], s.generated.tets),
                     percent(s.improved.alpha_histogram[b], s.improved.tets)});
  peak = std::ceil(peak / 10.0) * 10.0;
  const double plot_h = H - bottom - top, bin_w = (W - left - 10) / 10.0;
  h << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" font-size=\"11\">";
  for (int g = 0; g <= 4; ++g) {
    const double y = top + plot_h * (1.0 - g / 4.0);
    h << "<line x1=\"" << left << "\" x2=\"" << W - 10 << "\" y1=\"" << y << "\" y2=\"" << y
      << "\" stroke=\"#ddd\"/><text x=\"" << left - 6 << "\" y=\"" << y + 4 << "\" text-anchor=\"end\">"
      << num(peak * g / 4.0, "%.0f") << "%</text>";
  }
  for (int b = 0; b < 10; ++b) {
    const double x = left + b * bin_w;
    const double series[2] = {percent(s.generated.alpha_histogram[b], s.generated.tets),
                              percent(s.improved.alpha_histogram[b], s.improved.tets)};
    const char* colours[2] = {"#9ab", "#2a6"};
    const int count = s.improve ? 2 : 1;
    for (int k = 0; k < count; ++k) {
      const double bh = plot_h * series[k] / peak;
      h << "<rect x=\"" << x + 4 + k * (bin_w - 8) / count << "\" y=\"" << top + plot_h - bh << "\" width=\""
        << (bin_w - 8) / count << "\" height=\"" << bh << "\" fill=\"" << colours[k] << "\"><title>"
        << num(series[k], "%.3f") << "%</title></rect>";
    }
    h << "<text x=\"" << x + bin_w / 2 << "\" y=\"" << H - 12 << "\" text-anchor=\"middle\">" << num(b / 10.0, "%.1f")
      << "-" << num((b + 1) / 10.0, "%.1f") << "</text>";
  }
  h << "<rect x=\"" << W - 170 << "\" y=\"14\" width=\"10\" height=\"10\" fill=\"#9ab\"/><text x=\"" << W - 155
    << "\" y=\"23\">generated</text>";
  if (s.improve)
    h << "<rect x=\"" << W - 90 << "\" y=\"14\" width=\"10\" height=\"10\" fill=\"#2a6\"/><text x=\"" << W - 75
      << "\" y=\"23\">improved</text>";
  h << "</svg>\n";
}

void stages_svg(std::ostringstream& h, const RunSummary& s) {
  double total = 0.0, peak = 1e-9;
  for (const StageTime& t : s.stages) {
    total += t.seconds;
    peak = std::max(peak, t.seconds);
  }
  const int row = 20, W = 640, label = 100;
  h << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << row * s.stages.size() + 10
    << "\" font-size=\"11\">";
  for (std::size_t i = 0; i < s.stages.size(); ++i) {
    const double w = (W - label - 120) * s.stages[i].seconds / peak;
    const double y = 5 + row * static_cast<double>(i);
    h << "<text x=\"" << label - 6 << "\" y=\"" << y + 13 << "\" text-anchor=\"end\">" << escape(s.stages[i].name)
      << "</text><rect x=\"" << label << "\" y=\"" << y + 3 << "\" width=\"" << std::max(1.0, w)
      << "\" height=\"12\" fill=\"#58a\"/><text x=\"" << label + w + 6 << "\" y=\"" << y + 13 << "\">"
      << num(s.stages[i].seconds, "%.3f") << " s (" << num(total > 0 ? 100 * s.stages[i].seconds / total : 0, "%.0f")
      << "%)</text>";
  }
  h << "</svg>\n";
}

// A planar cut of the mesh: the plane through `origin` spanned by the unit vectors u and
// v (seen along u x v), the window |u| <= wu, |v| <= wv. Each tet the plane cuts is drawn
// as its cut polygon, filled by the tet's alpha; `highlight` triangles (crack faces) are
// drawn as red lines where the plane cuts them.
struct CutPlane {
  geometry::Vec3 origin, u, v;
  double wu = 1.0, wv = 1.0;
};

void cut_view_svg(std::ostringstream& h, const geometry::TetMesh& mesh, const CutPlane& c,
                  const std::vector<geometry::Triangle>& highlight) {
  const geometry::Vec3 n = geometry::cross(c.u, c.v);
  const int W = 800;
  const double scale = (W - 20) / (2 * c.wu);
  const int H = static_cast<int>(2 * c.wv * scale) + 20;
  auto sx = [&](const geometry::Vec3& p) { return 10 + (geometry::dot(p - c.origin, c.u) + c.wu) * scale; };
  auto sy = [&](const geometry::Vec3& p) { return H - 10 - (geometry::dot(p - c.origin, c.v) + c.wv) * scale; };
  h << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
    << "\" stroke=\"#222\" stroke-width=\"0.3\" stroke-linejoin=\"round\" overflow=\"hidden\"><rect width=\"100%\" "
       "height=\"100%\" "
       "fill=\"#fff\"/>";
  static constexpr int EDGES[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  auto cut = [&](const geometry::Vec3* p, int count, const int(*edges)[2], int nedges,
                 std::vector<geometry::Vec3>& out) {
    double d[4];
    bool below = false, above = false;
    for (int k = 0; k < count; ++k) {
      d[k] = geometry::dot(p[k] - c.origin, n);
      below |= d[k] < 0;
      above |= d[k] > 0;
    }
    out.clear();
    if (!below || !above) return;
    for (int e = 0; e < nedges; ++e) {
      const double da = d[edges[e][0]], db = d[edges[e][1]];
      if ((da < 0) == (db < 0) || da == db) continue;
      const double s = da / (da - db);
      out.push_back(p[edges[e][0]] + s * (p[edges[e][1]] - p[edges[e][0]]));
    }
  };
  std::vector<geometry::Vec3> poly;
  for (const geometry::Tet& t : mesh.tets) {
    const geometry::Vec3 p[4] = {mesh.points[t[0]], mesh.points[t[1]], mesh.points[t[2]], mesh.points[t[3]]};
    double lo_u = HUGE_VAL, hi_u = -HUGE_VAL, lo_v = HUGE_VAL, hi_v = -HUGE_VAL;  // the tet's extent in the view
    for (const auto& q : p) {
      const double a = geometry::dot(q - c.origin, c.u), b = geometry::dot(q - c.origin, c.v);
      lo_u = std::min(lo_u, a);
      hi_u = std::max(hi_u, a);
      lo_v = std::min(lo_v, b);
      hi_v = std::max(hi_v, b);
    }
    if (hi_u < -c.wu || lo_u > c.wu || hi_v < -c.wv || lo_v > c.wv) continue;
    cut(p, 4, EDGES, 6, poly);
    if (poly.size() < 3) continue;
    geometry::Vec3 centre{};
    for (const auto& q : poly) centre += q / static_cast<double>(poly.size());
    std::sort(poly.begin(), poly.end(), [&](const geometry::Vec3& a, const geometry::Vec3& b) {
      return std::atan2(geometry::dot(a - centre, c.v), geometry::dot(a - centre, c.u)) <
             std::atan2(geometry::dot(b - centre, c.v), geometry::dot(b - centre, c.u));
    });
    h << "<polygon fill=\"" << alpha_colour(geometry::radius_ratio(p[0], p[1], p[2], p[3])) << "\" points=\"";
    for (std::size_t k = 0; k < poly.size(); ++k)
      h << (k ? " " : "") << num(sx(poly[k]), "%.1f") << "," << num(sy(poly[k]), "%.1f");
    h << "\"/>";
  }
  static constexpr int TRI_EDGES[3][2] = {{0, 1}, {1, 2}, {2, 0}};
  for (const geometry::Triangle& t : highlight) {
    const geometry::Vec3 p[3] = {mesh.points[t[0]], mesh.points[t[1]], mesh.points[t[2]]};
    cut(p, 3, TRI_EDGES, 3, poly);
    if (poly.size() != 2) continue;
    h << "<line stroke=\"#d00\" stroke-width=\"2\" x1=\"" << num(sx(poly[0]), "%.1f") << "\" y1=\""
      << num(sy(poly[0]), "%.1f") << "\" x2=\"" << num(sx(poly[1]), "%.1f") << "\" y2=\"" << num(sy(poly[1]), "%.1f")
      << "\"/>";
  }
  h << "</svg>\n";
}

// The plane through the bounding box's middle across its thinnest direction.
CutPlane middle_cut(const geometry::TetMesh& mesh, std::string& caption) {
  geometry::Box3 box;
  for (const auto& p : mesh.points) box.extend(p);
  const geometry::Vec3 e = box.extent();
  const int axis = (e.x <= e.y && e.x <= e.z) ? 0 : (e.y <= e.z ? 1 : 2);
  const int u = axis == 0 ? 1 : 0, v = axis == 2 ? 1 : 2;  // the other two, in xyz order
  CutPlane c;
  c.origin = 0.5 * (box.min + box.max);
  // Slightly off the middle, so that structured meshes do not put points on the plane.
  c.origin[axis] += 1.234567e-4 * e[axis];
  c.u[u] = 1.0;
  c.v[v] = 1.0;
  c.wu = 0.5 * e[u] * 1.02;
  c.wv = 0.5 * e[v] * 1.02;
  const char* names = "xyz";
  caption = std::string("cut at ") + names[axis] + " = " + num(c.origin[axis], "%.6g") + ", seen along " + names[axis] +
            "; colour: alpha (red 0, yellow 0.5, green 1)";
  return c;
}

void cracks_section(std::ostringstream& h, const RunSummary& s, const geometry::TetMesh& mesh) {
  if (s.cracks.empty()) {
    h << "<p>None in this scenario.</p>\n";
    return;
  }
  h << "<table><tr><th>crack</th><th>type</th><th>front points</th><th>front</th><th>front_size</th>"
       "<th>front edge min / mean / max</th><th>tets at the front</th><th>element size at the front</th>"
       "<th>twins</th><th>triangles per side</th></tr>";
  for (const CrackSummary& c : s.cracks)
    h << "<tr><td>" << escape(c.name) << "</td><td>" << escape(c.type) << "</td><td>" << c.front_points << "</td><td>"
      << (c.closed ? "closed" : "open") << "</td><td>" << num(c.front_size) << "</td><td>" << num(c.front_edge_min)
      << " / " << num(c.front_edge_mean) << " / " << num(c.front_edge_max) << "</td><td>" << c.front_tets << "</td><td>"
      << num(c.front_element_size) << "</td><td>" << c.twins << "</td><td>" << c.crack_triangles << "</td></tr>";
  h << "</table>\n";
  for (const CrackSummary& c : s.cracks) {
    h << "<h3>" << escape(c.name) << "</h3>\n<p class=\"note\">Front edge length along the front (dashed: front_size "
      << num(c.front_size) << ").</p>\n";
    const int W = 640, H = 160, left = 50;
    double peak = c.front_size;
    for (double l : c.front_edges) peak = std::max(peak, l);
    peak *= 1.1;
    h << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" font-size=\"11\">";
    auto y = [&](double l) { return H - 20 - (H - 30) * l / peak; };
    h << "<text x=\"" << left - 6 << "\" y=\"" << y(peak) + 4 << "\" text-anchor=\"end\">" << num(peak) << "</text>"
      << "<text x=\"" << left - 6 << "\" y=\"" << y(0) + 4 << "\" text-anchor=\"end\">0</text>"
      << "<line stroke=\"#888\" stroke-dasharray=\"4 3\" x1=\"" << left << "\" x2=\"" << W - 10 << "\" y1=\""
      << y(c.front_size) << "\" y2=\"" << y(c.front_size) << "\"/><polyline fill=\"none\" stroke=\"#258\" points=\"";
    for (std::size_t i = 0; i < c.front_edges.size(); ++i)
      h << (i ? " " : "")
        << num(left + (W - 10 - left) * (c.front_edges.size() > 1 ? double(i) / (c.front_edges.size() - 1) : 0.0),
               "%.1f")
        << "," << num(y(c.front_edges[i]), "%.1f");
    h << "\"/></svg>\n";
    // The cut across the crack through its centre: the crack shows as a red line.
    CutPlane cut;
    cut.origin = c.center;
    cut.u = geometry::any_normal_to(c.normal);
    cut.v = c.normal;
    cut.wu = 1.6 * c.extent;
    cut.wv = 0.8 * c.extent;
    std::vector<geometry::Triangle> faces;
    for (std::size_t t = 0; t < mesh.boundary.size(); ++t) {
      const auto it = mesh.patch_names.find(mesh.boundary_patch[t]);
      if (it != mesh.patch_names.end() && it->second == c.name + "_upper") faces.push_back(mesh.boundary[t]);
    }
    h << "<p class=\"note\">Cut through the crack's centre across its plane (crack in red), colour alpha.</p>\n";
    cut_view_svg(h, mesh, cut, faces);
  }
}

void sif_section(std::ostringstream& h, const RunSummary& s) {
  h << "<h2>Stress-intensity factors</h2>\n<p class=\"note\">CalculiX, quadratic tets with quarter points at the "
       "fronts, displacement correlation. K_I blue, K_II orange, K_III green, along the front by arc length.</p>\n";
  for (const SifCurve& c : s.sif) {
    auto stats = [](const std::vector<double>& v) {
      double lo = HUGE_VAL, hi = -HUGE_VAL, sum = 0.0;
      int n = 0;
      for (double x : v)
        if (std::isfinite(x)) {
          lo = std::min(lo, x);
          hi = std::max(hi, x);
          sum += x;
          ++n;
        }
      return std::array<double, 3>{n ? lo : NAN, n ? sum / n : NAN, n ? hi : NAN};
    };
    const auto a = stats(c.k1), b = stats(c.k2), d = stats(c.k3);
    h << "<h3>" << escape(c.crack) << "</h3>\n<table><tr><th></th><th>min</th><th>mean</th><th>max</th></tr>"
      << "<tr><td>K_I</td><td>" << num(a[0]) << "</td><td>" << num(a[1]) << "</td><td>" << num(a[2]) << "</td></tr>"
      << "<tr><td>K_II</td><td>" << num(b[0]) << "</td><td>" << num(b[1]) << "</td><td>" << num(b[2]) << "</td></tr>"
      << "<tr><td>K_III</td><td>" << num(d[0]) << "</td><td>" << num(d[1]) << "</td><td>" << num(d[2])
      << "</td></tr></table>\n";
    const int W = 640, H = 200, left = 60;
    double lo = 0.0, hi = 0.0;
    for (const auto* v : {&c.k1, &c.k2, &c.k3})
      for (double x : *v)
        if (std::isfinite(x)) {
          lo = std::min(lo, x);
          hi = std::max(hi, x);
        }
    if (!(hi > lo)) hi = lo + 1.0;
    const double span = hi - lo, top = hi + 0.05 * span, bottom = lo - 0.05 * span;
    const double length = c.s.empty() ? 1.0 : std::max(c.s.back(), 1e-300);
    auto x = [&](double v) { return left + (W - 10 - left) * v / length; };
    auto y = [&](double v) { return H - 20 - (H - 30) * (v - bottom) / (top - bottom); };
    h << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" font-size=\"11\">"
      << "<text x=\"" << left - 6 << "\" y=\"" << y(hi) + 4 << "\" text-anchor=\"end\">" << num(hi) << "</text>"
      << "<text x=\"" << left - 6 << "\" y=\"" << y(lo) + 4 << "\" text-anchor=\"end\">" << num(lo) << "</text>"
      << "<line stroke=\"#888\" x1=\"" << left << "\" x2=\"" << W - 10 << "\" y1=\"" << num(y(0), "%.1f") << "\" y2=\""
      << num(y(0), "%.1f") << "\"/>";
    const char* colours[3] = {"#258", "#e80", "#2a2"};
    int k = 0;
    for (const auto* v : {&c.k1, &c.k2, &c.k3}) {
      h << "<polyline fill=\"none\" stroke=\"" << colours[k++] << "\" points=\"";
      bool first = true;
      for (std::size_t i = 0; i < v->size() && i < c.s.size(); ++i) {
        if (!std::isfinite((*v)[i])) continue;
        h << (first ? "" : " ") << num(x(c.s[i]), "%.1f") << "," << num(y((*v)[i]), "%.1f");
        first = false;
      }
      h << "\"/>";
    }
    h << "</svg>\n";
  }
}

}  // namespace

// The surface's sizes: its triangles against the plain size's count, by rule, and the
// faces that have the most triangles beyond it (up to 12).
void sizing_table(std::ostringstream& h, const surface::TriangulationReport& r,
                  const std::vector<std::pair<std::string, std::string>>& patches) {
  h << "<h2>Surface sizes</h2>\n<p>" << escape(describe_sizing(r)) << ".</p>\n";
  if (!r.sharp_edges.empty()) h << "<p class=\"note\">" << escape(describe_sharp_edges(r, 10)) << ".</p>\n";
  std::vector<const surface::FaceSizing*> faces = faces_by_excess(r);
  if (faces.size() > 12) faces.resize(12);
  h << "<table><tr><th>CAD face</th><th>target</th><th>triangles</th><th>plain size</th><th>finer by</th></tr>";
  for (const surface::FaceSizing* f : faces) {
    std::string name = "face_" + std::to_string(f->face);
    for (const auto& [id, n] : patches)
      if (id == std::to_string(f->face)) name = n;
    h << "<tr><td>" << f->face << " " << escape(name) << "</td><td>" << num(f->target, "%.4g") << "</td><td>"
      << f->triangles << "</td><td>" << num(f->plain_triangles, "%.0f") << "</td><td>"
      << escape(finer_rules(f->by_rule)) << "</td></tr>";
  }
  h << "</table>\n";
}

std::string html_report(const RunSummary& s, const geometry::TetMesh& mesh) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>crackmesh report: " << escape(s.scenario)
    << "</title>\n<style>body{font-family:sans-serif;margin:2em;max-width:60em}table{border-collapse:collapse}"
       "td,th{border:1px solid #bbb;padding:3px 8px;text-align:right}th{background:#eee}td:first-child{text-align:left}"
       "h2{margin-top:1.5em}.note{color:#555}</style></head><body>\n";
  h << "<h1>crackmesh report</h1>\n<p>Scenario <code>" << escape(s.scenario) << "</code>, model <code>"
    << escape(s.model) << "</code>, units " << escape(s.units) << ".</p>\n";
  double total = 0.0;
  for (const StageTime& t : s.stages) total += t.seconds;
  h << "<h2>Mesh</h2>\n<table><tr><th></th><th>count</th></tr><tr><td>tetrahedra</td><td>" << s.tets
    << "</td></tr><tr><td>points</td><td>" << s.points << "</td></tr><tr><td>inserted points</td><td>"
    << s.inserted_points << "</td></tr><tr><td>regions</td><td>" << s.regions
    << "</td></tr><tr><td>boundary triangles</td><td>" << s.surface_triangles << "</td></tr><tr><td>CAD faces</td><td>"
    << s.cad_faces << "</td></tr><tr><td>volume error</td><td>" << num(s.volume_error, "%.2e")
    << "</td></tr><tr><td>total time</td><td>" << num(total, "%.3f") << " s</td></tr></table>\n";
  h << "<p class=\"note\">Tets by phase: geometry " << s.geometry_tets << ", topology " << s.topology_tets
    << ", back-tracking " << s.backtracking_tets << " (" << s.backtracks << " steps).</p>\n";
  if (s.sizing) sizing_table(h, *s.sizing, s.patches);
  h << "<h2>Quality (Table 1)</h2>\n";
  table_one(h, s);
  if (s.limited_tets > 0) {
    h << "<p class=\"note\">" << s.limited_tets
      << " tets below &alpha; 0.1 remain; the worst, with the boundary triangle that limits each:</p>\n"
         "<table><tr><th>&alpha;</th><th>at</th><th>boundary triangle</th><th>patch</th><th>its smallest angle</th>"
         "<th>all points on the boundary</th><th>sharp edge or wedge (angle inside)</th></tr>";
    for (const LimitedTet& t : s.worst_tets)
      h << "<tr><td>" << num(t.alpha, "%.4f") << "</td><td>(" << num(t.centre.x, "%g") << ", " << num(t.centre.y, "%g")
        << ", " << num(t.centre.z, "%g") << ")</td><td>"
        << (t.boundary_triangle < 0 ? std::string("none") : std::to_string(t.boundary_triangle)) << "</td><td>"
        << escape(t.patch) << "</td><td>"
        << (t.boundary_triangle < 0 ? std::string() : num(t.triangle_min_angle, "%.1f")) << "</td><td>"
        << (t.fixed ? "yes" : "no") << "</td><td>"
        << (t.sharp_edge_angle > 0.0 ? std::string(t.on_sharp_edge ? "edge " : "across ") +
                                           escape(t.sharp_edge_patches[0] + " / " + t.sharp_edge_patches[1]) + ", " +
                                           num(t.sharp_edge_angle, "%.2g") + " deg"
                                     : std::string())
        << "</td></tr>";
    h << "</table>\n";
  }
  h << "<h2>&alpha; histogram</h2>\n";
  histogram_svg(h, s);
  h << "<h2>Cracks</h2>\n";
  cracks_section(h, s, mesh);
  if (!s.sif.empty()) sif_section(h, s);
  h << "<h2>Stage times</h2>\n";
  stages_svg(h, s);
  std::string caption;
  const CutPlane middle = middle_cut(mesh, caption);
  h << "<h2>Cut view</h2>\n<p class=\"note\">" << escape(caption) << "</p>\n";
  cut_view_svg(h, mesh, middle, {});
  h << "<h2>Boundary patches</h2>\n<table><tr><th>id</th><th>name</th></tr>";
  for (const auto& [id, name] : s.patches) h << "<tr><td>" << escape(id) << "</td><td>" << escape(name) << "</td></tr>";
  h << "</table>\n<h2>Outputs</h2>\n<ul>";
  for (const std::string& o : s.outputs) h << "<li><code>" << escape(o) << "</code></li>";
  h << "</ul>\n</body></html>\n";
  return h.str();
}

}  // namespace crackmesh::app
