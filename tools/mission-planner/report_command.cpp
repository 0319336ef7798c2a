// `mission-planner report MISSION --out report.html [--method M,...] [--tls X] [--json]`: one
// self-contained HTML file an authority can open offline (issue 15 part 4): Leaflet (Debian
// libjs-leaflet) inlined, the 001 risk map as a georeferenced overlay with its colour bar, no-fly
// and obstacle polygons, each trajectory as a polyline coloured by its per-primitive risk with a
// popup per primitive, the risk along each route (inline SVG), the risk per trajectory and method
// against the target level of safety, feasibility margins, the models and parameters with their
// references, and the SORA 2.5 ground risk class. --json prints the same numbers.

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "commands.hpp"
#include "evaluator_setup.hpp"
#include "figures.hpp"
#include "riskplan/api/api.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/file_io.hpp"
#include "riskplan/core/format.hpp"
#include "riskplan/missions/mission.hpp"
#include "riskplan/plot/figure.hpp"
#include "riskplan/primitives/feasibility.hpp"
#include "riskplan/risk/evaluators/path_pof.hpp"
#include "riskplan/risk/evaluators/risk_map.hpp"
#include "route_json.hpp"
#include "sora_section.hpp"

#ifndef RISKPLAN_LEAFLET_DIR
#define RISKPLAN_LEAFLET_DIR "/usr/share/javascript/leaflet"
#endif

namespace riskplan::cli {
namespace {

namespace fs = std::filesystem;

struct ReportArgs {
  std::string mission_file;
  std::string out_file;
  std::vector<std::string> methods{"dla", "sif", "pof", "map"};
  double tls_per_h = kTargetLevelPerHour;
  EvaluatorArgs evaluator;
  CommonOptions common;
};

/// One method's result for one trajectory.
struct MethodResult {
  std::string method;
  RiskResult result;
  std::vector<PofSeries> pof_series;
};

/// Everything the report says about one trajectory.
struct TrajectoryReport {
  const NamedTrajectory* trajectory = nullptr;
  std::vector<MethodResult> methods;
  std::vector<PrimitiveFeasibility> feasibility;
  std::optional<SoraAssessment> sora;
  std::string sora_error;
};

// A re-planned mission's flight before its start (Mission::flown_before), scored by each method:
// an authority reading the report of such a mission sees what the flight carried before it.
struct FlownReport {
  double duration_s = 0.0;
  std::vector<std::pair<std::string, double>> fatalities_per_mission;  // method, risk
};

// The literature behind each method (the project's source documents, by authors, title, year).
struct MethodInfo {
  const char* name;
  const char* model;
  const char* reference;
};

constexpr MethodInfo kMethods[] = {
    {"dla", "deterministic lethal area corridor along each primitive (000 eq 8)",
     "G. Avanzini, D. S. Martínez, Risk assessment in mission planning of uninhabited aerial "
     "vehicles, Proc. IMechE Part G 233(10), 2019 [000]"},
    {"sif", "statistical impact footprint from Monte Carlo over navigation errors (000)",
     "G. Avanzini, D. S. Martínez, Risk assessment in mission planning of uninhabited aerial "
     "vehicles, Proc. IMechE Part G 233(10), 2019 [000]"},
    {"pof",
     "probability of fatality per flight hour along the sampled path, four descent events "
     "(004 eqs 1-7)",
     "A. la Cour-Harbo, Quantifying risk of ground impact fatalities for small unmanned "
     "aircraft, J. Intell. Robot. Syst. 93, 2019 [004]; A. la Cour-Harbo, Ground impact "
     "probability distribution for small unmanned aircraft in ballistic descent, ICUAS 2020 [003]"},
    {"map", "layered ground risk map integrated along the track (001 eqs 6-13)",
     "S. Primatesta, A. Rizzo, A. la Cour-Harbo, Ground risk map for unmanned aircraft in urban "
     "environments, J. Intell. Robot. Syst. 97, 2020 [001]"},
};

const MethodInfo* method_info(const std::string& name) {
  for (const MethodInfo& m : kMethods)
    if (name == m.name)
      return &m;
  return nullptr;
}

std::string base64(const std::string& bytes) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned n = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    for (int k = 18; k >= 0; k -= 6)
      out += kAlphabet[(n >> k) & 63U];
  }
  if (i < bytes.size()) {
    unsigned n = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size())
      n |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += kAlphabet[(n >> 18) & 63U];
    out += kAlphabet[(n >> 12) & 63U];
    out += i + 1 < bytes.size() ? kAlphabet[(n >> 6) & 63U] : '=';
    out += '=';
  }
  return out;
}

