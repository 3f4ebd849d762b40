#pragma once
// Facts about the constellations that more than one library needs (the orbit code and the
// receiver model), kept in one place.

namespace canyon::geo {

// BeiDou's geostationary satellites: PRNs C01-C05 and C59-C63 (BDS-SIS-ICD-B1I-3.0, section
// 5.3: the GEO satellites broadcast the D2 navigation message; their orbit is evaluated in a
// frame rotated by -5 degrees, ICD table 5-11).
constexpr bool is_beidou_geo_prn(int prn) {
  return prn <= 5 || prn >= 59;
}

}  // namespace canyon::geo
