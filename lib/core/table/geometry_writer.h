#pragma once
// Writes an object's geometry group (outline, support, contacts, CoPs and the
// discretisation attributes) and the root provenance attributes, shared by the
// discretize stage and the table writer. See tables/SCHEMA.md.

#include "config/config.h"
#include "model/object_model.h"
#include "pullbounds_internal/h5io.h"

namespace pullbounds::table {

// format, schema version, generator, commit, config name and SHA-256, units,
// conventions, and the config text.
void write_provenance(const h5::Node& root, const config::Config& config, const char* format);
void write_object_geometry(const h5::Node& object_group, const model::ObjectModel& model);

}  // namespace pullbounds::table
