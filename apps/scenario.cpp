// Scenario files: parsing (yaml-cpp), overrides and checks. See scenario.h.
#include "scenario.h"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <type_traits>
#include <variant>
#include <set>
#include <sstream>

#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/io.h"

namespace crackmesh::app {

using geometry::Error;
using geometry::ErrorCode;
using geometry::Vec3;

std::string closest_word(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_distance = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const std::string& c : candidates) {
    // Levenshtein distance, one row at a time.
    std::vector<std::size_t> row(c.size() + 1);
    for (std::size_t j = 0; j <= c.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= word.size(); ++i) {
      std::size_t diagonal = row[0];
      row[0] = i;
      for (std::size_t j = 1; j <= c.size(); ++j) {
        const std::size_t up = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (word[i - 1] == c[j - 1] ? 0 : 1)});
        diagonal = up;
      }
    }
    if (row[c.size()] < best_distance) {
      best_distance = row[c.size()];
      best = c;
    }
  }
  return best;
}

namespace {

using Keys = std::vector<std::string>;

// Path segments of an override key: "cracks[0].radius" -> cracks, [0], radius.
struct Segment {
  std::string key;  // empty for an index
  std::size_t index = 0;
};

std::vector<Segment> parse_key_path(const std::string& path, const std::string& text) {
  std::vector<Segment> out;
  std::size_t i = 0;
  auto bad = [&](const std::string& why) { return Error(ErrorCode::InvalidArgument, "--set " + text + ": " + why); };
  while (i < path.size()) {
    if (path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos) throw bad("unclosed [ in the key path");
      std::size_t index = 0;
      const auto [end, ec] = std::from_chars(path.data() + i + 1, path.data() + close, index);
      if (ec != std::errc{} || end != path.data() + close) throw bad("expected a list index inside [ ]");
      out.push_back({"", index});
      i = close + 1;
      if (i < path.size() && path[i] == '.') ++i;
      continue;
    }
    std::size_t end = path.find_first_of(".[", i);
    if (end == std::string::npos) end = path.size();
    const std::string key = path.substr(i, end - i);
    if (key.empty()) throw bad("empty key in the key path");
    // A purely numeric segment (cracks.0.radius) is an index too.
    if (std::all_of(key.begin(), key.end(), [](unsigned char c) { return std::isdigit(c); }) && !out.empty())
      out.push_back({"", static_cast<std::size_t>(std::stoul(key))});
    else
      out.push_back({key, 0});
    i = end;
    if (i < path.size() && path[i] == '.') ++i;
  }
  if (out.empty() || !out.front().key.size()) throw bad("the key path must start with a key");
  return out;
}

// The canonical text of a key path: cracks[0].radius.
std::string key_path_text(const std::vector<Segment>& segments) {
  std::string s;
  for (const Segment& g : segments) {
    if (g.key.empty()) {
      s += "[" + std::to_string(g.index) + "]";
    } else {
      if (!s.empty()) s += ".";
      s += g.key;
    }
  }
  return s;
}

void apply_override(YAML::Node root, const std::string& text, std::map<std::string, std::string>& registry) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw Error(ErrorCode::InvalidArgument, "--set " + text + ": expected key.path=value");
  const std::vector<Segment> segments = parse_key_path(text.substr(0, eq), text);
  YAML::Node value;
  try {
    value = YAML::Load(text.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw Error(ErrorCode::InvalidArgument, "--set " + text + ": the value is not valid YAML: " + e.msg);
  }
  YAML::Node node = root;
  for (std::size_t k = 0; k < segments.size(); ++k) {
    const Segment& g = segments[k];
    const bool last = k + 1 == segments.size();
    const std::string so_far = key_path_text({segments.begin(), segments.begin() + k + 1});
    if (g.key.empty()) {
      if (!node.IsSequence())
        throw Error(ErrorCode::InvalidArgument, "--set " + text + ": " + so_far + ": not a list in the scenario");
      if (g.index > node.size() || (g.index == node.size() && !last))
        throw Error(ErrorCode::InvalidArgument,
                    "--set " + text + ": " + so_far + ": the list has " + std::to_string(node.size()) + " entries");
      if (last) {
        if (g.index == node.size())
          node.push_back(value);
        else
          node[g.index] = value;
      } else {
        YAML::Node child = node[g.index];
        node.reset(child);
      }
    } else {
      if (node.IsNull() || !node.IsDefined()) node = YAML::Node(YAML::NodeType::Map);
      if (!node.IsMap())
        throw Error(ErrorCode::InvalidArgument, "--set " + text + ": " + so_far + ": its parent is not a map");
      if (last) {
        node[g.key] = value;
      } else {
        if (!node[g.key] || node[g.key].IsNull()) node[g.key] = YAML::Node(YAML::NodeType::Map);
        YAML::Node child = node[g.key];
        node.reset(child);
      }
    }
  }
  registry[key_path_text(segments)] = "--set " + text;
}

