#include "riskplan/risk/harm/impact_probability.hpp"

#include <algorithm>
#include <string>

#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"

namespace riskplan {

namespace {

/// Fraction of each kernel cell (placed at the event) that lies on the layer's grid.
Grid<double> coverage(const GridGeometry& layer, const GridGeometry& placed) {
  return resample_density(Grid<double>(layer, 1.0), placed);
}

}  // namespace

PersonImpact004 person_impact_probability_004(const ImpactKernel& kernel, const Vec2& event_ne,
                                              const Grid<double>& population_ppm2,
                                              double exposure_factor, double person_area_m2) {
  require_finite(event_ne.x(), "event north_m");
  require_finite(event_ne.y(), "event east_m");
  if (!(exposure_factor >= 0.0 && exposure_factor <= 1.0)) {
    throw InputError("004 exposure (shelter) factor must be in [0, 1], got " +
                     format_exact(exposure_factor));
  }
  require_positive(person_area_m2, "004 person_area_m2");
  const GridGeometry placed = kernel.placed_at(event_ne);
  const Grid<double> density = resample_density(population_ppm2, placed);
  const Grid<double> covered = coverage(population_ppm2.geometry(), placed);
  PersonImpact004 out;
  double sum = 0.0;
  for (std::size_t i = 0; i < density.size(); ++i) {
    const double p = kernel.probability().values()[i];
    sum += p * density.values()[i];
    out.mass_off_map += p * std::max(0.0, 1.0 - covered.values()[i]);
  }
  out.probability = exposure_factor * person_area_m2 * sum;
  return out;
}

CasualtyExpectation001 casualty_expectation_001(const ImpactKernel& kernel, const Vec2& event_ne,
                                                const Layers& layers,
                                                const ExposedAreaModel& exposed_area,
                                                const FatalityModel& fatality,
                                                double sheltering_without_layer) {
  layers.validate();
  require_finite(event_ne.x(), "event north_m");
  require_finite(event_ne.y(), "event east_m");
  if (!(sheltering_without_layer >= 0.0 && sheltering_without_layer <= 10.0)) {
    throw InputError("sheltering_without_layer must be in [0, 10], got " +
                     format_exact(sheltering_without_layer));
  }
  const GridGeometry placed = kernel.placed_at(event_ne);
  const Grid<double> density = resample_density(layers.population_ppm2, placed);
  const Grid<double> covered = coverage(layers.geometry(), placed);
  const bool has_shelter = layers.sheltering.has_value();
  const Grid<double> shelter =
      has_shelter ? resample_density(*layers.sheltering, placed) : Grid<double>(placed, 0.0);
  CasualtyExpectation001 out;
  double on_map = 0.0, energy = 0.0, sheltering = 0.0;
  for (std::size_t i = 0; i < density.size(); ++i) {
    const double p = kernel.probability().values()[i];
    if (p == 0.0)
      continue;
    const double cover = std::clamp(covered.values()[i], 0.0, 1.0);
    out.mass_off_map += p * (1.0 - cover);
    if (cover == 0.0)
      continue;
    const double angle = kernel.mean_angle_rad().values()[i];
    out.p_impact += p * density.values()[i] * exposed_area.area_m2(angle);  // eq 7
    const double w = p * cover;
    on_map += w;
    energy += w * kernel.mean_energy_j().values()[i];  // eq 9
    // resample_density averages over the covered part as if the rest were 0: undo that.
    sheltering +=
        w * (has_shelter ? shelter.values()[i] / cover : sheltering_without_layer);  // eq 10
  }
  if (on_map > 0.0) {
    out.expected_energy_j = energy / on_map;
    out.expected_sheltering = std::clamp(sheltering / on_map, 0.0, 10.0);
    out.p_fatality = fatality.probability(out.expected_energy_j, out.expected_sheltering);
  }
  out.p_casualty = out.p_impact * out.p_fatality;
  return out;
}

}  // namespace riskplan
