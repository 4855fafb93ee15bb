// The extension stiffrt._stiffrt of the Python package `stiffrt` (whose
// __init__.py re-exports it): the offline analysis of stiffrt-analyze
// (model terms, SFR/SFP/SFE regions, nullspace optimisation) through the same
// functions the CLI calls (core/apps/analysis_report.hpp), and
// pycapacity-compatible force/velocity polytopes and ellipsoids (capacity.hpp).
// Every bad argument raises ValueError (FileNotFoundError for a missing
// file) with the CLI's message; nothing here aborts the interpreter.
//
// The parts: analysis_bindings.cpp (Model, load_model, model_terms, region,
// optimize), polytope_class.cpp (Polytope, Ellipsoid), capacity_bindings.cpp
// (force/velocity polytopes and ellipsoids), model_pickle.cpp (Model's
// pickle state), capability_map_bindings.cpp (the rows of the capability
// maps; python/stiffrt/maps.py makes the DataFrame); py_convert.hpp converts values.
#include <pybind11/pybind11.h>

#include <stdexcept>

#include "bindings/bindings.hpp"
#include "cli.hpp"
#include "stiffrt/core/model/model_loader.hpp"
#include "stiffrt/error.hpp"

PYBIND11_MODULE(_stiffrt, m) {
  namespace py = pybind11;
  using namespace stiffrt::python;
  namespace core = stiffrt::core;
  m.doc() = "stiffrt: stiffness feasibility analysis (SFR, SFP, SFE) and pycapacity-compatible capacity polytopes";

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const FileNotFound& e) {
      PyErr_SetString(PyExc_FileNotFoundError, e.what());
    } catch (const core::cli::UsageError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const core::ModelError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const stiffrt::Error& e) {  // every start-up error: config, model, file
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const std::domain_error& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  bind_analysis(m);
  bind_polytope_classes(m);
  bind_capacity_functions(m);
  bind_capability_maps(m);
}
