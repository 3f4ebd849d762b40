find_package(tomlplusplus CONFIG REQUIRED)
find_package(OpenMP REQUIRED)

# Stages of the pipeline, each an internal static library over libs/ (see docs/architecture.md);
# the `canyon` executable is a thin layer of subcommands that parse flags and call them.

# Job files of the map stage.
add_library(canyon_job STATIC job/job_file.cpp)
target_include_directories(canyon_job PUBLIC job)
target_link_libraries(canyon_job PUBLIC canyon::geo canyon::core canyon::receiver canyon::store
                                        canyon::city
                                 PRIVATE canyon::gnss tomlplusplus::tomlplusplus)
canyon_warnings(canyon_job)

# How a store looks in GIS: QGIS styles and project (store decorations), colour classes.
add_library(canyon_gis STATIC gis/qgis_style.cpp gis/style_classes.cpp gis/qgis_project.cpp
                              gis/store_export.cpp)
target_include_directories(canyon_gis PUBLIC gis)
target_link_libraries(canyon_gis PUBLIC canyon::store canyon::core canyon::geo
                                 PRIVATE nlohmann_json::nlohmann_json GDAL::GDAL)
canyon_warnings(canyon_gis)

# The map stage: job -> work units -> rasters + index.
add_library(canyon_map STATIC
  map/map_layout.cpp map/map_inputs.cpp map/tile_scene.cpp map/unit_predictor.cpp map/cell_integrity.cpp
  map/unit_variables.cpp map/progress.cpp map/map_runner.cpp)
target_include_directories(canyon_map PUBLIC map)
target_link_libraries(canyon_map PUBLIC canyon_job canyon::store canyon::predict canyon::raytrace
                                        canyon::receiver canyon::city canyon::gnss canyon::geo
                                        canyon::core
                                 PRIVATE canyon_gis OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json)
canyon_warnings(canyon_map)

# The probe stage: one point, one instant -> ray classes and the per-cell model's fix.
add_library(canyon_probe STATIC probe/point_probe.cpp probe/point_integrity.cpp)
target_include_directories(canyon_probe PUBLIC probe)
target_link_libraries(canyon_probe PUBLIC canyon::predict canyon::city canyon::gnss
                                          canyon::raytrace canyon::receiver canyon::geo
                                          canyon::core)
canyon_warnings(canyon_probe)

# The validation stage: sites x epochs of the probe's prediction, compared with measurements.
add_library(canyon_validate STATIC validate/sites_csv.cpp validate/rank_statistics.cpp
                                    validate/validation.cpp validate/validation_outputs.cpp
                                    validate/store_validation.cpp validate/session_statistics.cpp
                                    validate/session_ceiling.cpp validate/obs_residuals.cpp
                                    validate/obs_validation.cpp validate/obs_summary.cpp
                                    validate/truth_track.cpp validate/summary_json.cpp
                                    validate/obs_validation_reader.cpp
                                    validate/error_model_inputs.cpp validate/obs_integrity.cpp)
target_include_directories(canyon_validate PUBLIC validate)
target_link_libraries(canyon_validate PUBLIC canyon_probe canyon::store canyon::core
                                             nlohmann_json::nlohmann_json
                                      PRIVATE canyon_planner OpenMP::OpenMP_CXX)
canyon_warnings(canyon_validate)

# The plan stage: manifests -> routes over a store's published slots.
add_library(canyon_planner STATIC plan/planner_kind.cpp plan/slot_layers.cpp plan/manifest.cpp
                                   plan/route_planner.cpp plan/departure_window.cpp
                                   plan/plan_writer.cpp plan/mission_waypoints.cpp plan/mission_files.cpp plan/plan_comparison.cpp plan/plan_batch.cpp plan/ka_sweep.cpp plan/json_document.cpp)
target_include_directories(canyon_planner PUBLIC plan)
target_link_libraries(canyon_planner PUBLIC canyon::plan canyon::store canyon::geo canyon::core
                                            OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json)
canyon_warnings(canyon_planner)

# The report stage: store + plan outputs (+ the job) -> static HTML with PNG maps and SVG plots.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo cairo-svg cairo-png)
add_library(canyon_report STATIC
  report/svg_plot.cpp report/map_image.cpp report/plan_outputs.cpp report/report_data.cpp
  report/report_html.cpp report/report_builder.cpp report/validation_section.cpp
  report/obs_validation_section.cpp
  report/comparison_section.cpp)
target_include_directories(canyon_report PUBLIC report)
target_link_libraries(canyon_report PUBLIC canyon_planner canyon_validate canyon_gis canyon::store
                                           canyon::core
                                    PRIVATE canyon_job canyon::city canyon::gnss canyon::receiver
                                            PkgConfig::CAIRO GDAL::GDAL
                                            nlohmann_json::nlohmann_json)
canyon_warnings(canyon_report)

# The one `canyon` executable: a thin layer of subcommands over the stages and libraries.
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
  cli/validate_command.cpp
  cli/errormodel_command.cpp
  cli/receiver_options.cpp
  cli/city_options.cpp
  cli/cli_support.cpp
  cli/command_runner.cpp
  cli/stderr_reporter.cpp)
target_include_directories(canyon PRIVATE cli)
target_link_libraries(canyon PRIVATE canyon_report canyon_validate canyon_probe canyon_map canyon_planner
                                     canyon_gis canyon_job canyon::plan OpenMP::OpenMP_CXX
                                     canyon::receiver canyon::raytrace canyon::city canyon::gnss
                                     canyon::geo canyon::core CLI11::CLI11
                                     nlohmann_json::nlohmann_json GDAL::GDAL)
target_compile_definitions(canyon PRIVATE CANYON_VERSION="${PROJECT_VERSION}")
canyon_warnings(canyon)
