#include "riskplan/core/raster_io.hpp"

#include <gdal_alg.h>
#include <gdal_priv.h>
#include <gdalwarper.h>
#include <ogr_spatialref.h>

#include <GeographicLib/Ellipsoid.hpp>
#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/PolygonArea.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "riskplan/core/file_io.hpp"
#include "riskplan/core/format.hpp"

namespace riskplan {

namespace {

using Path = std::filesystem::path;

[[noreturn]] void fail(const Path& path, const std::string& message) {
  throw FileError(path.string() + ": " + message);
}

[[noreturn]] void fail_at(const Path& path, std::size_t line, const std::string& message) {
  throw FileError(path.string() + ":" + std::to_string(line) + ": " + message);
}

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

std::string_view trim(std::string_view text) {
  const auto is_space = [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; };
  while (!text.empty() && is_space(text.front()))
    text.remove_prefix(1);
  while (!text.empty() && is_space(text.back()))
    text.remove_suffix(1);
  return text;
}

// Parses a whole token as a double (locale independent); "nan" and "inf" are accepted here and
// judged by the caller.
std::optional<double> parse_double(std::string_view token) {
  token = trim(token);
  if (!token.empty() && token.front() == '+')
    token.remove_prefix(1);
  double value = 0.0;
  const auto result = std::from_chars(token.data(), token.data() + token.size(), value);
  if (token.empty() || result.ec != std::errc{} || result.ptr != token.data() + token.size()) {
    return std::nullopt;
  }
  return value;
}

// Throws unless the path names an existing regular file.
void require_readable_file(const Path& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status))
    fail(path, "file not found");
  if (!std::filesystem::is_regular_file(status))
    fail(path, "not a regular file");
}

std::vector<std::string> read_lines(const Path& path) {
  require_readable_file(path);
  std::ifstream in(path, std::ios::binary);
  if (!in)
    fail(path, "cannot open file for reading");
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r')
      line.pop_back();
    lines.push_back(std::move(line));
  }
  if (in.bad())
    fail(path, "read error");
  return lines;
}

void write_file(const Path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out)
    fail(path, "cannot open file for writing");
  out << text;
  out.close();
  if (!out)
    fail(path, "write error");
}

// The value a raster cell gets: NaN or the NODATA value become the fill, or an error naming
// where the cell is (`where` is "row r, col c" or "line n").
// A file's NODATA marker (a plain pair: std::optional here trips GCC 12's -Wmaybe-uninitialized).
struct Nodata {
  bool present = false;
  double value = 0.0;
};

// `where()` names the cell for a message; it is called only on an error, since formatting a name
// for every cell of a large raster costs more than reading it.
template <class Where>
double resolve_cell(const Path& path, double value, Nodata nodata, const RasterReadOptions& options,
                    const Where& where) {
  const bool missing = std::isnan(value) || (nodata.present && value == nodata.value);
  if (missing) {
    if (options.nodata_fill)
      return *options.nodata_fill;
    fail(path, "NODATA value " + format_exact(value) + " at " + where() +
                   " (give a nodata fill to replace NODATA cells)");
  }
  if (!std::isfinite(value))
    fail(path, "value " + format_exact(value) + " at " + where());
  return value;
}

std::string cell_name(std::size_t row, std::size_t col) {
  return "row " + std::to_string(row) + ", col " + std::to_string(col);
}

void require_finite_values(const Path& path, const Grid<double>& grid) {
  try {
    grid.geometry().validate();
  } catch (const InputError& e) {
    fail(path, std::string("cannot write grid: ") + e.what());
  }
  for (std::size_t r = 0; r < grid.rows(); ++r) {
    for (std::size_t c = 0; c < grid.cols(); ++c) {
      if (!std::isfinite(grid(r, c))) {
        fail(path, "cannot write non-finite value " + format_exact(grid(r, c)) + " at " +
                       cell_name(r, c));
      }
    }
  }
}

// ---------------------------------------------------------------- GeoTIFF (GDAL)

void register_gdal_drivers() {
  static std::once_flag once;
  std::call_once(once, [] { GDALAllRegister(); });
}

// The last GDAL error message, for appending to ours.
std::string gdal_reason() {
  const char* message = CPLGetLastErrorMsg();
  return (message && *message) ? std::string(" (GDAL: ") + message + ")" : std::string();
}

struct DatasetCloser {
  void operator()(GDALDataset* dataset) const { GDALClose(GDALDataset::ToHandle(dataset)); }
};
using DatasetPtr = std::unique_ptr<GDALDataset, DatasetCloser>;

GridGeometry geometry_from_transform(const Path& path, const std::array<double, 6>& gt, int x_size,
                                     int y_size) {
  if (gt[2] != 0.0 || gt[4] != 0.0) {
    fail(path, "rotated geotransform (terms " + format_exact(gt[2]) + ", " + format_exact(gt[4]) +
                   "); reproject to a north-up raster first");
  }
  if (!(gt[1] > 0.0) || !(gt[5] < 0.0)) {
    fail(path, "not north-up (pixel size " + format_exact(gt[1]) + " x " + format_exact(gt[5]) +
                   "); expected a positive width and negative height");
  }
  // Rasters from other tools may carry square cells written with a rounding difference.
  if (std::abs(gt[1] + gt[5]) > 1e-9 * gt[1]) {
    fail(path, "non-square cells " + format_exact(gt[1]) + " x " + format_exact(-gt[5]) +
                   " m; resample to square cells first");
  }
  GridGeometry g;
  g.west_m = gt[0];
  g.north_m = gt[3];
  g.cell_m = gt[1];
  g.cols = static_cast<std::size_t>(x_size);
  g.rows = static_cast<std::size_t>(y_size);
  try {
    g.validate();
  } catch (const InputError& e) {
    fail(path, e.what());
  }
  return g;
}

// Refuses, before allocating, a raster whose header asks for more memory than the budget allows
// (`copies` doubles per cell are held at once).
void require_cells(const MemoryBudget& budget, const Path& path, double cols, double rows,
                   double copies = 1.0) {
  budget.require(bytes_for(cols * rows, copies * sizeof(double)), "raster " + path.string(),
                 format_exact(cols) + " x " + format_exact(rows) + " cells");
}

DatasetPtr open_raster(const Path& path);  // defined with the CRS helpers below

// Refuses, before GDAL decodes anything, a file whose blocks (tiles or strips) need more memory
// than the budget. GDAL decodes band 1 a whole block at a time, and a pixel-interleaved file's
// block holds every band: a 10 x 10 raster that declares 24577 samples per pixel in 256 x 256
// tiles asks GDAL for 6.4 GB at once.
void require_block_memory(const MemoryBudget& budget, const Path& path, GDALDataset& dataset) {
  GDALRasterBand* band = dataset.GetRasterBand(1);
  int block_x = 0, block_y = 0;
  band->GetBlockSize(&block_x, &block_y);
  const char* interleave = dataset.GetMetadataItem("INTERLEAVE", "IMAGE_STRUCTURE");
  const bool pixel_interleaved = interleave && std::string_view(interleave) == "PIXEL";
  const double bands = pixel_interleaved ? dataset.GetRasterCount() : 1.0;
  const double sample_bytes = std::max(1, GDALGetDataTypeSizeBytes(band->GetRasterDataType()));
  const double block_cells = static_cast<double>(block_x) * block_y;
  budget.require(bytes_for(block_cells * bands, sample_bytes), "raster " + path.string(),
                 "blocks of " + std::to_string(block_x) + " x " + std::to_string(block_y) +
                     " cells" +
                     (bands > 1.0 ? " x " + format_exact(bands) + " interleaved bands" : ""));
}

