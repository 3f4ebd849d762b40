// Navigation inputs through the format detector: RINEX nav 2/3/4 (plain or gzip), YUMA, SEM.
#include "canyon/gnss/nav_file.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = canyon::fuzz::write_input(data, size, "nav");
  canyon::fuzz::expect_clean_failure([&] {
    canyon::gnss::NavigationSet nav;
    canyon::gnss::load_nav_file(nav, path, canyon::geo::parse_iso8601("2026-04-27T14:00:00Z"));
    nav.finalize();
  });
  return 0;
}