std::string read_leaflet(const char* name) {
  const fs::path file = fs::path(RISKPLAN_LEAFLET_DIR) / name;
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw FileError(file.string() +
                    ": cannot read Leaflet, which the report inlines (install the Debian package "
                    "libjs-leaflet, see tools/setup.sh)");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Text safe inside a <script> element.
std::string script_safe(std::string text) {
  for (std::size_t p = 0; (p = text.find("</", p)) != std::string::npos; p += 3)
    text.replace(p, 2, "<\\/");
  return text;
}

// The root <svg> tag's size in CSS pixels, fitted to the page: Cairo writes it in points
// (width="1100pt"), which a browser draws 4/3 as wide as the chart's pixels, wider than a laptop
// window, so the chart's right side (its legend) was cut off behind a scroll bar.
void fit_svg_to_page(std::string& svg) {
  const std::size_t end = svg.find('>');
  if (end == std::string::npos)
    return;
  std::string root = svg.substr(0, end);
  for (const char* attribute : {"width=\"", "height=\""}) {
    const std::size_t at = root.find(attribute);
    if (at == std::string::npos)
      continue;
    const std::size_t close = root.find('"', at + std::strlen(attribute));
    if (close != std::string::npos && close >= 2 && root.compare(close - 2, 2, "pt") == 0)
      root.erase(close - 2, 2);
  }
  svg.replace(0, end, root + " style=\"max-width:100%;height:auto\"");
}

// An inline SVG whose ids (Cairo's glyph and clip ids) are prefixed, so several charts in one
// page do not share ids, sized to fit the page (fit_svg_to_page).
std::string inline_svg(std::string svg, const std::string& prefix) {
  if (const auto start = svg.find("<svg"); start != std::string::npos)
    svg.erase(0, start);  // the XML declaration
  fit_svg_to_page(svg);
  const auto replace_all = [&](const std::string& from, const std::string& to) {
    for (std::size_t p = 0; (p = svg.find(from, p)) != std::string::npos; p += to.size())
      svg.replace(p, from.size(), to);
  };
  replace_all("id=\"", "id=\"" + prefix);
  replace_all("href=\"#", "href=\"#" + prefix);
  replace_all("url(#", "url(#" + prefix);
  return svg;
}

// Lat/lon of a mission point as [lat, lon].
nlohmann::json latlon(const Mission& m, const Vec2& p) {
  const GeoPoint g = m.frame.to_geo(Vec3(p.x(), p.y(), 0.0));
  return nlohmann::json::array({g.lat_deg, g.lon_deg});
}

// The cells of a mask as rectangles (runs along each row), each a polygon of 4 [lat, lon].
nlohmann::json mask_polygons(const Mission& m, const Grid<double>& mask) {
  nlohmann::json out = nlohmann::json::array();
  const GridGeometry& g = mask.geometry();
  for (std::size_t r = 0; r < g.rows; ++r) {
    for (std::size_t c = 0; c < g.cols;) {
      if (!(mask(r, c) > 0.5)) {
        ++c;
        continue;
      }
      std::size_t e = c;
      while (e < g.cols && mask(r, e) > 0.5)
        ++e;
      const double n = g.north_m - g.cell_m * static_cast<double>(r), s = n - g.cell_m;
      const double w = g.west_m + g.cell_m * static_cast<double>(c);
      const double east = g.west_m + g.cell_m * static_cast<double>(e);
      out.push_back(
          {latlon(m, {n, w}), latlon(m, {n, east}), latlon(m, {s, east}), latlon(m, {s, w})});
      c = e;
    }
  }
  return out;
}

std::string hex(plot::Rgb c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c.r, c.g, c.b);
  return buf;
}

// A vertical colour bar as inline SVG: gradient, ticks, the TLS mark and the range.
std::string colour_bar_svg(const plot::ResolvedScale& s, const std::string& label, double tls,
                           const std::string& id) {
  const int h = 260, top = 24, left = 10, w = 20;
  std::ostringstream o;
  o << "<svg class=\"rp-colourbar\" xmlns=\"http://www.w3.org/2000/svg\" width=\"230\" height=\""
    << h + 70 << "\"><defs><linearGradient id=\"" << id
    << "\" x1=\"0\" y1=\"1\" x2=\"0\" y2=\"0\">";
  for (int k = 0; k <= 10; ++k)
    o << "<stop offset=\"" << k / 10.0 << "\" stop-color=\"" << hex(s.colour_at(k / 10.0))
      << "\"/>";
  o << "</linearGradient></defs><text x=\"0\" y=\"14\" font-size=\"13\">" << escape_markup(label)
    << "</text><rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << w << "\" height=\"" << h
    << "\" fill=\"url(#" << id << ")\" stroke=\"black\"/>";
  const auto row = [&](double v) { return top + (1.0 - s.position(v).value_or(0.0)) * h; };
  for (double t : s.ticks())
    o << "<line x1=\"" << left + w << "\" x2=\"" << left + w + 5 << "\" y1=\"" << row(t)
      << "\" y2=\"" << row(t) << "\" stroke=\"black\"/><text x=\"" << left + w + 8 << "\" y=\""
      << row(t) + 4 << "\" font-size=\"12\">" << plot::format_tick(t) << "</text>";
  const double y = row(tls);
  o << "<line x1=\"" << left - 6 << "\" x2=\"" << left + w + 6 << "\" y1=\"" << y << "\" y2=\"" << y
    << "\" stroke=\"black\" stroke-width=\"2\" stroke-dasharray=\"3,2\"/><text x=\""
    << left + w + 60 << "\" y=\"" << y + 4 << "\" font-size=\"12\" font-weight=\"bold\">TLS "
    << plot::format_tick(tls) << (tls < s.min() ? " (below)" : (tls > s.max() ? " (above)" : ""))
    << "</text>";
  o << "<text x=\"0\" y=\"" << top + h + 20 << "\" font-size=\"11\">range "
    << plot::format_tick(s.min()) << " to " << plot::format_tick(s.max())
    << (s.log10() ? ", log scale" : ", linear") << "</text></svg>";
  return o.str();
}

