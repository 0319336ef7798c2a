#pragma once
// Reads exported vector files back with GDAL/OGR: an independent parser, as GIS tools use.

#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#include <ogrsf_frmts.h>

namespace riskplan::test {

/// One feature as OGR sees it: geometry type name, points (x = lon, y = lat, z) and the
/// value of the "kind" field when there is one.
struct OgrFeature {
  std::string geometry;
  std::vector<OGRPoint> points;
  std::string kind;
};

/// Every feature of every layer of a vector file, in order; empty when OGR cannot open it.
inline std::vector<OgrFeature> read_with_ogr(const std::filesystem::path& file) {
  static std::once_flag once;
  std::call_once(once, [] { GDALAllRegister(); });
  std::vector<OgrFeature> out;
  GDALDataset* ds = static_cast<GDALDataset*>(
      GDALOpenEx(file.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, nullptr, nullptr, nullptr));
  if (!ds)
    return out;
  for (OGRLayer* layer : ds->GetLayers()) {
    for (const auto& f : *layer) {
      OgrFeature item;
      const OGRGeometry* g = f->GetGeometryRef();
      if (g) {
        item.geometry = OGRGeometryTypeToName(wkbFlatten(g->getGeometryType()));
        if (wkbFlatten(g->getGeometryType()) == wkbPoint)
          item.points.push_back(*g->toPoint());
        if (wkbFlatten(g->getGeometryType()) == wkbLineString)
          for (const OGRPoint& p : *g->toLineString())
            item.points.push_back(p);
      }
      const int kind = f->GetFieldIndex("kind");
      if (kind >= 0)
        item.kind = f->GetFieldAsString(kind);
      out.push_back(std::move(item));
    }
  }
  GDALClose(ds);
  return out;
}

}  // namespace riskplan::test
