#include "unit_variables.hpp"

namespace canyon::map {

const std::vector<store::VariableDef>& unit_variables() {
  static const std::vector<store::VariableDef> v = {
      {"error_max_m", "m", "worst horizontal positioning error over the slot's epochs", "values",
       1},
      {"error_mean_m", "m", "mean horizontal positioning error over the slot's epochs with a fix",
       "values", 2},
      {"cp", "",
       "contact points: buildings whose walls are within the error radius (the job's "
       "contact.error_stat of the error over the slot)",
       "values", 3},
      {"n_sats_used", "", "fewest satellites used in a fix over the slot's epochs", "values", 4},
      {"hdop", "", "worst HDOP over the slot's epochs", "values", 5},
      {"ground_m", "m",
       "ground elevation under the cell (the city model's vertical reference): where a layer "
       "above the ground lies, and where take-off and landing start",
       "values", 6},
      {"error_p50_m", "m",
       "median horizontal positioning error over the slot's epochs with a fix (linear "
       "interpolation between order statistics)",
       "values", 7},
      {"error_p95_m", "m",
       "95th percentile of the horizontal positioning error over the slot's epochs with a fix",
       "values", 8},
      {"nofix_frac", "", "fraction of the slot's epochs without a fix", "values", 9},
      {"mask", "",
       "bit flags: 1 obstacle (inside a building), 2 no fix at any epoch, "
       "4 no fix at some epochs",
       "mask", 1},
  };
  return v;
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
  const std::vector<const std::vector<float>*> values = {
      &r.error_max_m, &r.error_mean_m, &r.cp,          &r.n_sats_used, &r.hdop,
      &r.ground_m,    &r.error_p50_m,  &r.error_p95_m, &r.nofix_frac};
  const auto& vars = unit_variables();
  for (std::size_t b = 0; b < values.size(); ++b)
    d.bands.push_back({vars[b].name, vars[b].unit, vars[b].description, values[b]->data()});
  d.nodata = kNoData;
  d.mask_name = "mask";
  d.mask = r.mask.data();
  d.mask_bits = {"obstacle: inside a building at this height", "no fix at any epoch",
                 "no fix at some epochs"};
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
