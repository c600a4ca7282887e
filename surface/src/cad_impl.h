// Private: the OpenCASCADE side of CadModel, shared by the surface stage's sources.
#pragma once

#include <TopoDS_Shape.hxx>

#include "crackmesh/surface/cad.h"

namespace crackmesh::surface {

struct CadModel::Impl {
  TopoDS_Shape shape;  // a compound of the solids
  CadInfo info;
};


}  // namespace crackmesh::surface
