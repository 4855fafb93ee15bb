#pragma once
// The parts of the Python module `stiffrt`; module.cpp puts them together
// and turns C++ exceptions into Python ones. Private to python/src.
#include <pybind11/pybind11.h>

#include <stdexcept>

namespace stiffrt::python {

// A missing or unreadable file: FileNotFoundError in Python.
class FileNotFound : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// analysis_bindings.cpp: the Model class, load_model, model_terms, region, optimize.
void bind_analysis(pybind11::module_& m);
// polytope_class.cpp: the pycapacity-style Polytope and Ellipsoid classes.
void bind_polytope_classes(pybind11::module_& m);
// capacity_bindings.cpp: the pycapacity-compatible capacity functions.
void bind_capacity_functions(pybind11::module_& m);
// capability_map_bindings.cpp: the rows of stiffrt.capability_map (private names).
void bind_capability_maps(pybind11::module_& m);

}  // namespace stiffrt::python
