#pragma once
// The error model's bin (receiver/error_model.hpp) of a signal the per-cell prediction used:
// its ray class as the model's class (LOS, MULTIPATH, and anything else used, an NLOS path, as
// nlos), its elevation and its predicted C/N0 (0, no prediction: the lowest C/N0 bin). One rule
// for the map's integrity bands and `canyon probe --error-model`.

#include <cmath>

#include "canyon/raytrace/scene.hpp"
#include "canyon/receiver/error_model.hpp"

namespace canyon::predict {

inline const receiver::ErrorBin& predicted_bin(const receiver::ErrorModel& model,
                                               raytrace::SignalClass cls, double el_deg,
                                               double cn0_dbhz) {
  const receiver::ErrorClass c = cls == raytrace::SignalClass::LOS ? receiver::ErrorClass::Los
                                 : cls == raytrace::SignalClass::MULTIPATH
                                     ? receiver::ErrorClass::Multipath
                                     : receiver::ErrorClass::Nlos;
  return model.bound(c, el_deg, cn0_dbhz > 0 ? cn0_dbhz : NAN);
}

}  // namespace canyon::predict
