// Scenario files (shared/SCENARIO.md): what `crackmesh run` reads.
//
// load_scenario parses one YAML file, applies `--set key.path=value` overrides, and checks
// every key: types, ranges, required keys, unknown keys (with the closest known key
// suggested). All problems are reported together, one line each, in the form
//   bracket.yaml:14:13: cracks[0].radius: expected a positive number, got "abc"
// (for a value given by an override: `--set cracks[0].radius=abc: cracks[0].radius: ...`).
#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "crackmesh/cracks/crack_spec.h"
#include "crackmesh/geometry/vec3.h"
#include "crackmesh/surface/cad.h"

namespace crackmesh::app {

// Where a value came from, for messages of later stages: "file:line:column" or
// "--set path=value".
struct Where {
  std::string location;
  std::string key;  // the key path, e.g. cracks[1].radius
  std::string at() const { return location + ": " + key; }
};

struct ModelSpec {
  std::filesystem::path file;  // resolved against the scenario's folder; empty for a primitive
  std::optional<surface::Primitive> primitive;
  std::string primitive_name;  // as written: box, plate, cylinder, ct_specimen
  Where where;
};

struct MeshSpec {
  double size = 0.0;  // required
  double min_size = 0.0, max_size = 0.0;
  double curvature = 0.0;  // chord deviation / size on curved faces; 0: default (0.1)
  double deflection = 0.0; // absolute chord deviation (model units); 0: curvature * size
  double angle = 0.0;      // degrees an element spans on a curved face; 0: default (20)
  double grading = 0.0;    // 0: default
  surface::AssemblyMode assembly = surface::AssemblyMode::Fragment;
  std::map<int, double> face_sizes;
  bool improve = true;
  int order = 1;
  bool quarter_point = false;
  Where where;
};

struct LoadSpec {
  std::vector<std::string> faces;  // CAD face ids (as text) or primitive face names
  geometry::Vec3 traction;
  Where where;
};

struct SupportSpec {
  std::vector<std::string> faces;
  std::array<bool, 3> fix{false, false, false};
  Where where;
};

struct AnalysisSpec {
  double young = 0.0, poisson = 0.0;
  std::vector<LoadSpec> loads;
  std::vector<SupportSpec> supports;
};

// growth: (crackmesh grow). Every point of a front advances da_max (dK / dK_max)^m a step.
struct GrowthSpec {
  int steps = 0;                // required, >= 1
  double da_max = 0.0;          // required, > 0
  double paris_c = 0.0, paris_m = 0.0;  // law: {paris: {C, m}}, required
  double load_ratio = 0.0;      // R in [0, 1)
  bool plane = false;           // direction: plane (else mts)
  double zone = 3.0;            // front sizes around the old and new fronts
  double k_c = 0.0;             // 0: no stop by K
  Where where, da_where;
};

struct Scenario {
  std::filesystem::path file;
  ModelSpec model;
  std::string units = "mm";
  std::optional<Where> units_where;  // where `units` was given (else the model's, or mm)
  MeshSpec mesh;
  std::vector<cracks::CrackSpec> cracks;
  std::vector<Where> crack_where;  // one per crack
  std::optional<AnalysisSpec> analysis;
  std::optional<GrowthSpec> growth;
  std::vector<std::filesystem::path> outputs;  // resolved against the scenario's folder
  std::optional<std::filesystem::path> report;
};

// Reads and checks `file`; `overrides` are "key.path=value" strings (value in YAML syntax,
// e.g. mesh.size=1.5, cracks[0].center=[1,2,3]). Throws geometry::Error: FileNotFound
// when the file cannot be read, FileFormat with every problem found (file:line:column,
// key path, what is wrong), InvalidArgument for a malformed override.
Scenario load_scenario(const std::filesystem::path& file, const std::vector<std::string>& overrides = {});

// The closest of `candidates` to `word` by edit distance, or "" when none is close.
std::string closest_word(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace crackmesh::app
