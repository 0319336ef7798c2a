#include "riskplan/missions/mission.hpp"

#include <algorithm>
#include <cctype>

#include "mission_format.hpp"

namespace riskplan {

const GridGeometry& Mission::map_geometry() const {
  return unread_map_geometry ? *unread_map_geometry : layers.geometry();
}

bool Mission::has_unread_layers() const {
  return std::any_of(layer_sources.begin(), layer_sources.end(),
                     [](const LayerSource& s) { return s.by_window; });
}

const NamedTrajectory* Mission::find_trajectory(const std::string& name) const {
  const auto it = std::find_if(trajectories.begin(), trajectories.end(),
                               [&](const NamedTrajectory& t) { return t.name == name; });
  return it == trajectories.end() ? nullptr : &*it;
}

const LayerSource* Mission::layer_source(std::string_view name) const {
  for (const LayerSource& s : layer_sources) {
    if (s.layer == name)
      return &s;
  }
  return nullptr;
}

std::string Mission::unused_trajectory_name(const std::string& name) const {
  std::string out = name;
  for (std::size_t n = 2; find_trajectory(out) != nullptr; ++n)
    out = name + " (" + std::to_string(n) + ")";
  return out;
}

std::vector<std::filesystem::path> Mission::input_files() const {
  std::vector<std::filesystem::path> out;
  if (!file.empty())
    out.push_back(file);
  for (const LayerSource& source : layer_sources) {
    out.push_back(source.file);
    std::string ext = source.file.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext != ".shp")
      continue;
    for (const char* companion : {".shx", ".dbf", ".prj", ".cpg"}) {
      std::filesystem::path other = source.file;
      other.replace_extension(companion);
      std::error_code ec;
      if (std::filesystem::exists(other, ec))
        out.push_back(other);
    }
  }
  return out;
}

namespace missions_detail {
namespace {

bool has_extension(const std::filesystem::path& file,
                   std::initializer_list<std::string_view> extensions) {
  std::string ext = file.extension().string();
  for (char& c : ext)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return std::find(extensions.begin(), extensions.end(), ext) != extensions.end();
}

}  // namespace

bool is_vector_file(const std::filesystem::path& file) {
  return has_extension(file, {".geojson", ".json", ".kml", ".shp", ".gpkg"});
}

bool is_raster_file(const std::filesystem::path& file) {
  return has_extension(file, {".asc", ".tif", ".tiff", ".csv"});
}

}  // namespace missions_detail
}  // namespace riskplan