class Checker {
 public:
  Checker(std::string label, std::filesystem::path dir, std::map<std::string, std::string> overridden)
      : label_(std::move(label)), dir_(std::move(dir)), overridden_(std::move(overridden)) {}

  std::vector<std::string> problems;

  Where where(const YAML::Node& node, const std::string& path) const {
    // A value set by an override (or inside one) is located by the override.
    for (std::string p = path;;) {
      const auto it = overridden_.find(p);
      if (it != overridden_.end()) return {it->second, path};
      const std::size_t cut = p.find_last_of(".[");
      if (cut == 0 || cut == std::string::npos) break;
      p = p.substr(0, cut);
    }
    const YAML::Mark m = node.Mark();
    if (m.is_null() || m.line < 0) return {label_ + ":1:1", path};  // an empty file
    return {label_ + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1), path};
  }

  void fail(const YAML::Node& node, const std::string& path, const std::string& what) {
    problems.push_back(where(node, path).at() + ": " + what);
  }

  static std::string describe(const YAML::Node& node) {
    if (!node.IsDefined() || node.IsNull()) return "nothing";
    if (node.IsSequence()) return "a list";
    if (node.IsMap()) return "a map";
    return "\"" + node.Scalar() + "\"";
  }

  // The keys of a map, each known; `required` ones present. Returns false when `node` is
  // not a map.
  bool keys(const YAML::Node& node, const std::string& path, const Keys& known, const Keys& required) {
    if (!node.IsMap()) {
      fail(node, path, "expected a map, got " + describe(node));
      return false;
    }
    std::set<std::string> seen;
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string key = it->first.Scalar();
      const std::string sub = join(path, key);
      if (!seen.insert(key).second) {
        fail(it->first, sub, "duplicate key");
        continue;
      }
      if (std::find(known.begin(), known.end(), key) == known.end()) {
        const std::string near = closest_word(key, known);
        fail(it->first, sub, "unknown key" + (near.empty() ? std::string() : "; did you mean \"" + near + "\"?"));
      }
    }
    for (const std::string& r : required)
      if (!seen.count(r))
        fail(node, path.empty() ? r : path,
             path.empty() ? "missing required key" : "missing required key \"" + r + "\"");
    return true;
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  std::optional<double> number(const YAML::Node& node, const std::string& path, const char* expected = "a number") {
    if (node.IsScalar()) {
      const std::string& s = node.Scalar();
      const char* begin = s.data() + (s.size() > 1 && s[0] == '+' ? 1 : 0);
      double v = 0.0;
      const auto [end, ec] = std::from_chars(begin, s.data() + s.size(), v);
      if (!s.empty() && ec == std::errc{} && end == s.data() + s.size() && std::isfinite(v)) return v;
      if (not_finite(s)) {
        fail(node, path, std::string("expected ") + expected + ", got " + describe(node) + " (not a finite number)");
        return std::nullopt;
      }
    }
    fail(node, path, std::string("expected ") + expected + ", got " + describe(node));
    return std::nullopt;
  }
  // YAML's and C's names of infinity and NaN (.inf, -.Inf, .NaN, nan, inf, ...).
  static bool not_finite(std::string s) {
    if (!s.empty() && (s[0] == '+' || s[0] == '-')) s.erase(0, 1);
    if (!s.empty() && s[0] == '.') s.erase(0, 1);
    for (char& ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    return s == "nan" || s == "inf" || s == "infinity";
  }
  // > 0 (or >= 0 when zero_ok).
  double positive(const YAML::Node& node, const std::string& path, bool zero_ok = false) {
    const char* expected = zero_ok ? "a number >= 0" : "a positive number";
    const std::optional<double> v = number(node, path, expected);
    if (!v) return 0.0;
    if (*v < 0.0 || (*v == 0.0 && !zero_ok)) {
      fail(node, path, std::string("expected ") + expected + ", got \"" + node.Scalar() + "\"");
      return 0.0;
    }
    return *v;
  }
  Vec3 vec3(const YAML::Node& node, const std::string& path, bool nonzero = false) {
    if (!node.IsSequence() || node.size() != 3) {
      fail(node, path, "expected a list of 3 numbers, got " + describe(node));
      return {};
    }
    Vec3 v;
    for (int k = 0; k < 3; ++k) {
      const std::optional<double> c = number(node[k], path + "[" + std::to_string(k) + "]");
      if (!c) return {};
      v[k] = *c;
    }
    if (nonzero && !(geometry::norm(v) > 0.0)) fail(node, path, "expected a non-zero direction, got [0, 0, 0]");
    return v;
  }
  bool boolean(const YAML::Node& node, const std::string& path) {
    if (node.IsScalar()) {
      const std::string& s = node.Scalar();
      if (s == "true" || s == "yes" || s == "on") return true;
      if (s == "false" || s == "no" || s == "off") return false;
    }
    fail(node, path, "expected true or false, got " + describe(node));
    return false;
  }
  std::string text(const YAML::Node& node, const std::string& path) {
    if (node.IsScalar() && !node.Scalar().empty()) return node.Scalar();
    fail(node, path, "expected a text, got " + describe(node));
    return {};
  }
  std::filesystem::path file(const YAML::Node& node, const std::string& path) {
    const std::string t = text(node, path);
    if (t.empty()) return {};
    const std::filesystem::path p = t;
    return (p.is_absolute() ? p : dir_ / p).lexically_normal();
  }

 private:
  std::string label_;
  std::filesystem::path dir_;
  std::map<std::string, std::string> overridden_;
};

