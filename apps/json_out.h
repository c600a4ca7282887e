// JSON forms of the library's statistics, shared by the subcommands.
#pragma once

#include <nlohmann/json.hpp>

#include "crackmesh/geometry/quality.h"

namespace crackmesh::app {

// A number, or null when it is not finite (JSON has no infinity).
nlohmann::json finite_or_null(double v);

// The paper's Table 1 statistics with the alpha histogram (shared/tools/meshcheck.py's keys).
nlohmann::json quality_json(const geometry::QualityStats& s);

}  // namespace crackmesh::app
