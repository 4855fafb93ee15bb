#pragma once
// The Python object stiffrt.Model (what load_model returns) and the argument
// conversions that read a model's defaults from its analysis config, shared
// by the analysis bindings and the capability maps. Private to python/src.
#include <optional>
#include <string>

#include "analysis/analysis_setup.hpp"
#include "bindings/py_convert.hpp"
#include "stiffrt/core/model/robot_model.hpp"

namespace stiffrt::python {

struct Model {
  core::RobotModel robot;
  std::string source;  // the path given to load_model
  py::object analysis = py::none();  // the analysis config's extras (dict) or None
  // What the CLI's --config reads from the same file (Kc, direction,
  // resolution: defaults of region/optimize through the same functions).
  core::cli::AnalysisConfig config;
};

// `name` (a model's Kc): None gives the analysis config's stiffness_N_per_m
// (else an error, as --kc); an m x m matrix or m values (the diagonal),
// checked symmetric positive definite with the CLI's words.
core::TaskMatrix stiffness_or_config(const Model& model, const py::handle& Kc_obj, const std::string& name = "Kc");
// `name` (a direction): None gives the analysis config's direction (or nullopt).
std::optional<core::TaskVector> direction_or_config(const Model& model, const py::handle& dir_obj,
                                                    const std::string& name = "direction");
// None: the analysis config's resolution, else Moore-Penrose (as the CLI).
core::RedundancyResolution resolution_arg(const Model& model, const std::optional<std::string>& text,
                                          const std::string& name = "resolution");

// model_pickle.cpp: Model's __getstate__/__setstate__ (every number of the
// robot model and the config's defaults, so that a Dask worker rebuilds the
// same model bit for bit without the files it was loaded from).
py::tuple model_state(const Model& model);
Model model_from_state(const py::tuple& state);

}  // namespace stiffrt::python