nlohmann::json margins_json(const std::vector<PrimitiveFeasibility>& f) {
  double power = INFINITY, load = INFINITY, cl = INFINITY, speed = INFINITY;
  std::size_t infeasible = 0;
  for (const PrimitiveFeasibility& p : f) {
    power = std::min(power, p.power_margin_w);
    if (p.load_factor_margin)
      load = std::min(load, *p.load_factor_margin);
    if (p.lift_coefficient_margin)
      cl = std::min(cl, *p.lift_coefficient_margin);
    if (p.airspeed_margin_mps)
      speed = std::min(speed, *p.airspeed_margin_mps);
    infeasible += !p.feasible;
  }
  const auto opt = [](double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
  };
  return {{"infeasible_primitives", infeasible},
          {"min_power_margin_w", opt(power)},
          {"min_load_factor_margin", opt(load)},
          {"min_lift_coefficient_margin", opt(cl)},
          {"min_airspeed_margin_mps", opt(speed)}};
}

nlohmann::json method_json(const MethodResult& r, double tls) {
  nlohmann::json events = nlohmann::json::object();
  for (const auto& [name, value] : r.result.events_per_flight_hour)
    events[name] = number_or_null(value);
  return {{"method", r.method},
          {"fatalities_per_mission", number_or_null(r.result.fatalities_per_mission)},
          {"fatalities_per_flight_hour", number_or_null(r.result.fatalities_per_flight_hour)},
          {"events_per_flight_hour", events},
          {"lost_mass", number_or_null(r.result.lost_mass)},
          {"within_tls", r.result.fatalities_per_flight_hour <= tls}};
}

// The whole flight of a trajectory that continues the mission's flown_before, by one method (the
// flown part scored by that method, FlownReport); null otherwise.
nlohmann::json whole_flight_by(const Mission& m, const TrajectoryReport& t, const MethodResult& r,
                               const std::optional<FlownReport>& flown) {
  if (!flown)
    return nullptr;
  const auto it = std::ranges::find(flown->fatalities_per_mission, r.method,
                                    &std::pair<std::string, double>::first);
  if (it == flown->fatalities_per_mission.end())
    return nullptr;
  const auto whole = api::whole_flight(m, t.trajectory->trajectory, r.result, it->second);
  return whole ? whole_flight_json(*whole) : nlohmann::json(nullptr);
}

nlohmann::json report_json(const Mission& m, const ReportArgs& args,
                           const std::vector<TrajectoryReport>& all, const RiskMap& map,
                           const std::optional<FlownReport>& flown) {
  nlohmann::json trajectories = nlohmann::json::array();
  for (const TrajectoryReport& t : all) {
    nlohmann::json methods = nlohmann::json::array();
    for (const MethodResult& r : t.methods) {
      methods.push_back(method_json(r, args.tls_per_h));
      methods.back()["whole_flight"] = whole_flight_by(m, t, r, flown);
    }
    nlohmann::json j = {{"name", t.trajectory->name},
                        {"duration_s", t.trajectory->trajectory.duration_s()},
                        {"length_m", t.trajectory->trajectory.length_m()},
                        {"primitives", t.trajectory->trajectory.size()},
                        {"methods", methods},
                        {"margins", margins_json(t.feasibility)}};
    j["sora"] = t.sora ? sora_json(*t.sora) : nlohmann::json{{"error", t.sora_error}};
    trajectories.push_back(j);
  }
  return {{"mission", m.name},
          {"vehicle", m.vehicle.name},
          {"tls_per_flight_hour", args.tls_per_h},
          {"methods", args.methods},
          {"risk_map",
           {{"cell_m", map.geometry.cell_m},
            {"flight_altitude_m", map.flight_altitude_m},
            {"min_per_h", number_or_null(map.summary.final.min)},
            {"max_per_h", number_or_null(map.summary.final.max)},
            {"mean_per_h", number_or_null(map.summary.final.mean)},
            {"share_below_tls", number_or_null(map.summary.share_below_threshold)}}},
          {"trajectories", trajectories}};
}

