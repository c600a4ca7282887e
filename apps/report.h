// The HTML report of a run: one self-contained file (inline SVG, no scripts, no links).
#pragma once

#include <string>

#include "crackmesh/geometry/mesh.h"
#include "pipeline.h"

namespace crackmesh::app {

// The paper's Table 1 before and after improvement, the alpha histograms (its Figs
// 16-18), stage times, the mesh's counts and patches, and a cut view of `mesh` through
// the middle of its bounding box, tets coloured by alpha.
std::string html_report(const RunSummary& summary, const geometry::TetMesh& mesh);

}  // namespace crackmesh::app
