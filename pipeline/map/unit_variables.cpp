#include "unit_variables.hpp"

namespace canyon::map {

const std::vector<MapVariable>& map_variables() {
  static const std::vector<MapVariable> v = {
      {"error_max_m", "m", "worst horizontal positioning error over the slot's epochs",
       &UnitResult::error_max_m},
      {"error_mean_m", "m", "mean horizontal positioning error over the slot's epochs with a fix",
       &UnitResult::error_mean_m},
      {"cp", "",
       "contact points: buildings whose walls are within the error radius (the job's "
       "contact.error_stat of the error over the slot)",
       &UnitResult::cp},
      {"n_sats_used", "", "fewest satellites used in a fix over the slot's epochs",
       &UnitResult::n_sats_used},
      {"hdop", "", "worst HDOP over the slot's epochs", &UnitResult::hdop},
      {"ground_m", "m",
       "ground elevation under the cell (the city model's vertical reference): where a layer "
       "above the ground lies, and where take-off and landing start",
       &UnitResult::ground_m},
      {"error_p50_m", "m",
       "median horizontal positioning error over the slot's epochs with a fix (linear "
       "interpolation between order statistics)",
       &UnitResult::error_p50_m},
      {"error_p95_m", "m",
       "95th percentile of the horizontal positioning error over the slot's epochs with a fix",
       &UnitResult::error_p95_m},
      {"nofix_frac", "", "fraction of the slot's epochs without a fix", &UnitResult::nofix_frac},
      {"hpl_p95_m", "m",
       "95th percentile of the horizontal protection level (ARAIM-style solution separation, "
       "the job's [integrity] budget and the receiver's error model) over the slot's epochs "
       "that have one",
       &UnitResult::hpl_p95_m, true},
      {"hpl_max_m", "m", "largest horizontal protection level over the slot's epochs that have one",
       &UnitResult::hpl_max_m, true},
      {"availability", "",
       "fraction of the slot's epochs with a horizontal protection level within the job's "
       "[integrity] alert_limit_m (an epoch without a fix or a protection level is unavailable)",
       &UnitResult::availability, true},
  };
  return v;
}

std::vector<MapVariable> unit_bands(bool integrity) {
  std::vector<MapVariable> out;
  for (const MapVariable& m : map_variables())
    if (integrity || !m.integrity) out.push_back(m);
  return out;
}

std::vector<store::VariableDef> unit_variables(bool integrity) {
  std::vector<store::VariableDef> out;
  int band = 0;
  for (const MapVariable& m : unit_bands(integrity))
    out.push_back(
        {std::string(m.name), std::string(m.unit), std::string(m.description), "values", ++band});
  // The mask's description lists its bits as the mask file's metadata does.
  std::string bits = "bit flags:";
  for (std::size_t b = 0; b < kMaskBits.size(); ++b)
    bits += (b ? ", " : " ") + std::to_string(1 << b) + " " + std::string(kMaskBits[b]);
  out.push_back({"mask", "", bits, "mask", 1});
  return out;
}

void write_unit(store::TileStore& store, const MapLayout& layout, const UnitRef& u,
                const std::string& fp, const UnitResult& r, long run, double seconds) {
  const Tile& t = layout.tiles()[static_cast<std::size_t>(u.tile)];
  store::UnitData d;
  d.grid.crs_wkt = layout.area().crs_wkt;
  d.grid.pixel = layout.resolution();
  d.grid.left = layout.area().origin_x + static_cast<double>(t.col0) * d.grid.pixel;
  d.grid.top = layout.area().origin_y + static_cast<double>(t.row0 + t.ny) * d.grid.pixel;
  d.grid.cols = r.cols;
  d.grid.rows = r.rows;
  const std::vector<MapVariable> bands = unit_bands(r.integrity);
  const std::vector<store::VariableDef> vars = unit_variables(r.integrity);
  for (std::size_t b = 0; b < bands.size(); ++b)
    d.bands.push_back(
        {vars[b].name, vars[b].unit, vars[b].description, (r.*bands[b].member).data()});
  d.nodata = kNoData;
  d.mask_name = "mask";
  d.mask = r.mask.data();
  d.mask_bits.assign(kMaskBits.begin(), kMaskBits.end());
  store::UnitRow row;
  row.key = layout.key(u);
  row.fingerprint = fp;
  row.run_id = run;
  row.compute_s = seconds;
  row.cells = static_cast<long>(r.cols) * r.rows;
  row.obstacle_cells = r.obstacle_cells;
  row.nofix_cells = r.nofix_cells;
  store.write_unit(row, d, vars);
}

}  // namespace canyon::map