Grid<double> read_geotiff(const Path& path, const RasterReadOptions& options,
                          const MemoryBudget& budget) {
  CPLErrorHandlerPusher quiet(CPLQuietErrorHandler);
  DatasetPtr dataset = open_raster(path);
  std::array<double, 6> gt{};
  if (dataset->GetGeoTransform(gt.data()) != CE_None) {
    fail(path, "has no geotransform (georeference)");
  }
  const int x_size = dataset->GetRasterXSize();
  const int y_size = dataset->GetRasterYSize();
  const GridGeometry geometry = geometry_from_transform(path, gt, x_size, y_size);
  require_cells(budget, path, x_size, y_size);
  require_block_memory(budget, path, *dataset);

  GDALRasterBand* band = dataset->GetRasterBand(1);
  int has_nodata = 0;
  const double nodata_value = band->GetNoDataValue(&has_nodata);
  const Nodata nodata{has_nodata != 0, nodata_value};
  std::vector<double> values(geometry.size());
  if (band->RasterIO(GF_Read, 0, 0, x_size, y_size, values.data(), x_size, y_size, GDT_Float64, 0,
                     0, nullptr) != CE_None) {
    fail(path, "cannot read band 1" + gdal_reason());
  }
  for (std::size_t i = 0; i < values.size(); ++i) {
    values[i] = resolve_cell(path, values[i], nodata, options,
                             [&] { return cell_name(i / geometry.cols, i % geometry.cols); });
  }
  return Grid<double>(geometry, std::move(values));
}

void write_geotiff(const Path& path, const Grid<double>& grid) {
  require_finite_values(path, grid);
  const GridGeometry& g = grid.geometry();
  constexpr auto kMaxSide = static_cast<std::size_t>(std::numeric_limits<int>::max());
  if (g.rows > kMaxSide || g.cols > kMaxSide)
    fail(path, "grid too large for GeoTIFF");
  register_gdal_drivers();
  CPLErrorHandlerPusher quiet(CPLQuietErrorHandler);
  CPLErrorReset();
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName("GTiff");
  if (!driver)
    fail(path, "GDAL has no GTiff driver");
  const int x_size = static_cast<int>(g.cols);
  const int y_size = static_cast<int>(g.rows);
  DatasetPtr dataset(driver->Create(path.c_str(), x_size, y_size, 1, GDT_Float64, nullptr));
  if (!dataset)
    fail(path, "cannot create GeoTIFF" + gdal_reason());
  std::array<double, 6> gt{g.west_m, g.cell_m, 0.0, g.north_m, 0.0, -g.cell_m};
  if (dataset->SetGeoTransform(gt.data()) != CE_None) {
    fail(path, "cannot set geotransform" + gdal_reason());
  }
  // RasterIO takes a non-const buffer even for writing; it does not modify it.
  std::vector<double> values = grid.values();
  if (dataset->GetRasterBand(1)->RasterIO(GF_Write, 0, 0, x_size, y_size, values.data(), x_size,
                                          y_size, GDT_Float64, 0, 0, nullptr) != CE_None) {
    fail(path, "cannot write band 1" + gdal_reason());
  }
  // Closing flushes the file; an error there is a failed write too.
  CPLErrorReset();
  dataset.reset();
  if (CPLGetLastErrorType() >= CE_Failure)
    fail(path, "cannot finish writing" + gdal_reason());
}

// ---------------------------------------------------------------- ESRI ASCII grid

struct AscHeader {
  std::map<std::string, std::pair<double, std::size_t>> entries;  // key -> (value, line)
};

std::size_t asc_count(const Path& path, const AscHeader& header, const std::string& key) {
  const auto it = header.entries.find(key);
  if (it == header.entries.end())
    fail(path, "header has no '" + key + "'");
  const double value = it->second.first;
  if (!(value >= 1.0) || value != std::floor(value) || value > 1e12) {
    fail_at(path, it->second.second,
            "'" + key + "' must be a positive integer, got " + format_exact(value));
  }
  return static_cast<std::size_t>(value);
}

// Lower-left corner coordinate from either the corner or the centre key.
double asc_corner(const Path& path, const AscHeader& header, const std::string& axis,
                  double cell_m) {
  const auto corner = header.entries.find(axis + "llcorner");
  const auto center = header.entries.find(axis + "llcenter");
  if (corner != header.entries.end() && center != header.entries.end()) {
    fail_at(path, center->second.second,
            "header has both " + axis + "llcorner and " + axis + "llcenter");
  }
  if (corner != header.entries.end())
    return corner->second.first;
  if (center != header.entries.end())
    return center->second.first - 0.5 * cell_m;
  fail(path, "header has no '" + axis + "llcorner' or '" + axis + "llcenter'");
}

bool starts_with_letter(std::string_view line) {
  line = trim(line);
  return !line.empty() && std::isalpha(static_cast<unsigned char>(line.front())) != 0 &&
         !parse_double(line.substr(0, line.find_first_of(" \t")));
}

// Reads the "key value" lines at the top of the file; `index` ends at the first data line.
AscHeader parse_asc_header(const Path& path, const std::vector<std::string>& lines,
                           std::size_t& index) {
  static const std::array<std::string, 8> kKeys = {"ncols",     "nrows",       "xllcorner",
                                                   "xllcenter", "yllcorner",   "yllcenter",
                                                   "cellsize",  "nodata_value"};
  AscHeader header;
  for (index = 0; index < lines.size() && starts_with_letter(lines[index]); ++index) {
    std::istringstream fields(lines[index]);
    std::string key, value_text, extra;
    fields >> key >> value_text;
    const std::size_t line_number = index + 1;
    if (fields >> extra)
      fail_at(path, line_number, "header line has more than a key and value");
    key = lower(key);
    if (key == "dx" || key == "dy")
      fail_at(path, line_number, "non-square cells (dx/dy)");
    if (std::find(kKeys.begin(), kKeys.end(), key) == kKeys.end()) {
      fail_at(path, line_number, "unknown header key '" + key + "'");
    }
    const auto value = parse_double(value_text);
    if (!value || (key != "nodata_value" && !std::isfinite(*value))) {
      fail_at(path, line_number, "bad value '" + value_text + "' for '" + key + "'");
    }
    if (!header.entries.emplace(key, std::make_pair(*value, line_number)).second) {
      fail_at(path, line_number, "'" + key + "' given twice");
    }
  }
  return header;
}

GridGeometry asc_geometry(const Path& path, const AscHeader& header) {
  GridGeometry g;
  g.cols = asc_count(path, header, "ncols");
  g.rows = asc_count(path, header, "nrows");
  const auto cell = header.entries.find("cellsize");
  if (cell == header.entries.end())
    fail(path, "header has no 'cellsize'");
  if (!(cell->second.first > 0.0)) {
    fail_at(path, cell->second.second,
            "cellsize must be > 0, got " + format_exact(cell->second.first));
  }
  g.cell_m = cell->second.first;
  g.west_m = asc_corner(path, header, "x", g.cell_m);
  g.north_m = asc_corner(path, header, "y", g.cell_m) + g.cell_m * static_cast<double>(g.rows);
  try {
    g.validate();
  } catch (const InputError& e) {
    fail(path, e.what());
  }
  return g;
}

