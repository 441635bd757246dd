// Files compiled into the bridge at build time (bridge/cmake/embed_files.cmake): the channels' schemas and
// the viewer, so that the binary needs nothing installed beside it.
#pragma once

#include <string_view>
#include <vector>

namespace dtrrt::bridge {

struct EmbeddedFile {
  std::string_view name;
  std::string_view data;
};

namespace schemas {
// One FileDescriptorSet (with its imports) per channel schema, named by the schema ("foxglove.Grid").
const std::vector<EmbeddedFile>& embeddedFiles();
}  // namespace schemas

namespace web {
// Every file of bridge/web/, named by its file name.
const std::vector<EmbeddedFile>& embeddedFiles();
}  // namespace web

}  // namespace dtrrt::bridge
