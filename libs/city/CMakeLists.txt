find_package(CGAL REQUIRED)

canyon_library(city
  SOURCES src/height_text.cpp src/footprint.cpp src/ogr_loader.cpp src/city_model.cpp
          src/contact_points.cpp src/terrain.cpp src/terrain_dem.cpp src/terrain_tin.cpp
          src/solid_columns.cpp src/snap.cpp src/footprint_contains.cpp
          src/kml_outline.cpp
  PUBLIC_DEPS canyon::geo canyon::core
  PRIVATE_DEPS GDAL::GDAL CGAL::CGAL)
