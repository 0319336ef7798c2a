#include "riskplan/core/raster_io.hpp"

#include <gdal_priv.h>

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

double resolve_cell(const Path& path, double value, Nodata nodata, const RasterReadOptions& options,
                    const std::string& where) {
  const bool missing = std::isnan(value) || (nodata.present && value == nodata.value);
  if (missing) {
    if (options.nodata_fill)
      return *options.nodata_fill;
    fail(path, "NODATA value " + format_exact(value) + " at " + where +
                   " (give a nodata fill to replace NODATA cells)");
  }
  if (!std::isfinite(value))
    fail(path, "value " + format_exact(value) + " at " + where);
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

Grid<double> read_geotiff(const Path& path, const RasterReadOptions& options) {
  require_readable_file(path);
  register_gdal_drivers();
  CPLErrorHandlerPusher quiet(CPLQuietErrorHandler);
  CPLErrorReset();
  // Verbose errors make GDAL say why a file was not recognised.
  constexpr unsigned kOpenFlags = GDAL_OF_RASTER | GDAL_OF_READONLY | GDAL_OF_VERBOSE_ERROR;
  DatasetPtr dataset(
      GDALDataset::FromHandle(GDALOpenEx(path.c_str(), kOpenFlags, nullptr, nullptr, nullptr)));
  if (!dataset)
    fail(path, "cannot open as a raster" + gdal_reason());
  if (dataset->GetRasterCount() < 1)
    fail(path, "has no raster band");
  std::array<double, 6> gt{};
  if (dataset->GetGeoTransform(gt.data()) != CE_None) {
    fail(path, "has no geotransform (georeference)");
  }
  const int x_size = dataset->GetRasterXSize();
  const int y_size = dataset->GetRasterYSize();
  const GridGeometry geometry = geometry_from_transform(path, gt, x_size, y_size);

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
                             cell_name(i / geometry.cols, i % geometry.cols));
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
      values.push_back(resolve_cell(
          path, *value, nodata, options,
          "line " + std::to_string(line_number) + " (" + cell_name(i / g.cols, i % g.cols) + ")"));
    }
  }
  if (values.size() < g.size()) {
    fail_at(path, lines.size(),
            "file ends after " + std::to_string(values.size()) +
                " of nrows x ncols = " + std::to_string(g.size()) + " values (truncated?)");
  }
  return values;
}

Grid<double> read_asc(const Path& path, const RasterReadOptions& options) {
  const std::vector<std::string> lines = read_lines(path);
  std::size_t index = 0;
  const AscHeader header = parse_asc_header(path, lines, index);
  const GridGeometry g = asc_geometry(path, header);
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
    const double resolved =
        resolve_cell(path, *value, Nodata{}, options, "line " + std::to_string(line_number));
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

Grid<double> read_raster(const std::filesystem::path& path, const RasterReadOptions& options) {
  if (options.nodata_fill && !std::isfinite(*options.nodata_fill)) {
    throw InputError("nodata fill must be finite, got " + format_exact(*options.nodata_fill));
  }
  switch (format_of(path)) {
    case Format::geotiff:
      return read_geotiff(path, options);
    case Format::asc:
      return read_asc(path, options);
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

}  // namespace riskplan