bool has_extension(const std::filesystem::path& p, std::initializer_list<const char*> exts) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return std::any_of(exts.begin(), exts.end(), [&](const char* x) { return e == x; });
}

void read_model(Checker& c, const YAML::Node& node, ModelSpec& model) {
  model.where = c.where(node, "model");
  if (node.IsScalar()) {
    model.file = c.file(node, "model");
    if (model.file.empty()) return;
    if (!surface::is_cad_file(model.file) && !geometry::is_surface_format(model.file)) {
      c.fail(node, "model",
             "unknown model format \"" + model.file.extension().string() +
                 "\" (expected .step .stp .igs .iges .brep .stl .obj .off .mesh)");
      return;
    }
    std::error_code ec;
    if (!std::filesystem::is_regular_file(model.file, ec)) c.fail(node, "model", "no such file " + model.file.string());
    return;
  }
  if (!node.IsMap()) {
    c.fail(node, "model", "expected a file name or a map {primitive: ...}, got " + Checker::describe(node));
    return;
  }
  const Keys kinds = {"box", "plate", "cylinder", "ct_specimen"};
  const YAML::Node kind_node = node["primitive"];
  if (!kind_node) {
    c.keys(node, "model", {"primitive"}, {"primitive"});
    return;
  }
  const std::string kind = c.text(kind_node, "model.primitive");
  surface::Primitive p;
  model.primitive_name = kind;
  if (kind == "box" || kind == "plate") {
    if (!c.keys(node, "model", {"primitive", "size"}, {"size"})) return;
    p.kind = surface::Primitive::Kind::Box;
    if (node["size"]) {
      const std::size_t problems = c.problems.size();
      p.size = c.vec3(node["size"], "model.size");
      const bool numbers = c.problems.size() == problems;  // (an entry that is no number is reported once)
      for (int k = 0; k < 3 && numbers; ++k)
        if (!(p.size[k] > 0.0))
          c.fail(node["size"][k], "model.size[" + std::to_string(k) + "]",
                 "expected a positive number, got \"" + node["size"][k].Scalar() + "\"");
    }
  } else if (kind == "cylinder") {
    if (!c.keys(node, "model", {"primitive", "radius", "height"}, {"radius", "height"})) return;
    p.kind = surface::Primitive::Kind::Cylinder;
    if (node["radius"]) p.radius = c.positive(node["radius"], "model.radius");
    if (node["height"]) p.height = c.positive(node["height"], "model.height");
  } else if (kind == "ct_specimen") {
    if (!c.keys(node, "model", {"primitive", "width", "thickness", "notch_length"}, {"width", "thickness"})) return;
    p.kind = surface::Primitive::Kind::CtSpecimen;
    if (node["width"]) p.width = c.positive(node["width"], "model.width");
    if (node["thickness"]) p.thickness = c.positive(node["thickness"], "model.thickness");
    if (node["notch_length"]) {
      p.notch_length = c.positive(node["notch_length"], "model.notch_length");
      if (p.width > 0 && p.notch_length > 0 && !(p.notch_length >= 0.15 * p.width && p.notch_length <= 0.9 * p.width))
        c.fail(node["notch_length"], "model.notch_length",
               "expected a length between 0.15 and 0.9 x width, got \"" + node["notch_length"].Scalar() + "\"");
    }
  } else {
    if (kind.empty()) return;
    const std::string near = closest_word(kind, kinds);
    c.fail(kind_node, "model.primitive",
           "unknown primitive \"" + kind + "\" (expected box, plate, cylinder or ct_specimen)" +
               (near.empty() ? std::string() : "; did you mean \"" + near + "\"?"));
    return;
  }
  model.primitive = p;
}

