#include "riskplan/core/grid.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <system_error>

#include "riskplan/core/format.hpp"

namespace riskplan {

namespace {

// Number of target cells needed to cover `length_m`; a ratio within 1e-9 of an integer is that
// integer, so that 1000 m / 25 m gives 40 cells rather than 41 because of rounding.
std::size_t cells_to_cover(double length_m, double cell_m) {
  const double ratio = length_m / cell_m;
  const double nearest = std::round(ratio);
  if (std::abs(ratio - nearest) <= 1e-9 * std::max(1.0, nearest)) {
    return static_cast<std::size_t>(std::max(1.0, nearest));
  }
  return static_cast<std::size_t>(std::ceil(ratio));
}

// Overlap of the source cells along one axis with each target cell. Coordinates are offsets
// from the source's first edge, increasing along the axis (eastward for columns, southward for
// rows). Each target cell lists (source index, overlap length [m]).
struct Overlap {
  std::size_t source = 0;
  double length_m = 0.0;
};

std::vector<std::vector<Overlap>> axis_overlaps(std::size_t source_count, double source_cell_m,
                                                std::size_t target_count, double target_cell_m,
                                                double target_offset_m) {
  std::vector<std::vector<Overlap>> overlaps(target_count);
  const double source_end_m = source_cell_m * static_cast<double>(source_count);
  for (std::size_t t = 0; t < target_count; ++t) {
    const double lo = target_offset_m + target_cell_m * static_cast<double>(t);
    const double hi = target_offset_m + target_cell_m * static_cast<double>(t + 1);
    if (hi <= 0.0 || lo >= source_end_m)
      continue;
    const double first = std::floor(std::max(lo, 0.0) / source_cell_m);
    auto s = static_cast<std::size_t>(std::max(0.0, first - 1.0));
    for (; s < source_count; ++s) {
      // Edges computed the same way for neighbouring cells, so overlaps telescope and the
      // lengths over all target cells sum to the source cell's width up to rounding.
      const double s_lo = source_cell_m * static_cast<double>(s);
      const double s_hi = source_cell_m * static_cast<double>(s + 1);
      if (s_lo >= hi)
        break;
      const double length = std::min(hi, s_hi) - std::max(lo, s_lo);
      if (length > 0.0)
        overlaps[t].push_back({s, length});
    }
  }
  return overlaps;
}

}  // namespace

GridGeometry window_geometry(const GridGeometry& grid, const GridWindow& window,
                             const std::string& grid_name) {
  const GridWindow& w = window;
  if (w.rows == 0 || w.cols == 0 || w.row >= grid.rows || w.col >= grid.cols ||
      w.rows > grid.rows - w.row || w.cols > grid.cols - w.col) {
    throw InputError("window of " + std::to_string(w.rows) + " x " + std::to_string(w.cols) +
                     " cells at row " + std::to_string(w.row) + ", col " + std::to_string(w.col) +
                     " is empty or reaches outside " + grid_name + " (" + grid.describe() + ")");
  }
  GridGeometry out = grid;
  out.north_m = grid.north_m - static_cast<double>(w.row) * grid.cell_m;
  out.west_m = grid.west_m + static_cast<double>(w.col) * grid.cell_m;
  out.rows = w.rows;
  out.cols = w.cols;
  return out;
}

void GridGeometry::validate() const {
  if (!std::isfinite(north_m) || !std::isfinite(west_m)) {
    throw InputError("grid corner must be finite, got north " + format_exact(north_m) +
                     " m, west " + format_exact(west_m) + " m");
  }
  if (!std::isfinite(cell_m) || cell_m <= 0.0) {
    throw InputError("grid cell size must be finite and > 0, got " + format_exact(cell_m) + " m");
  }
  if (rows == 0 || cols == 0) {
    throw InputError("grid must have at least one row and one column, got " + std::to_string(rows) +
                     " x " + std::to_string(cols));
  }
  if (rows > std::numeric_limits<std::size_t>::max() / cols) {
    throw InputError("grid of " + std::to_string(rows) + " x " + std::to_string(cols) +
                     " cells is too large");
  }
}

Vec2 GridGeometry::cell_center(CellIndex cell) const {
  return {north_m - cell_m * (static_cast<double>(cell.row) + 0.5),
          west_m + cell_m * (static_cast<double>(cell.col) + 0.5)};
}

std::optional<CellIndex> GridGeometry::cell_of(const Vec2& point_ne) const {
  const double n = point_ne.x();
  const double e = point_ne.y();
  // The edge tests use the same expressions as south_m()/east_m() so that a point exactly on
  // the south or east edge is outside whatever the rounding of the division below.
  if (!(n <= north_m && n > south_m() && e >= west_m && e < east_m()))
    return std::nullopt;
  const double row = std::floor((north_m - n) / cell_m);
  const double col = std::floor((e - west_m) / cell_m);
  // The point is inside, so an index past the end can only come from rounding in the division.
  return CellIndex{std::min(static_cast<std::size_t>(row), rows - 1),
                   std::min(static_cast<std::size_t>(col), cols - 1)};
}

bool GridGeometry::contains(const Vec2& point_ne) const {
  const double n = point_ne.x();
  const double e = point_ne.y();
  return n <= north_m && n >= south_m() && e >= west_m && e <= east_m();
}

bool GridGeometry::same_as(const GridGeometry& other) const {
  const double tolerance_m = 1e-6 * std::max(cell_m, other.cell_m);
  return rows == other.rows && cols == other.cols &&
         std::abs(cell_m - other.cell_m) <= tolerance_m &&
         std::abs(north_m - other.north_m) <= tolerance_m &&
         std::abs(west_m - other.west_m) <= tolerance_m;
}

std::string GridGeometry::describe() const {
  return std::to_string(rows) + " x " + std::to_string(cols) + " cells of " + format_exact(cell_m) +
         " m, north " + format_exact(north_m) + " m, west " + format_exact(west_m) + " m";
}

std::optional<double> sample_bilinear(const Grid<double>& grid, const Vec2& point_ne) {
  const GridGeometry& g = grid.geometry();
  if (grid.empty() || !g.contains(point_ne))
    return std::nullopt;
  // Continuous index of the point among cell centres; the border half cell uses edge values.
  const double u =
      std::clamp((point_ne.y() - g.west_m) / g.cell_m - 0.5, 0.0, static_cast<double>(g.cols - 1));
  const double v =
      std::clamp((g.north_m - point_ne.x()) / g.cell_m - 0.5, 0.0, static_cast<double>(g.rows - 1));
  const auto c0 = static_cast<std::size_t>(u);
  const auto r0 = static_cast<std::size_t>(v);
  const std::size_t c1 = std::min(c0 + 1, g.cols - 1);
  const std::size_t r1 = std::min(r0 + 1, g.rows - 1);
  const double fu = u - static_cast<double>(c0);
  const double fv = v - static_cast<double>(r0);
  const double top = grid(r0, c0) + fu * (grid(r0, c1) - grid(r0, c0));
  const double bottom = grid(r1, c0) + fu * (grid(r1, c1) - grid(r1, c0));
  const double value = top + fv * (bottom - top);
  if (!std::isfinite(value)) {
    throw InputError("sample_bilinear: non-finite grid value near row " + std::to_string(r0) +
                     ", col " + std::to_string(c0));
  }
  return value;
}

double integrate(const Grid<double>& density) {
  // Neumaier summation: large rasters of small densities would otherwise lose digits.
  double sum = 0.0;
  double compensation = 0.0;
  const auto& values = density.values();
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double v = values[i];
    if (!std::isfinite(v)) {
      throw InputError("integrate: value " + format_exact(v) + " at row " +
                       std::to_string(i / density.cols()) + ", col " +
                       std::to_string(i % density.cols()) + " is not finite");
    }
    const double t = sum + v;
    compensation += std::abs(sum) >= std::abs(v) ? (sum - t) + v : (v - t) + sum;
    sum = t;
  }
  return (sum + compensation) * density.geometry().cell_area_m2();
}

