# The one `canyon` executable: a thin layer of subcommands over the libraries.
add_executable(canyon
  cli/main.cpp
  cli/sky_command.cpp
  cli/city_command.cpp
  cli/probe_command.cpp
  cli/envelope_command.cpp
  cli/receiver_options.cpp
  cli/city_options.cpp
  cli/cli_support.cpp)
target_include_directories(canyon PRIVATE cli)
target_link_libraries(canyon PRIVATE canyon::receiver canyon::raytrace canyon::city canyon::gnss canyon::geo canyon::core CLI11::CLI11
                                     nlohmann_json::nlohmann_json)
target_compile_definitions(canyon PRIVATE CANYON_VERSION="${PROJECT_VERSION}")
canyon_warnings(canyon)
