#pragma once
// What the drawing subcommands (evaluate --png, map, study, report) put on their figures: the
// mission's zones, start and goal, trajectories split per primitive, titles, the risk-along-route
// chart and the --format option.

#include <CLI/CLI.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "riskplan/missions/mission.hpp"
#include "riskplan/plot/figure.hpp"
#include "riskplan/risk/evaluators/evaluator.hpp"
#include "riskplan/risk/evaluators/path_pof.hpp"

namespace riskplan::cli {

/// The target level of safety the figures mark: 1e-6 fatalities per flight hour.
inline constexpr double kTargetLevelPerHour = 1e-6;

/// Adds `--format png|svg|pdf` (default: from each file's extension, else PNG).
CLI::Option* add_format_option(CLI::App& command, std::optional<std::string>& format);
/// The figure format for `file`: --format when given, else by extension.
plot::Format figure_format(const std::filesystem::path& file,
                           const std::optional<std::string>& format);
/// ".png", ".svg" or ".pdf".
std::string figure_extension(plot::Format format);

/// The ground track of each primitive of `trajectory` (points every `step_m` metres, both ends
/// included; hover primitives give their start twice so every piece has 2 points).
std::vector<std::vector<Vec2>> primitive_tracks(const Trajectory& trajectory, double step_m);

/// The mission's context on a map: its frame (lat/lon corners), no-fly zones (hatched blue,
/// named), obstacles taller than `flight_altitude_m` above the ground (hatched dark grey, named;
/// all obstacle cells when no altitude is given), then the start and goal markers. Call after
/// the rasters and tracks, so the markers sit on top.
void add_mission_context(plot::MapFigure& figure, const Mission& mission,
                         std::optional<double> flight_altitude_m = std::nullopt);
/// As above with the no-fly and obstacle masks taken from `layers` (on the mission's grid), for a
/// mission whose layers were left unread at load (LayerLoading::by_window) and read since.
void add_mission_context(plot::MapFigure& figure, const Mission& mission, const Layers& layers,
                         std::optional<double> flight_altitude_m = std::nullopt);
/// Adds every trajectory of `mission` as a risk track coloured by `values[k]` per primitive
/// (empty values: the track in one colour).
void add_trajectory(plot::MapFigure& figure, const NamedTrajectory& trajectory,
                    std::vector<double> values, const std::optional<plot::ColourScale>& scale,
                    double step_m);

/// "Mission city_center · vehicle Mini fixed wing · method dla (000)".
std::string figure_title(const Mission& mission, const std::string& method);

/// Risk along a route against flight time: each primitive's fatalities per flight hour (steps),
/// the cumulative risk (fatalities so far divided by the hours flown so far, which ends at the
/// route's total per flight hour), and for POF each event's series; the TLS as a dashed line.
plot::LineChart route_risk_chart(const Mission& mission, const std::string& method,
                                 const NamedTrajectory& trajectory, const RiskResult& result,
                                 const std::vector<PofSeries>& pof_series = {});

}  // namespace riskplan::cli