void read_mesh(Checker& c, const YAML::Node& node, MeshSpec& mesh) {
  mesh.where = c.where(node, "mesh");
  if (!c.keys(
          node, "mesh",
          {"size", "min_size", "max_size", "curvature", "deflection", "angle", "grading", "assembly", "face_sizes",
           "improve", "order", "quarter_point"},
          {"size"}))
    return;
  if (node["size"]) mesh.size = c.positive(node["size"], "mesh.size");
  if (node["min_size"]) mesh.min_size = c.positive(node["min_size"], "mesh.min_size");
  if (node["max_size"]) mesh.max_size = c.positive(node["max_size"], "mesh.max_size");
  if (node["curvature"]) mesh.curvature = c.positive(node["curvature"], "mesh.curvature");
  if (node["grading"]) mesh.grading = c.positive(node["grading"], "mesh.grading");
  if (node["deflection"]) mesh.deflection = c.positive(node["deflection"], "mesh.deflection");
  if (node["curvature"] && node["deflection"])
    c.fail(node["deflection"], "mesh.deflection", "give mesh.curvature or mesh.deflection, not both");
  if (const YAML::Node a = node["angle"]) {
    mesh.angle = c.positive(a, "mesh.angle");
    if (mesh.angle > 90.0) c.fail(a, "mesh.angle", "expected degrees in (0, 90], got \"" + a.Scalar() + "\"");
  }
  if (const YAML::Node a = node["assembly"]) {
    const std::string mode = a.IsScalar() ? a.Scalar() : "";
    if (mode == "fragment")
      mesh.assembly = surface::AssemblyMode::Fragment;
    else if (mode == "separate")
      mesh.assembly = surface::AssemblyMode::Separate;
    else if (mode == "fuse")
      mesh.assembly = surface::AssemblyMode::Fuse;
    else
      c.fail(a, "mesh.assembly", "expected fragment, separate or fuse, got " + Checker::describe(a));
  }
  if (mesh.min_size > 0 && mesh.size > 0 && mesh.min_size > mesh.size)
    c.fail(node["min_size"], "mesh.min_size", "must not exceed mesh.size (" + node["size"].Scalar() + ")");
  if (mesh.max_size > 0 && mesh.size > 0 && mesh.max_size < mesh.size)
    c.fail(node["max_size"], "mesh.max_size", "must not be below mesh.size (" + node["size"].Scalar() + ")");
  if (const YAML::Node fs = node["face_sizes"]) {
    if (!fs.IsMap()) {
      c.fail(fs, "mesh.face_sizes", "expected a map {face id: size}, got " + Checker::describe(fs));
    } else {
      for (auto it = fs.begin(); it != fs.end(); ++it) {
        const std::string key = it->first.Scalar();
        const std::string path = "mesh.face_sizes." + key;
        int id = 0;
        const auto [end, ec] = std::from_chars(key.data(), key.data() + key.size(), id);
        if (ec != std::errc{} || end != key.data() + key.size() || id < 1) {
          c.fail(it->first, path, "expected a CAD face id (1, 2, ...), got \"" + key + "\"");
          continue;
        }
        mesh.face_sizes[id] = c.positive(it->second, path);
      }
    }
  }
  if (node["improve"]) mesh.improve = c.boolean(node["improve"], "mesh.improve");
  if (const YAML::Node o = node["order"]) {
    const std::optional<double> v = c.number(o, "mesh.order", "1 or 2");
    if (v && *v != 1.0 && *v != 2.0)
      c.fail(o, "mesh.order", "expected 1 or 2, got \"" + o.Scalar() + "\"");
    else if (v)
      mesh.order = static_cast<int>(*v);
  }
  if (node["quarter_point"]) {
    mesh.quarter_point = c.boolean(node["quarter_point"], "mesh.quarter_point");
    if (mesh.quarter_point && mesh.order != 2)
      c.fail(node["quarter_point"], "mesh.quarter_point",
             "needs mesh.order: 2 (quarter points sit on quadratic edges)");
  }
}

