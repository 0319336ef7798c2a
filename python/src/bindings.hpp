#pragma once
// Shared pieces of the Python module `riskplan`: the bind_* functions each source file defines,
// numpy conversions, and the evaluator settings that evaluate, plan and study take as keyword
// arguments (the same names and defaults as mission-planner's flags).

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "riskplan/core/grid.hpp"
#include "riskplan/missions/mission.hpp"
#include "riskplan/risk/evaluators/evaluator.hpp"
#include "riskplan/risk/evaluators/risk_map.hpp"
#include "riskplan/risk/evaluators/sif_corridor.hpp"

namespace riskplan::python {

namespace py = pybind11;

void bind_errors(py::module_& m);
void bind_missions(py::module_& m);
void bind_evaluate(py::module_& m);
void bind_maps(py::module_& m);
void bind_plan(py::module_& m);
void bind_study(py::module_& m);
void bind_descent(py::module_& m);
void bind_exports(py::module_& m);

/// A number with 4 significant digits, for __repr__ ("6.661e-05").
std::string short_number(double value);

/// A 1-D numpy array that owns `values` (moved, not copied).
py::array_t<double> to_numpy(std::vector<double> values);

/// A rows x cols numpy array of a grid's values (row 0 is the north edge, as in GDAL).
py::array_t<double> grid_to_numpy(const Grid<double>& grid);

/// A grid over `geometry` from a 2-D array of its shape. Throws InputError naming `what` for
/// another shape.
Grid<double> grid_from_numpy(
    const py::array_t<double, py::array::c_style | py::array::forcecast>& a,
    const GridGeometry& geometry, const std::string& what);

/// A trajectory's primitives as an n x 4 array: airspeed_mps, climb_rate_mps, turn_rate_radps,
/// duration_s.
py::array_t<double> primitives_array(const Trajectory& t);

/// A pose as (north_m, east_m, down_m, heading_rad clockwise from north).
py::tuple pose_tuple(const Pose& p);

/// The GDAL geotransform of a grid in the mission frame: (west_m, cell_m, 0, north_m, 0, -cell_m).
py::tuple geotransform(const GridGeometry& g);

class Tracker;  // interruptible.hpp

/// The evaluator flags of mission-planner (evaluator_setup.hpp), as keyword arguments.
struct EvaluatorSettings {
  std::string method = "dla";
  std::string fall = "parabolic";
  std::string failure_rate = "ballistic";
  std::string sheltering = "linear";
  SifOptions sif;
  std::string tail = "spread";
  std::string weighting = "conserving";
  std::map<std::string, double> pof_spacing;          ///< event -> m
  std::map<std::string, double> pof_cell;             ///< event -> m
  std::map<std::string, double> pof_population_cell;  ///< event -> m
  bool keep_cells = false;
  std::optional<std::uint64_t> seed;
  unsigned threads = 0;  ///< 0: one per core (as --threads 0)
  /// Progress of the risk map ("map") is reported here, which may stop it; none: not reported.
  Tracker* tracker = nullptr;
};

/// Reads the evaluator keyword arguments (fall, failure_rate, sheltering, sigma_h, sigma_v,
/// sigma_hdot, sigma_s, sigma_vs, samples, tail, weighting, pof_spacing, pof_cell,
/// pof_population_cell) from `kwargs` into `s`. Throws TypeError for any other keyword.
void read_evaluator_kwargs(const py::kwargs& kwargs, EvaluatorSettings& s);

/// Worker threads of the settings (0: one per core).
unsigned thread_count(const EvaluatorSettings& s);

/// The scene of a mission with the settings' seed (references into `mission`).
RiskScene scene_for(const Mission& mission, const EvaluatorSettings& s);

/// The risk map options mission-planner uses for a mission (evaluator_setup.cpp
/// risk_map_options): its risk_map settings, `cell_m` when given, the threads and the mission's
/// memory budget.
RiskMapOptions risk_map_options(const Mission& mission, std::optional<double> cell_m,
                                unsigned threads);

/// The evaluator mission-planner builds for the same flags (tools/mission-planner/
/// evaluator_setup.cpp), without its SIF table file cache: the table is built in memory. Call
/// without the GIL. Throws InputError as the command line does.
std::unique_ptr<RiskEvaluator> make_evaluator(const EvaluatorSettings& s, const Mission& mission,
                                              const RiskScene& scene);

/// The docstring paragraph listing the evaluator keyword arguments.
extern const char* const kEvaluatorKwargsDoc;

}  // namespace riskplan::python
