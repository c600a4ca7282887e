// Private: crack surfaces read from a file.
#pragma once

#include <string>

#include "crackmesh/cracks/insert.h"

namespace crackmesh::cracks {

// Reads an open triangulated surface (.obj .off .stl .mesh) as the crack `name`: manifold,
// consistently oriented (its normal side is the upper side), one border loop (the front),
// no degenerate triangle; edges joining two border points inside it are split. Throws
// geometry::Error naming the crack and the file.
CrackSurface read_crack_surface(const std::string& name, const std::string& file);

}  // namespace crackmesh::cracks
