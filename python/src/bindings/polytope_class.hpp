#pragma once
// pycapacity's Polytope and Ellipsoid objects in the module `stiffrt`: the
// same attributes (numpy arrays or None) and methods (find_vertices,
// find_halfplanes, find_faces, find_from_point_cloud, chebyshev_ball, +, &).
#include "bindings/py_convert.hpp"
#include "capacity.hpp"

namespace stiffrt::python {

struct Polytope {
  py::object vertices = py::none(), H = py::none(), d = py::none(), faces = py::none(),
             face_indices = py::none(), torque_vertices = py::none();
};

struct Ellipsoid {
  py::object radii = py::none(), rotation = py::none(), center = py::none();
};

// The Python objects of a computed polytope / ellipsoid.
Polytope wrap(const CapacityPolytope& p);
Ellipsoid wrap(const CapacityEllipsoid& e);

// The Minkowski sum (the hull of the pairwise vertex sums); finds the
// vertices of a or b first where they have none.
Polytope minkowski_sum(Polytope& a, Polytope& b);

// Adds the Polytope and Ellipsoid classes to the module.
void bind_polytope_classes(py::module_& m);

}  // namespace stiffrt::python
