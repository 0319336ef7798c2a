// The SIF's size against the energy parameter Pi = V0^2 / (g h0) for several navigation errors,
// at h_hat = h0 / h_p = 30 (000, "Comparison of the Expected Impact Areas", Figs 7 and 8):
// the length L = 3 sigma_x and the width W = 3 sigma_y of the 3-sigma ellipse of the impact
// points, divided by h0, next to the DLA's length and width (000's dashed lines).
//
// 000 prints no values for the non-dimensional errors of its figures; this study uses
// sigma_hat = 0.01, 0.02, 0.05 and 0.1 (Fig. 7: sigma_hat_dh/dt = sigma_hdot / V0, with
// sigma_hat_h = sigma_hat_V = 0.01; Fig. 8: sigma_hat_y = sigma_s / h0 with
// sigma_hat_v = sigma_v / V0 = 0.01, and sigma_hat_v with sigma_hat_y = 0.01) and the Talon's
// span (1.718 m) for the DLA. Level flight at failure, drag-free fall (000), 4000 seeded draws per
// state, the same draws for every state (common random numbers).
//
// Usage: sif_size_study [OUT_DIR]  writes sif_length.csv/.png and sif_width.csv/.png to OUT_DIR
// (default: the current folder) and prints one summary line per curve.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "riskplan/core/csv_writer.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/file_io.hpp"
#include "riskplan/plot/figure.hpp"
#include "riskplan/risk/evaluators/dla_corridor.hpp"
#include "riskplan/risk/evaluators/sif_corridor.hpp"

namespace {

using namespace riskplan;
namespace fs = std::filesystem;

constexpr double kHHat = 30.0;          // 000 Figs 7-8
constexpr double kPersonHeight = 1.8;   // h_p [m], PersonSize default
constexpr double kSpan = 1.718;         // b [m], Talon (missions/data/vehicles.yaml)
constexpr std::size_t kSamples = 4000;  // draws per state
constexpr std::uint64_t kSeed = 7;
const std::vector<double> kPi{0.05, 0.1, 0.25, 0.5, 1, 1.5, 2, 3, 4, 5, 6, 8, 10};

/// Non-dimensional navigation errors (000: sigma_hat).
struct Errors {
  double h = 0.01, v_along = 0.01, hdot = 0.01, s = 0.01, v_cross = 0.01;
};

struct Curve {
  std::string name;
  std::vector<double> value;  // L / h0 or W / h0 per Pi
};

SifStats stats_at(double pi, const Errors& e, const std::vector<std::array<double, 5>>& draws) {
  const double h0 = kHHat * kPersonHeight;
  const double v0 = std::sqrt(pi * kStandardGravity_mps2 * h0);
  SifOptions o;
  o.sigma_altitude_m = e.h * h0;
  o.sigma_airspeed_mps = e.v_along * v0;
  o.sigma_climb_rate_mps = e.hdot * v0;
  o.sigma_cross_track_m = e.s * h0;
  o.sigma_cross_speed_mps = e.v_cross * v0;
  o.samples = kSamples;
  const ParabolicDescent fall(ParabolicParams{1.0, kStandardGravity_mps2});
  return sif_monte_carlo(SifState{v0, h0, 0.0}, o, fall, 0.9, draws);
}

DlaFootprint dla_at(double pi) {
  const double h0 = kHHat * kPersonHeight;
  const ParabolicDescent fall(ParabolicParams{1.0, kStandardGravity_mps2});
  DescentInput in;
  in.altitude_m = h0;
  in.airspeed_mps = std::sqrt(pi * kStandardGravity_mps2 * h0);
  return dla_footprint(fall.descend(in), kSpan, PersonSize{});
}

void write(const fs::path& dir, const std::string& stem, const std::string& what,
           const std::vector<Curve>& curves) {
  std::vector<std::string> header{"pi"};
  for (const Curve& c : curves)
    header.push_back(c.name);
  CsvWriter csv(header);
  for (std::size_t i = 0; i < kPi.size(); ++i) {
    csv.number(kPi[i]);
    for (const Curve& c : curves)
      csv.number(c.value[i]);
    csv.end_row();
  }
  OutputSet outputs;
  outputs.stage_text(dir / (stem + ".csv"), csv.str());
  plot::LineChart chart;
  chart.title = what + " of the 3-sigma SIF, h_hat = 30 (000)";
  chart.x_label = "Pi = V0^2 / (g h0)";
  chart.y_label = what + " / h0";
  for (const Curve& c : curves)
    chart.series.push_back({c.name, kPi, c.value, std::nullopt});
  chart.series.back().colour = plot::Rgb{0, 0, 0};  // the DLA, 000's thick dashed line
  const plot::Image image = chart.render(1000, 600);
  outputs.stage_with(dir / (stem + ".png"),
                     [&image](const fs::path& temp) { plot::write_png(image, temp); });
  outputs.commit();
  for (const Curve& c : curves) {
    std::printf("%s %-28s", stem.c_str(), c.name.c_str());
    for (std::size_t i = 0; i < kPi.size(); ++i)
      if (kPi[i] == 0.5 || kPi[i] == 1 || kPi[i] == 4 || kPi[i] == 10)
        std::printf("  Pi=%-4g %.4f", kPi[i], c.value[i]);
    std::printf("\n");
  }
}

int run(const fs::path& dir) {
  fs::create_directories(dir);
  const auto draws = sif_standard_draws(kSamples, kSeed);
  const double h0 = kHHat * kPersonHeight;
  std::vector<Curve> length, width;
  for (double s : {0.01, 0.02, 0.05, 0.1}) {
    Errors e;
    e.hdot = s;
    Curve c{"sigma_hat_dh/dt " + plot::format_tick(s), {}};
    for (double pi : kPi)
      c.value.push_back(3.0 * stats_at(pi, e, draws).sigma_along_m / h0);
    length.push_back(c);
  }
  for (double s : {0.01, 0.02, 0.05, 0.1}) {
    Errors e;
    e.s = s;
    Curve c{"sigma_hat_y " + plot::format_tick(s), {}};
    for (double pi : kPi)
      c.value.push_back(3.0 * stats_at(pi, e, draws).sigma_cross_m / h0);
    width.push_back(c);
  }
  for (double s : {0.02, 0.05}) {
    Errors e;
    e.v_cross = s;
    Curve c{"sigma_hat_v " + plot::format_tick(s), {}};
    for (double pi : kPi)
      c.value.push_back(3.0 * stats_at(pi, e, draws).sigma_cross_m / h0);
    width.push_back(c);
  }
  Curve dla_l{"DLA length", {}}, dla_w{"DLA width", {}};
  for (double pi : kPi) {
    const DlaFootprint d = dla_at(pi);
    dla_l.value.push_back(d.length_m / h0);
    dla_w.value.push_back(d.width_m / h0);
  }
  length.push_back(dla_l);
  width.push_back(dla_w);
  write(dir, "sif_length", "Length", length);
  write(dir, "sif_width", "Width", width);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc > 1 ? fs::path(argv[1]) : fs::current_path());
  } catch (const riskplan::Error& e) {
    std::cerr << "sif_size_study: " << e.what() << "\n";
    return 2;
  }
}