// Values may wrap over lines; the count must match the header exactly.
std::vector<double> read_asc_values(const Path& path, const std::vector<std::string>& lines,
                                    std::size_t index, const GridGeometry& g, Nodata nodata,
                                    const RasterReadOptions& options) {
  std::vector<double> values;
  values.reserve(g.size());
  for (; index < lines.size(); ++index) {
    const std::size_t line_number = index + 1;
    std::istringstream tokens(lines[index]);
    std::string token;
    while (tokens >> token) {
      if (values.size() == g.size()) {
        fail_at(path, line_number,
                "more than nrows x ncols = " + std::to_string(g.size()) + " values");
      }
      const auto value = parse_double(token);
      if (!value)
        fail_at(path, line_number, "'" + token + "' is not a number");
      const std::size_t i = values.size();
      values.push_back(resolve_cell(path, *value, nodata, options, [&] {
        return "line " + std::to_string(line_number) + " (" + cell_name(i / g.cols, i % g.cols) +
               ")";
      }));
    }
  }
  if (values.size() < g.size()) {
    fail_at(path, lines.size(),
            "file ends after " + std::to_string(values.size()) +
                " of nrows x ncols = " + std::to_string(g.size()) + " values (truncated?)");
  }
  return values;
}

Grid<double> read_asc(const Path& path, const RasterReadOptions& options,
                      const MemoryBudget& budget) {
  const std::vector<std::string> lines = read_lines(path);
  std::size_t index = 0;
  const AscHeader header = parse_asc_header(path, lines, index);
  const GridGeometry g = asc_geometry(path, header);
  require_cells(budget, path, static_cast<double>(g.cols), static_cast<double>(g.rows));
  Nodata nodata;
  if (const auto it = header.entries.find("nodata_value"); it != header.entries.end()) {
    nodata = {true, it->second.first};
  }
  return Grid<double>(g, read_asc_values(path, lines, index, g, nodata, options));
}

// The lower-left northing written to the header. The reader computes north = yll + rows * cell,
// so among the doubles next to north - rows * cell pick one that gives north back exactly.
double asc_south_for_exact_north(const GridGeometry& g) {
  const double span = g.cell_m * static_cast<double>(g.rows);
  const double first_guess = g.north_m - span;
  double below = first_guess;
  double above = first_guess;
  for (int step = 0; step < 8; ++step) {
    if (below + span == g.north_m)
      return below;
    if (above + span == g.north_m)
      return above;
    below = std::nextafter(below, -std::numeric_limits<double>::infinity());
    above = std::nextafter(above, std::numeric_limits<double>::infinity());
  }
  return first_guess;
}

void write_asc(const Path& path, const Grid<double>& grid) {
  require_finite_values(path, grid);
  const GridGeometry& g = grid.geometry();
  std::string text;
  text += "ncols " + std::to_string(g.cols) + "\n";
  text += "nrows " + std::to_string(g.rows) + "\n";
  text += "xllcorner " + format_exact(g.west_m) + "\n";
  text += "yllcorner " + format_exact(asc_south_for_exact_north(g)) + "\n";
  text += "cellsize " + format_exact(g.cell_m) + "\n";
  for (std::size_t r = 0; r < g.rows; ++r) {
    for (std::size_t c = 0; c < g.cols; ++c) {
      if (c > 0)
        text += ' ';
      text += format_exact(grid(r, c));
    }
    text += '\n';
  }
  write_file(path, text);
}

// ---------------------------------------------------------------- CSV of cell centres

struct CsvRow {
  double east_m = 0.0;
  double north_m = 0.0;
  double value = 0.0;
  std::size_t line = 0;
};

std::vector<std::string_view> split_commas(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(trim(line.substr(start, comma - start)));
    if (comma == std::string_view::npos)
      break;
    start = comma + 1;
  }
  return fields;
}

std::vector<CsvRow> parse_csv_rows(const Path& path, const std::vector<std::string>& lines,
                                   const RasterReadOptions& options) {
  std::size_t index = 0;
  while (index < lines.size() && trim(lines[index]).empty())
    ++index;
  if (index == lines.size())
    fail(path, "empty file (expected header 'east_m,north_m,value')");
  std::string header;
  for (const std::string_view field : split_commas(lines[index])) {
    if (!header.empty())
      header += ',';
    header += lower(std::string(field));
  }
  if (header != "east_m,north_m,value") {
    fail_at(path, index + 1, "header must be 'east_m,north_m,value', got '" + lines[index] + "'");
  }
  std::vector<CsvRow> rows;
  for (++index; index < lines.size(); ++index) {
    const std::size_t line_number = index + 1;
    if (trim(lines[index]).empty())
      continue;
    const auto fields = split_commas(lines[index]);
    if (fields.size() != 3) {
      fail_at(path, line_number, "expected 3 fields, got " + std::to_string(fields.size()));
    }
    const auto east = parse_double(fields[0]);
    const auto north = parse_double(fields[1]);
    if (!east || !north || !std::isfinite(*east) || !std::isfinite(*north)) {
      fail_at(path, line_number, "bad coordinates '" + lines[index] + "'");
    }
    // An empty value field is a NODATA cell, like NaN.
    const auto value =
        fields[2].empty() ? std::optional<double>(std::nan("")) : parse_double(fields[2]);
    if (!value)
      fail_at(path, line_number, "'" + std::string(fields[2]) + "' is not a number");
    const double resolved = resolve_cell(path, *value, Nodata{}, options,
                                         [&] { return "line " + std::to_string(line_number); });
    rows.push_back({*east, *north, resolved, line_number});
  }
  if (rows.empty())
    fail(path, "no data rows after the header");
  return rows;
}

// Distinct coordinates along one axis, ascending, each with the line of a row using it.
std::vector<std::pair<double, std::size_t>> distinct(const std::vector<CsvRow>& rows,
                                                     double CsvRow::*field) {
  std::vector<std::pair<double, std::size_t>> values;
  values.reserve(rows.size());
  for (const CsvRow& row : rows)
    values.emplace_back(row.*field, row.line);
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end(),
                           [](const auto& a, const auto& b) { return a.first == b.first; }),
               values.end());
  return values;
}

// Checks that the distinct centres lie on a regular spacing and returns it (0 for one value).
double regular_spacing(const Path& path, const std::vector<std::pair<double, std::size_t>>& axis,
                       const std::string& name) {
  if (axis.size() < 2)
    return 0.0;
  const double spacing =
      (axis.back().first - axis.front().first) / static_cast<double>(axis.size() - 1);
  for (std::size_t k = 0; k < axis.size(); ++k) {
    const double expected = axis.front().first + spacing * static_cast<double>(k);
    // Same tolerance as GridGeometry::same_as: a millionth of a cell.
    if (std::abs(axis[k].first - expected) > 1e-6 * spacing) {
      fail_at(path, axis[k].second,
              name + " " + format_exact(axis[k].first) + " is not on the regular spacing of " +
                  format_exact(spacing) + " m implied by the other cell centres");
    }
  }
  return spacing;
}

