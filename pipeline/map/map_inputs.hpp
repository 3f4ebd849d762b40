#pragma once
// Everything a map run shares between its units, loaded once: the city model in the working
// CRS, the scene frame (one origin for the whole area, so every tile sees the satellites at the
// same scene coordinates), the satellites of every epoch of every slot, the receiver envelope.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "canyon/city/city_model.hpp"
#include "canyon/gnss/navigation_set.hpp"
#include "canyon/predict/epoch_model.hpp"
#include "canyon/raytrace/scene_frame.hpp"
#include "canyon/receiver/error_model.hpp"
#include "canyon/receiver/receiver_model.hpp"
#include "cell_integrity.hpp"
#include "job_file.hpp"
#include "map_layout.hpp"

namespace canyon::map {

// Satellites above the mask at the area's centre at one epoch, and the per-cell model of that
// epoch seen from there (see canyon/predict/epoch_model.hpp for why one place serves the area).
struct EpochSky {
  geo::GpsTime time;
  std::vector<std::string> ids;
  std::vector<raytrace::Vec3> scene;       // where the received signal left, in the scene frame
  std::vector<gnss::OrbitSource> sources;  // per satellite: where its orbit came from
  std::vector<double> age_s;               // and its record's age (epoch - reference epoch)
  std::unique_ptr<predict::EpochModel> model;
  IntegritySky integrity;  // the satellites' directions and systems, for protection levels
};

class MapInputs {
 public:
  // Loads the job's buildings and navigation; throws InputError naming the file.
  MapInputs(const job::Job& job, const MapLayout& layout);
  ~MapInputs();

  const job::Job& job() const { return job_; }
  const city::CityModel& model() const { return model_; }
  const raytrace::SceneFrame& frame() const { return *frame_; }
  const receiver::ReceiverModel& receiver_model() const { return *receiver_; }
  // The receiver's error model when the job has [integrity], else null.
  const receiver::ErrorModel* error_model() const {
    return error_model_ ? &*error_model_ : nullptr;
  }
  const std::vector<EpochSky>& epochs(int slot) const {
    return slots_[static_cast<std::size_t>(slot)];
  }
  // Scene elevation of each receiver of a layer (grid order): the local ground + the height
  // (heights_reference ground), or the height as a fixed altitude; `below_ground` marks cells
  // whose ground reaches a fixed altitude (obstacles).
  struct Elevations {
    std::vector<double> z;
    std::vector<std::uint8_t> below_ground;
  };
  Elevations layer_elevations(const raytrace::GridLayer& grid, int height) const;
  // The terrain that may occlude the receivers of a tile (any of its layers).
  raytrace::TerrainOcclusion terrain_occlusion(const store::TileDef& tile) const;
  // The lowest receiver elevation of a height layer anywhere in the area.
  double lowest_z(int height) const;
  // Buildings within this distance of a tile are in its scene (see halo_m()).
  double halo_m() const { return halo_m_; }
  // Digests: of a slot's satellites (ids and scene positions to 1 mm), and of the run-wide
  // parameters a unit depends on (receiver, mask, grid, CP method).
  const std::string& slot_digest(int slot) const {
    return slot_digests_[static_cast<std::size_t>(slot)];
  }
  const std::string& parameters_digest() const { return parameters_digest_; }

 private:
  const job::Job& job_;
  city::CityModel model_;
  std::unique_ptr<raytrace::SceneFrame> frame_;
  std::unique_ptr<receiver::ReceiverModel> receiver_;
  std::optional<receiver::ErrorModel> error_model_;
  std::vector<std::vector<EpochSky>> slots_;
  std::vector<std::string> slot_digests_;
  std::string parameters_digest_;
  double halo_m_ = 0;
  double altitude_offset_ = 0;  // scene z of altitude 0 in the heights' reference
  const MapLayout& layout_;
};

}  // namespace canyon::map