// The tracks' colours: one scale over every trajectory and primitive (the first method's risk
// per flight hour).
plot::ResolvedScale track_scale(const std::vector<TrajectoryReport>& all) {
  std::vector<double> values;
  for (const TrajectoryReport& t : all)
    for (const PrimitiveRisk& p : t.methods.front().result.primitives)
      values.push_back(p.fatalities_per_flight_hour);
  return plot::ResolvedScale(plot::scale_for(values, "", plot::ColourScale::Palette::viridis),
                             values);
}

// The page's data for its script: overlay, zones, trajectories with per-primitive popups.
nlohmann::json page_data(const Mission& m, const std::vector<TrajectoryReport>& all,
                         const RiskMap& map, const std::string& overlay_png) {
  const GridGeometry& g = map.geometry;
  nlohmann::json zones = nlohmann::json::array();
  if (m.layers.no_fly)
    for (auto& p : mask_polygons(m, *m.layers.no_fly))
      zones.push_back({{"kind", "no-fly zone"}, {"points", p}});
  if (m.layers.obstacle_height_m) {
    Grid<double> tall(m.layers.obstacle_height_m->geometry(), 0.0);
    for (std::size_t i = 0; i < tall.size(); ++i)
      tall.values()[i] =
          m.layers.obstacle_height_m->values()[i] > map.flight_altitude_m ? 1.0 : 0.0;
    for (auto& p : mask_polygons(m, tall))
      zones.push_back({{"kind", "obstacle above flight altitude"}, {"points", p}});
  }
  const plot::ResolvedScale tracks_scale = track_scale(all);
  nlohmann::json tracks = nlohmann::json::array();
  for (const TrajectoryReport& t : all) {
    const Trajectory& traj = t.trajectory->trajectory;
    nlohmann::json line = nlohmann::json::array();
    for (const Vec2& p : traj.ground_track(0.5 * g.cell_m))
      line.push_back(latlon(m, p));
    nlohmann::json pieces = nlohmann::json::array();
    const auto parts = primitive_tracks(traj, 0.5 * g.cell_m);
    for (std::size_t k = 0; k < parts.size(); ++k) {
      const Primitive& p = traj.primitives()[k];
      std::ostringstream pop;
      pop << "<b>" << escape_markup(t.trajectory->name) << ", primitive " << k << "</b><br>V "
          << format_number(p.airspeed_mps) << " m/s, ḣ " << format_number(p.climb_rate_mps)
          << " m/s, χ̇ " << format_number(p.turn_rate_radps) << " rad/s, Δt "
          << format_number(p.duration_s) << " s";
      for (const MethodResult& r : t.methods)
        if (k < r.result.primitives.size())
          pop << "<br>" << r.method << ": "
              << format_number(r.result.primitives[k].fatalities_per_flight_hour)
              << " fatalities/h, " << format_number(r.result.primitives[k].fatalities_per_mission)
              << " per mission";
      if (k < t.feasibility.size()) {
        const PrimitiveFeasibility& f = t.feasibility[k];
        pop << "<br>margins: power " << format_number(f.power_margin_w) << " W";
        if (f.load_factor_margin)
          pop << ", load factor " << format_number(*f.load_factor_margin);
        if (f.lift_coefficient_margin)
          pop << ", C_L " << format_number(*f.lift_coefficient_margin);
        if (f.airspeed_margin_mps)
          pop << ", airspeed " << format_number(*f.airspeed_margin_mps) << " m/s";
        if (!f.feasible)
          pop << "<br><b>infeasible:</b> " << escape_markup(f.reason);
      }
      nlohmann::json pts = nlohmann::json::array();
      for (const Vec2& q : parts[k])
        pts.push_back(latlon(m, q));
      const double v = k < t.methods.front().result.primitives.size()
                           ? t.methods.front().result.primitives[k].fatalities_per_flight_hour
                           : 0.0;
      pieces.push_back(
          {{"points", pts}, {"colour", hex(tracks_scale.colour(v))}, {"popup", pop.str()}});
    }
    tracks.push_back({{"name", t.trajectory->name}, {"line", line}, {"pieces", pieces}});
  }
  nlohmann::json markers = nlohmann::json::array();
  markers.push_back({{"name", "start"}, {"at", latlon(m, m.start.position_ned_m.head<2>())}});
  if (m.goal)
    markers.push_back({{"name", "goal"}, {"at", latlon(m, m.goal->pose.position_ned_m.head<2>())}});
  return {{"overlay", "data:image/png;base64," + base64(overlay_png)},
          {"bounds", {latlon(m, {g.south_m(), g.west_m}), latlon(m, {g.north_m, g.east_m()})}},
          {"zones", zones},
          {"tracks", tracks},
          {"markers", markers}};
}

