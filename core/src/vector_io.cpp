#include "riskplan/core/vector_io.hpp"

#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <utility>

#include "riskplan/core/format.hpp"

namespace riskplan {

namespace {

using Path = std::filesystem::path;

// ---------------------------------------------------------------- reading (GDAL/OGR)

void register_gdal_drivers() {
  static std::once_flag once;
  std::call_once(once, [] { GDALAllRegister(); });
}

std::string gdal_reason() {
  const char* message = CPLGetLastErrorMsg();
  return (message && *message) ? std::string(" (GDAL: ") + message + ")" : std::string();
}

struct DatasetCloser {
  void operator()(GDALDataset* dataset) const { GDALClose(GDALDataset::ToHandle(dataset)); }
};

struct TransformDeleter {
  void operator()(OGRCoordinateTransformation* t) const {
    OGRCoordinateTransformation::DestroyCT(t);
  }
};

// What a feature's coordinates need to become local (north, east): an optional reprojection to
// WGS84 longitude/latitude, then the local frame.
struct FeatureContext {
  const Path& path;
  const GeoFrame& frame;
  OGRCoordinateTransformation* to_wgs84 = nullptr;  // null: already WGS84 lon/lat
  std::string where;                                // "layer 'x', feature 3"
};

[[noreturn]] void fail(const FeatureContext& context, const std::string& message) {
  throw FileError(context.path.string() + ": " + context.where + ": " + message);
}

Vec2 to_local(const FeatureContext& context, double x, double y) {
  if (context.to_wgs84 && !context.to_wgs84->Transform(1, &x, &y)) {
    fail(context, "cannot transform (" + format_exact(x) + ", " + format_exact(y) + ") to WGS84" +
                      gdal_reason());
  }
  if (!std::isfinite(x) || !std::isfinite(y) || std::abs(y) > 90.0 || std::abs(x) > 540.0) {
    fail(context, "coordinate (" + format_exact(x) + ", " + format_exact(y) +
                      ") is not a longitude/latitude; does the file declare its CRS?");
  }
  // Same height as the reference, so the horizontal position is that of the tangent plane.
  const Vec3 ned = context.frame.to_ned({y, x, context.frame.reference().alt_m});
  return {ned.x(), ned.y()};
}

std::vector<Vec2> read_ring(const FeatureContext& context, const OGRLinearRing& ring) {
  std::vector<Vec2> points;
  points.reserve(static_cast<std::size_t>(ring.getNumPoints()));
  for (int i = 0; i < ring.getNumPoints(); ++i) {
    points.push_back(to_local(context, ring.getX(i), ring.getY(i)));
  }
  // OGR rings repeat the first point at the end; the edge loop closes rings itself.
  if (points.size() > 1 && points.front() == points.back())
    points.pop_back();
  if (points.size() < 3) {
    fail(context, "ring with " + std::to_string(points.size()) + " distinct points (need 3)");
  }
  return points;
}

LocalPolygon read_polygon(const FeatureContext& context, const OGRPolygon& polygon, double value) {
  if (polygon.IsEmpty() || !polygon.getExteriorRing())
    fail(context, "empty polygon");
  LocalPolygon local;
  local.value = value;
  local.rings.push_back(read_ring(context, *polygon.getExteriorRing()));
  for (int i = 0; i < polygon.getNumInteriorRings(); ++i) {
    local.rings.push_back(read_ring(context, *polygon.getInteriorRing(i)));
  }
  return local;
}

double feature_value(const FeatureContext& context, const OGRFeature& feature, int field,
                     const std::string& name) {
  if (!feature.IsFieldSetAndNotNull(field))
    fail(context, "no value for field '" + name + "'");
  const OGRFieldType type = feature.GetFieldDefnRef(field)->GetType();
  double value = 0.0;
  if (type == OFTInteger || type == OFTInteger64 || type == OFTReal) {
    value = feature.GetFieldAsDouble(field);
  } else if (type == OFTString) {
    const std::string text = feature.GetFieldAsString(field);
    const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
    if (text.empty() || result.ec != std::errc{} || result.ptr != text.data() + text.size()) {
      fail(context, "field '" + name + "' = '" + text + "' is not a number");
    }
  } else {
    fail(context, "field '" + name + "' is not numeric");
  }
  if (!std::isfinite(value)) {
    fail(context, "field '" + name + "' = " + format_exact(value) + " is not finite");
  }
  return value;
}

void read_feature(const FeatureContext& context, const OGRFeature& feature, double value,
                  std::vector<LocalPolygon>& out) {
  const OGRGeometry* geometry = feature.GetGeometryRef();
  if (!geometry)
    fail(context, "feature has no geometry");
  const OGRwkbGeometryType type = wkbFlatten(geometry->getGeometryType());
  if (type == wkbPolygon) {
    out.push_back(read_polygon(context, *geometry->toPolygon(), value));
  } else if (type == wkbMultiPolygon) {
    for (const OGRPolygon* part : *geometry->toMultiPolygon()) {
      out.push_back(read_polygon(context, *part, value));
    }
  } else {
    fail(context, std::string("geometry type ") + OGRGeometryTypeToName(type) +
                      " is not supported (only Polygon and MultiPolygon)");
  }
}

void read_layer(const Path& path, const GeoFrame& frame, OGRLayer& layer,
                const OGRSpatialReference& wgs84, const std::optional<std::string>& value_field,
                std::vector<LocalPolygon>& out) {
  const std::string layer_name = std::string("layer '") + layer.GetName() + "'";
  std::unique_ptr<OGRCoordinateTransformation, TransformDeleter> transform;
  if (const OGRSpatialReference* srs = layer.GetSpatialRef(); srs && !srs->IsSame(&wgs84)) {
    // The layer's own axis mapping says how its x/y map to the CRS axes; the target uses
    // traditional GIS order so that x is longitude and y latitude.
    transform.reset(OGRCreateCoordinateTransformation(srs, &wgs84));
    if (!transform) {
      throw FileError(path.string() + ": " + layer_name + ": cannot transform its CRS to WGS84" +
                      gdal_reason());
    }
  }
  int field = -1;
  if (value_field) {
    field = layer.GetLayerDefn()->GetFieldIndex(value_field->c_str());
    if (field < 0) {
      throw FileError(path.string() + ": " + layer_name + " has no field '" + *value_field + "'");
    }
  }
  const int name_field = layer.GetLayerDefn()->GetFieldIndex("name");
  layer.ResetReading();
  std::size_t index = 0;
  for (OGRFeatureUniquePtr feature(layer.GetNextFeature()); feature;
       feature.reset(layer.GetNextFeature()), ++index) {
    const FeatureContext context{path, frame, transform.get(),
                                 layer_name + ", feature " + std::to_string(index)};
    const double value = field >= 0 ? feature_value(context, *feature, field, *value_field) : 0.0;
    const std::size_t first = out.size();
    read_feature(context, *feature, value, out);
    if (name_field >= 0 && feature->IsFieldSetAndNotNull(name_field)) {
      for (std::size_t i = first; i < out.size(); ++i)
        out[i].name = feature->GetFieldAsString(name_field);
    }
  }
}

// ---------------------------------------------------------------- geometry

struct Box {
  double n_lo = 0.0;
  double n_hi = 0.0;
  double e_lo = 0.0;
  double e_hi = 0.0;
};

// Row band and column strip edges, written once so every caller gets bitwise the same edges.
double row_top(const GridGeometry& g, std::size_t row) {
  return g.north_m - g.cell_m * static_cast<double>(row);
}
double col_left(const GridGeometry& g, std::size_t col) {
  return g.west_m + g.cell_m * static_cast<double>(col);
}

// East extent [lo, hi] of the part of segment a-b whose northing lies in the closed band
// [n_lo, n_hi]; nullopt when the segment misses the band. The segment is monotone in
// northing, so clamping each endpoint's northing into the band gives where it enters and
// leaves; endpoints already inside keep their exact coordinates.
std::optional<std::pair<double, double>> band_extent(const Vec2& a, const Vec2& b, double n_lo,
                                                     double n_hi) {
  if (std::max(a.x(), b.x()) < n_lo || std::min(a.x(), b.x()) > n_hi)
    return std::nullopt;
  if (a.x() == b.x())
    return std::minmax(a.y(), b.y());
  // Interpolating with t in [0, 1] cannot overflow, unlike a slope of a near-horizontal edge.
  const auto east_at = [&](const Vec2& end, double n) {
    return n == end.x() ? end.y() : a.y() + (n - a.x()) / (b.x() - a.x()) * (b.y() - a.y());
  };
  const double e0 = east_at(a, std::clamp(a.x(), n_lo, n_hi));
  const double e1 = east_at(b, std::clamp(b.x(), n_lo, n_hi));
  return std::minmax(e0, e1);
}

// Easting where edge a-b crosses the line of northing n, when it does (half-open rule so a
// vertex on the line counts once).
std::optional<double> crossing_east(const Vec2& a, const Vec2& b, double n) {
  if ((a.x() > n) == (b.x() > n))
    return std::nullopt;
  return a.y() + (n - a.x()) / (b.x() - a.x()) * (b.y() - a.y());
}

template <typename EdgeFn>
void for_each_edge(const LocalPolygon& polygon, EdgeFn&& fn) {
  for (std::size_t r = 0; r < polygon.rings.size(); ++r) {
    const auto& ring = polygon.rings[r];
    for (std::size_t i = 0; i < ring.size(); ++i)
      fn(r, ring[i], ring[(i + 1) % ring.size()]);
  }
}

// Even-odd rule for one ring, with a ray towards increasing easting.
bool inside_ring(const std::vector<Vec2>& ring, const Vec2& p) {
  bool inside = false;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const auto e = crossing_east(ring[i], ring[(i + 1) % ring.size()], p.x());
    if (e && *e > p.y())
      inside = !inside;
  }
  return inside;
}

void validate_polygon(const LocalPolygon& polygon, std::size_t index) {
  for (const auto& ring : polygon.rings) {
    if (ring.size() < 3) {
      throw InputError("polygon " + std::to_string(index) + ": ring with " +
                       std::to_string(ring.size()) + " points (need 3)");
    }
    for (const Vec2& p : ring) {
      if (!p.allFinite()) {
        throw InputError("polygon " + std::to_string(index) + ": vertex (" + format_exact(p.x()) +
                         ", " + format_exact(p.y()) + ") is not finite");
      }
    }
  }
  if (!std::isfinite(polygon.value)) {
    throw InputError("polygon " + std::to_string(index) + ": value " + format_exact(polygon.value) +
                     " is not finite");
  }
}

// Index range [first, last] from fractional positions, widened by one against rounding and
// clipped to [0, count - 1]; the exact edge tests decide within it.
std::pair<std::size_t, std::size_t> index_range(double lo, double hi, std::size_t count) {
  const double top = static_cast<double>(count - 1);
  const double first = std::clamp(std::floor(lo) - 1.0, 0.0, top);
  const double last = std::clamp(std::floor(hi) + 1.0, 0.0, top);
  return {static_cast<std::size_t>(first), static_cast<std::size_t>(last)};
}

struct CellRange {
  std::size_t r0 = 0, r1 = 0, c0 = 0, c1 = 0;
};

// The rows and columns the polygon's bounding box can touch; nullopt when it misses the grid.
std::optional<CellRange> candidate_cells(const LocalPolygon& polygon, const GridGeometry& g) {
  if (polygon.rings.empty())
    return std::nullopt;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double n_min = kInf, n_max = -kInf, e_min = kInf, e_max = -kInf;
  for_each_edge(polygon, [&](std::size_t, const Vec2& a, const Vec2&) {
    n_min = std::min(n_min, a.x());
    n_max = std::max(n_max, a.x());
    e_min = std::min(e_min, a.y());
    e_max = std::max(e_max, a.y());
  });
  if (n_max < g.south_m() || n_min > g.north_m || e_max < g.west_m || e_min > g.east_m()) {
    return std::nullopt;
  }
  const auto [r0, r1] =
      index_range((g.north_m - n_max) / g.cell_m, (g.north_m - n_min) / g.cell_m, g.rows);
  const auto [c0, c1] =
      index_range((e_min - g.west_m) / g.cell_m, (e_max - g.west_m) / g.cell_m, g.cols);
  return CellRange{r0, r1, c0, c1};
}

// One row of for_each_touched_cell: cells an edge meets are marked, every other cell lies
// wholly inside one face and is decided by its centre against the sorted edge crossings of the
// row's centre line (the same crossings inside_ring counts).
class RowScanner {
 public:
  RowScanner(const LocalPolygon& polygon, const GridGeometry& g, const CellRange& range)
      : polygon_(polygon),
        g_(g),
        range_(range),
        on_boundary_(range.c1 - range.c0 + 1),
        crossings_(polygon.rings.size()),
        passed_(polygon.rings.size()) {}

