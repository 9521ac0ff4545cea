// How a built-in volume is first shown, for those designed with one: its own transfer function
// (instead of the Otsu default of transfer_function.h) and whether it is lit. Files, and the
// built-ins without a look, keep the generic defaults (unlit, default_tf()).
#pragma once

#include <optional>

#include "transfer_function.h"

namespace tauview {

struct Volume;

struct BuiltinLook {
  TransferFunction tf;
  bool shade = false;  // the viewer turns gradient lighting on for its first view
};

// The look of `v` if it is a built-in that has one (by its name, "builtin:NAME"), else nullopt.
std::optional<BuiltinLook> builtin_look(const Volume& v);

}  // namespace tauview