std::string table_number(double v) {
  return std::isfinite(v) ? format_number(v) : "–";
}

// JSON `flown_before`: null for a mission whose flight begins at its start.
nlohmann::json flown_json(const std::optional<FlownReport>& flown) {
  if (!flown)
    return nullptr;
  nlohmann::json methods = nlohmann::json::array();
  for (const auto& [method, risk] : flown->fatalities_per_mission)
    methods.push_back({{"method", method}, {"fatalities_per_mission", risk}});
  return {{"duration_s", flown->duration_s}, {"methods", methods}};
}

std::string flown_html(const std::optional<FlownReport>& flown) {
  if (!flown)
    return "";
  std::ostringstream h;
  h << "<p><b>This mission continues a flight</b> (a re-plan): " << format_number(flown->duration_s)
    << " s were flown before its start (<code>flown_before</code>), carrying ";
  for (std::size_t i = 0; i < flown->fatalities_per_mission.size(); ++i) {
    const auto& [method, risk] = flown->fatalities_per_mission[i];
    h << (i ? ", " : "") << table_number(risk) << " fatalities per mission by " << method;
  }
  h << ". The figures below are those of each trajectory alone: the whole flight of a route "
       "from the start adds this part to it.</p>\n";
  return h.str();
}

std::string report_html(const Mission& m, const ReportArgs& args,
                        const std::vector<TrajectoryReport>& all, const RiskMap& map,
                        const std::optional<FlownReport>& flown) {
  // The overlay: the final map's colours per cell, blocked cells (-1) in slate blue.
  plot::ColourScale scale = plot::scale_for(map.final_per_h.values(), "fatalities per flight hour");
  const plot::ResolvedScale resolved(scale, map.final_per_h.values());
  const GridGeometry& g = map.geometry;
  plot::Image overlay(static_cast<int>(g.cols), static_cast<int>(g.rows));
  for (std::size_t r = 0; r < g.rows; ++r)
    for (std::size_t c = 0; c < g.cols; ++c) {
      const double v = map.final_per_h(r, c);
      overlay.set(static_cast<int>(c), static_cast<int>(r),
                  v < 0.0 ? plot::Rgb{70, 70, 200} : resolved.colour(v));
    }
  const nlohmann::json data = page_data(m, all, map, plot::encode_png(overlay));

  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>Risk report: "
    << escape_markup(m.name) << "</title>\n<style>\n"
    << read_leaflet("leaflet.css")
    << "\nbody{font-family:'DejaVu Sans',sans-serif;margin:20px;color:#111}"
       "#map{height:560px;width:100%;border:1px solid #333;background:#fff}"
       ".maprow{display:flex;gap:16px;align-items:flex-start}.maprow>div:first-child{flex:1}"
       "table{border-collapse:collapse;margin:8px 0}td,th{border:1px solid #999;padding:3px "
       "8px;text-align:right}th{background:#eee}td.l,th.l{text-align:left}.bad{color:#b00;"
       "font-weight:bold}.ok{color:#070}\n</style></head><body>\n";
  h << "<h1>Ground risk report: " << escape_markup(m.name) << "</h1>\n<p>Vehicle <b>"
    << escape_markup(m.vehicle.name) << "</b> (" << format_number(m.vehicle.mass_kg)
    << " kg). Methods: ";
  for (std::size_t i = 0; i < args.methods.size(); ++i)
    h << (i ? ", " : "") << args.methods[i];
  h << ". Target level of safety (TLS): " << plot::format_tick(args.tls_per_h)
    << " fatalities per flight hour. Trajectories coloured by the per-primitive risk of "
    << args.methods.front() << " (click a primitive for its values).</p>\n"
    << flown_html(flown);
  h << "<div class=\"maprow\"><div><div id=\"map\"></div></div><div>"
    << colour_bar_svg(resolved, "risk map (001), per flight hour", args.tls_per_h, "rpbar-map")
    << colour_bar_svg(track_scale(all), "tracks (" + args.methods.front() + "), per flight hour",
                      args.tls_per_h, "rpbar-track")
    << "<p style=\"font-size:12px\">Overlay: the final risk map of 001 at "
    << format_number(map.flight_altitude_m) << " m, " << format_number(g.cell_m)
    << " m cells;<br>blue: no-fly or obstacle cells (-1).</p></div></div>\n";

  h << "<h2>Risk per trajectory and method</h2>\n<table><tr><th class=\"l\">trajectory</th><th "
       "class=\"l\">method</th><th>per mission</th><th>per flight hour</th><th "
       "class=\"l\">per event (per flight hour)</th><th>vs TLS</th></tr>\n";
  for (const TrajectoryReport& t : all) {
    for (const MethodResult& r : t.methods) {
      std::string events;
      for (const auto& [name, v] : r.result.events_per_flight_hour)
        events += (events.empty() ? "" : ", ") + name + " " + table_number(v);
      const bool ok = r.result.fatalities_per_flight_hour <= args.tls_per_h;
      h << "<tr><td class=\"l\">" << escape_markup(t.trajectory->name) << "</td><td class=\"l\">"
        << r.method << "</td><td>" << table_number(r.result.fatalities_per_mission) << "</td><td>"
        << table_number(r.result.fatalities_per_flight_hour) << "</td><td class=\"l\">"
        << (events.empty() ? "–" : events) << "</td><td class=\"" << (ok ? "ok" : "bad") << "\">"
        << (ok ? "within" : "above") << " ("
        << format_number(r.result.fatalities_per_flight_hour / args.tls_per_h, 3)
        << " × TLS)</td></tr>\n";
    }
  }
  h << "</table>\n";

  h << "<h2>Risk along each route</h2>\n";
  int chart_id = 0;
  for (const TrajectoryReport& t : all) {
    // The POF result where there is one (it has the per-event series), else the first method.
    const MethodResult& r = t.methods.front();
    const auto pof = std::ranges::find(t.methods, std::string("pof"), &MethodResult::method);
    const MethodResult& shown = pof != t.methods.end() ? *pof : r;
    const plot::LineChart chart =
        route_risk_chart(m, shown.method, *t.trajectory, shown.result, shown.pof_series);
    h << "<div class=\"rp-chart\">"
      << inline_svg(chart.svg(1100, 440), "c" + std::to_string(chart_id++) + "-") << "</div>\n";
  }

  h << "<h2>Feasibility margins</h2>\n<table><tr><th class=\"l\">trajectory</th><th>infeasible "
       "primitives</th><th>min power margin [W]</th><th>min load factor margin</th><th>min C_L "
       "margin</th><th>min airspeed margin [m/s]</th></tr>\n";
  for (const TrajectoryReport& t : all) {
    const nlohmann::json j = margins_json(t.feasibility);
    const auto cell = [&](const char* key) {
      return j.at(key).is_null() ? std::string("–") : format_number(j.at(key).get<double>());
    };
    h << "<tr><td class=\"l\">" << escape_markup(t.trajectory->name) << "</td><td>"
      << j.at("infeasible_primitives").get<std::size_t>() << "</td><td>"
      << cell("min_power_margin_w") << "</td><td>" << cell("min_load_factor_margin") << "</td><td>"
      << cell("min_lift_coefficient_margin") << "</td><td>" << cell("min_airspeed_margin_mps")
      << "</td></tr>\n";
  }
  h << "</table>\n";

  h << "<h2>SORA 2.5 ground risk class</h2>\n<p>Intrinsic ground risk class of JARUS SORA 2.5 "
       "(Main Body, Table 2) from the characteristic dimension, the maximum speed and the "
       "highest population density over the trajectory's footprint plus its ground risk buffer "
       "(1:1 rule: as wide as the highest height above ground flown), and the raw iGRC of Annex "
       "F, 1 − log10(TLOS / (D·A<sub>c</sub>)) with TLOS 1e-6 per flight hour and A<sub>c</sub> "
       "from 001 eq 6 at a 35° impact angle.</p>\n<table><tr><th class=\"l\">trajectory</th><th>"
       "dimension [m]</th><th>max speed [m/s]</th><th>buffer [m]</th><th>max density "
       "[people/km²]</th><th class=\"l\">Table 2 cell</th><th>iGRC</th><th>A<sub>c</sub> "
       "[m²]</th><th>raw iGRC (Annex F)</th></tr>\n";
  for (const TrajectoryReport& t : all) {
    if (!t.sora) {
      h << "<tr><td class=\"l\">" << escape_markup(t.trajectory->name)
        << "</td><td class=\"l\" colspan=\"8\">" << escape_markup(t.sora_error) << "</td></tr>\n";
      continue;
    }
    const SoraAssessment& s = *t.sora;
    h << "<tr><td class=\"l\">" << escape_markup(t.trajectory->name) << "</td><td>"
      << format_number(s.inputs.characteristic_dimension_m) << "</td><td>"
      << format_number(s.inputs.max_speed_mps, 3) << "</td><td>"
      << format_number(s.ground_risk_buffer_m) << "</td><td>"
      << format_number(s.inputs.max_population_density_ppkm2) << "</td><td class=\"l\">"
      << escape_markup(s.igrc.describe()) << "</td><td>"
      << (s.igrc.igrc ? std::to_string(*s.igrc.igrc) : std::string("–")) << "</td><td>"
      << format_number(s.critical_area_m2, 3) << "</td><td>"
      << (s.raw_igrc ? format_number(*s.raw_igrc, 3) : std::string("–")) << "</td></tr>\n";
  }
  h << "</table>\n";

  h << "<h2>Models, parameters and references</h2>\n<table><tr><th class=\"l\">method</th><th "
       "class=\"l\">model</th><th class=\"l\">reference</th></tr>\n";
  for (const std::string& name : args.methods) {
    const MethodInfo* info = method_info(name);
    h << "<tr><td class=\"l\">" << name << "</td><td class=\"l\">" << (info ? info->model : "")
      << "</td><td class=\"l\">" << (info ? info->reference : "") << "</td></tr>\n";
  }
  h << "</table>\n<table><tr><th class=\"l\">parameter</th><th class=\"l\">value</th></tr>\n";
  const auto param = [&](const std::string& name, const std::string& value) {
    h << "<tr><td class=\"l\">" << escape_markup(name) << "</td><td class=\"l\">"
      << escape_markup(value) << "</td></tr>\n";
  };
  const Vehicle& v = m.vehicle;
  param("vehicle",
        v.name + (v.type == VehicleType::fixed_wing ? " (fixed wing)" : " (rotorcraft)"));
  param("mass", format_number(v.mass_kg) + " kg");
  param("cruise speed", format_number(v.cruise_speed_mps) + " m/s");
  param("maximum power", format_number(v.max_power_w) + " W");
  param("failure rates [per flight hour]",
        "ballistic " + plot::format_tick(m.failure_rates.ballistic_per_h) + ", glide " +
            plot::format_tick(m.failure_rates.glide_per_h) + ", parachute " +
            plot::format_tick(m.failure_rates.parachute_per_h) + ", flyaway " +
            plot::format_tick(m.failure_rates.flyaway_per_h));
  param("wind", format_number(m.wind.speed_mps) + " m/s from " +
                    format_number(m.wind.from_rad * 180.0 / M_PI) + "°");
  param("population cell", format_number(m.layers.geometry().cell_m) + " m");
  param("risk map cell, altitude",
        format_number(g.cell_m) + " m, " + format_number(map.flight_altitude_m) + " m");
  param("sheltering (corridors)", args.evaluator.sheltering);
  param("SORA", "JARUS SORA 2.5 (2024), Main Body Table 2 and Annex F");
  h << "</table>\n";

  h << "<script>\n" << script_safe(read_leaflet("leaflet.js")) << "\n</script>\n";
  h << "<script>\nconst RP = " << script_safe(data.dump()) << ";\n"
    << R"JS(
const map = L.map('map', {attributionControl: false, preferCanvas: false});
L.imageOverlay(RP.overlay, RP.bounds, {opacity: 0.8, className: 'rp-overlay'}).addTo(map);
for (const z of RP.zones)
  L.polygon(z.points, {className: 'rp-zone', color: z.kind.startsWith('no-fly') ? '#1438c8' : '#333',
            weight: 1.5, fillOpacity: 0.35}).bindTooltip(z.kind).addTo(map);
for (const t of RP.tracks) {
  L.polyline(t.line, {className: 'rp-trajectory', color: '#1e1e1e', weight: 8, opacity: 0.9})
      .bindTooltip('trajectory ' + t.name).addTo(map);
  for (const p of t.pieces)
    L.polyline(p.points, {className: 'rp-primitive', color: p.colour, weight: 5, opacity: 1})
        .bindPopup(p.popup).addTo(map);
}
for (const k of RP.markers)
  L.circleMarker(k.at, {className: 'rp-marker', radius: 7, color: '#fff', weight: 2,
                 fillColor: k.name === 'start' ? '#00aa00' : '#c800c8', fillOpacity: 1})
      .bindTooltip(k.name, {permanent: true, direction: 'right'}).addTo(map);
map.fitBounds(RP.bounds);
L.control.scale({metric: true, imperial: false}).addTo(map);
document.body.dataset.rpReady = 'yes';
)JS"
    << "</script>\n</body></html>\n";
  return h.str();
}

