find_package(CGAL REQUIRED)

canyon_library(city
  SOURCES src/height_text.cpp src/footprint.cpp src/ogr_loader.cpp src/city_model.cpp
          src/contact_points.cpp
  PUBLIC_DEPS canyon::geo canyon::core
  PRIVATE_DEPS GDAL::GDAL CGAL::CGAL)