void read_cracks(Checker& c, const YAML::Node& node, Scenario& s) {
  if (!node.IsSequence()) {
    c.fail(node, "cracks", "expected a list of cracks, got " + Checker::describe(node));
    return;
  }
  const Keys types = {"penny", "ellipse", "semi_ellipse", "quarter_ellipse", "through", "surface"};
  const std::map<std::string, Keys> type_keys = {
      {"penny", {"center", "normal", "radius"}},
      {"ellipse", {"center", "normal", "major_axis", "a", "c"}},
      {"semi_ellipse", {"center", "normal", "depth_dir", "a", "c"}},
      {"quarter_ellipse", {"center", "normal", "axis_a", "axis_c", "a", "c"}},
      {"through", {"start", "normal", "direction", "length"}},
      {"surface", {"file"}},
  };
  std::map<std::string, std::string> names;  // name -> where first seen
  for (std::size_t i = 0; i < node.size(); ++i) {
    const YAML::Node k = node[i];
    const std::string path = "cracks[" + std::to_string(i) + "]";
    const std::size_t problems_before = c.problems.size();
    if (!k.IsMap()) {
      c.fail(k, path, "expected a map describing a crack, got " + Checker::describe(k));
      continue;
    }
    const YAML::Node type_node = k["type"];
    std::string type = type_node ? c.text(type_node, path + ".type") : "";
    Keys known = {"name", "type", "front_size"};
    Keys required = known;
    if (!type.empty() && !type_keys.count(type)) {
      const std::string near = closest_word(type, types);
      c.fail(type_node, path + ".type",
             "unknown crack type \"" + type +
                 "\" (expected penny, ellipse, semi_ellipse, quarter_ellipse, through or surface)" +
                 (near.empty() ? std::string() : "; did you mean \"" + near + "\"?"));
      type.clear();
    }
    if (!type.empty())
      for (const std::string& key : type_keys.at(type)) {
        known.push_back(key);
        required.push_back(key);
      }
    if (type.empty()) {
      // Without a type the shape keys cannot be checked; name the missing ones only.
      for (const auto& [t, ks] : type_keys)
        for (const std::string& key : ks)
          if (std::find(known.begin(), known.end(), key) == known.end()) known.push_back(key);
      if (!type_node) c.fail(k, path, "missing required key \"type\"");
      required = {"name", "front_size"};
    }
    c.keys(k, path, known, required);
    cracks::CrackSpec spec;
    if (k["name"]) {
      spec.name = c.text(k["name"], path + ".name");
      const Where w = c.where(k["name"], path + ".name");
      if (!spec.name.empty() && !names.emplace(spec.name, w.location).second)
        c.fail(k["name"], path + ".name",
               "duplicate crack name \"" + spec.name + "\" (first at " + names[spec.name] + ")");
    }
    if (k["front_size"]) spec.front_size = c.positive(k["front_size"], path + ".front_size");
    auto vec = [&](const char* key, bool direction) {
      return k[key] ? c.vec3(k[key], path + "." + key, direction) : Vec3{};
    };
    auto len = [&](const char* key) { return k[key] ? c.positive(k[key], path + "." + key) : 0.0; };
    if (type == "penny") {
      spec.shape = cracks::PennyCrack{vec("center", false), vec("normal", true), len("radius")};
    } else if (type == "ellipse") {
      spec.shape = cracks::EllipticalCrack{vec("center", false), vec("normal", true), vec("major_axis", true), len("a"),
                                           len("c")};
    } else if (type == "semi_ellipse") {
      spec.shape = cracks::SemiEllipticalCrack{vec("center", false), vec("normal", true), vec("depth_dir", true),
                                               len("a"), len("c")};
    } else if (type == "quarter_ellipse") {
      spec.shape = cracks::QuarterEllipticalCrack{
          vec("center", false), vec("normal", true), vec("axis_a", true), vec("axis_c", true), len("a"), len("c")};
    } else if (type == "through") {
      spec.shape =
          cracks::ThroughCrack{vec("start", false), vec("normal", true), vec("direction", true), len("length")};
    } else if (type == "surface") {
      cracks::SurfaceCrack sc;
      if (k["file"]) {
        const std::filesystem::path f = c.file(k["file"], path + ".file");
        std::error_code ec;
        if (!f.empty() && !std::filesystem::is_regular_file(f, ec))
          c.fail(k["file"], path + ".file", "no such file " + f.string());
        sc.file = f.string();
      }
      spec.shape = sc;
    } else {
      continue;
    }
    // What the crack stage itself refuses (parallel directions, ...), located at the
    // crack; only when its fields read well, so that one mistake gives one message.
    if (c.problems.size() == problems_before && !spec.name.empty())
      for (const std::string& problem : cracks::check(spec)) c.fail(k, path, problem);
    s.cracks.push_back(spec);
    s.crack_where.push_back(c.where(k, path));
  }
}

