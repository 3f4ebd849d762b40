// Moving AI benchmark maps and scenario files.
#include "canyon/plan/moving_ai.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const bool scen = data[0] & 1;
  const std::string path = canyon::fuzz::write_input(data + 1, size - 1, scen ? "s.scen" : "m.map");
  canyon::fuzz::expect_clean_failure([&] {
    if (scen) {
      canyon::plan::read_moving_ai_scen(path);
    } else {
      canyon::plan::read_moving_ai_map(path);
    }
  });
  return 0;
}
