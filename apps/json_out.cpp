#include "json_out.h"

#include <cmath>

namespace crackmesh::app {

nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json quality_json(const geometry::QualityStats& s) {
  const double n = s.tets > 0 ? static_cast<double>(s.tets) : 1.0;
  nlohmann::json j;
  j["tets"] = s.tets;
  j["alpha"] = {{"mean", s.alpha_mean},
                {"min", s.alpha_min},
                {"max", s.alpha_max},
                {"below_0.1", static_cast<double>(s.alpha_below_01) / n},
                {"below_0.2", static_cast<double>(s.alpha_below_02) / n},
                {"count_below_0.1", s.alpha_below_01},
                {"count_below_0.2", s.alpha_below_02},
                {"histogram", s.alpha_histogram}};
  j["dihedral"] = {{"min", s.dihedral_min}, {"max", s.dihedral_max}};
  j["gamma"] = {{"mean", s.gamma_mean}, {"max", finite_or_null(s.gamma_max)}};
  j["inverted"] = s.inverted;
  j["zero_volume"] = s.zero_volume;
  j["volume"] = s.volume;
  return j;
}

}  // namespace crackmesh::app
