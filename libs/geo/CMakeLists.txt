canyon_library(geo
  SOURCES src/ellipsoid.cpp src/local_frame.cpp src/time.cpp src/iso8601.cpp src/crs.cpp
          src/geoid.cpp src/gis_open.cpp
  PUBLIC_DEPS canyon::core Eigen3::Eigen
  PRIVATE_DEPS GDAL::GDAL)