Grid<double> read_csv(const Path& path, const RasterReadOptions& options) {
  const std::vector<CsvRow> rows = parse_csv_rows(path, read_lines(path), options);
  const auto eastings = distinct(rows, &CsvRow::east_m);
  const auto northings = distinct(rows, &CsvRow::north_m);
  const double de = regular_spacing(path, eastings, "east_m");
  const double dn = regular_spacing(path, northings, "north_m");
  if (de == 0.0 && dn == 0.0)
    fail(path, "a single cell centre does not give a cell size");
  if (de > 0.0 && dn > 0.0 && std::abs(de - dn) > 1e-6 * std::max(de, dn)) {
    fail(path, "cells are not square: east spacing " + format_exact(de) + " m, north spacing " +
                   format_exact(dn) + " m");
  }
  GridGeometry g;
  g.cell_m = de > 0.0 ? de : dn;
  g.cols = eastings.size();
  g.rows = northings.size();
  g.west_m = eastings.front().first - 0.5 * g.cell_m;
  g.north_m = northings.back().first + 0.5 * g.cell_m;
  const auto cell_index = [&](const CsvRow& row) {
    const auto col =
        static_cast<std::size_t>(std::lround((row.east_m - eastings.front().first) / g.cell_m));
    const auto r =
        static_cast<std::size_t>(std::lround((northings.back().first - row.north_m) / g.cell_m));
    return r * g.cols + col;
  };
  const auto repeats = [&](const CsvRow& row, std::size_t first_line) {
    fail_at(path, row.line,
            "cell centre (" + format_exact(row.east_m) + ", " + format_exact(row.north_m) +
                ") repeats line " + std::to_string(first_line));
  };
  const auto missing = [&](std::size_t i) {
    const Vec2 center = g.cell_center({i / g.cols, i % g.cols});
    fail(path, "no value for the cell centred at east_m " + format_exact(center.y()) +
                   ", north_m " + format_exact(center.x()) + " (" +
                   cell_name(i / g.cols, i % g.cols) + "); the file must hold a full grid");
  };
  // Fewer rows than cells: a cell is missing, and the grid the centres span may be far larger
  // than the file (20000 rows on a diagonal span 4e8 cells). Find the error with memory for the
  // rows only, never allocating the grid.
  if (rows.size() < g.size()) {
    std::unordered_map<std::size_t, std::size_t> line_of;
    for (const CsvRow& row : rows) {
      const auto [it, added] = line_of.emplace(cell_index(row), row.line);
      if (!added)
        repeats(row, it->second);
    }
    std::vector<std::size_t> present;
    present.reserve(line_of.size());
    for (const auto& entry : line_of)
      present.push_back(entry.first);
    std::sort(present.begin(), present.end());
    std::size_t i = 0;
    while (i < present.size() && present[i] == i)
      ++i;
    missing(i);
  }
  std::vector<double> values(g.size(), 0.0);
  std::vector<std::size_t> line_of(g.size(), 0);
  for (const CsvRow& row : rows) {
    const std::size_t i = cell_index(row);
    if (line_of[i] != 0)
      repeats(row, line_of[i]);
    line_of[i] = row.line;
    values[i] = row.value;
  }
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (line_of[i] == 0)
      missing(i);
  }
  return Grid<double>(g, std::move(values));
}

void write_csv(const Path& path, const Grid<double>& grid) {
  require_finite_values(path, grid);
  const GridGeometry& g = grid.geometry();
  std::string text = "east_m,north_m,value\n";
  for (std::size_t r = 0; r < g.rows; ++r) {
    for (std::size_t c = 0; c < g.cols; ++c) {
      const Vec2 center = g.cell_center({r, c});
      text += format_exact(center.y()) + ',' + format_exact(center.x()) + ',' +
              format_exact(grid(r, c)) + '\n';
    }
  }
  write_file(path, text);
}

enum class Format { geotiff, asc, csv };

Format format_of(const Path& path) {
  const std::string extension = lower(path.extension().string());
  if (extension == ".tif" || extension == ".tiff")
    return Format::geotiff;
  if (extension == ".asc")
    return Format::asc;
  if (extension == ".csv")
    return Format::csv;
  fail(path, "unknown raster extension '" + path.extension().string() +
                 "' (use .tif, .tiff, .asc or .csv)");
}

}  // namespace

// ---------------------------------------------------------------- CRS, warping, COG