  template <typename CellFn>
  void scan(std::size_t row, CellFn&& fn) {
    collect(row);
    std::fill(passed_.begin(), passed_.end(), 0);
    for (std::size_t col = range_.c0; col <= range_.c1; ++col) {
      const double e_center = g_.cell_center({row, col}).y();
      bool inside = true;
      for (std::size_t ring = 0; ring < crossings_.size(); ++ring) {
        const auto& list = crossings_[ring];
        while (passed_[ring] < list.size() && list[passed_[ring]] <= e_center)
          ++passed_[ring];
        const bool odd = (list.size() - passed_[ring]) % 2 == 1;  // crossings east of centre
        inside = inside && (ring == 0 ? odd : !odd);
      }
      if (on_boundary_[col - range_.c0] || inside)
        fn(row, col);
    }
  }

 private:
  void collect(std::size_t row) {
    const double n_hi = row_top(g_, row);
    const double n_lo = row_top(g_, row + 1);
    const double n_center = g_.cell_center({row, 0}).x();
    std::fill(on_boundary_.begin(), on_boundary_.end(), 0);
    for (auto& list : crossings_)
      list.clear();
    for_each_edge(polygon_, [&](std::size_t ring, const Vec2& a, const Vec2& b) {
      if (const auto e = crossing_east(a, b, n_center))
        crossings_[ring].push_back(*e);
      const auto extent = band_extent(a, b, n_lo, n_hi);
      if (!extent)
        return;
      const auto [lo, hi] = index_range((extent->first - g_.west_m) / g_.cell_m,
                                        (extent->second - g_.west_m) / g_.cell_m, g_.cols);
      for (std::size_t col = std::max(lo, range_.c0); col <= std::min(hi, range_.c1); ++col) {
        if (extent->first <= col_left(g_, col + 1) && extent->second >= col_left(g_, col)) {
          on_boundary_[col - range_.c0] = 1;
        }
      }
    });
    for (auto& list : crossings_)
      std::sort(list.begin(), list.end());
  }

