#include "stiffrt/core/feasibility/feasibility_status.hpp"

namespace stiffrt::core {

const char* to_string(FeasibilityStatus s) {
  switch (s) {
    case FeasibilityStatus::kOk:
      return "ok";
    case FeasibilityStatus::kSizeMismatch:
      return "size mismatch between Jacobian, stiffness, limits or direction";
    case FeasibilityStatus::kNonFinite:
      return "non-finite input (NaN or inf, or a torque limit that is not > 0)";
    case FeasibilityStatus::kZeroDirection:
      return "direction of zero length";
    case FeasibilityStatus::kNotPositiveDefinite:
      return "matrix is not symmetric positive definite";
    case FeasibilityStatus::kSingular:
      return "singular configuration (Jacobian loses rank)";
    case FeasibilityStatus::kUnbounded:
      return "no torque limit is reached along this direction";
  }
  return "unknown";
}

}  // namespace stiffrt::core