namespace {

using SrsPtr = std::unique_ptr<OGRSpatialReference>;

struct TransformDeleter {
  void operator()(OGRCoordinateTransformation* t) const {
    OGRCoordinateTransformation::DestroyCT(t);
  }
};
using TransformPtr = std::unique_ptr<OGRCoordinateTransformation, TransformDeleter>;

struct GenImgDeleter {
  void operator()(void* transformer) const { GDALDestroyGenImgProjTransformer(transformer); }
};
using GenImgPtr = std::unique_ptr<void, GenImgDeleter>;

// A CRS from WKT or a PROJ string, x = easting/longitude whatever the CRS's axis order.
SrsPtr srs_from(const std::string& definition) {
  auto srs = std::make_unique<OGRSpatialReference>();
  if (srs->SetFromUserInput(definition.c_str()) != OGRERR_NONE)
    throw InputError("GDAL cannot read the CRS '" + definition + "'");
  srs->SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  return srs;
}

std::string wkt_of(const OGRSpatialReference& srs) {
  char* text = nullptr;
  srs.exportToWkt(&text);
  std::string wkt = text ? text : "";
  CPLFree(text);
  return wkt;
}

DatasetPtr open_raster(const Path& path) {
  require_readable_file(path);
  register_gdal_drivers();
  CPLErrorReset();
  // Verbose errors make GDAL say why a file was not recognised.
  constexpr unsigned kOpenFlags = GDAL_OF_RASTER | GDAL_OF_READONLY | GDAL_OF_VERBOSE_ERROR;
  DatasetPtr dataset(
      GDALDataset::FromHandle(GDALOpenEx(path.c_str(), kOpenFlags, nullptr, nullptr, nullptr)));
  if (!dataset)
    fail(path, "cannot open as a raster" + gdal_reason());
  if (dataset->GetRasterCount() < 1)
    fail(path, "has no raster band");
  return dataset;
}

// A source raster with the CRS it declares, read whole into memory.
struct SourceRaster {
  DatasetPtr dataset;
  const OGRSpatialReference* srs = nullptr;  // owned by dataset
  std::array<double, 6> gt{};
  int cols = 0;
  int rows = 0;
};

SourceRaster open_source(const Path& path) {
  SourceRaster source;
  source.dataset = open_raster(path);
  source.srs = source.dataset->GetSpatialRef();
  if (!source.srs || source.srs->IsEmpty()) {
    fail(path,
         "declares no CRS; give the file its CRS (GeoTIFF keys, or a .prj beside an "
         ".asc), or set layers.crs: local when its coordinates are metres east/north of "
         "the mission reference");
  }
  if (source.dataset->GetGeoTransform(source.gt.data()) != CE_None)
    fail(path, "has no geotransform (georeference)");
  if (source.gt[2] != 0.0 || source.gt[4] != 0.0)
    fail(path, "rotated geotransform; reproject to a north-up raster first");
  source.cols = source.dataset->GetRasterXSize();
  source.rows = source.dataset->GetRasterYSize();
  return source;
}

// Point (x, y) of the source's pixel/line coordinates (px, py) in its CRS.
std::array<double, 2> pixel_to_crs(const std::array<double, 6>& gt, double px, double py) {
  return {gt[0] + px * gt[1] + py * gt[2], gt[3] + px * gt[4] + py * gt[5]};
}

// True area [m^2] of every source cell on the CRS's ellipsoid: for a geographic CRS the exact
// area of the latitude band piece (authalic latitudes); otherwise the geodesic quadrilateral of
// the cell's corners transformed to the CRS's geographic CRS.
std::vector<double> source_cell_areas(const Path& path, const SourceRaster& s) {
  OGRErr err = OGRERR_NONE;
  const double a = s.srs->GetSemiMajor(&err);
  const double inv_f = s.srs->GetInvFlattening(&err);
  const GeographicLib::Geodesic geodesic(a, inv_f > 0.0 ? 1.0 / inv_f : 0.0);
  std::vector<double> areas(static_cast<std::size_t>(s.cols) * static_cast<std::size_t>(s.rows));
  if (s.srs->IsGeographic()) {
    const GeographicLib::Ellipsoid ellipsoid(a, inv_f > 0.0 ? 1.0 / inv_f : 0.0);
    const double per_radian = ellipsoid.Area() / (4.0 * GeographicLib::Math::pi());
    const double dlon_rad = std::abs(s.gt[1]) * GeographicLib::Math::pi() / 180.0;
    for (int r = 0; r < s.rows; ++r) {
      const double lat0 = s.gt[3] + r * s.gt[5];
      const double lat1 = lat0 + s.gt[5];
      if (std::abs(lat0) > 90.0 + 1e-9 || std::abs(lat1) > 90.0 + 1e-9) {
        fail(path, "row " + std::to_string(r) + " lies beyond latitude +-90 (" +
                       format_exact(lat0) + ", " + format_exact(lat1) + ")");
      }
      const auto sin_authalic = [&](double lat) {
        return std::sin(ellipsoid.AuthalicLatitude(std::clamp(lat, -90.0, 90.0)) *
                        GeographicLib::Math::pi() / 180.0);
      };
      const double area = per_radian * dlon_rad * std::abs(sin_authalic(lat0) - sin_authalic(lat1));
      std::fill_n(areas.begin() + static_cast<std::ptrdiff_t>(r) * s.cols, s.cols, area);
    }
    return areas;
  }
  SrsPtr geographic(s.srs->CloneGeogCS());
  geographic->SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  OGRSpatialReference source_srs(*s.srs);
  source_srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  TransformPtr to_geo(OGRCreateCoordinateTransformation(&source_srs, geographic.get()));
  if (!to_geo)
    fail(path, "cannot transform its CRS to geographic coordinates" + gdal_reason());
  // Corners of one row of cells at a time: (cols + 1) x 2 points.
  const auto n = static_cast<std::size_t>(s.cols) + 1;
  std::vector<double> x(2 * n), y(2 * n);
  for (int r = 0; r < s.rows; ++r) {
    for (std::size_t k = 0; k < 2 * n; ++k) {
      const auto p = pixel_to_crs(s.gt, static_cast<double>(k % n), r + static_cast<double>(k / n));
      x[k] = p[0];
      y[k] = p[1];
    }
    if (!to_geo->Transform(static_cast<int>(2 * n), x.data(), y.data())) {
      fail(path, "cannot transform the corners of row " + std::to_string(r) +
                     " to geographic coordinates" + gdal_reason());
    }
    for (int c = 0; c < s.cols; ++c) {
      GeographicLib::PolygonArea polygon(geodesic);
      const std::array<std::size_t, 4> corners = {
          static_cast<std::size_t>(c), static_cast<std::size_t>(c) + 1, n + c + 1, n + c};
      for (const std::size_t k : corners)
        polygon.AddPoint(y[k], x[k]);
      double perimeter = 0.0, area = 0.0;
      polygon.Compute(false, true, perimeter, area);
      areas[static_cast<std::size_t>(r) * s.cols + c] = std::abs(area);
    }
  }
  return areas;
}

// The source band as people per source cell (people quantities) or as read (others), with
// NODATA cells resolved.
std::vector<double> source_values(const Path& path, const SourceRaster& s,
                                  const ReprojectOptions& options) {
  GDALRasterBand* band = s.dataset->GetRasterBand(1);
  int has_nodata = 0;
  const double nodata_value = band->GetNoDataValue(&has_nodata);
  std::vector<double> values(static_cast<std::size_t>(s.cols) * static_cast<std::size_t>(s.rows));
  if (band->RasterIO(GF_Read, 0, 0, s.cols, s.rows, values.data(), s.cols, s.rows, GDT_Float64, 0,
                     0, nullptr) != CE_None) {
    fail(path, "cannot read band 1" + gdal_reason());
  }
  const RasterReadOptions fill{options.nodata_fill};
  for (std::size_t i = 0; i < values.size(); ++i) {
    values[i] = resolve_cell(path, values[i], Nodata{has_nodata != 0, nodata_value}, fill,
                             [&] { return cell_name(i / s.cols, i % s.cols); });
  }
  if (options.quantity == RasterQuantity::people_density) {
    const std::vector<double> areas = source_cell_areas(path, s);
    for (std::size_t i = 0; i < values.size(); ++i)
      values[i] *= options.density_scale * areas[i];
  }
  return values;
}

GDALDriver* driver_named(const Path& path, const char* name) {
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName(name);
  if (!driver)
    fail(path, std::string("GDAL has no ") + name + " driver");
  return driver;
}

// An in-memory Float64 dataset holding `values` with the given georeference.
// (`type` Float32 rounds each value to the nearest float.)
DatasetPtr mem_dataset(const Path& path, int cols, int rows, const std::array<double, 6>& gt,
                       const OGRSpatialReference& srs, double* values,
                       GDALDataType type = GDT_Float64) {
  DatasetPtr dataset(driver_named(path, "MEM")->Create("", cols, rows, 1, type, nullptr));
  if (!dataset)
    fail(path, "cannot create an in-memory raster" + gdal_reason());
  std::array<double, 6> transform = gt;
  dataset->SetGeoTransform(transform.data());
  dataset->SetSpatialRef(&srs);
  if (values && dataset->GetRasterBand(1)->RasterIO(GF_Write, 0, 0, cols, rows, values, cols, rows,
                                                    GDT_Float64, 0, 0, nullptr) != CE_None) {
    fail(path, "cannot fill an in-memory raster" + gdal_reason());
  }
  return dataset;
}

std::array<double, 6> transform_of(const GridGeometry& g) {
  return {g.west_m, g.cell_m, 0.0, g.north_m, 0.0, -g.cell_m};
}

GDALResampleAlg resampling_of(RasterQuantity quantity) {
  switch (quantity) {
    case RasterQuantity::people_per_cell:
    case RasterQuantity::people_density:
      return GRA_Sum;
    case RasterQuantity::average:
      return GRA_Average;
    case RasterQuantity::maximum:
      return GRA_Max;
  }
  return GRA_Average;
}

void warp(const Path& path, GDALDataset& source, GDALDataset& target, GDALResampleAlg algorithm,
          void* transformer) {
  std::unique_ptr<GDALWarpOptions, decltype(&GDALDestroyWarpOptions)> options(
      GDALCreateWarpOptions(), GDALDestroyWarpOptions);
  options->hSrcDS = GDALDataset::ToHandle(&source);
  options->hDstDS = GDALDataset::ToHandle(&target);
  options->nBandCount = 1;
  options->panSrcBands = static_cast<int*>(CPLMalloc(sizeof(int)));
  options->panSrcBands[0] = 1;
  options->panDstBands = static_cast<int*>(CPLMalloc(sizeof(int)));
  options->panDstBands[0] = 1;
  options->eResampleAlg = algorithm;
  options->eWorkingDataType = GDT_Float64;
  options->pfnTransformer = GDALGenImgProjTransform;
  options->pTransformerArg = transformer;
  options->papszWarpOptions = CSLSetNameValue(options->papszWarpOptions, "INIT_DEST", "0");
  GDALWarpOperation operation;
  if (operation.Initialize(options.get()) != CE_None ||
      operation.ChunkAndWarpImage(0, 0, target.GetRasterXSize(), target.GetRasterYSize()) !=
          CE_None) {
    fail(path, "cannot reproject onto the mission grid" + gdal_reason());
  }
}

// For each point (col + offset, row + offset) of the target, whether it maps inside the source
// raster; `extra` points per axis beyond the cells (1 for cell corners, 0 for centres).
std::vector<char> points_inside(const Path& path, std::size_t cols, std::size_t rows, double offset,
                                const SourceRaster& s, void* transformer) {
  std::vector<char> inside(cols * rows, 0);
  std::vector<double> x(cols), y(cols), z(cols);
  std::vector<int> ok(cols);
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < cols; ++c) {
      x[c] = static_cast<double>(c) + offset;  // target pixel/line coordinates
      y[c] = static_cast<double>(r) + offset;
      z[c] = 0.0;
    }
    // TRUE: destination pixel -> source pixel.
    if (!GDALGenImgProjTransform(transformer, TRUE, static_cast<int>(cols), x.data(), y.data(),
                                 z.data(), ok.data())) {
      fail(path, "cannot map the mission grid into the raster" + gdal_reason());
    }
    for (std::size_t c = 0; c < cols; ++c) {
      inside[r * cols + c] =
          ok[c] && x[c] >= 0.0 && x[c] <= s.cols && y[c] >= 0.0 && y[c] <= s.rows;
    }
  }
  return inside;
}

