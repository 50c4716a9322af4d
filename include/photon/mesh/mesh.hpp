#pragma once
/// \file
/// The OpenMesh extension in one include (link `photon::openmesh`): triangle meshes as a
/// `photon::shape`, their BVH, mesh files, and `mesh` blocks in scene files.
#include <photon/mesh/icosphere.hpp>
#include <photon/mesh/io.hpp>
#include <photon/mesh/loader.hpp>
#include <photon/mesh/transform.hpp>
#include <photon/mesh/triangle_mesh.hpp>

namespace photon {

/// The tracer's mesh: double precision, like `sphere` and `plane`.
using mesh = triangle_mesh<double>;

} // namespace photon
