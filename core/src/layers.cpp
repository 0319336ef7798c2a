#include "riskplan/core/layers.hpp"

#include <charconv>
#include <cmath>
#include <functional>
#include <string>
#include <utility>

#include "riskplan/core/format.hpp"

namespace riskplan {

namespace {

// Throws InputError "<layer> layer: value <v> at row r, col c <problem>" for the first cell
// whose value `problem` describes (empty string: the value is fine).
void check_values(const Grid<double>& grid, const std::string& layer,
                  const std::function<std::string(double)>& problem) {
  for (std::size_t r = 0; r < grid.rows(); ++r) {
    for (std::size_t c = 0; c < grid.cols(); ++c) {
      const double v = grid(r, c);
      const std::string what = std::isfinite(v) ? problem(v) : std::string("is not finite");
      if (!what.empty()) {
        throw InputError(layer + " layer: value " + format_exact(v) + " at row " +
                         std::to_string(r) + ", col " + std::to_string(c) + " " + what);
      }
    }
  }
}

std::string non_negative(double v) {
  return v < 0.0 ? "is negative" : "";
}

void check_optional_layer(const std::optional<Grid<double>>& layer, const std::string& name,
                          const GridGeometry& reference,
                          const std::function<std::string(double)>& problem) {
  if (!layer)
    return;
  if (layer->empty())
    throw InputError(name + " layer: is empty");
  if (!layer->geometry().same_as(reference)) {
    throw InputError(name + " layer: geometry " + layer->geometry().describe() +
                     " differs from the population layer's " + reference.describe());
  }
  check_values(*layer, name, problem);
}

}  // namespace

void Layers::validate() const {
  if (population_ppm2.empty())
    throw InputError("population layer: is empty");
  try {
    population_ppm2.geometry().validate();
  } catch (const InputError& e) {
    throw InputError(std::string("population layer: ") + e.what());
  }
  check_values(population_ppm2, "population", non_negative);
  const GridGeometry& g = geometry();
  check_optional_layer(sheltering, "sheltering", g, [](double v) {
    return v < 0.0 || v > 10.0 ? std::string("outside [0, 10]") : std::string();
  });
  check_optional_layer(obstacle_height_m, "obstacle height", g, non_negative);
  check_optional_layer(terrain_height_m, "terrain height", g, [](double) { return std::string(); });
  check_optional_layer(no_fly, "no-fly", g, [](double v) {
    return v == 0.0 || v == 1.0 ? std::string() : std::string("is neither 0 nor 1");
  });
}

std::optional<double> Layers::terrain_at(const Vec2& point_ne) const {
  if (!geometry().cell_of(point_ne))
    return std::nullopt;
  if (!terrain_height_m)
    return 0.0;
  return terrain_height_m->value_at(point_ne);
}

bool Layers::is_no_fly(const Vec2& point_ne) const {
  if (!no_fly || !geometry().cell_of(point_ne))
    return false;
  const auto value = no_fly->value_at(point_ne);
  return value && *value == 1.0;
}

Layers slice(const Layers& layers, const GridWindow& window) {
  Layers out;
  if (!layers.population_ppm2.empty())
    out.population_ppm2 = slice(layers.population_ppm2, window);
  for (auto [from, to] : {std::pair{&layers.sheltering, &out.sheltering},
                          std::pair{&layers.obstacle_height_m, &out.obstacle_height_m},
                          std::pair{&layers.terrain_height_m, &out.terrain_height_m},
                          std::pair{&layers.no_fly, &out.no_fly}}) {
    if (*from)
      *to = slice(**from, window);
  }
  return out;
}

Grid<double> people_per_cell_to_density(const Grid<double>& people_per_cell) {
  people_per_cell.geometry().validate();
  check_values(people_per_cell, "people per cell", non_negative);
  Grid<double> density = people_per_cell;
  const double area_m2 = density.geometry().cell_area_m2();
  for (double& v : density.values())
    v /= area_m2;
  return density;
}

}  // namespace riskplan
