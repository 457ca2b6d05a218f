#pragma once
// The table: a complete sweep and its fits (fit/sweep_fits.h) as the
// versioned HDF5 table of tables/SCHEMA.md, written atomically (nothing at
// `path` unless the whole table was written). The same inputs always give
// the same bytes.

#include "config/config.h"
#include "fit/sweep_fits.h"
#include "model/object_model.h"
#include "sweep/sweep.h"

#include <string>
#include <vector>

namespace pullbounds::table {

// Throws std::invalid_argument when the fits, the sweep and the config
// differ in their task count; I/O errors as std::runtime_error naming `path`.
void write_table(const config::Config& config, const std::vector<model::ObjectModel>& models,
                 const sweep::SweepResult& sweep, const fit::SweepFits& fits, const std::string& path);

}  // namespace pullbounds::table
