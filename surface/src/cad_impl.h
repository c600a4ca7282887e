// Private: the OpenCASCADE side of CadModel, shared by the surface stage's sources.
#pragma once

#include <TopoDS_Shape.hxx>

#include "crackmesh/surface/cad.h"

namespace crackmesh::surface {

struct CadModel::Impl {
  TopoDS_Shape shape;  // a compound of the solids
  CadInfo info;
};

// Heals `shape`, keeps its solids (sewing its faces into one when it has none) and fills
// the model's shape and info; info.path must name the source (used in messages).
// Throws geometry::Error{FileFormat} when no solid results or one has zero volume.
void adopt_shape(CadModel& model, TopoDS_Shape shape, const ImportParams& params = {});

}  // namespace crackmesh::surface
