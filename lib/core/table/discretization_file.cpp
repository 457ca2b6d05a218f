#include "table/discretization_file.h"

#include "io/atomic_output.h"
#include "pullbounds/table_schema.h"
#include "table/geometry_writer.h"

namespace pullbounds::table {

void write_discretization(const config::Config& config, const std::vector<model::ObjectModel>& models,
                          const std::string& path) {
  io::AtomicOutput out(path);
  {
    h5::File file = h5::File::create(out.temporary_path());
    const h5::Node root = file.root();
    write_provenance(root, config, schema::kFormatDiscretization);
    h5::Handle objects = h5::create_group(root, schema::kObjects);
    const h5::Node objects_node{objects.id(), path, std::string("/") + schema::kObjects};
    for (const auto& m : models) {
      h5::Handle g = h5::create_group(objects_node, m.spec.name);
      write_object_geometry(h5::Node{g.id(), path, objects_node.path + "/" + m.spec.name}, m);
    }
    file.close();
  }
  out.commit();
}

}  // namespace pullbounds::table
