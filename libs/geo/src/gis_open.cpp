#include "canyon/geo/gis_open.hpp"

#include <gdal_priv.h>

#include <mutex>

namespace canyon::geo {

GDALDataset* open_gis_readonly(const std::string& path, unsigned gdal_open_flags) {
  static std::once_flag once;
  std::call_once(once, [] { GDALAllRegister(); });
  // Options only for the driver that knows them: others would warn about an unknown option.
  const char* gml_options[] = {"WRITE_GFS=NO", nullptr};
  GDALDriverH driver = GDALIdentifyDriverEx(path.c_str(), gdal_open_flags, nullptr, nullptr);
  const bool is_gml = driver && std::string(GDALGetDriverShortName(driver)) == "GML";
  return static_cast<GDALDataset*>(GDALOpenEx(path.c_str(), gdal_open_flags | GDAL_OF_READONLY,
                                              nullptr, is_gml ? gml_options : nullptr, nullptr));
}

}  // namespace canyon::geo
