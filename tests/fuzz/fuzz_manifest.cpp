// Delivery manifests, CSV and GeoJSON (the first byte picks which reader sees the rest).
#include "fuzz_input.hpp"
#include "manifest.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const bool geojson = data[0] & 1;
  const std::string path =
      canyon::fuzz::write_input(data + 1, size - 1, geojson ? "m.geojson" : "m.csv");
  canyon::fuzz::expect_clean_failure([&] {
    if (geojson) {
      canyon::planner::read_manifest_geojson(path);
    } else {
      canyon::planner::read_manifest_csv(path);
    }
  });
  return 0;
}
