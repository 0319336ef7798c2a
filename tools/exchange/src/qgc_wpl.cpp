// The MAVLink plain-text mission format `QGC WPL 110` (https://mavlink.io/en/file_formats/):
// a header line, then one tab-separated item per line, INDEX CURRENT FRAME COMMAND PARAM1..7
// AUTOCONTINUE, item 0 being the home position.

#include <charconv>
#include <cmath>
#include <sstream>

#include "exchange_support.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"

namespace riskplan::exchange {
namespace {

std::string wpl_line(std::size_t index, bool current, const detail::QgcItem& item) {
  std::ostringstream line;
  line << index << '\t' << (current ? 1 : 0) << '\t' << item.frame << '\t' << item.command;
  for (double p : item.params)
    line << '\t' << format_exact(std::isnan(p) ? 0.0 : p);  // the text format has no null
  line << "\t1\n";
  return line.str();
}

std::vector<std::string> fields_of(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string f; in >> f;)
    out.push_back(f);
  return out;
}

double parse_number(const std::string& text, const std::string& where) {
  double v = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc() || ptr != end)
    throw FileError(where + ": '" + text + "' is not a number");
  return v;
}

int parse_int(const std::string& text, const std::string& where) {
  int v = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc() || ptr != end)
    throw FileError(where + ": '" + text + "' is not an integer");
  return v;
}

}  // namespace

std::string to_qgc_wpl(const TrackExport& track, const QgcOptions& options) {
  track.validate();
  const auto items = detail::qgc_items(track, options);
  const GeoPoint home = home_position(track);
  std::string out = "QGC WPL 110\n";
  out += wpl_line(0, true,
                  {detail::kCmdWaypoint,
                   detail::kFrameGlobal,
                   {0.0, 0.0, 0.0, 0.0, home.lat_deg, home.lon_deg, home_amsl_m(track)}});
  for (std::size_t i = 0; i < items.size(); ++i)
    out += wpl_line(i + 1, false, items[i]);
  return out;
}

ImportedRoute parse_qgc_wpl(const std::string& text, const std::string& display_name) {
  std::istringstream in(text);
  std::string line;
  std::size_t line_no = 1;
  if (!std::getline(in, line) || fields_of(line) != std::vector<std::string>{"QGC", "WPL", "110"}) {
    throw FileError(display_name + ":1: expected the header 'QGC WPL 110', got '" + line + "'");
  }
  ImportedRoute route;
  bool home_seen = false;
  std::size_t expected_index = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::vector<std::string> f = fields_of(line);
    if (f.empty())
      continue;
    const std::string where = display_name + ":" + std::to_string(line_no);
    if (f.size() != 12)
      throw FileError(where + ": expected 12 fields, got " + std::to_string(f.size()));
    const int index = parse_int(f[0], where + ": INDEX");
    if (index < 0 || static_cast<std::size_t>(index) != expected_index)
      throw FileError(where + ": INDEX " + f[0] + ", expected " + std::to_string(expected_index));
    ++expected_index;
    const int frame = parse_int(f[2], where + ": COORD_FRAME");
    const int command = parse_int(f[3], where + ": COMMAND");
    std::array<double, 7> params{};
    for (std::size_t i = 0; i < 7; ++i)
      params[i] = parse_number(f[4 + i], where + ": PARAM" + std::to_string(i + 1));
    if (index == 0) {  // home: the datum of relative heights when given AMSL
      if (!std::isfinite(params[4]) || !std::isfinite(params[5]) || !std::isfinite(params[6]))
        throw FileError(where + ": the home position must be finite");
      home_seen = true;
      if (frame == detail::kFrameGlobal || frame == detail::kFrameGlobalInt)
        route.home_amsl = GeoPoint{params[4], params[5], params[6]};
      continue;
    }
    detail::import_item(route, command, frame, params, where);
  }
  if (!home_seen)
    throw FileError(display_name + ": no items (expected the home position on line 2)");
  detail::require_route(route, display_name);
  return route;
}

}  // namespace riskplan::exchange
