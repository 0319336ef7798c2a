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
#include <vector>

#include "riskplan/core/format.hpp"

namespace riskplan {

namespace {

using Path = std::filesystem::path;

// ---------------------------------------------------------------- reading (GDAL/OGR)

void register_gdal_drivers() {
  static std::once_flag once;
  std::call_once(once, [] { GDALAllRegister(); });
}

// The failures GDAL reports while a handler of this kind is pushed (it may report one and carry
// on, as for a GeoJSON `crs` it cannot read, which it then takes as WGS84).
struct FailureLog {
  std::vector<std::string> messages;
};

void CPL_STDCALL log_failures(CPLErr level, CPLErrorNum, const char* message) {
  if (level >= CE_Failure && message)
    static_cast<FailureLog*>(CPLGetErrorHandlerUserData())->messages.emplace_back(message);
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

// What a feature's coordinates need to become local (north, east): the transformation to WGS84
// longitude/latitude (null: already), an optional clipping window, then the local frame.
struct FeatureContext {
  const Path& path;
  const GeoFrame& frame;
  OGRCoordinateTransformation* to_wgs84 = nullptr;  // null: already WGS84 lon/lat
  const OGRPolygon* window = nullptr;               // null: no clipping
  double segment_deg = 0.0;                         // edge split length with a window
  std::string where;                                // "layer 'x', feature 3"
};

[[noreturn]] void fail(const FeatureContext& context, const std::string& message) {
  throw FileError(context.path.string() + ": " + context.where + ": " + message);
}

// Longitude/latitude (already in WGS84) to local (north, east).
Vec2 to_local(const FeatureContext& context, double lon, double lat) {
  // Same height as the reference, so the horizontal position is that of the frame.
  const Vec3 ned = context.frame.to_ned({lat, lon, context.frame.reference().alt_m});
  return {ned.x(), ned.y()};
}

// Refuses a WGS84 coordinate out of range: most often local metres in a file read as degrees.
void check_range(const FeatureContext& context, const OGRLinearRing& ring) {
  for (int i = 0; i < ring.getNumPoints(); ++i) {
    const double lon = ring.getX(i), lat = ring.getY(i);
    if (!std::isfinite(lon) || !std::isfinite(lat) || std::abs(lat) > 90.0 || lon < -180.0 ||
        lon > 360.0) {
      fail(context, "coordinate (" + format_exact(lon) + ", " + format_exact(lat) +
                        ") is not a longitude/latitude (latitude in [-90, 90], longitude in "
                        "[-180, 360]); are these metres, and does the file declare its CRS?");
    }
  }
}

void check_range(const FeatureContext& context, const OGRPolygon& polygon) {
  if (const OGRLinearRing* outer = polygon.getExteriorRing())
    check_range(context, *outer);
  for (int i = 0; i < polygon.getNumInteriorRings(); ++i)
    check_range(context, *polygon.getInteriorRing(i));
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
  local.feature = context.where;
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

// The polygons of a (clipped) geometry: a polygon, the parts of a multipolygon, the polygons of
// a collection (clipping may add the lines and points where a polygon touches the window).
void collect_polygons(const OGRGeometry& geometry, std::vector<const OGRPolygon*>& out) {
  const OGRwkbGeometryType type = wkbFlatten(geometry.getGeometryType());
  if (type == wkbPolygon && !geometry.IsEmpty()) {
    out.push_back(geometry.toPolygon());
  } else if (type == wkbMultiPolygon || type == wkbGeometryCollection) {
    for (const OGRGeometry* part : *geometry.toGeometryCollection())
      collect_polygons(*part, out);
  }
}

using GeometryPtr = std::unique_ptr<OGRGeometry>;

// The feature's geometry in WGS84 lon/lat, range-checked, clipped to the window and split.
GeometryPtr wgs84_geometry(const FeatureContext& context, const OGRGeometry& geometry) {
  GeometryPtr wgs84(geometry.clone());
  if (context.to_wgs84 && wgs84->transform(context.to_wgs84) != OGRERR_NONE)
    fail(context, "cannot transform the geometry to WGS84" + gdal_reason());
  std::vector<const OGRPolygon*> parts;
  collect_polygons(*wgs84, parts);
  for (const OGRPolygon* part : parts)
    check_range(context, *part);
  if (!context.window)
    return wgs84;
  GeometryPtr clipped(wgs84->Intersection(context.window));
  if (!clipped)
    fail(context, "cannot clip the polygon to the map" + gdal_reason());
  clipped->segmentize(context.segment_deg);
  return clipped;
}

void read_feature(const FeatureContext& context, const OGRFeature& feature, double value,
                  std::vector<LocalPolygon>& out) {
  const OGRGeometry* geometry = feature.GetGeometryRef();
  if (!geometry)
    fail(context, "feature has no geometry");
  const OGRwkbGeometryType type = wkbFlatten(geometry->getGeometryType());
  if (type != wkbPolygon && type != wkbMultiPolygon) {
    fail(context, std::string("geometry type ") + OGRGeometryTypeToName(type) +
                      " is not supported (only Polygon and MultiPolygon)");
  }
  const GeometryPtr wgs84 = wgs84_geometry(context, *geometry);
  std::vector<const OGRPolygon*> parts;
  collect_polygons(*wgs84, parts);
  if (parts.empty() && context.window) {
    out.push_back(LocalPolygon{{}, value, "", context.where});  // outside the map's window
    return;
  }
  for (const OGRPolygon* part : parts)
    out.push_back(read_polygon(context, *part, value));
}

// The CRS of a layer that declares none: WGS84 for the formats that define it as their default
// (GeoJSON, RFC 7946; KML), else an error.
void require_default_crs(const Path& path, GDALDataset& dataset, const std::string& layer_name) {
  const std::string driver = dataset.GetDriverName();
  if (driver == "GeoJSON" || driver == "GeoJSONSeq" || driver == "KML" || driver == "LIBKML")
    return;
  throw FileError(path.string() + ": " + layer_name + " declares no CRS (" + driver +
                  " has no default; a shapefile needs its .prj)");
}

// Longitude/latitude window around the map: its corners and edge points in WGS84, plus 10 % of
// the span (and 0.001 deg) on every side, so polygons are clipped well outside the map.
std::unique_ptr<OGRPolygon> map_window(const GeoFrame& frame, const GridGeometry& g,
                                       double& segment_deg) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double lon_lo = kInf, lon_hi = -kInf, lat_lo = kInf, lat_hi = -kInf;
  constexpr int kSteps = 16;
  for (int i = 0; i <= kSteps; ++i) {
    for (int j = 0; j <= kSteps; ++j) {
      if (i != 0 && i != kSteps && j != 0 && j != kSteps)
        continue;  // the boundary is enough
      const double north = g.south_m() + (g.north_m - g.south_m()) * i / kSteps;
      const double east = g.west_m + (g.east_m() - g.west_m) * j / kSteps;
      const GeoPoint p = frame.to_geo({north, east, 0.0});
      lon_lo = std::min(lon_lo, p.lon_deg);
      lon_hi = std::max(lon_hi, p.lon_deg);
      lat_lo = std::min(lat_lo, p.lat_deg);
      lat_hi = std::max(lat_hi, p.lat_deg);
    }
  }
  const double lon_pad = 0.1 * (lon_hi - lon_lo) + 1e-3, lat_pad = 0.1 * (lat_hi - lat_lo) + 1e-3;
  lon_lo = std::max(lon_lo - lon_pad, -180.0);
  lon_hi = std::min(lon_hi + lon_pad, 360.0);
  lat_lo = std::max(lat_lo - lat_pad, -90.0);
  lat_hi = std::min(lat_hi + lat_pad, 90.0);
  // A degree of latitude is at least 110.5 km: one cell's length in degrees, at most.
  segment_deg = g.cell_m / 111e3;
  auto ring = std::make_unique<OGRLinearRing>();
  ring->addPoint(lon_lo, lat_lo);
  ring->addPoint(lon_hi, lat_lo);
  ring->addPoint(lon_hi, lat_hi);
  ring->addPoint(lon_lo, lat_hi);
  ring->closeRings();
  auto window = std::make_unique<OGRPolygon>();
  window->addRingDirectly(ring.release());
  return window;
}

struct ReadSettings {
  const OGRSpatialReference& wgs84;
  const std::optional<std::string>& value_field;
  const OGRPolygon* window = nullptr;
  double segment_deg = 0.0;
};

void read_layer(const Path& path, const GeoFrame& frame, GDALDataset& dataset, OGRLayer& layer,
                const ReadSettings& settings, std::vector<LocalPolygon>& out) {
  const std::string layer_name = std::string("layer '") + layer.GetName() + "'";
  std::unique_ptr<OGRCoordinateTransformation, TransformDeleter> transform;
  const OGRSpatialReference* srs = layer.GetSpatialRef();
  if (!srs)
    require_default_crs(path, dataset, layer_name);
  if (srs && !srs->IsSame(&settings.wgs84)) {
    // The layer's own axis mapping says how its x/y map to the CRS axes; the target uses
    // traditional GIS order so that x is longitude and y latitude.
    transform.reset(OGRCreateCoordinateTransformation(srs, &settings.wgs84));
    if (!transform) {
      throw FileError(path.string() + ": " + layer_name + ": cannot transform its CRS to WGS84" +
                      gdal_reason());
    }
  }
  int field = -1;
  if (settings.value_field) {
    field = layer.GetLayerDefn()->GetFieldIndex(settings.value_field->c_str());
    if (field < 0) {
      throw FileError(path.string() + ": " + layer_name + " has no field '" +
                      *settings.value_field + "'");
    }
  }
  const int name_field = layer.GetLayerDefn()->GetFieldIndex("name");
  layer.ResetReading();
  std::size_t index = 0;
  for (OGRFeatureUniquePtr feature(layer.GetNextFeature()); feature;
       feature.reset(layer.GetNextFeature()), ++index) {
    const FeatureContext context{path,
                                 frame,
                                 transform.get(),
                                 settings.window,
                                 settings.segment_deg,
                                 layer_name + ", feature " + std::to_string(index)};
    const double value =
        field >= 0 ? feature_value(context, *feature, field, *settings.value_field) : 0.0;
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

// Calls fn(row, col) once for every cell of `cells` the polygon touches (the same test as
// polygon_touches_cell), visiting only the rows and columns of its bounding box. Each cell is
// decided on the lattice of `g` whatever `cells` is, so a window's cells match the whole map's.
template <typename CellFn>
void for_each_touched_cell(const LocalPolygon& polygon, const GridGeometry& g,
                           const CellRange& cells, CellFn&& fn) {
  auto range = candidate_cells(polygon, g);
  if (!range)
    return;
  range->r0 = std::max(range->r0, cells.r0);
  range->r1 = std::min(range->r1, cells.r1);
  range->c0 = std::max(range->c0, cells.c0);
  range->c1 = std::min(range->c1, cells.c1);
  if (range->r0 > range->r1 || range->c0 > range->c1)
    return;
  RowScanner scanner(polygon, g, *range);
  for (std::size_t row = range->r0; row <= range->r1; ++row)
    scanner.scan(row, fn);
}

// The window as a cell range (of a grid window_geometry has checked it lies inside).
CellRange window_cells(const RasterWindow& w) {
  return {w.row, w.row + w.rows - 1, w.col, w.col + w.cols - 1};
}

// rasterize_mask over the cells of `w` of the grid `g`, on the window's grid.
Grid<double> mask_over(const std::vector<LocalPolygon>& polygons, const GridGeometry& g,
                       const RasterWindow& w, const GridGeometry& out_g) {
  Grid<double> mask(out_g, 0.0);
  for (std::size_t i = 0; i < polygons.size(); ++i) {
    validate_polygon(polygons[i], i);
    for_each_touched_cell(polygons[i], g, window_cells(w), [&](std::size_t row, std::size_t col) {
      mask(row - w.row, col - w.col) = 1.0;
    });
  }
  return mask;
}

// rasterize_max_value over the cells of `w` of the grid `g`, on the window's grid.
Grid<double> max_value_over(const std::vector<LocalPolygon>& polygons, const GridGeometry& g,
                            const RasterWindow& w, const GridGeometry& out_g) {
  Grid<double> result(out_g, 0.0);
  Grid<char> touched(out_g, 0);
  for (std::size_t i = 0; i < polygons.size(); ++i) {
    validate_polygon(polygons[i], i);
    for_each_touched_cell(polygons[i], g, window_cells(w), [&](std::size_t row, std::size_t col) {
      const std::size_t r = row - w.row, c = col - w.col;
      const double value = polygons[i].value;
      result(r, c) = touched(r, c) ? std::max(result(r, c), value) : value;
      touched(r, c) = 1;
    });
  }
  return result;
}

}  // namespace

std::vector<LocalPolygon> read_polygons(const std::filesystem::path& path, const GeoFrame& frame,
                                        const std::optional<std::string>& value_field,
                                        const std::optional<GridGeometry>& map) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw FileError(path.string() + ": file not found");
  if (map)
    map->validate();
  register_gdal_drivers();
  CPLErrorHandlerPusher quiet(CPLQuietErrorHandler);
  CPLErrorReset();
  // Verbose errors make GDAL say why a file was not recognised.
  constexpr unsigned kOpenFlags = GDAL_OF_VECTOR | GDAL_OF_READONLY | GDAL_OF_VERBOSE_ERROR;
  FailureLog failures;
  CPLPushErrorHandlerEx(log_failures, &failures);
  std::unique_ptr<GDALDataset, DatasetCloser> dataset(
      GDALDataset::FromHandle(GDALOpenEx(path.c_str(), kOpenFlags, nullptr, nullptr, nullptr)));
  for (int i = 0; dataset && i < dataset->GetLayerCount(); ++i)
    dataset->GetLayer(i)->GetSpatialRef();  // some drivers read the CRS only when asked
  CPLPopErrorHandler();
  if (!dataset) {
    throw FileError(path.string() + ": cannot open as a vector file" + gdal_reason());
  }
  // GDAL opens a GeoJSON whose `crs` it cannot read as WGS84 after reporting an error: refuse.
  if (!failures.messages.empty()) {
    throw FileError(path.string() + ": GDAL could not read all of it, e.g. an unknown CRS (GDAL: " +
                    failures.messages.front() + ")");
  }
  OGRSpatialReference wgs84;
  wgs84.SetWellKnownGeogCS("WGS84");
  wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  double segment_deg = 0.0;
  const auto window = map ? map_window(frame, *map, segment_deg) : nullptr;
  const ReadSettings settings{wgs84, value_field, window.get(), segment_deg};
  std::vector<LocalPolygon> polygons;
  for (int i = 0; i < dataset->GetLayerCount(); ++i) {
    read_layer(path, frame, *dataset, *dataset->GetLayer(i), settings, polygons);
  }
  return polygons;
}

std::size_t touched_cell_count(const LocalPolygon& polygon, const GridGeometry& geometry) {
  geometry.validate();
  validate_polygon(polygon, 0);
  std::size_t count = 0;
  for_each_touched_cell(polygon, geometry, window_cells(whole_window(geometry)),
                        [&](std::size_t, std::size_t) { ++count; });
  return count;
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
  return mask_over(polygons, geometry, whole_window(geometry), geometry);
}

Grid<double> rasterize_max_value(const std::vector<LocalPolygon>& polygons,
                                 const GridGeometry& geometry) {
  return max_value_over(polygons, geometry, whole_window(geometry), geometry);
}

Grid<double> rasterize_mask(const std::vector<LocalPolygon>& polygons, const GridGeometry& geometry,
                            const RasterWindow& window) {
  const GridGeometry out = window_geometry(geometry, window, "the rasterised grid");
  return mask_over(polygons, geometry, window, out);
}

Grid<double> rasterize_max_value(const std::vector<LocalPolygon>& polygons,
                                 const GridGeometry& geometry, const RasterWindow& window) {
  const GridGeometry out = window_geometry(geometry, window, "the rasterised grid");
  return max_value_over(polygons, geometry, window, out);
}

}  // namespace riskplan
