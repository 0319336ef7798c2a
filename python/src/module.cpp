// The Python module `riskplan`: missions, evaluation by method name, risk maps, planning,
// studies and batched descent models over numpy arrays (python/README.md).

#include <iomanip>
#include <sstream>

#include "bindings.hpp"
#include "riskplan/core/error.hpp"

namespace riskplan::python {

std::string short_number(double value) {
  std::ostringstream out;
  out << std::setprecision(4) << value;
  return out.str();
}

py::array_t<double> to_numpy(std::vector<double> values) {
  auto* owned = new std::vector<double>(std::move(values));
  py::capsule free_when_done(owned, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  return py::array_t<double>({static_cast<py::ssize_t>(owned->size())}, owned->data(),
                             free_when_done);
}

py::array_t<double> grid_to_numpy(const Grid<double>& grid) {
  py::array_t<double> out(
      {static_cast<py::ssize_t>(grid.rows()), static_cast<py::ssize_t>(grid.cols())});
  std::copy(grid.values().begin(), grid.values().end(), out.mutable_data());
  return out;
}

Grid<double> grid_from_numpy(
    const py::array_t<double, py::array::c_style | py::array::forcecast>& a,
    const GridGeometry& geometry, const std::string& what) {
  if (a.ndim() != 2 || static_cast<std::size_t>(a.shape(0)) != geometry.rows ||
      static_cast<std::size_t>(a.shape(1)) != geometry.cols) {
    std::string shape;
    for (py::ssize_t d = 0; d < a.ndim(); ++d)
      shape += (d ? " x " : "") + std::to_string(a.shape(d));
    throw InputError(what + ": needs an array of " + std::to_string(geometry.rows) + " x " +
                     std::to_string(geometry.cols) + " (rows x cols), got " +
                     (shape.empty() ? std::string("a scalar") : shape));
  }
  return Grid<double>(geometry, std::vector<double>(a.data(), a.data() + a.size()));
}

py::array_t<double> primitives_array(const Trajectory& t) {
  py::array_t<double> out({static_cast<py::ssize_t>(t.size()), py::ssize_t{4}});
  auto a = out.mutable_unchecked<2>();
  for (std::size_t k = 0; k < t.size(); ++k) {
    const Primitive& p = t.primitives()[k];
    a(k, 0) = p.airspeed_mps;
    a(k, 1) = p.climb_rate_mps;
    a(k, 2) = p.turn_rate_radps;
    a(k, 3) = p.duration_s;
  }
  return out;
}

py::tuple pose_tuple(const Pose& p) {
  return py::make_tuple(p.position_ned_m.x(), p.position_ned_m.y(), p.position_ned_m.z(),
                        p.heading_rad);
}

py::tuple geotransform(const GridGeometry& g) {
  return py::make_tuple(g.west_m, g.cell_m, 0.0, g.north_m, 0.0, -g.cell_m);
}

}  // namespace riskplan::python

PYBIND11_MODULE(riskplan, m) {
  namespace rp = riskplan::python;
  m.doc() =
      "riskplan: drone mission risk planning (load missions, evaluate by method name, risk maps "
      "of 001, plan minimum-risk routes, parameter studies, batched descent models). SI units; "
      "numpy arrays in and out; errors are riskplan.InputError (a ValueError) and friends, with "
      "mission-planner's messages.";
  m.attr("__version__") = "0.1.0";
  rp::bind_errors(m);
  rp::bind_missions(m);
  rp::bind_evaluate(m);
  rp::bind_maps(m);
  rp::bind_plan(m);
  rp::bind_study(m);
  rp::bind_descent(m);
  rp::bind_exports(m);
}
