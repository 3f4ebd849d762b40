// SP3 precise orbits: the reader, and the interpolation an SP3 orbit source runs (at each
// sample, between samples and outside them) on whatever the reader accepts.
#include "canyon/gnss/sp3.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = canyon::fuzz::write_input(data, size, "sp3");
  canyon::fuzz::expect_clean_failure([&] {
    const canyon::gnss::Sp3File f = canyon::gnss::read_sp3(path);
    for (const auto& [sat, samples] : f.samples) {
      const canyon::gnss::Sp3Track track{sat, f.path, f.interval_s, samples};
      for (std::size_t k = 0; k < samples.size() && k < 40; ++k) {
        for (double dt : {-1e4, -0.5 * f.interval_s, 0.0, 0.5 * f.interval_s, 1e4}) {
          const auto t = samples[k].time + dt;
          if (!canyon::gnss::sp3_gap(track, t)) (void)canyon::gnss::interpolate(track, t);
          (void)canyon::gnss::sp3_predicted(track, t);
        }
      }
    }
  });
  return 0;
}
