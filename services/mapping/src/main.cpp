// mapping: loads a map_server map, publishes it, folds laser scans into it and publishes the changes.
#include "dtrrt/runtime/node_main.hpp"
#include "mapping_node.hpp"
#include "mapping_params.hpp"

int main(int argc, char** argv) {
  using namespace dtrrt;
  return runtime::runNodeMain<mapping::MappingNode, mapping::MappingParams>(
      argc, argv, "mapping",
      "publishes a map_server map on 'map' and the obstacles its laser scans add on 'map_updates'",
      mapping::bindParams, mapping::validate);
}
