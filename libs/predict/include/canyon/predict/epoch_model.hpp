#pragma once
// The one per-cell prediction of canyon, used by the map stage for every cell of a layer and by
// `canyon probe` for one point: ray classes -> pseudorange errors (the correlator envelope for
// MULTIPATH, the extra path for NLOS) -> which signals the receiver uses (mask, C/N0 mask,
// NLOS exclusion) -> least-squares fix (RAIM where the profile has it) -> PDOP mask -> the
// open-sky error floor.
//
// An EpochModel holds everything shared by the cells of one epoch seen from one place: the
// satellites' lines of sight, weights and C/N0 verdicts, and the linear fixer. The map builds
// one per epoch for its whole area, seen from the area's centre (the parallax across 1 km moves
// a line of sight by 5e-5 rad: 1 mm of fix error for a 20 m pseudorange error, and C/N0 by
// < 0.01 dB); the probe builds one at its point. Immutable after construction: thread-safe.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "canyon/raytrace/diffraction.hpp"
#include "canyon/raytrace/scene.hpp"
#include "canyon/receiver/linear_fixer.hpp"
#include "canyon/receiver/receiver_model.hpp"

namespace canyon::predict {

// One epoch's satellites as seen from the place the model is built for.
struct EpochSatellites {
  std::vector<Eigen::Vector3d> los_enu;  // unit vectors place -> satellite, local ENU
  std::vector<int> systems;              // constellation keys (RINEX letters; one clock each)
  std::vector<int> prns;                 // with the system: which signals the satellite has
  std::vector<double> elevation_rad;     // for the mask, weights and C/N0
  std::vector<double> range_m;           // for the C/N0 link budget
};

// What happened to one satellite's signal at a cell (filled on request: the probe lists it).
struct SatelliteOutcome {
  bool used = false;
  // The receiver would track the signal: a path (direct, reflected or diffracted) at a C/N0 the
  // receiver can track (whether or not the fix then uses it).
  bool tracked = false;
  double weight = 0;
  double error_m = 0;   // pseudorange error (0 for LOS; meaningless when blocked)
  double cn0_dbhz = 0;  // modelled C/N0 of the tracked signal (the reflection's when NLOS)
  double reflection_loss_db = NAN;   // the reflection's power below the direct signal, if any
  double diffraction_loss_db = NAN;  // the diffracted signal's, if one is tracked
  receiver::Signal signal = receiver::Signal::L1CA;
  const char* reason = "";  // why not used: blocked, below mask, below C/N0 mask, ...
};

// One cell's rays, in the ray tracer's layout (satellite s at [s * stride]): class, the
// reflection's extra path and wall (index into `walls`; -1 without a reflection). Without
// walls the reflections are taken at the fixed attenuation.
struct CellRays {
  const raytrace::SignalClass* cls = nullptr;
  const float* extra_m = nullptr;
  const std::int32_t* wall = nullptr;
  std::size_t stride = 1;
  const std::vector<raytrace::Wall>* walls = nullptr;
  // Roof-edge diffraction paths of BLOCKED and NLOS rays (receiver.diffraction), or none.
  const raytrace::DiffractionPath* diffraction = nullptr;
  // Code tracking noise, or none: one standard normal draw per satellite (in satellite order,
  // not strided), scaled by the DLL thermal noise at the tracked signal's C/N0 and added to its
  // pseudorange error (what makes a static receiver's fix wander from second to second).
  const double* code_noise = nullptr;
  // The wall an NLOS ray's signal met first when it is a double reflection (`wall` is then the
  // one seen from the receiver; raytrace/double_reflection.hpp), -1 for a single one; or none.
  const std::int32_t* far_wall = nullptr;
};

struct CellPrediction {
  bool fix = false;          // a fix the receiver reports (solved, and within the PDOP mask)
  std::string reason;        // why not, when !fix
  double error_h_m = 0;      // horizontal error with the open-sky floor (what the map stores)
  double fix_error_h_m = 0;  // the least-squares fix's horizontal error alone
  Eigen::Vector3d error_enu{0, 0, 0};  // fix - truth, ENU
  double hdop = 0, pdop = 0;
  int n_used = 0;
  int raim_excluded = 0;
  bool raim_alarm = false;
};

class EpochModel {
 public:
  EpochModel(const receiver::ReceiverModel& receiver, const EpochSatellites& satellites);

  std::size_t satellites() const { return weight_.size(); }

