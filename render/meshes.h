#pragma once
// Unit meshes that people (and other instanced things) are built from. Each is closed and wound
// counter-clockwise seen from outside, so back faces can be culled.
#include <cstdint>
#include <vector>

namespace socnav::render {

enum class MeshKind { kBox, kLimb, kLimbBox, kSphere, kSphereLow, kDisc };
inline constexpr int kMeshKinds = 6;

struct Mesh {
  std::vector<float> vertices;         // (n x 6): position xyz, normal xyz
  std::vector<std::uint32_t> indices;  // (triangles x 3)
};

// kBox: the cube [-0.5, 0.5]^3, flat normals.
// kLimb: a cylinder of radius 1 from z = -1 up to z = 0 (it hangs from its joint at the
//        origin), 8 smooth sides, flat caps (28 triangles).
// kLimbBox: the box [-1, 1] x [-1, 1] x [-1, 0], hanging the same way (12 triangles), for limbs
//           of people far away.
// kSphere: a radius-1 icosphere (one subdivision, 80 triangles); kSphereLow: the plain
//          icosahedron (20 triangles) for small parts.
// kDisc: a flat, upward-facing radius-1 disc at z = 0 (blob shadows).
Mesh make_mesh(MeshKind kind);

}  // namespace socnav::render
