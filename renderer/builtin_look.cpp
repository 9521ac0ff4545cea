#include "builtin_look.h"

#include "volume.h"

namespace tauview {

std::optional<BuiltinLook> builtin_look(const Volume& v) {
  if (v.name != "builtin:knot") return std::nullopt;
  // builtin:knot stores air 0, skin 100 and bone 220 (volume.cpp). The skin is a faint warm
  // glass, the bone opaque ivory; the values between (the bone's own edge passes through the
  // skin's) stay thin because both edges are sharp.
  BuiltinLook look;
  look.shade = true;
  look.tf.opacity = {{0, 0}, {55, 0}, {80, 0.15}, {110, 0.15}, {140, 0}, {165, 0}, {200, 0.9}, {255, 0.95}};
  look.tf.color = {{0, 1, 0.62, 0.5}, {100, 1, 0.75, 0.62}, {150, 0.9, 0.8, 0.7}, {210, 0.96, 0.93, 0.85},
                   {255, 1, 1, 1}};
  return look;
}

}  // namespace tauview