  // Per-cell working storage (one per thread), so a prediction allocates nothing.
  struct Scratch {
    std::vector<std::uint8_t> used;
    std::vector<double> error, weight;
    // Per satellite, the last wall a reflection of it came off and what depends on that pair
    // alone (loss; an NLOS signal's C/N0, weight and tracking): neighbouring cells mostly see a
    // satellite off the same wall, and the loss and weight cost a log10, a pow and a sqrt each.
    struct WallMemo {
      std::int32_t wall = -1;
      bool nlos_ready = false, nlos_tracked = false;
      double loss_db = 0, nlos_cn0 = 0, nlos_weight = 0;
    };
    std::vector<WallMemo> walls;
    std::uint64_t model = 0;  // the EpochModel (serial) and walls the memo is of
    const void* wall_list = nullptr;
    // A cell whose every ray is LOS or BLOCKED (no reflection) has the prediction of every
    // other such cell with the same satellites blocked: nothing else of the cell enters it. Most
    // cells of a layer above most roofs, and neighbouring cells below them, share such a
    // pattern; the fix of one is kept for the rest (bit for bit the same answer).
    struct Pattern {
      std::uint64_t blocked[2];  // bit s: satellite s BLOCKED (at most kPatternSatellites)
      bool operator==(const Pattern& o) const {
        return blocked[0] == o.blocked[0] && blocked[1] == o.blocked[1];
      }
    };
    struct PatternHash {
      std::size_t operator()(const Pattern& p) const {
        return static_cast<std::size_t>((p.blocked[0] * 0x9E3779B97F4A7C15ull) ^
                                        (p.blocked[1] * 0xC2B2AE3D27D4EB4Full));
      }
    };
    struct PatternPrediction {
      CellPrediction prediction;
      std::vector<SatelliteOutcome> outcomes;  // each satellite's (for callers that ask)
    };
    using Patterns = std::unordered_map<Pattern, PatternPrediction, PatternHash>;
    Patterns patterns;
    // The last cell's entry (a neighbour's, mostly); entries stay in place as the map grows.
    const Patterns::value_type* last_pattern = nullptr;
    std::uint64_t pattern_model = 0;  // the EpochModel (serial) the patterns are of
  };

  // The prediction at a cell. With `outcomes` (one per satellite), each signal's fate is
  // written there.
  CellPrediction predict(const CellRays& rays, Scratch& scratch,
                         SatelliteOutcome* outcomes = nullptr) const;
  // Satellites up to which a cell's pattern of blocked rays is remembered (Scratch::Pattern).
  static constexpr std::size_t kPatternSatellites = 128;
  // Patterns remembered per Scratch and model; past that a cell's prediction is computed
  // afresh. The bound caps the memory: an entry holds an outcome per satellite (~56 B), so at
  // most ~30 MB per thread with 128 satellites, ~7 MB with 30.
  static constexpr std::size_t kMaxPatterns = 1 << 12;
  // Without walls: reflections at the fixed attenuation.
  CellPrediction predict(const raytrace::SignalClass* cls, const float* extra_m, std::size_t stride,
                         Scratch& scratch, SatelliteOutcome* outcomes = nullptr) const {
    return predict(CellRays{cls, extra_m, nullptr, stride, nullptr}, scratch, outcomes);
  }

 private:
  // The prediction itself (predict() without the pattern memo).
  CellPrediction predict_afresh(const CellRays& rays, Scratch& scratch,
                                SatelliteOutcome* outcomes) const;

  const receiver::ReceiverModel& rx_;
  const receiver::ReceiverSettings& settings_;
  std::uint64_t serial_;  // unique per model: a Scratch's wall memo is of one model only
  receiver::LinearFixer fixer_;
  std::vector<receiver::Signal> signal_;
  std::vector<double> inv_sqrt_lambda_;  // 1 / sqrt(carrier wavelength [m]): v from v sqrt(lambda)
  std::vector<Eigen::Vector2d> los_h_;   // horizontal part of the line of sight (east, north)
  // Per satellite: elevation, weight of the direct signal and of an NLOS signal at the fixed
  // attenuation, C/N0 of both, and the antenna's LHCP/RHCP ratio (Fresnel reflections).
  std::vector<double> elevation_, weight_, weight_reflected_, cn0_direct_, cn0_reflected_,
      cross_polar_;
  std::vector<std::uint8_t> above_mask_, system_used_, direct_ok_, reflected_ok_;
};

}  // namespace canyon::predict
