#pragma once
// The predicted protection level of a probed point: the satellites the model's fix uses, each
// bounded by the error model's bin of its predicted class (an NLOS or diffracted path as nlos),
// elevation and predicted C/N0, in the ARAIM-style horizontal protection level
// (receiver/protection_level.hpp). What a map cell's HPL band will hold for one epoch.

#include "canyon/receiver/error_model.hpp"
#include "canyon/receiver/protection_level.hpp"
#include "point_probe.hpp"

namespace canyon::probe {

receiver::ProtectionLevel predicted_protection_level(const ProbeResult& result,
                                                     const receiver::ErrorModel& model,
                                                     const receiver::IntegrityBudget& budget);

}  // namespace canyon::probe