std::vector<std::string> face_list(Checker& c, const YAML::Node& node, const std::string& path) {
  std::vector<std::string> out;
  if (node.IsScalar()) {
    out.push_back(node.Scalar());
  } else if (node.IsSequence() && node.size() > 0) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string t = c.text(node[i], path + "[" + std::to_string(i) + "]");
      if (!t.empty()) out.push_back(t);
    }
  } else {
    c.fail(node, path, "expected a list of CAD face ids or face names, got " + Checker::describe(node));
  }
  return out;
}

void read_analysis(Checker& c, const YAML::Node& node, AnalysisSpec& a) {
  if (!c.keys(node, "analysis", {"material", "loads", "supports"}, {"material", "loads"})) return;
  if (const YAML::Node m = node["material"]) {
    if (c.keys(m, "analysis.material", {"E", "nu"}, {"E", "nu"})) {
      if (m["E"]) a.young = c.positive(m["E"], "analysis.material.E");
      if (m["nu"]) {
        const std::optional<double> nu = c.number(m["nu"], "analysis.material.nu", "a Poisson ratio in (-1, 0.5)");
        if (nu && !(*nu > -1.0 && *nu < 0.5))
          c.fail(m["nu"], "analysis.material.nu",
                 "expected a Poisson ratio in (-1, 0.5), got \"" + m["nu"].Scalar() + "\"");
        else if (nu)
          a.poisson = *nu;
      }
    }
  }
  if (const YAML::Node loads = node["loads"]) {
    if (!loads.IsSequence() || loads.size() == 0) {
      c.fail(loads, "analysis.loads", "expected a list of {faces, traction}, got " + Checker::describe(loads));
    } else {
      for (std::size_t i = 0; i < loads.size(); ++i) {
        const std::string path = "analysis.loads[" + std::to_string(i) + "]";
        const YAML::Node l = loads[i];
        if (!c.keys(l, path, {"faces", "traction"}, {"faces", "traction"})) continue;
        LoadSpec spec;
        spec.where = c.where(l, path);
        if (l["faces"]) spec.faces = face_list(c, l["faces"], path + ".faces");
        if (l["traction"]) spec.traction = c.vec3(l["traction"], path + ".traction");
        a.loads.push_back(spec);
      }
    }
  }
  if (const YAML::Node supports = node["supports"]) {
    if (!supports.IsSequence()) {
      c.fail(supports, "analysis.supports", "expected a list of {faces, fix}, got " + Checker::describe(supports));
    } else {
      for (std::size_t i = 0; i < supports.size(); ++i) {
        const std::string path = "analysis.supports[" + std::to_string(i) + "]";
        const YAML::Node s = supports[i];
        if (!c.keys(s, path, {"faces", "fix"}, {"faces", "fix"})) continue;
        SupportSpec spec;
        spec.where = c.where(s, path);
        if (s["faces"]) spec.faces = face_list(c, s["faces"], path + ".faces");
        if (const YAML::Node fix = s["fix"]) {
          if (!fix.IsSequence() || fix.size() == 0) {
            c.fail(fix, path + ".fix", "expected a list of directions (x, y, z), got " + Checker::describe(fix));
          } else {
            for (std::size_t j = 0; j < fix.size(); ++j) {
              const std::string d = fix[j].IsScalar() ? fix[j].Scalar() : "";
              if (d == "x" || d == "y" || d == "z")
                spec.fix[d[0] - 'x'] = true;
              else
                c.fail(fix[j], path + ".fix[" + std::to_string(j) + "]",
                       "expected x, y or z, got " + Checker::describe(fix[j]));
            }
          }
        }
        a.supports.push_back(spec);
      }
    }
  }
}

