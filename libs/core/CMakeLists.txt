canyon_library(core
  SOURCES src/error.cpp src/line_reader.cpp src/numbers.cpp
  PRIVATE_DEPS ZLIB::ZLIB)
