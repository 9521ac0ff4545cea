// Double-precision 3-vectors for the camera, geometry and ray set-up: GLM's glm::dvec3 (the
// kernels' SIMD code uses floats). Use GLM's free functions (glm::dot, glm::cross, glm::length,
// glm::normalize; unqualified calls find them by argument-dependent lookup). They evaluate in the
// order the hand-written vector did (dot: (x x' + y y') + z z'; normalize: v * (1 / length)), and
// the project builds with -ffp-contract=off, so images are bit-identical to the old type's.
// glm::normalize of a zero vector is NaN (the old type returned it unchanged): callers guard.
//
// GLM_FORCE_CTOR_INIT (set on tauview_renderer, PUBLIC) makes `Vec3 v;` zero, as before, and a
// default glm::dquat the identity.
#pragma once

#ifndef GLM_FORCE_CTOR_INIT
#error "build with -DGLM_FORCE_CTOR_INIT (renderer/CMakeLists.txt sets it on tauview_renderer)"
#endif

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace tauview {

using Vec3 = glm::dvec3;

}  // namespace tauview
