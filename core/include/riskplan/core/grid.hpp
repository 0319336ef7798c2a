#pragma once
// A north-up georeferenced raster in the local horizontal frame (north_m, east_m). Row 0 is the
// northernmost row, column 0 the westernmost; cells are square. Values are stored row-major.

#include <algorithm>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "riskplan/core/error.hpp"
#include "riskplan/core/types.hpp"

namespace riskplan {

/// Row/column index of a grid cell.
struct CellIndex {
  std::size_t row = 0;
  std::size_t col = 0;
  bool operator==(const CellIndex&) const = default;
};

/// Where a raster sits: its north-west outer corner, cell size and shape.
struct GridGeometry {
  double north_m = 0.0;  ///< northing of the top edge of row 0 [m], local frame
  double west_m = 0.0;   ///< easting of the left edge of column 0 [m], local frame
  double cell_m = 1.0;   ///< cell side [m], > 0
  std::size_t rows = 0;
  std::size_t cols = 0;

  /// Throws InputError for non-finite corner, non-positive cell size or an empty grid.
  void validate() const;

  std::size_t size() const { return rows * cols; }
  double south_m() const { return north_m - cell_m * static_cast<double>(rows); }
  double east_m() const { return west_m + cell_m * static_cast<double>(cols); }
  double cell_area_m2() const { return cell_m * cell_m; }
  /// Centre of a cell (north_m, east_m).
  Vec2 cell_center(CellIndex cell) const;
  /// The cell containing a point; std::nullopt outside (and for a NaN point). Each cell holds
  /// its north and west edges: points on the south/east outer edges belong to no cell, points
  /// on the north/west edges to the first row/column, points on an inner line to the cell
  /// south/east of it.
  std::optional<CellIndex> cell_of(const Vec2& point_ne) const;
  /// True when the point lies inside the grid's outer rectangle (edges included).
  bool contains(const Vec2& point_ne) const;
  /// Same shape and position to within 1e-6 of a cell.
  bool same_as(const GridGeometry& other) const;
  /// "300 x 400 cells of 10 m, north 1500 m, west -2000 m" for messages.
  std::string describe() const;

  bool operator==(const GridGeometry&) const = default;
};

/// A raster of values of type T over a GridGeometry.
template <typename T>
class Grid {
 public:
  Grid() = default;
  /// A grid filled with `fill`. Throws InputError for an invalid geometry.
  explicit Grid(const GridGeometry& geometry, T fill = T{})
      : geometry_(geometry), data_((geometry.validate(), geometry.size()), fill) {}
  /// A grid over existing values (row-major). Throws InputError when the size does not match.
  Grid(const GridGeometry& geometry, std::vector<T> values)
      : geometry_(geometry), data_(std::move(values)) {
    geometry_.validate();
    if (data_.size() != geometry_.size()) {
      throw InputError("grid of " + geometry_.describe() + " needs " +
                       std::to_string(geometry_.size()) + " values, got " +
                       std::to_string(data_.size()));
    }
  }

  const GridGeometry& geometry() const { return geometry_; }
  std::size_t rows() const { return geometry_.rows; }
  std::size_t cols() const { return geometry_.cols; }
  std::size_t size() const { return data_.size(); }
  bool empty() const { return data_.empty(); }

  T& operator()(std::size_t row, std::size_t col) { return data_[row * geometry_.cols + col]; }
  const T& operator()(std::size_t row, std::size_t col) const {
    return data_[row * geometry_.cols + col];
  }
  T& operator[](CellIndex c) { return (*this)(c.row, c.col); }
  const T& operator[](CellIndex c) const { return (*this)(c.row, c.col); }

  /// Value of the cell containing a point; std::nullopt outside the grid.
  std::optional<T> value_at(const Vec2& point_ne) const {
    auto cell = geometry_.cell_of(point_ne);
    if (!cell)
      return std::nullopt;
    return (*this)[*cell];
  }

  std::vector<T>& values() { return data_; }
  const std::vector<T>& values() const { return data_; }

  bool operator==(const Grid&) const = default;

 private:
  GridGeometry geometry_;
  std::vector<T> data_;
};

/// A window of a grid's cells: rows [row, row + rows) and columns [col, col + cols), row 0 the
/// northernmost.
struct GridWindow {
  std::size_t row = 0;
  std::size_t col = 0;
  std::size_t rows = 0;
  std::size_t cols = 0;
  bool operator==(const GridWindow&) const = default;
};

/// The window of every cell of a grid of `geometry`.
inline GridWindow whole_window(const GridGeometry& geometry) {
  return {0, 0, geometry.rows, geometry.cols};
}

/// The geometry of a window's cells on the lattice of `grid`: the corner moved `row` cells south
/// and `col` cells east (north_m - row * cell_m, west_m + col * cell_m: the same arithmetic
/// everywhere, so windows of one grid agree bit for bit), `rows` x `cols` cells. Throws
/// InputError when the window is empty or reaches outside the grid, naming the window, the grid
/// as `grid_name` (e.g. "the map") and its geometry.
GridGeometry window_geometry(const GridGeometry& grid, const GridWindow& window,
                             const std::string& grid_name = "the grid");

/// The cells of `window` of a grid, on window_geometry. Throws as window_geometry.
template <typename T>
Grid<T> slice(const Grid<T>& grid, const GridWindow& window) {
  Grid<T> out(window_geometry(grid.geometry(), window));
  for (std::size_t r = 0; r < window.rows; ++r) {
    const auto from = grid.values().begin() +
                      static_cast<std::ptrdiff_t>((window.row + r) * grid.cols() + window.col);
    std::copy(from, from + static_cast<std::ptrdiff_t>(window.cols),
              out.values().begin() + static_cast<std::ptrdiff_t>(r * window.cols));
  }
  return out;
}

/// Bilinear interpolation between cell centres [same unit as the grid]. Within half a cell of the
/// border the nearest edge values are used (no extrapolation); std::nullopt outside the grid.
/// Throws InputError when the cells used hold a non-finite value.
std::optional<double> sample_bilinear(const Grid<double>& grid, const Vec2& point_ne);

/// Sum over cells of value x cell area: for a density grid [people/m^2], the number of people.
/// Compensated summation; throws InputError naming the cell for a non-finite value.
double integrate(const Grid<double>& density);

/// Resamples a density grid (value per m^2) onto square cells of `cell_m`, keeping the north-west
/// corner. Each new cell gets the area-weighted mean of the old cells it overlaps, so the
/// integral (people) is conserved exactly (up to rounding, ~1e-15 relative); new cells beyond the
/// old extent count as zero density. The new grid has ceil(extent / cell_m) rows and columns,
/// a ratio within 1e-9 of a whole number counting as that number. Throws InputError for a
/// non-positive or non-finite cell size or a non-finite density.
Grid<double> resample_density(const Grid<double>& density, double cell_m);

/// Resamples onto an existing target geometry, conserving the integral over the overlap; target
/// cells outside the source get zero. Throws InputError for an invalid geometry or non-finite
/// density.
Grid<double> resample_density(const Grid<double>& density, const GridGeometry& target);

}  // namespace riskplan
