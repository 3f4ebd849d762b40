cmake_minimum_required(VERSION 3.25)
project(canyon VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "GNSS urban-canyon error maps and drone route planning")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CANYON_WERROR "Treat project warnings as errors" OFF)
option(CANYON_BUILD_TESTS "Build the test suite" ON)
option(CANYON_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(CANYON_FUZZ "Build the libFuzzer targets (clang; see the fuzz preset)" OFF)

# ccache pays off on a 2-core machine where the same TUs are rebuilt often.
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(CanyonTargets)

find_package(GDAL CONFIG REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(ZLIB REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)

# The executable lands at <build>/canyon (a fixed point other tools rely on).
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")

add_subdirectory(libs)
add_subdirectory(pipeline)

# Shared, read-only data beside the checkout (see datasets/README.md).
set(CANYON_SHARED_DATASETS "${PROJECT_SOURCE_DIR}/../shared/datasets"
    CACHE PATH "Directory holding the shared GNSS/city/grid datasets")

if(CANYON_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(CANYON_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

if(CANYON_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

add_custom_target(demo
  COMMAND bash "${PROJECT_SOURCE_DIR}/jobs/demo.sh" "$<TARGET_FILE:canyon>"
  DEPENDS canyon
  WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
  USES_TERMINAL
  COMMENT "Running the demo job on the shared data")
# The second demo city (PLATEAU Shibuya: terrain, raised viaducts), ~5 min on 2 cores.
add_custom_target(demo-shibuya
  COMMAND bash "${PROJECT_SOURCE_DIR}/jobs/shibuya.sh" "$<TARGET_FILE:canyon>"
  DEPENDS canyon
  WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
  USES_TERMINAL
  COMMENT "Running the Shibuya demo job on the shared data")
