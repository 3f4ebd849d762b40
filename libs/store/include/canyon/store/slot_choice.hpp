#pragma once
// How a user names a slot of a store, the same for every command (report, sample, plan,
// validate --store, store export): by its id ("20260427T140000Z", as store info lists it) or by
// an instant inside it, in any form canyon reads times (ISO 8601 with Z, an offset such as
// +02:00, or a GNSS scale such as "2026-04-27T15:00:10 GPST"). A slot contains the instants
// start <= t < end, compared as times (not as text), so every scale picks the same slot.

#include <optional>
#include <string>

#include "canyon/store/store_types.hpp"

namespace canyon::store {

class SlotChoice {
 public:
  // Throws std::invalid_argument saying what a slot is named by when `text` is neither a slot
  // id nor a time canyon reads (callers report it as bad usage).
  static SlotChoice parse(const std::string& text);

  const std::string& text() const { return text_; }  // as the user gave it
  bool is_id() const { return !instant_ns_; }
  bool matches(const SlotDef& slot) const;

 private:
  std::string text_;
  std::optional<long long> instant_ns_;  // an instant (geo::GpsTime::ns()); none: an id
};

// A slot's id from its start ("2026-04-27T14:00:00Z" -> "20260427T140000Z"): what the map stage
// names slots by, and what SlotChoice recognises as an id.
std::string slot_id_from_start(const std::string& start_utc);

}  // namespace canyon::store
