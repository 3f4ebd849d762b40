find_package(OpenSSL REQUIRED)

canyon_library(core
  SOURCES src/error.cpp src/line_reader.cpp src/numbers.cpp src/digest.cpp src/markup.cpp
          src/csv.cpp src/reporter.cpp src/top_values.cpp
  PRIVATE_DEPS ZLIB::ZLIB OpenSSL::Crypto)
