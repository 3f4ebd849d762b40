#pragma once
// Opening a GIS input read-only, for every reader of the project: no file is ever written beside
// an input. GDAL's GML driver otherwise saves the schema it scanned as a `.gfs` sidecar next to
// the file, which as root lands in read-only shared data and changes how later opens read it.

#include <string>

class GDALDataset;

namespace canyon::geo {

// GDALOpenEx(path, flags | GDAL_OF_READONLY) with the options that keep drivers from writing
// beside the input (GML: WRITE_GFS=NO). nullptr when GDAL cannot open it (its last error says
// why). The caller owns the dataset (GDALClose).
GDALDataset* open_gis_readonly(const std::string& path, unsigned gdal_open_flags);

}  // namespace canyon::geo
