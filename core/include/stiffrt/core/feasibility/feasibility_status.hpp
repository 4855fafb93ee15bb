#pragma once
// Outcome of a stiffness-feasibility computation. The per-tick functions
// never throw: they return one of these and leave their outputs in a defined
// state (documented per function). Analysis-only functions throw
// std::invalid_argument with a message for bad input instead.
namespace stiffrt::core {

enum class FeasibilityStatus {
  kOk,
  kSizeMismatch,      // J, Kc, limits or direction sizes disagree
  kNonFinite,         // NaN/inf in an input
  kZeroDirection,     // direction of (near) zero length
  kNotPositiveDefinite,  // Kc or M is not symmetric positive definite
  kSingular,          // J M⁻¹ Jᵀ or J Jᵀ is singular (J loses rank)
  kUnbounded,         // no torque limit is reached along the direction (result = +inf)
};

// Short English name ("ok", "singular Jacobian", ...) for messages.
const char* to_string(FeasibilityStatus s);

}  // namespace stiffrt::core
