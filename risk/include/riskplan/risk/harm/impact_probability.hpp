#pragma once
// Per-event expectations of a kernel placed at an event point over the map layers: 004 eq 7
// (probability of hitting a person) and 001 eqs 7-10 (exposed-area impact probability, expected
// energy and sheltering, fatality). The layers are averaged over each kernel cell (area-weighted,
// core's resample_density), so kernel and layers may have different cell sizes. These are the
// direct per-event computations; a risk map over many event points convolves the same products.

#include "riskplan/core/layers.hpp"
#include "riskplan/core/types.hpp"
#include "riskplan/risk/harm/fatality.hpp"
#include "riskplan/risk/harm/impact_kernel.hpp"
#include "riskplan/risk/harm/lethal_area.hpp"

namespace riskplan {

/// 004 eq 7 for one event.
struct PersonImpact004 {
  double probability = 0.0;   ///< S A_person sum(PDF o D)
  double mass_off_map = 0.0;  ///< kernel probability over cells (or parts) outside the layer
};

/// 004 eq 7: p = S * A_person * sum over cells of PDF * D, with S the exposure (shelter) factor
/// of 004 2.5 (probability of being outdoors, in [0, 1]) and A_person [m^2] > 0. The kernel's
/// origin is placed at event_ne. Throws InputError for invalid arguments.
PersonImpact004 person_impact_probability_004(const ImpactKernel& kernel, const Vec2& event_ne,
                                              const Grid<double>& population_ppm2,
                                              double exposure_factor, double person_area_m2);

/// 001 eqs 7-10 and 8 for one event.
struct CasualtyExpectation001 {
  double p_impact = 0.0;             ///< eq 7: sum PDF * D * A_exp(theta)
  double expected_energy_j = 0.0;    ///< eq 9, over the kernel mass on the map
  double expected_sheltering = 0.0;  ///< eq 10, over the kernel mass on the map
  double p_fatality = 0.0;           ///< eq 8 at the expectations
  double p_casualty = 0.0;           ///< p_impact * p_fatality (eq 2 without P_event)
  double mass_off_map = 0.0;         ///< kernel probability outside the layers
};

/// 001 eqs 7-10: the kernel placed at event_ne over layers.population_ppm2 and
/// layers.sheltering (S in [0, 10]; `sheltering_without_layer` where the layer is absent, 001
/// uses 2.5 where it has no information). Exposed area from each cell's mean impact angle.
/// Throws InputError for invalid layers or arguments.
CasualtyExpectation001 casualty_expectation_001(const ImpactKernel& kernel, const Vec2& event_ne,
                                                const Layers& layers,
                                                const ExposedAreaModel& exposed_area,
                                                const FatalityModel& fatality,
                                                double sheltering_without_layer = 2.5);

}  // namespace riskplan
