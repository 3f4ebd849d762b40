find_package(tomlplusplus CONFIG REQUIRED)

# Job files of the map stage (internal library of the pipeline).
add_library(canyon_job STATIC job/job_file.cpp)
target_include_directories(canyon_job PUBLIC job)
target_link_libraries(canyon_job PUBLIC canyon::geo canyon::core
                                 PRIVATE canyon::city canyon::gnss canyon::receiver
                                         tomlplusplus::tomlplusplus)
canyon_warnings(canyon_job)

# The map stage: job -> work units -> rasters + index (internal library of the pipeline).
find_package(OpenMP REQUIRED)
add_library(canyon_map STATIC
  map/map_layout.cpp map/map_inputs.cpp map/tile_scene.cpp map/unit_predictor.cpp
  map/progress.cpp map/map_runner.cpp map/qgis_style.cpp map/style_classes.cpp map/qgis_project.cpp)
target_include_directories(canyon_map PUBLIC map)
target_link_libraries(canyon_map PUBLIC canyon_job canyon::store canyon::raytrace canyon::receiver
                                        canyon::city canyon::gnss canyon::geo canyon::core
                                 PRIVATE OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json)
canyon_warnings(canyon_map)

# The plan stage: manifests -> routes over a store's published slots (internal library).
add_library(canyon_planner STATIC plan/slot_layers.cpp plan/manifest.cpp plan/route_planner.cpp
                                   plan/departure_window.cpp plan/plan_writer.cpp
                                   plan/json_document.cpp)
target_include_directories(canyon_planner PUBLIC plan)
target_link_libraries(canyon_planner PUBLIC canyon::plan canyon::store canyon::geo canyon::core OpenMP::OpenMP_CXX
                                            nlohmann_json::nlohmann_json)
canyon_warnings(canyon_planner)

# The report stage: store + plan outputs -> static HTML with PNG maps and SVG plots (cairo).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo cairo-svg cairo-png)
add_library(canyon_report STATIC
  report/svg_plot.cpp report/map_image.cpp report/plan_outputs.cpp report/report_builder.cpp)
target_include_directories(canyon_report PUBLIC report)
target_link_libraries(canyon_report PUBLIC canyon_map canyon_planner canyon::store canyon::core
                                    PRIVATE PkgConfig::CAIRO GDAL::GDAL nlohmann_json::nlohmann_json)
canyon_warnings(canyon_report)

# The one `canyon` executable: a thin layer of subcommands over the libraries.
add_executable(canyon
  cli/main.cpp
  cli/sky_command.cpp
  cli/city_command.cpp
  cli/probe_command.cpp
  cli/envelope_command.cpp
  cli/job_command.cpp
  cli/map_command.cpp
  cli/store_command.cpp
  cli/gridbench_command.cpp
  cli/plan_command.cpp
  cli/sample_command.cpp
  cli/report_command.cpp
  cli/receiver_options.cpp
  cli/city_options.cpp
  cli/cli_support.cpp)
target_include_directories(canyon PRIVATE cli)
target_link_libraries(canyon PRIVATE canyon_report canyon_map canyon_planner canyon_job canyon::plan OpenMP::OpenMP_CXX canyon::receiver canyon::raytrace canyon::city canyon::gnss canyon::geo canyon::core CLI11::CLI11
                                     nlohmann_json::nlohmann_json)
target_compile_definitions(canyon PRIVATE CANYON_VERSION="${PROJECT_VERSION}")
canyon_warnings(canyon)
