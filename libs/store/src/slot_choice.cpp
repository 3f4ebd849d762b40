#include "canyon/store/slot_choice.hpp"

#include <regex>
#include <stdexcept>

#include "canyon/geo/time.hpp"

namespace canyon::store {
namespace {

// What slot_id_from_start() makes: the UTC start in ISO 8601's basic format.
bool looks_like_slot_id(const std::string& text) {
  static const std::regex id(R"(\d{8}T\d{6}(\.\d+)?Z)");
  return std::regex_match(text, id);
}

long long ns(const std::string& iso) {
  return geo::parse_iso8601(iso).ns();
}

}  // namespace

std::string slot_id_from_start(const std::string& start_utc) {
  std::string out;
  for (char c : start_utc)
    if (c != '-' && c != ':') out.push_back(c);
  return out;
}

SlotChoice SlotChoice::parse(const std::string& text) {
  SlotChoice c;
  c.text_ = text;
  if (looks_like_slot_id(text)) return c;
  try {
    c.instant_ns_ = geo::parse_iso8601(text).ns();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("'" + text +
                                "' is neither a slot id (e.g. 20260427T140000Z, see canyon store "
                                "info) nor an instant inside a slot (" +
                                e.what() + ")");
  }
  return c;
}

bool SlotChoice::matches(const SlotDef& slot) const {
  if (!instant_ns_) return slot.id == text_;
  return ns(slot.start_utc) <= *instant_ns_ && *instant_ns_ < ns(slot.end_utc);
}

}  // namespace canyon::store