std::vector<TrajectoryReport> evaluate_all(const Mission& m, const ReportArgs& args,
                                           const RiskScene& scene,
                                           std::optional<FlownReport>& flown) {
  if (m.flown_before)
    flown = FlownReport{m.flown_before->duration_s(), {}};
  std::vector<TrajectoryReport> out;
  for (const NamedTrajectory& t : m.trajectories) {
    TrajectoryReport r;
    r.trajectory = &t;
    r.feasibility = check_feasibility(t.trajectory, m.vehicle, m.reference.alt_m);
    try {
      r.sora = assess_sora(m, t);  // Annex F's TLOS, 1e-6 per flight hour, whatever --tls
    } catch (const InputError& e) {
      r.sora_error = e.what();
    }
    out.push_back(std::move(r));
  }
  for (const std::string& method : args.methods) {
    EvaluatorArgs e = args.evaluator;
    e.method = method;
    args.common.stage("building the " + method + " evaluator");
    const auto evaluator = make_evaluator(e, m, scene, args.common);
    for (TrajectoryReport& r : out) {
      args.common.stage("evaluating trajectory " + r.trajectory->name + " (" + method + ")");
      MethodResult mr;
      mr.method = method;
      if (const auto* pof = dynamic_cast<const PathPofEvaluator*>(evaluator.get())) {
        PathPofResult detailed = pof->evaluate_detailed(r.trajectory->trajectory, scene);
        mr.result = std::move(detailed.result);
        mr.pof_series = std::move(detailed.series);
      } else {
        mr.result = evaluator->evaluate(r.trajectory->trajectory, scene);
      }
      require_finite_result(mr.result.fatalities_per_flight_hour,
                            "the " + method + " risk of trajectory " + r.trajectory->name);
      r.methods.push_back(std::move(mr));
    }
    if (flown)
      flown->fatalities_per_mission.emplace_back(method,
                                                 *api::flown_before_risk(m, *evaluator, scene));
  }
  return out;
}

