canyon_library(gnss
  SOURCES
    src/satellite.cpp
    src/kepler_orbit.cpp
    src/glonass_orbit.cpp
    src/sbas_orbit.cpp
    src/rinex_nav_reader.cpp
    src/almanac.cpp
    src/yuma_reader.cpp
    src/sem_reader.cpp
    src/sp3_reader.cpp
    src/sp3_orbit.cpp
    src/nav_file.cpp
    src/navigation_set.cpp
    src/signal_geometry.cpp
    src/sky.cpp
  PUBLIC_DEPS canyon::geo canyon::core)