// 1 for every target cell whose centre or a corner maps inside the source raster, else 0: a
// cell partly inside keeps what the warp put into it (the people of its covered part).
std::vector<char> covered_cells(const Path& path, const GridGeometry& g, const SourceRaster& s,
                                void* transformer) {
  std::vector<char> covered = points_inside(path, g.cols, g.rows, 0.5, s, transformer);
  const std::vector<char> corners =
      points_inside(path, g.cols + 1, g.rows + 1, 0.0, s, transformer);
  const auto corner = [&](std::size_t r, std::size_t c) { return corners[r * (g.cols + 1) + c]; };
  for (std::size_t r = 0; r < g.rows; ++r) {
    for (std::size_t c = 0; c < g.cols; ++c) {
      char& cell = covered[r * g.cols + c];
      cell = cell || corner(r, c) || corner(r, c + 1) || corner(r + 1, c) || corner(r + 1, c + 1);
    }
  }
  return covered;
}

GenImgPtr image_transformer(const Path& path, GDALDataset& source, GDALDataset& target) {
  GenImgPtr transformer(GDALCreateGenImgProjTransformer2(GDALDataset::ToHandle(&source),
                                                         GDALDataset::ToHandle(&target), nullptr));
  if (!transformer)
    fail(path, "cannot transform its CRS to the mission frame" + gdal_reason());
  return transformer;
}

}  // namespace

std::optional<std::string> raster_crs_wkt(const std::filesystem::path& path) {
  if (format_of(path) == Format::csv)
    return std::nullopt;
  CPLErrorHandlerPusher quiet(CPLQuietErrorHandler);
  const DatasetPtr dataset = open_raster(path);
  const OGRSpatialReference* srs = dataset->GetSpatialRef();
  if (!srs || srs->IsEmpty())
    return std::nullopt;
  return wkt_of(*srs);
}

std::optional<std::string> vertical_crs_name(const std::string& crs) {
  CPLErrorHandlerPusher quiet(CPLQuietErrorHandler);
  const SrsPtr srs = srs_from(crs);
  if (!srs->IsCompound() && !srs->IsVertical())
    return std::nullopt;
  const char* name = srs->GetAttrValue("VERT_CS");
  return std::string(name ? name : "unnamed vertical CRS");
}

bool same_crs(const std::string& a, const std::string& b) {
  CPLErrorHandlerPusher quiet(CPLQuietErrorHandler);
  const SrsPtr first = srs_from(a);
  const SrsPtr second = srs_from(b);
  return first->IsSame(second.get()) != 0;
}

ReprojectedRaster read_raster_onto(const std::filesystem::path& path, const GeoFrame& frame,
                                   const GridGeometry& target, const ReprojectOptions& options,
                                   const MemoryBudget& budget) {
  target.validate();
  if (options.nodata_fill && !std::isfinite(*options.nodata_fill))
    throw InputError("nodata fill must be finite, got " + format_exact(*options.nodata_fill));
  if (format_of(path) == Format::csv)
    fail(path, "a .csv raster declares no CRS; set layers.crs: local or use a GeoTIFF");
  CPLErrorHandlerPusher quiet(CPLQuietErrorHandler);
  SourceRaster source = open_source(path);
  // The source values, their MEM copy (and cell areas), and the target with its coverage.
  require_cells(budget, path, source.cols, source.rows, 3.0);
  require_block_memory(budget, path, *source.dataset);
  require_cells(budget, path, static_cast<double>(target.cols), static_cast<double>(target.rows),
                2.5);
  std::vector<double> values = source_values(path, source, options);
  const bool people = options.quantity == RasterQuantity::people_per_cell ||
                      options.quantity == RasterQuantity::people_density;
  ReprojectedRaster out;
  out.source_crs_wkt = wkt_of(*source.srs);
  for (const double v : values)
    out.source_people += people ? v : 0.0;
  const DatasetPtr source_mem =
      mem_dataset(path, source.cols, source.rows, source.gt, *source.srs, values.data());
  values = {};
  const SrsPtr frame_srs = srs_from(frame.crs_wkt());
  const DatasetPtr target_mem =
      mem_dataset(path, static_cast<int>(target.cols), static_cast<int>(target.rows),
                  transform_of(target), *frame_srs, nullptr);
  const GenImgPtr transformer = image_transformer(path, *source_mem, *target_mem);
  warp(path, *source_mem, *target_mem, resampling_of(options.quantity), transformer.get());
  std::vector<double> result(target.size());
  if (target_mem->GetRasterBand(1)->RasterIO(
          GF_Read, 0, 0, static_cast<int>(target.cols), static_cast<int>(target.rows),
          result.data(), static_cast<int>(target.cols), static_cast<int>(target.rows), GDT_Float64,
          0, 0, nullptr) != CE_None) {
    fail(path, "cannot read the reprojected raster" + gdal_reason());
  }
  const std::vector<char> covered = covered_cells(path, target, source, transformer.get());
  double in_map = 0.0;
  for (std::size_t i = 0; i < result.size(); ++i) {
    if (!covered[i]) {
      if (!options.nodata_fill) {
        const Vec2 centre = target.cell_center({i / target.cols, i % target.cols});
        fail(path, "the mission grid cell at north " + format_exact(centre.x()) + " m, east " +
                       format_exact(centre.y()) + " m (" +
                       cell_name(i / target.cols, i % target.cols) +
                       ") lies outside the raster (give a nodata fill, or a smaller grid)");
      }
      result[i] = *options.nodata_fill;
      continue;
    }
    if (!std::isfinite(result[i]))
      fail(path, "reprojection gave a non-finite value at " +
                     cell_name(i / target.cols, i % target.cols));
    in_map += result[i];
  }
  if (people)
    out.people_outside_map = out.source_people - in_map;
  out.grid = Grid<double>(target, std::move(result));
  return out;
}