int run_report(const ReportArgs& args) {
  if (args.out_file.empty() && !args.common.json)
    throw InputError(
        "report: give --out FILE.html for the report, --json for its numbers, or both");
  if (args.methods.empty())
    throw InputError("--method: give at least one evaluator");
  for (const std::string& name : args.methods)
    if (!method_info(name))
      throw InputError("--method: unknown evaluator '" + name + "' (known: dla, sif, pof, map)");
  if (!(args.tls_per_h > 0.0) || !std::isfinite(args.tls_per_h))
    throw InputError("--tls must be a finite number > 0 (fatalities per flight hour)");
  args.common.stage("loading the mission");
  const Mission m = load_mission(args.mission_file);
  if (m.trajectories.empty())
    throw InputError(m.file.string() + ": the mission has no named trajectories to report on");
  const OutputSet check(inputs_of(m, args.common));
  if (!args.out_file.empty())
    check.require_not_input(args.out_file);
  const RiskScene scene = scene_for(m, args.common);
  std::optional<FlownReport> flown;
  const std::vector<TrajectoryReport> all = evaluate_all(m, args, scene, flown);
  args.common.stage("computing the risk map");
  RiskMapOptions options = risk_map_options(m, args.common, std::nullopt);
  options.threshold_per_h = args.tls_per_h;
  const RiskMap map = compute_risk_map(m.layers, m.vehicle, m.wind, m.failure_rates, options);
  nlohmann::json numbers = report_json(m, args, all, map, flown);
  numbers["flown_before"] = flown_json(flown);
  require_finite_json(numbers, "the report");
  if (!args.out_file.empty()) {
    args.common.stage("writing the report");
    OutputSet outputs(inputs_of(m, args.common));
    outputs.stage_text(args.out_file, report_html(m, args, all, map, flown));
    outputs.commit();
  }
  if (args.common.json) {
    nlohmann::json out = numbers;
    if (!args.out_file.empty())
      out["file"] = args.out_file;
    print_json(out);
  } else if (!args.common.quiet) {
    std::cout << "wrote " << args.out_file << " (" << all.size() << " trajectories, "
              << args.methods.size() << " methods)\n";
  }
  return kOk;
}

}  // namespace

