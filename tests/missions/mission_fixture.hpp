#pragma once
// A small valid mission in a temporary folder, shared by the missions tests: a 10 x 10 map of
// 100 m cells (north 0..1000 m, east 0..1000 m) with 10 people per hectare everywhere, a Talon
// and one 10 s straight trajectory. Tests change one thing and check what the loader says.

#include <string>

#include "riskplan/missions/mission.hpp"
#include "riskplan_test/support.hpp"

namespace riskplan::test {

/// The text of the valid mission; the line numbers in the comments are fixed (tests rely on
/// them to check the line a message names).
std::string base_mission_yaml();

/// An ESRI ASCII grid of `rows` x `cols` cells of `cell_m` with its south-west corner at
/// (0, 0) and every cell set to `value`.
std::string uniform_asc(std::size_t rows, std::size_t cols, double cell_m, double value);

/// A temporary folder holding pop.asc (the fixture's population raster).
class MissionFolder {
 public:
  MissionFolder();
  const std::filesystem::path& path() const { return dir_.path(); }
  std::filesystem::path operator/(const std::string& name) const { return dir_ / name; }

  /// Writes `yaml` to mission.yaml in the folder and loads it.
  Mission load(const std::string& yaml, const MissionLoadOptions& options = {}) const;
  /// The message of the riskplan::Error that loading `yaml` throws; fails the test and returns
  /// "" when it loads.
  std::string error_of(const std::string& yaml, const MissionLoadOptions& options = {}) const;

 private:
  TempDir dir_;
};

/// Checks, field by field with exact equality, that two missions are the same (the file they
/// came from excepted). Trajectories (and flown_before) compare by name, source, start,
/// primitives and waypoints.
void expect_same_mission(const Mission& a, const Mission& b);

/// `text` with the first occurrence of `from` replaced by `to`; fails the test when `from` is
/// not in `text`.
std::string replaced(const std::string& text, const std::string& from, const std::string& to);

/// The fixture's mission with its reference at 45 m above the ellipsoid (EGM96's N there is
/// 44.68-44.73 m) and a terrain layer `dem.asc` of 10 m everywhere (written into `folder`),
/// whose entry ends with `terrain_keys` (e.g. ", vertical_datum: egm96").
std::string mission_with_dem_yaml(const MissionFolder& folder, const std::string& terrain_keys);

/// The fixture's mission with a `flown_before` of one 20 m/s primitive of `duration_s` from
/// east 20 m, heading east: 4 s ends at the fixture's start (north 100, east 100 m).
std::string mission_flown_before_yaml(double duration_s);

}  // namespace riskplan::test
