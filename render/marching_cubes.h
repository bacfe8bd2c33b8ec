// Iso-surfaces of a node scalar on a UniformGrid3D by marching cubes (Lorensen & Cline 1987).
//
// The case table is generated at start-up rather than typed in: for each of the 256 corner
// sign patterns, every cube face contributes segments that cut off its runs of "outside"
// corners (value ≤ level), oriented counter-clockwise as seen from outside the cube; the
// segments chain into closed loops that are fanned into triangles. Because a face's segments
// depend only on that face's four corners, neighbouring cubes agree on shared faces and the
// surface is watertight (the ambiguous faces are always resolved by separating the outside
// corners). Vertices on shared edges are shared (two z-slabs of edge ids are kept), normals
// are −∇f (pointing out of the region value > level) from central differences, triangles
// wind counter-clockwise seen from outside that region, and an
// optional colour field is interpolated to the vertices.
#pragma once

#include <string>

#include "render/grid3d.h"
#include "render/mesh.h"

namespace panto::render {

/// Iso-surface `level` of `field` (e.g. "q_criterion_1ps2"); vertex scalars from
/// `colour_field` ("" → the iso field itself). Throws panto::InputError for a missing field.
TriangleMesh marching_cubes(const UniformGrid3D& grid, const std::string& field, double level,
                            const std::string& colour_field = "");

}  // namespace panto::render