void register_report_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "report",
      "One self-contained HTML risk report (works offline): risk map overlay, zones, "
      "trajectories coloured by risk, risk along each route, risk against the TLS, margins, "
      "models and references, SORA 2.5 ground risk class (exit 0 ok, 2 bad input)");
  cmd->add_option("mission", args->mission_file, "Mission file (riskplan-mission/1 YAML)")
      ->required();
  cmd->add_option("--out", args->out_file, "The HTML report to write");
  add_evaluator_options(*cmd, args->evaluator);
  cmd->remove_option(cmd->get_option("--method"));
  cmd->add_option("--method", args->methods,
                  "Evaluators, comma-separated or repeated (dla, sif, pof, map)")
      ->delimiter(',')
      ->capture_default_str();
  add_number_option(*cmd, "--tls", args->tls_per_h,
                    "Target level of safety [fatalities per flight hour]", Domain::positive)
      ->capture_default_str();
  add_common_options(*cmd, args->common);
  cmd->footer(
      "Examples:\n  mission-planner report missions/examples/city_center.yaml --out report.html\n"
      "  mission-planner report missions/examples/coastal_town.yaml --method dla,pof --json");
  cmd->callback([args, &exit_code] {
    exit_code = run_guarded(args->common, [&] { return run_report(*args); });
  });
}

}  // namespace riskplan::cli
