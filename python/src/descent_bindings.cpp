// ballistic_descent(...): the batched ballistic model of risk/descent/ballistic_batch.hpp over
// numpy arrays that broadcast like numpy's; inputs are read in place (strided views), not copied.

#include <pybind11/stl.h>

#include <chrono>

#include "bindings.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/risk/descent/ballistic_batch.hpp"

namespace riskplan::python {
namespace {

using Array = py::array_t<double, py::array::forcecast>;

// A view of `a` broadcast to `shape`: stride 0 for one value, its own stride for a 1-D array,
// the data itself when it is C-contiguous in that shape; otherwise (an N-D broadcast) a
// contiguous copy of the broadcast, kept alive in `keep`.
DoubleView view_of(const py::array& broadcast, const std::vector<py::ssize_t>& shape,
                   std::vector<py::array>& keep) {
  const py::ssize_t size = broadcast.size();
  if (size == 0)
    return {static_cast<const double*>(broadcast.data()), 1};
  bool all_zero = true;
  for (py::ssize_t d = 0; d < broadcast.ndim(); ++d)
    all_zero = all_zero && (broadcast.strides(d) == 0 || shape[static_cast<std::size_t>(d)] == 1);
  if (all_zero)
    return {static_cast<const double*>(broadcast.data()), 0};
  if (broadcast.ndim() == 1 && broadcast.strides(0) % static_cast<py::ssize_t>(sizeof(double)) == 0)
    return {static_cast<const double*>(broadcast.data()),
            broadcast.strides(0) / static_cast<py::ssize_t>(sizeof(double))};
  if (broadcast.flags() & py::array::c_style)
    return {static_cast<const double*>(broadcast.data()), 1};
  keep.push_back(py::module_::import("numpy").attr("ascontiguousarray")(broadcast));
  return {static_cast<const double*>(keep.back().data()), 1};
}

}  // namespace

void bind_descent(py::module_& m) {
  m.def(
      "ballistic_descent",
      [](const Array& mass_kg, const Array& frontal_area_m2, const Array& drag_coef,
         const Array& altitude_m, const Array& vx_mps, const Array& vy_mps,
         const Array& air_density_kgpm3, const Array& gravity_mps2, bool velocities) {
        const py::module_ np = py::module_::import("numpy");
        const py::tuple views =
            np.attr("broadcast_arrays")(mass_kg, frontal_area_m2, drag_coef, altitude_m, vx_mps,
                                        vy_mps, air_density_kgpm3, gravity_mps2);
        const py::array first = views[0].cast<py::array>();
        std::vector<py::ssize_t> shape(first.shape(), first.shape() + first.ndim());
        std::vector<py::array> keep;
        keep.reserve(8);
        DoubleView v[8];
        for (std::size_t q = 0; q < 8; ++q)
          v[q] = view_of(views[q].cast<py::array>(), shape, keep);
        BallisticBatchInput in;
        in.count = static_cast<std::size_t>(first.size());
        in.mass_kg = v[0];
        in.frontal_area_m2 = v[1];
        in.drag_coef = v[2];
        in.altitude_m = v[3];
        in.vx_mps = v[4];
        in.vy_mps = v[5];
        in.air_density_kgpm3 = v[6];
        in.gravity_mps2 = v[7];
        py::array_t<double> distance(shape), time(shape), speed(shape);
        std::optional<py::array_t<double>> ivx, ivy;
        BallisticBatchOutput out;
        out.distance_m = distance.mutable_data();
        out.time_s = time.mutable_data();
        out.impact_speed_mps = speed.mutable_data();
        if (velocities) {
          ivx.emplace(shape);
          ivy.emplace(shape);
          out.impact_vx_mps = ivx->mutable_data();
          out.impact_vy_mps = ivy->mutable_data();
        }
        std::size_t integrated = 0;
        double seconds = 0.0;
        {
          py::gil_scoped_release release;
          const auto t0 = std::chrono::steady_clock::now();
          integrated = ballistic_descent_batch(in, out);
          seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        }
        py::dict d;
        d["distance_m"] = distance;
        d["time_s"] = time;
        d["impact_speed_mps"] = speed;
        if (velocities) {
          d["impact_vx_mps"] = *ivx;
          d["impact_vy_mps"] = *ivy;
        }
        d["integrated"] = integrated;
        d["seconds"] = seconds;
        return d;
      },
      py::arg("mass_kg"), py::arg("frontal_area_m2"), py::arg("drag_coef"), py::arg("altitude_m"),
      py::arg("vx_mps"), py::arg("vy_mps") = 0.0, py::arg("air_density_kgpm3") = 1.225,
      py::arg("gravity_mps2") = 9.80665, py::kw_only(), py::arg("velocities") = false,
      "Ballistic descents with quadratic drag, m v' = m g - c |v| v, c = rho C_D A / 2 (003 eq "
      "1), by the exact ODE solution tabulated once and interpolated (the accurate model of "
      "mission-planner descent ballistic; the ODE itself outside the table). Inputs are numbers "
      "or numpy arrays that broadcast together: mass_kg [kg] > 0, frontal_area_m2 [m^2] > 0, "
      "drag_coef [-] >= 0, altitude_m [m above ground] >= 0, vx_mps [m/s] >= 0 (horizontal), "
      "vy_mps [m/s] (vertical, down positive), air_density_kgpm3 > 0, gravity_mps2 > 0. "
      "Returns a dict of arrays of the broadcast shape: distance_m [m], time_s [s], "
      "impact_speed_mps [m/s] (and impact_vx_mps, impact_vy_mps with velocities=True), plus "
      "`integrated`, the number of samples off the table, and `seconds`, the wall time of the C++ "
      "batch (for overhead measurements). InputError names the quantity, index "
      "and value for an input outside its domain. Releases the GIL.");
}

}  // namespace riskplan::python
