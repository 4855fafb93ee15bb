// Links stiffrt-core through pkg-config: Wτ of eq. (4) is 1/τlim per joint.
#include "stiffrt/core/feasibility/sfe.hpp"

int main() {
  stiffrt::core::JointVector limits(2);
  limits << 2.0, 4.0;
  const stiffrt::core::JointVector w = stiffrt::core::torque_scaling(limits);
  return (w.size() == 2 && w[0] == 0.5 && w[1] == 0.25) ? 0 : 1;
}
