// Points, boxes and rigid motions in millimetres (GLM doubles): the vocabulary every layer above
// shares, and nothing of pop-ups in it.
#pragma once
#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

namespace popup90 {

using Vec3 = glm::dvec3;

// Axis-aligned box.
struct Box3 {
  Vec3 min{0, 0, 0}, max{0, 0, 0};
};

// Rigid transform p -> R p + t.
struct Pose {
  glm::dmat3 R{1.0};
  Vec3 t{0, 0, 0};
  Vec3 apply(const Vec3& p) const { return R * p + t; }
  Pose inverse() const { return {glm::transpose(R), -(glm::transpose(R) * t)}; }
  Pose then(const Pose& next) const { return {next.R * R, next.R * t + next.t}; }  // next ∘ this
};

}  // namespace popup90
