#!/bin/sh
# examples/consumer built against the install tree with find_package(stiffrt):
# its program loads the installed paper_2link model and prints σ along −y at
# configuration A (10°, 110°) for the paper's Kc; the value must equal the
# closed form of eq. (8) with the planar 2-link Jacobian written out here
# (L1 = 0.14 m, L2 = 0.12 m, |τ| ≤ 3, 2 N·m: the paper's Fig. 1 arm).
set -eu
src=$1 prefix=$2 build=$3 cxx=$4
rm -rf "$build"
cmake -S "$src" -B "$build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_CXX_COMPILER="$cxx" \
  -DCMAKE_BUILD_TYPE=Release > "$build.log" 2>&1 || { cat "$build.log"; exit 1; }
cmake --build "$build" >> "$build.log" 2>&1 || { cat "$build.log"; exit 1; }
out=$("$build/stiffrt_sigma")
echo "$out"
python3 - "$out" <<'PY'
import math, sys
got = float(sys.argv[1].split()[1])
l1, l2 = 0.14, 0.12
q1, q2 = math.radians(10), math.radians(110)
J = [[-l1 * math.sin(q1) - l2 * math.sin(q1 + q2), -l2 * math.sin(q1 + q2)],
     [l1 * math.cos(q1) + l2 * math.cos(q1 + q2), l2 * math.cos(q1 + q2)]]
Kc = [[1000.0, 200.0], [200.0, 2000.0]]
w = [1 / 3.0, 1 / 2.0]
d = [0.0, -1.0]
Kd = [sum(Kc[i][j] * d[j] for j in range(2)) for i in range(2)]
u = [w[k] * sum(J[i][k] * Kd[i] for i in range(2)) for k in range(2)]   # Wτ Jᵀ Kc d
sigma = 1.0 / math.sqrt(sum(x * x for x in u))                          # eq. (8)
if abs(got - sigma) > 1e-9 * sigma:
    sys.exit(f"sigma {got} != closed form {sigma}")
print(f"ok: sigma {got} m = closed form {sigma} m")
PY
# A bad input is an error with exit 2, not a number.
if "$build/stiffrt_sigma" "$prefix/share/stiffrt/config/robots/no_such_model.yaml" 2>/dev/null; then
  echo "a missing model file was accepted"; exit 1
fi
