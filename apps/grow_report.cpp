// The HTML report of crackmesh grow (grow.h): the fronts of all steps overlaid, seen
// normal to the crack and along it; K along the front per step; crack size against cycles;
// the zone's share per step. One self-contained file, inline SVG.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "grow.h"

namespace crackmesh::app {
namespace {

using geometry::Vec3;

std::string num(double v, const char* format = "%.4g") {
  char b[64];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

// A step's colour, from blue (first) to red (last).
std::string step_colour(std::size_t i, std::size_t n) {
  const double t = n > 1 ? static_cast<double>(i) / static_cast<double>(n - 1) : 0.0;
  char b[16];
  std::snprintf(b, sizeof b, "#%02x%02x%02x", static_cast<int>(40 + 200 * t), 80, static_cast<int>(220 - 180 * t));
  return b;
}

// The frame of the first step's fronts: centre, normal (Newell's, of the front closed by
// its chord) and two in-plane axes.
struct Frame {
  Vec3 centre, u, v, n;
};

Frame crack_frame(const GrowthCrack& c) {
  Frame f;
  const std::size_t m = c.points.size();
  for (const GrowthPoint& p : c.points) f.centre += p.at / static_cast<double>(m);
  Vec3 n{0, 0, 0};
  for (std::size_t i = 0; i < m; ++i) n += geometry::cross(c.points[i].at - f.centre, c.points[(i + 1) % m].at - f.centre);
  f.n = geometry::norm(n) > 0 ? geometry::normalized(n) : Vec3{0, 0, 1};
  Vec3 u = c.points.front().at - f.centre;
  u -= geometry::dot(u, f.n) * f.n;
  f.u = geometry::norm(u) > 0 ? geometry::normalized(u) : Vec3{1, 0, 0};
  f.v = geometry::cross(f.n, f.u);
  return f;
}

// A plot box: data ranges mapped to an SVG of W x H with margins.
struct Plot {
  double x0, x1, y0, y1;
  int W = 420, H = 300, left = 56, bottom = 28, top = 10, right = 10;
  bool equal = false;  // same scale on both axes
  void fix() {
    if (!(x1 > x0)) x1 = x0 + 1;
    if (!(y1 > y0)) y1 = y0 + 1;
    const double px = 0.05 * (x1 - x0), py = 0.05 * (y1 - y0);
    x0 -= px, x1 += px, y0 -= py, y1 += py;
    if (equal) {
      const double sx = (x1 - x0) / (W - left - right), sy = (y1 - y0) / (H - top - bottom);
      const double s = std::max(sx, sy);
      const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
      x0 = cx - 0.5 * s * (W - left - right), x1 = cx + 0.5 * s * (W - left - right);
      y0 = cy - 0.5 * s * (H - top - bottom), y1 = cy + 0.5 * s * (H - top - bottom);
    }
  }
  double x(double v) const { return left + (W - left - right) * (v - x0) / (x1 - x0); }
  double y(double v) const { return H - bottom - (H - top - bottom) * (v - y0) / (y1 - y0); }
  void open(std::ostringstream& h, const std::string& xlabel, const std::string& ylabel) const {
    h << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" font-size=\"11\">"
      << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << W - left - right << "\" height=\""
      << H - top - bottom << "\" fill=\"none\" stroke=\"#bbb\"/>"
      << "<text x=\"" << left << "\" y=\"" << H - 8 << "\">" << num(x0) << "</text>"
      << "<text x=\"" << W - right << "\" y=\"" << H - 8 << "\" text-anchor=\"end\">" << num(x1) << "</text>"
      << "<text x=\"" << 0.5 * (left + W - right) << "\" y=\"" << H - 8 << "\" text-anchor=\"middle\">" << xlabel
      << "</text><text x=\"" << left - 4 << "\" y=\"" << top + 10 << "\" text-anchor=\"end\">" << num(y1)
      << "</text><text x=\"" << left - 4 << "\" y=\"" << H - bottom << "\" text-anchor=\"end\">" << num(y0)
      << "</text><text x=\"4\" y=\"" << 0.5 * H << "\">" << ylabel << "</text>";
  }
  void polyline(std::ostringstream& h, const std::vector<std::array<double, 2>>& pts, const std::string& colour,
                bool closed) const {
    h << "<" << (closed ? "polygon" : "polyline") << " fill=\"none\" stroke=\"" << colour << "\" points=\"";
    for (std::size_t i = 0; i < pts.size(); ++i)
      h << (i ? " " : "") << num(x(pts[i][0]), "%.1f") << "," << num(y(pts[i][1]), "%.1f");
    h << "\"/>";
  }
};

// Per step, crack k's front points in the frame: (u, v) normal to the crack, (u, n) along it.
void fronts_svg(std::ostringstream& h, const GrowthResult& r, std::size_t k, const Frame& f, bool normal_view) {
  Plot p{HUGE_VAL, -HUGE_VAL, HUGE_VAL, -HUGE_VAL};
  p.equal = true;
  std::vector<std::vector<std::array<double, 2>>> lines;
  for (const GrowthStep& st : r.steps) {
    std::vector<std::array<double, 2>> pts;
    if (k < st.cracks.size())
      for (const GrowthPoint& q : st.cracks[k].points) {
        const Vec3 d = q.at - f.centre;
        const double a = geometry::dot(d, f.u), b = geometry::dot(d, normal_view ? f.v : f.n);
        pts.push_back({a, b});
        p.x0 = std::min(p.x0, a), p.x1 = std::max(p.x1, a), p.y0 = std::min(p.y0, b), p.y1 = std::max(p.y1, b);
      }
    lines.push_back(std::move(pts));
  }
  p.fix();
  p.open(h, "u", normal_view ? "v" : "n");
  for (std::size_t i = 0; i < lines.size(); ++i)
    p.polyline(h, lines[i], step_colour(i, lines.size()), normal_view && r.steps[i].cracks[k].closed);
  h << "</svg>\n";
}

// K_I along crack k's front (by arc length / front length) per step.
void k_svg(std::ostringstream& h, const GrowthResult& r, std::size_t k) {
  Plot p{0, 1, HUGE_VAL, -HUGE_VAL};
  p.W = 640;
  std::vector<std::vector<std::array<double, 2>>> lines;
  for (const GrowthStep& st : r.steps) {
    std::vector<std::array<double, 2>> pts;
    if (k < st.cracks.size()) {
      const auto& c = st.cracks[k].points;
      std::vector<double> s{0.0};
      for (std::size_t i = 1; i < c.size(); ++i) s.push_back(s.back() + geometry::distance(c[i].at, c[i - 1].at));
      const double length = std::max(s.back(), 1e-300);
      for (std::size_t i = 0; i < c.size(); ++i) {
        if (!std::isfinite(c[i].k1)) continue;
        pts.push_back({s[i] / length, c[i].k1});
        p.y0 = std::min(p.y0, c[i].k1), p.y1 = std::max(p.y1, c[i].k1);
      }
    }
    lines.push_back(std::move(pts));
  }
  p.fix();
  p.open(h, "s / front length", "K_I");
  for (std::size_t i = 0; i < lines.size(); ++i) p.polyline(h, lines[i], step_colour(i, lines.size()), false);
  h << "</svg>\n";
}

// Crack k's size (mean distance of the front from the first front's centre) against cycles.
void size_svg(std::ostringstream& h, const GrowthResult& r, std::size_t k, const Frame& f) {
  Plot p{HUGE_VAL, -HUGE_VAL, HUGE_VAL, -HUGE_VAL};
  std::vector<std::array<double, 2>> pts;
  for (const GrowthStep& st : r.steps) {
    if (k >= st.cracks.size() || st.cracks[k].points.empty()) continue;
    double size = 0.0;
    for (const GrowthPoint& q : st.cracks[k].points) size += geometry::distance(q.at, f.centre);
    size /= static_cast<double>(st.cracks[k].points.size());
    pts.push_back({st.cycles, size});
    p.x0 = std::min(p.x0, st.cycles), p.x1 = std::max(p.x1, st.cycles);
    p.y0 = std::min(p.y0, size), p.y1 = std::max(p.y1, size);
  }
  p.fix();
  p.open(h, "cycles", "size");
  p.polyline(h, pts, "#258", false);
  for (const auto& q : pts)
    h << "<circle r=\"3\" fill=\"#258\" cx=\"" << num(p.x(q[0]), "%.1f") << "\" cy=\"" << num(p.y(q[1]), "%.1f")
      << "\"/>";
  h << "</svg>\n";
}

// The zone's share of the mesh per step (bars), with the tets.
void zone_svg(std::ostringstream& h, const GrowthResult& r) {
  const int W = 640, H = 180, left = 56, bottom = 24, top = 10;
  double peak = 0.15;
  for (const GrowthStep& st : r.steps) peak = std::max(peak, st.zone_share);
  const double bar = (W - left - 10.0) / std::max<std::size_t>(1, r.steps.size());
  h << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" font-size=\"11\">";
  const double y15 = H - bottom - (H - top - bottom) * 0.15 / peak;
  h << "<line stroke=\"#c33\" stroke-dasharray=\"4 3\" x1=\"" << left << "\" x2=\"" << W - 10 << "\" y1=\""
    << num(y15, "%.1f") << "\" y2=\"" << num(y15, "%.1f") << "\"/><text x=\"" << left - 4 << "\" y=\""
    << num(y15 + 4, "%.1f") << "\" text-anchor=\"end\">15%</text>";
  for (std::size_t i = 0; i < r.steps.size(); ++i) {
    const GrowthStep& st = r.steps[i];
    const double hgt = (H - top - bottom) * st.zone_share / peak;
    h << "<rect fill=\"#6a9\" x=\"" << num(left + i * bar + 2, "%.1f") << "\" y=\"" << num(H - bottom - hgt, "%.1f")
      << "\" width=\"" << num(bar - 4, "%.1f") << "\" height=\"" << num(hgt, "%.1f") << "\"><title>step " << st.step
      << ": " << st.zone_tets << " tets, " << num(100 * st.zone_share, "%.1f") << "%</title></rect><text x=\""
      << num(left + (i + 0.5) * bar, "%.1f") << "\" y=\"" << H - 8 << "\" text-anchor=\"middle\">" << st.step
      << "</text>";
  }
  h << "</svg>\n";
}

}  // namespace

std::string growth_report(const Scenario& s, const GrowthResult& r) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>crackmesh grow: " << s.file.filename().string()
    << "</title><style>body{font-family:sans-serif;margin:2em;max-width:72em}table{border-collapse:collapse}"
       "td,th{border:1px solid #ccc;padding:2px 8px;text-align:right}.note{color:#555}</style></head><body>\n"
    << "<h1>crackmesh grow: " << s.file.filename().string() << "</h1>\n<p>" << r.steps.size()
    << " steps; stopped by " << (r.failed ? "a failure: " + r.stop : r.stop) << ".</p>\n";
  h << "<table><tr><th>step</th><th>cycles</th><th>tets</th><th>zone tets</th><th>zone share</th>"
       "<th>zone &alpha; min</th><th>zone &alpha; mean</th><th>mesh s</th><th>solve s</th></tr>";
  for (const GrowthStep& st : r.steps)
    h << "<tr><td>" << st.step << "</td><td>" << num(st.cycles) << "</td><td>" << st.tets << "</td><td>"
      << st.zone_tets << "</td><td>" << num(100 * st.zone_share, "%.1f") << "%</td><td>"
      << (st.zone_tets ? num(st.zone_quality.alpha_min, "%.3f") : "") << "</td><td>"
      << (st.zone_tets ? num(st.zone_quality.alpha_mean, "%.3f") : "") << "</td><td>" << num(st.seconds_mesh, "%.2f")
      << "</td><td>" << num(st.seconds_solve, "%.2f") << "</td></tr>";
  h << "</table>\n";
  if (!r.steps.empty())
    for (std::size_t k = 0; k < r.steps.front().cracks.size(); ++k) {
      const GrowthCrack& first = r.steps.front().cracks[k];
      const Frame f = crack_frame(first);
      h << "<h2>" << first.name << "</h2>\n<p class=\"note\">Fronts of every step, blue (first) to red (last): "
           "normal to the first front's plane, and along it (the plane edge-on).</p>\n";
      fronts_svg(h, r, k, f, true);
      fronts_svg(h, r, k, f, false);
      h << "<p class=\"note\">K_I along the front per step.</p>\n";
      k_svg(h, r, k);
      h << "<p class=\"note\">Size (mean distance of the front from the first front's centre) against cycles.</p>\n";
      size_svg(h, r, k, f);
    }
  h << "<h2>Remeshed zone</h2>\n<p class=\"note\">Share of the mesh remeshed to make each step's mesh; the dashed "
       "line is 15%.</p>\n";
  zone_svg(h, r);
  h << "</body></html>\n";
  return h.str();
}

}  // namespace crackmesh::app
