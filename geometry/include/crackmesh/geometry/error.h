// crackmesh::geometry — the error type every library stage throws at its boundary.
//
// An Error carries a code naming the failure and a message that says where the problem
// is (file:line for input files, triangle/edge/crack ids for meshes). Stages catch
// OpenCASCADE and CGAL exceptions at their edge and convert them to an Error.
#pragma once

#include <stdexcept>
#include <string>

namespace crackmesh::geometry {

enum class ErrorCode {
  FileNotFound,     // the file cannot be opened
  FileFormat,       // malformed content: bad header, counts, numbers, indices
  UnsupportedFormat,// the extension or a file feature is not supported
  FileWrite,        // the output cannot be written
  InvalidMesh,      // a mesh violates an invariant (open, non-manifold, inverted, ...)
  InvalidArgument,  // a parameter is out of range
  MeshingFailed,    // a meshing stage could not complete
  Stopped,          // a signal or the time limit stopped the run (geometry/stop.h)
};

const char* error_code_name(ErrorCode code);

class Error : public std::runtime_error {
 public:
  Error(ErrorCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  ErrorCode code() const { return code_; }

 private:
  ErrorCode code_;
};

}  // namespace crackmesh::geometry