  const LocalPolygon& polygon_;
  const GridGeometry& g_;
  CellRange range_;
  std::vector<char> on_boundary_;
  std::vector<std::vector<double>> crossings_;
  std::vector<std::size_t> passed_;
};

// Calls fn(row, col) once for every cell the polygon touches (the same test as
// polygon_touches_cell), visiting only the rows and columns of its bounding box.
template <typename CellFn>
void for_each_touched_cell(const LocalPolygon& polygon, const GridGeometry& g, CellFn&& fn) {
  const auto range = candidate_cells(polygon, g);
  if (!range)
    return;
  RowScanner scanner(polygon, g, *range);
  for (std::size_t row = range->r0; row <= range->r1; ++row)
    scanner.scan(row, fn);
}

}  // namespace

std::vector<LocalPolygon> read_polygons(const std::filesystem::path& path, const GeoFrame& frame,
                                        const std::optional<std::string>& value_field) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw FileError(path.string() + ": file not found");
  register_gdal_drivers();
  CPLErrorHandlerPusher quiet(CPLQuietErrorHandler);
  CPLErrorReset();
  // Verbose errors make GDAL say why a file was not recognised.
  constexpr unsigned kOpenFlags = GDAL_OF_VECTOR | GDAL_OF_READONLY | GDAL_OF_VERBOSE_ERROR;
  std::unique_ptr<GDALDataset, DatasetCloser> dataset(
      GDALDataset::FromHandle(GDALOpenEx(path.c_str(), kOpenFlags, nullptr, nullptr, nullptr)));
  if (!dataset) {
    throw FileError(path.string() + ": cannot open as a vector file" + gdal_reason());
  }
  OGRSpatialReference wgs84;
  wgs84.SetWellKnownGeogCS("WGS84");
  wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  std::vector<LocalPolygon> polygons;
  for (int i = 0; i < dataset->GetLayerCount(); ++i) {
    read_layer(path, frame, *dataset->GetLayer(i), wgs84, value_field, polygons);
  }
  return polygons;
}