Grid<double> resample_density(const Grid<double>& density, double cell_m) {
  if (!std::isfinite(cell_m) || cell_m <= 0.0) {
    throw InputError("resample_density: cell size must be finite and > 0, got " +
                     format_exact(cell_m) + " m");
  }
  const GridGeometry& source = density.geometry();
  source.validate();
  GridGeometry target;
  target.north_m = source.north_m;
  target.west_m = source.west_m;
  target.cell_m = cell_m;
  target.rows = cells_to_cover(source.cell_m * static_cast<double>(source.rows), cell_m);
  target.cols = cells_to_cover(source.cell_m * static_cast<double>(source.cols), cell_m);
  return resample_density(density, target);
}

Grid<double> resample_density(const Grid<double>& density, const GridGeometry& target) {
  const GridGeometry& source = density.geometry();
  source.validate();
  target.validate();
  for (double v : density.values()) {
    if (!std::isfinite(v))
      throw InputError("resample_density: density holds a non-finite value");
  }
  // Cell overlaps are products of overlaps along each axis, so the 2D area-weighted mean is
  // done as two 1D passes: columns first, then rows.
  const auto col_overlaps = axis_overlaps(source.cols, source.cell_m, target.cols, target.cell_m,
                                          target.west_m - source.west_m);
  const auto row_overlaps = axis_overlaps(source.rows, source.cell_m, target.rows, target.cell_m,
                                          source.north_m - target.north_m);
  std::vector<double> by_column(source.rows * target.cols, 0.0);
  for (std::size_t r = 0; r < source.rows; ++r) {
    for (std::size_t tc = 0; tc < target.cols; ++tc) {
      double sum = 0.0;
      for (const Overlap& o : col_overlaps[tc])
        sum += o.length_m * density(r, o.source);
      by_column[r * target.cols + tc] = sum;
    }
  }
  Grid<double> result(target, 0.0);
  const double inverse_area = 1.0 / target.cell_area_m2();
  for (std::size_t tr = 0; tr < target.rows; ++tr) {
    for (std::size_t tc = 0; tc < target.cols; ++tc) {
      double sum = 0.0;
      for (const Overlap& o : row_overlaps[tr]) {
        sum += o.length_m * by_column[o.source * target.cols + tc];
      }
      result(tr, tc) = sum * inverse_area;
    }
  }
  return result;
}

}  // namespace riskplan