GridGeometry footprint_grid(const std::filesystem::path& path, const GeoFrame& frame,
                            double cell_m) {
  if (format_of(path) == Format::csv)
    fail(path, "a .csv raster declares no CRS; set layers.crs: local or use a GeoTIFF");
  CPLErrorHandlerPusher quiet(CPLQuietErrorHandler);
  const SourceRaster s = open_source(path);
  OGRSpatialReference source_srs(*s.srs);
  source_srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  const SrsPtr frame_srs = srs_from(frame.crs_wkt());
  TransformPtr to_frame(OGRCreateCoordinateTransformation(&source_srs, frame_srs.get()));
  if (!to_frame)
    fail(path, "cannot transform its CRS to the mission frame" + gdal_reason());
  const auto to_local = [&](double px, double py) {
    auto p = pixel_to_crs(s.gt, px, py);
    if (!to_frame->Transform(1, &p[0], &p[1]))
      fail(path, "cannot transform its extent to the mission frame" + gdal_reason());
    return p;  // (east, north)
  };
  // Inside every edge of the footprint, sampled finely enough for its curvature.
  constexpr int kSamples = 64;
  double west = -std::numeric_limits<double>::infinity(), east = -west;
  double south = west, north = east;
  for (int k = 0; k <= kSamples; ++k) {
    const double t = static_cast<double>(k) / kSamples;
    west = std::max(west, to_local(0.0, t * s.rows)[0]);
    east = std::min(east, to_local(s.cols, t * s.rows)[0]);
    north = std::min(north, to_local(t * s.cols, 0.0)[1]);
    south = std::max(south, to_local(t * s.cols, s.rows)[1]);
  }
  if (!(cell_m > 0.0)) {
    const auto centre = to_local(0.5 * s.cols, 0.5 * s.rows);
    const auto right = to_local(0.5 * s.cols + 1.0, 0.5 * s.rows);
    const auto down = to_local(0.5 * s.cols, 0.5 * s.rows + 1.0);
    const double area = std::abs((right[0] - centre[0]) * (down[1] - centre[1]) -
                                 (right[1] - centre[1]) * (down[0] - centre[0]));
    const double side = std::sqrt(area);
    // Three significant digits: scaling up by a power of ten and back down gives the double
    // nearest to the decimal (94.1, not 94.10000000000001).
    const double digits = 2.0 - std::floor(std::log10(side));
    const double power = std::pow(10.0, std::abs(digits));  // a whole number, exact
    cell_m = digits >= 0.0 ? std::round(side * power) / power : std::round(side / power) * power;
  }
  GridGeometry g;
  g.cell_m = cell_m;
  g.west_m = west;
  g.north_m = north;
  const double cols = std::floor((east - g.west_m) / cell_m);
  const double rows = std::floor((g.north_m - south) / cell_m);
  if (!(cols >= 1.0) || !(rows >= 1.0)) {
    fail(path, "its footprint in the mission frame holds no whole cell of " + format_exact(cell_m) +
                   " m");
  }
  g.cols = static_cast<std::size_t>(cols);
  g.rows = static_cast<std::size_t>(rows);
  return g;
}

namespace {

/// What both map writers (write_map_geotiff, MapGeoTiffTileWriter) set up before writing.
struct MapGeoTiffSetup {
  SrsPtr srs;                    ///< the options' CRS
  std::optional<double> nodata;  ///< the options' NoData marker
  /// The creation options of the Cloud Optimized GeoTIFF (GDAL's COG driver).
  CPLStringList cog_options;

  /// Marks band 1's NoData value, if any.
  void mark_nodata(GDALDataset& dataset) const {
    if (nodata)
      dataset.GetRasterBand(1)->SetNoDataValue(*nodata);
  }
  /// Georeferences `dataset` as `map` in the CRS and marks its NoData value.
  void georeference(GDALDataset& dataset, const GridGeometry& map) const {
    std::array<double, 6> gt = transform_of(map);
    dataset.SetGeoTransform(gt.data());
    dataset.SetSpatialRef(srs.get());
    mark_nodata(dataset);
  }
};

/// Checks the map's sides against GDAL's int sizes, parses the CRS of `options` and chooses the
/// COG's tiles for `map`. Throws FileError naming `path`.
MapGeoTiffSetup map_geotiff_setup(const Path& path, const GridGeometry& map,
                                  const MapGeoTiffOptions& options) {
  constexpr auto kMaxSide = static_cast<std::size_t>(std::numeric_limits<int>::max());
  if (map.rows > kMaxSide || map.cols > kMaxSide)
    fail(path, "grid too large for GeoTIFF");
  register_gdal_drivers();
  CPLErrorHandlerPusher quiet(CPLQuietErrorHandler);
  CPLErrorReset();
  MapGeoTiffSetup setup;
  setup.nodata = options.nodata;
  try {
    setup.srs = srs_from(options.crs_wkt);
  } catch (const InputError& e) {
    fail(path, e.what());
  }
  // Tiles of 512 pixels, or smaller (down to 16) so that a small map still gets overviews: the
  // COG driver adds them while the map is larger than one tile.
  const std::size_t side = std::max(map.rows, map.cols);
  std::size_t block = 512;
  while (block > 16 && block * 2 > side)
    block /= 2;
  setup.cog_options.SetNameValue("COMPRESS", "DEFLATE");
  setup.cog_options.SetNameValue("OVERVIEWS", "AUTO");
  setup.cog_options.SetNameValue("OVERVIEW_RESAMPLING", "AVERAGE");
  setup.cog_options.SetNameValue("BLOCKSIZE", std::to_string(block).c_str());
  // A map may compress to under 4 GiB and still need BigTIFF offsets while it is written
  // (IF_NEEDED judges by the uncompressed size only for uncompressed files).
  setup.cog_options.SetNameValue("BIGTIFF", "IF_SAFER");
  return setup;
}

}  // namespace

void write_map_geotiff(const std::filesystem::path& path, const Grid<double>& grid,
                       const MapGeoTiffOptions& options) {
  require_finite_values(path, grid);
  const GridGeometry& g = grid.geometry();
  for (std::size_t i = 0; i < grid.size(); ++i) {
    if (std::abs(grid.values()[i]) > std::numeric_limits<float>::max()) {
      fail(path, "value " + format_exact(grid.values()[i]) + " at " +
                     cell_name(i / g.cols, i % g.cols) + " is beyond Float32");
    }
  }
  const MapGeoTiffSetup setup = map_geotiff_setup(path, g, options);
  CPLErrorHandlerPusher quiet(CPLQuietErrorHandler);
  std::vector<double> values = grid.values();
  const DatasetPtr mem = mem_dataset(path, static_cast<int>(g.cols), static_cast<int>(g.rows),
                                     transform_of(g), *setup.srs, values.data(), GDT_Float32);
  setup.mark_nodata(*mem);
  OutputSet outputs;
  const Path temp = outputs.stage(path);
  DatasetPtr written(
      driver_named(path, "COG")
          ->CreateCopy(temp.c_str(), mem.get(), FALSE, setup.cog_options.List(), nullptr, nullptr));
  if (!written) {
    std::filesystem::remove(temp);
    fail(path, "cannot write the GeoTIFF" + gdal_reason());
  }
  CPLErrorReset();
  written.reset();
  if (CPLGetLastErrorType() >= CE_Failure)
    fail(path, "cannot finish writing" + gdal_reason());
  outputs.commit();
}

Grid<double> read_raster(const std::filesystem::path& path, const RasterReadOptions& options,
                         const MemoryBudget& budget) {
  if (options.nodata_fill && !std::isfinite(*options.nodata_fill)) {
    throw InputError("nodata fill must be finite, got " + format_exact(*options.nodata_fill));
  }
  switch (format_of(path)) {
    case Format::geotiff:
      return read_geotiff(path, options, budget);
    case Format::asc:
      return read_asc(path, options, budget);
    case Format::csv:
      return read_csv(path, options);
  }
  fail(path, "unknown raster format");
}

void write_raster(const std::filesystem::path& path, const Grid<double>& grid) {
  switch (format_of(path)) {
    case Format::geotiff:
      return write_geotiff(path, grid);
    case Format::asc:
      return write_asc(path, grid);
    case Format::csv:
      return write_csv(path, grid);
  }
}

// ---------------------------------------------------------------- windows and tiles