bool polygon_touches_cell(const LocalPolygon& polygon, const GridGeometry& geometry,
                          CellIndex cell) {
  geometry.validate();
  if (cell.row >= geometry.rows || cell.col >= geometry.cols) {
    throw InputError("polygon_touches_cell: cell (row " + std::to_string(cell.row) + ", col " +
                     std::to_string(cell.col) + ") is outside the grid of " + geometry.describe());
  }
  validate_polygon(polygon, 0);
  if (polygon.rings.empty())
    return false;
  const Box box{row_top(geometry, cell.row + 1), row_top(geometry, cell.row),
                col_left(geometry, cell.col), col_left(geometry, cell.col + 1)};
  bool touches = false;
  for_each_edge(polygon, [&](std::size_t, const Vec2& a, const Vec2& b) {
    const auto extent = band_extent(a, b, box.n_lo, box.n_hi);
    touches = touches || (extent && extent->first <= box.e_hi && extent->second >= box.e_lo);
  });
  if (touches)
    return true;
  // No edge meets the cell, so the whole cell is in one face: test its centre.
  const Vec2 center = geometry.cell_center(cell);
  if (!inside_ring(polygon.rings.front(), center))
    return false;
  return std::none_of(polygon.rings.begin() + 1, polygon.rings.end(),
                      [&](const auto& hole) { return inside_ring(hole, center); });
}

Grid<double> rasterize_mask(const std::vector<LocalPolygon>& polygons,
                            const GridGeometry& geometry) {
  Grid<double> mask(geometry, 0.0);
  for (std::size_t i = 0; i < polygons.size(); ++i) {
    validate_polygon(polygons[i], i);
    for_each_touched_cell(polygons[i], geometry,
                          [&](std::size_t row, std::size_t col) { mask(row, col) = 1.0; });
  }
  return mask;
}

Grid<double> rasterize_max_value(const std::vector<LocalPolygon>& polygons,
                                 const GridGeometry& geometry) {
  Grid<double> result(geometry, 0.0);
  Grid<char> touched(geometry, 0);
  for (std::size_t i = 0; i < polygons.size(); ++i) {
    validate_polygon(polygons[i], i);
    for_each_touched_cell(polygons[i], geometry, [&](std::size_t row, std::size_t col) {
      const double value = polygons[i].value;
      result(row, col) = touched(row, col) ? std::max(result(row, col), value) : value;
      touched(row, col) = 1;
    });
  }
  return result;
}

}  // namespace riskplan
