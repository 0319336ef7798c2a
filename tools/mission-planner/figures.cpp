#include "figures.hpp"

#include <algorithm>
#include <cmath>

#include "riskplan/core/error.hpp"
#include "riskplan/risk/harm/impact_kernel.hpp"

namespace riskplan::cli {

CLI::Option* add_format_option(CLI::App& command, std::optional<std::string>& format) {
  return command
      .add_option("--format", format,
                  "Figure format: png, svg or pdf (default: from the file extension, else png)")
      ->check(CLI::IsMember({"png", "svg", "pdf"}));
}

plot::Format figure_format(const std::filesystem::path& file,
                           const std::optional<std::string>& format) {
  return plot::format_for(file, format ? std::optional(plot::parse_format(*format)) : std::nullopt);
}

std::string figure_extension(plot::Format format) {
  return "." + std::string(plot::to_string(format));
}

std::vector<std::vector<Vec2>> primitive_tracks(const Trajectory& trajectory, double step_m) {
  std::vector<std::vector<Vec2>> out;
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    const Primitive& p = trajectory.primitives()[k];
    const double length = p.ground_length_m();
    const int n = std::max(1, static_cast<int>(std::ceil(length / step_m)));
    std::vector<Vec2> piece;
    for (int i = 0; i <= n; ++i) {
      const double tau = p.duration_s * static_cast<double>(i) / n;
      piece.push_back(trajectory.state_in_primitive(k, tau).position_ned_m.head<2>());
    }
    out.push_back(std::move(piece));
  }
  return out;
}

void add_mission_context(plot::MapFigure& figure, const Mission& m,
                         std::optional<double> flight_altitude_m) {
  add_mission_context(figure, m, m.layers, flight_altitude_m);
}

void add_mission_context(plot::MapFigure& figure, const Mission& m, const Layers& layers,
                         std::optional<double> flight_altitude_m) {
  figure.set_geo_frame(m.frame);
  if (layers.no_fly)
    figure.add_mask(*layers.no_fly, {20, 60, 200}, "no-fly zone (hatched)", "no-fly");
  if (layers.obstacle_height_m) {
    Grid<double> tall(layers.obstacle_height_m->geometry(), 0.0);
    const auto& h = layers.obstacle_height_m->values();
    for (std::size_t i = 0; i < h.size(); ++i)
      tall.values()[i] = h[i] > flight_altitude_m.value_or(0.0) ? 1.0 : 0.0;
    figure.add_mask(tall, {60, 60, 60},
                    flight_altitude_m ? "obstacle above flight altitude" : "obstacle", "obstacle");
  }
  figure.add_marker(m.start.position_ned_m.head<2>(), {0, 170, 0}, "start");
  if (m.goal)
    figure.add_marker(m.goal->pose.position_ned_m.head<2>(), {200, 0, 200}, "goal");
}

void add_trajectory(plot::MapFigure& figure, const NamedTrajectory& t, std::vector<double> values,
                    const std::optional<plot::ColourScale>& scale, double step_m) {
  auto pieces = primitive_tracks(t.trajectory, step_m);
  if (pieces.empty())
    return;
  if (values.size() != pieces.size())
    values.assign(pieces.size(), 0.0);
  figure.add_risk_track(std::move(pieces), std::move(values), scale, t.name);
}

std::string figure_title(const Mission& m, const std::string& method) {
  return "Mission " + m.name + " · vehicle " + m.vehicle.name + " · method " + method;
}

plot::LineChart route_risk_chart(const Mission& m, const std::string& method,
                                 const NamedTrajectory& t, const RiskResult& r,
                                 const std::vector<PofSeries>& pof_series) {
  plot::LineChart chart;
  chart.title =
      "Risk along route " + t.name + " (" + m.name + ", " + m.vehicle.name + ", " + method + ")";
  chart.x_label = "flight time [s]";
  chart.y_label = "fatalities per flight hour";
  chart.log_y = true;
  plot::Series per{"per primitive", {}, {}, plot::series_colour(0)};
  per.steps = true;
  plot::Series cumulative{
      "cumulative (fatalities so far / hours so far)", {}, {}, plot::Rgb{0, 0, 0}};
  double time = 0.0, fatalities = 0.0;
  for (const PrimitiveRisk& p : r.primitives) {
    per.x.push_back(time);
    per.y.push_back(p.fatalities_per_flight_hour);
    time += p.duration_s;
    fatalities += p.fatalities_per_mission;
    cumulative.x.push_back(time);
    cumulative.y.push_back(time > 0.0 ? fatalities / (time / 3600.0) : 0.0);
  }
  per.x.push_back(time);  // the last step's end
  per.y.push_back(r.primitives.empty() ? 0.0 : r.primitives.back().fatalities_per_flight_hour);
  chart.series.push_back(per);
  for (std::size_t k = 0; k < pof_series.size(); ++k) {
    const PofSeries& s = pof_series[k];
    plot::Series e{"POF " + std::string(to_string(s.event)), s.time_s, s.fatalities_per_flight_hour,
                   plot::series_colour(k + 1)};
    chart.series.push_back(std::move(e));
  }
  chart.series.push_back(cumulative);
  bool positive = false;
  for (const auto& s : chart.series)
    positive = positive || std::ranges::any_of(s.y, [](double y) { return y > 0.0; });
  chart.log_y = positive;
  if (positive)
    chart.reference_lines.push_back({kTargetLevelPerHour, "TLS 1e-6 per flight hour"});
  chart.notes.push_back("Total: " + plot::format_tick(r.fatalities_per_flight_hour) +
                        " fatalities per flight hour, " +
                        plot::format_tick(r.fatalities_per_mission) + " per mission over " +
                        plot::format_tick(r.duration_s) + " s.");
  return chart;
}

}  // namespace riskplan::cli