namespace {

struct OpenGeoTiff {
  DatasetPtr dataset;
  GridGeometry geometry;
};

OpenGeoTiff open_geotiff(const Path& path) {
  if (format_of(path) != Format::geotiff)
    fail(path, "windowed reading needs a GeoTIFF (.tif / .tiff)");
  OpenGeoTiff o;
  o.dataset = open_raster(path);
  std::array<double, 6> gt{};
  if (o.dataset->GetGeoTransform(gt.data()) != CE_None)
    fail(path, "has no geotransform (georeference)");
  o.geometry =
      geometry_from_transform(path, gt, o.dataset->GetRasterXSize(), o.dataset->GetRasterYSize());
  return o;
}

}  // namespace

GridGeometry read_raster_geometry(const std::filesystem::path& path) {
  CPLErrorHandlerPusher quiet(CPLQuietErrorHandler);
  return open_geotiff(path).geometry;
}

Grid<double> read_raster_window(const std::filesystem::path& path, const RasterWindow& window,
                                const RasterReadOptions& options, const MemoryBudget& budget) {
  if (options.nodata_fill && !std::isfinite(*options.nodata_fill)) {
    throw InputError("nodata fill must be finite, got " + format_exact(*options.nodata_fill));
  }
  CPLErrorHandlerPusher quiet(CPLQuietErrorHandler);
  const OpenGeoTiff tiff = open_geotiff(path);
  GridGeometry geometry;
  try {
    geometry = window_geometry(tiff.geometry, window, "the raster");
  } catch (const InputError& e) {
    fail(path, e.what());
  }
  require_cells(budget, path, static_cast<double>(window.cols), static_cast<double>(window.rows));
  require_block_memory(budget, path, *tiff.dataset);
  GDALRasterBand* band = tiff.dataset->GetRasterBand(1);
  int has_nodata = 0;
  const double nodata_value = band->GetNoDataValue(&has_nodata);
  const Nodata nodata{has_nodata != 0, nodata_value};
  std::vector<double> values(window.rows * window.cols);
  const int x = static_cast<int>(window.col), y = static_cast<int>(window.row);
  const int w = static_cast<int>(window.cols), h = static_cast<int>(window.rows);
  if (band->RasterIO(GF_Read, x, y, w, h, values.data(), w, h, GDT_Float64, 0, 0, nullptr) !=
      CE_None) {
    fail(path, "cannot read band 1" + gdal_reason());
  }
  for (std::size_t i = 0; i < values.size(); ++i) {
    values[i] = resolve_cell(path, values[i], nodata, options, [&] {
      return cell_name(window.row + i / window.cols, window.col + i % window.cols);
    });
  }
  return Grid<double>(geometry, std::move(values));
}

struct MapGeoTiffTileWriter::State {
  Path path, tiles;
  GridGeometry map;
  MapGeoTiffSetup setup;
  DatasetPtr dataset;
  ~State() {
    dataset.reset();
    std::error_code ec;
    std::filesystem::remove(tiles, ec);
  }
};

MapGeoTiffTileWriter::MapGeoTiffTileWriter(const std::filesystem::path& path,
                                           const GridGeometry& map,
                                           const MapGeoTiffOptions& options)
    : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.path = path;
  s.tiles = path.parent_path() / ("." + path.filename().string() + ".tiles.tif");
  s.map = map;
  try {
    map.validate();
  } catch (const InputError& e) {
    fail(path, std::string("cannot write grid: ") + e.what());
  }
  s.setup = map_geotiff_setup(path, map, options);
  CPLErrorHandlerPusher quiet(CPLQuietErrorHandler);
  CPLStringList creation;
  creation.SetNameValue("TILED", "YES");
  creation.SetNameValue("BLOCKXSIZE", "256");
  creation.SetNameValue("BLOCKYSIZE", "256");
  creation.SetNameValue("COMPRESS", "DEFLATE");
  creation.SetNameValue("BIGTIFF", "IF_SAFER");
  s.dataset.reset(driver_named(path, "GTiff")
                      ->Create(s.tiles.c_str(), static_cast<int>(map.cols),
                               static_cast<int>(map.rows), 1, GDT_Float32, creation.List()));
  if (!s.dataset)
    fail(path, "cannot create the tiled GeoTIFF" + gdal_reason());
  s.setup.georeference(*s.dataset, map);
}

MapGeoTiffTileWriter::~MapGeoTiffTileWriter() = default;

void MapGeoTiffTileWriter::write(const Grid<double>& tile) {
  State& s = *state_;
  if (!s.dataset)
    fail(s.path, "tile written after finish()");
  const GridGeometry& t = tile.geometry();
  const double row = (s.map.north_m - t.north_m) / s.map.cell_m;
  const double col = (t.west_m - s.map.west_m) / s.map.cell_m;
  const double r = std::round(row), c = std::round(col);
  if (!(std::abs(t.cell_m - s.map.cell_m) <= 1e-9 * s.map.cell_m) || !(std::abs(row - r) <= 1e-6) ||
      !(std::abs(col - c) <= 1e-6) || r < 0.0 || c < 0.0 ||
      r + static_cast<double>(t.rows) > static_cast<double>(s.map.rows) ||
      c + static_cast<double>(t.cols) > static_cast<double>(s.map.cols)) {
    fail(s.path, "tile " + t.describe() + " is not on the lattice of the map " + s.map.describe() +
                     " or reaches outside it");
  }
  const auto r0 = static_cast<std::size_t>(r), c0 = static_cast<std::size_t>(c);
  for (std::size_t i = 0; i < tile.size(); ++i) {
    const double v = tile.values()[i];
    if (!std::isfinite(v) || std::abs(v) > std::numeric_limits<float>::max()) {
      fail(s.path, "value " + format_exact(v) + " at " +
                       cell_name(r0 + i / t.cols, c0 + i % t.cols) +
                       " is not finite or beyond Float32");
    }
  }
  CPLErrorHandlerPusher quiet(CPLQuietErrorHandler);
  std::vector<double> values = tile.values();  // RasterIO takes a non-const buffer
  if (s.dataset->GetRasterBand(1)->RasterIO(
          GF_Write, static_cast<int>(c0), static_cast<int>(r0), static_cast<int>(t.cols),
          static_cast<int>(t.rows), values.data(), static_cast<int>(t.cols),
          static_cast<int>(t.rows), GDT_Float64, 0, 0, nullptr) != CE_None) {
    fail(s.path, "cannot write a tile" + gdal_reason());
  }
}

void MapGeoTiffTileWriter::finish() {
  State& s = *state_;
  if (!s.dataset)
    fail(s.path, "finish() called twice");
  CPLErrorHandlerPusher quiet(CPLQuietErrorHandler);
  CPLErrorReset();
  s.dataset.reset();  // flushes the tiles
  if (CPLGetLastErrorType() >= CE_Failure)
    fail(s.path, "cannot finish the tiled GeoTIFF" + gdal_reason());
  DatasetPtr source(GDALDataset::FromHandle(GDALOpen(s.tiles.c_str(), GA_ReadOnly)));
  if (!source)
    fail(s.path, "cannot reopen the tiled GeoTIFF" + gdal_reason());
  // The creation options of write_map_geotiff (BigTIFF when it may be beyond classic TIFF).
  const CPLStringList creation(s.setup.cog_options);
  CPLErrorReset();
  DatasetPtr written(
      driver_named(s.path, "COG")
          ->CreateCopy(s.path.c_str(), source.get(), FALSE, creation.List(), nullptr, nullptr));
  if (!written)
    fail(s.path, "cannot write the GeoTIFF" + gdal_reason());
  written.reset();
  source.reset();
  if (CPLGetLastErrorType() >= CE_Failure)
    fail(s.path, "cannot finish writing" + gdal_reason());
  std::error_code ec;
  std::filesystem::remove(s.tiles, ec);
}

}  // namespace riskplan