void read_growth(Checker& c, const YAML::Node& node, GrowthSpec& g) {
  g.where = c.where(node, "growth");
  if (!c.keys(node, "growth", {"steps", "da_max", "law", "load_ratio", "direction", "zone", "K_c"},
              {"steps", "da_max", "law"}))
    return;
  if (const YAML::Node n = node["steps"]) {
    const std::optional<double> v = c.number(n, "growth.steps", "a whole number >= 1");
    if (v && !(*v >= 1 && *v == std::floor(*v) && *v <= 10000))
      c.fail(n, "growth.steps", "expected a whole number from 1 to 10000, got \"" + n.Scalar() + "\"");
    else if (v)
      g.steps = static_cast<int>(*v);
  }
  if (const YAML::Node n = node["da_max"]) {
    g.da_max = c.positive(n, "growth.da_max");
    g.da_where = c.where(n, "growth.da_max");
  }
  if (const YAML::Node law = node["law"]) {
    if (c.keys(law, "growth.law", {"paris"}, {"paris"}) && law["paris"]) {
      const YAML::Node p = law["paris"];
      if (c.keys(p, "growth.law.paris", {"C", "m"}, {"C", "m"})) {
        if (p["C"]) g.paris_c = c.positive(p["C"], "growth.law.paris.C");
        if (p["m"]) g.paris_m = c.positive(p["m"], "growth.law.paris.m");
      }
    }
  }
  if (const YAML::Node n = node["load_ratio"]) {
    const std::optional<double> v = c.number(n, "growth.load_ratio", "a load ratio in [0, 1)");
    if (v && !(*v >= 0 && *v < 1))
      c.fail(n, "growth.load_ratio", "expected a load ratio in [0, 1), got \"" + n.Scalar() + "\"");
    else if (v)
      g.load_ratio = *v;
  }
  if (const YAML::Node n = node["direction"]) {
    const std::string d = n.IsScalar() ? n.Scalar() : "";
    if (d == "mts" || d == "plane")
      g.plane = d == "plane";
    else
      c.fail(n, "growth.direction", "expected mts or plane, got " + Checker::describe(n));
  }
  if (const YAML::Node n = node["zone"]) {
    const double z = c.positive(n, "growth.zone");
    if (z > 0 && z < 1)
      c.fail(n, "growth.zone", "expected at least 1 (front sizes around the fronts), got \"" + n.Scalar() + "\"");
    else if (z > 0)
      g.zone = z;
  }
  if (const YAML::Node n = node["K_c"]) g.k_c = c.positive(n, "growth.K_c");
}

std::string fmt_number(double v) {
  char tmp[32];
  std::snprintf(tmp, sizeof tmp, "%g", v);
  return tmp;
}

// A crack's largest dimension as specified (0 for a surface from a file).
double crack_extent(const cracks::CrackSpec& k) {
  return std::visit(
      [](const auto& shape) -> double {
        using T = std::decay_t<decltype(shape)>;
        if constexpr (std::is_same_v<T, cracks::PennyCrack>) return shape.radius;
        else if constexpr (std::is_same_v<T, cracks::ThroughCrack>) return shape.length;
        else if constexpr (std::is_same_v<T, cracks::SurfaceCrack>) return 0.0;
        else return std::max(shape.a, shape.c);
      },
      k.shape);
}

