#pragma once
// The report's planner comparisons, from what `canyon plan` wrote (plan_comparison.hpp,
// ka_sweep.hpp): every planner on the same requests at each height (the paper's Table 3) and
// each at its chosen height (Table 4's rule), with the paired differences against conventional
// A* and their bootstrap 95 % intervals; the ka sweep (Table 5) as a table and an SVG
// trade-off curve. Cells are the CSV files' own text, so the report and the files agree.

#include <sstream>
#include <string>

#include "plan_outputs.hpp"

namespace canyon::report {

// Writes the section's HTML into `body` (nothing for a plan without comparison.csv) and, with
// a ka sweep, plots/ka_sweep.svg under `out_dir`; returns how many plots it wrote.
int write_comparison_section(std::ostringstream& body, const CsvRows& comparison,
                             const CsvRows& paired, const CsvRows& ka_sweep,
                             const std::string& out_dir);

}  // namespace canyon::report