// growth: needs analysis: and cracks:, and a da_max from a tenth of each crack's front size
// to its size.
void check_growth(Checker& c, const YAML::Node& node, const Scenario& s) {
  const GrowthSpec& g = *s.growth;
  if (!s.analysis) c.fail(node, "growth", "needs an analysis: section (K along the fronts drives the growth)");
  if (s.cracks.empty()) c.fail(node, "growth", "needs a crack to grow (cracks: is empty)");
  if (!(g.da_max > 0)) return;
  for (const cracks::CrackSpec& k : s.cracks) {
    if (g.da_max < 0.1 * k.front_size)
      c.fail(node["da_max"], "growth.da_max",
             "expected at least a tenth of crack " + k.name + "'s front_size " + fmt_number(k.front_size) + ", got " +
                 fmt_number(g.da_max));
    const double extent = crack_extent(k);
    if (extent > 0 && g.da_max > extent)
      c.fail(node["da_max"], "growth.da_max",
             "expected at most crack " + k.name + "'s size " + fmt_number(extent) + ", got " + fmt_number(g.da_max));
  }
}

}  // namespace

Scenario load_scenario(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  const std::string label = file.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw Error(ErrorCode::FileNotFound, label + ": no such file");
  YAML::Node root;
  try {
    root = YAML::LoadFile(label);
  } catch (const YAML::DeepRecursion& e) {
    throw Error(ErrorCode::FileFormat, label + ":" + std::to_string(e.mark.line + 1) + ":" +
                                           std::to_string(e.mark.column + 1) + ": YAML nesting deeper than " +
                                           std::to_string(e.depth()) + " levels (lists or maps inside each other)");
  } catch (const YAML::ParserException& e) {
    throw Error(ErrorCode::FileFormat, label + ":" + std::to_string(e.mark.line + 1) + ":" +
                                           std::to_string(e.mark.column + 1) + ": YAML syntax error: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw Error(ErrorCode::FileNotFound, label + ": cannot be read: " + e.msg);
  }
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap())
    throw Error(ErrorCode::FileFormat, label + ":1:1: expected a map of scenario keys (model, mesh, ...) at the top");
  std::map<std::string, std::string> overridden;
  for (const std::string& o : overrides) apply_override(root, o, overridden);

  Scenario s;
  s.file = file;
  Checker c(label, file.parent_path(), overridden);
  c.keys(root, "", {"model", "units", "mesh", "cracks", "analysis", "growth", "outputs", "report"},
         {"model", "mesh", "outputs"});
  if (root["model"]) read_model(c, root["model"], s.model);
  if (root["units"]) {
    s.units = c.text(root["units"], "units");
    s.units_where = c.where(root["units"], "units");
  }
  if (root["mesh"]) read_mesh(c, root["mesh"], s.mesh);
  if (const YAML::Node k = root["cracks"]; k && !k.IsNull()) read_cracks(c, k, s);
  if (const YAML::Node a = root["analysis"]; a && !a.IsNull()) {
    AnalysisSpec spec;
    read_analysis(c, a, spec);
    s.analysis = spec;
  }
  if (const YAML::Node g = root["growth"]; g && !g.IsNull()) {
    GrowthSpec spec;
    read_growth(c, g, spec);
    s.growth = spec;
    check_growth(c, g, s);
  }
  if (const YAML::Node out = root["outputs"]) {
    if (!out.IsSequence() || out.size() == 0) {
      c.fail(out, "outputs", "expected a list of mesh files (.msh .vtu .inp .mesh), got " + Checker::describe(out));
    } else {
      std::set<std::filesystem::path> seen;
      for (std::size_t i = 0; i < out.size(); ++i) {
        const std::string path = "outputs[" + std::to_string(i) + "]";
        const std::filesystem::path p = c.file(out[i], path);
        if (p.empty()) continue;
        if (!geometry::is_volume_format(p.string()))
          c.fail(out[i], path,
                 "unknown mesh format \"" + p.extension().string() + "\" (expected .msh .vtu .inp .mesh)");
        else if (!seen.insert(p.lexically_normal()).second)
          c.fail(out[i], path, "the same file is listed twice");
        else
          s.outputs.push_back(p);
      }
    }
  }
  if (const YAML::Node r = root["report"]; r && !r.IsNull()) {
    const std::filesystem::path p = c.file(r, "report");
    if (!p.empty() && !has_extension(p, {".html", ".htm"}))
      c.fail(r, "report", "the report is an HTML file (.html), got \"" + p.extension().string() + "\"");
    else if (!p.empty())
      s.report = p;
  }
  if (!c.problems.empty()) {
    std::ostringstream msg;
    for (std::size_t i = 0; i < c.problems.size(); ++i) msg << (i ? "\n" : "") << c.problems[i];
    throw Error(ErrorCode::FileFormat, msg.str());
  }
  return s;
}

}  // namespace crackmesh::app
