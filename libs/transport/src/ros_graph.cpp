// ros_discovery_info: the ROS 2 graph's list of nodes (rmw_dds_common, Jazzy's 16-byte GIDs).
#include "ros_graph.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <mutex>
#include <set>

#include "dtrrt/transport/messages.hpp"

namespace dtrrt::transport::detail {
namespace {

// ROS 2 node names hold letters, digits and '_' and do not start with a digit.
std::string nodeName(const std::string& participant) {
  std::string out;
  for (char c : participant) out += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  if (out.empty() || std::isdigit(static_cast<unsigned char>(out.front()))) out.insert(out.begin(), '_');
  return out;
}

std::string nodeNamespace(std::string ns) {
  while (!ns.empty() && ns.back() == '/') ns.pop_back();
  while (!ns.empty() && ns.front() == '/') ns.erase(ns.begin());
  return "/" + ns;
}

WriterId fromHex(const std::string& hex) {
  WriterId id;
  for (std::size_t k = 0; k < id.bytes.size() && 2 * k + 1 < hex.size(); ++k)
    id.bytes[k] = static_cast<std::uint8_t>(std::stoi(hex.substr(2 * k, 2), nullptr, 16));
  return id;
}

msgs::rmw_dds_common::Gid gidOf(const WriterId& id) {
  msgs::rmw_dds_common::Gid g;
  std::copy(id.bytes.begin(), id.bytes.end(), g.data.begin());
  return g;
}

class RosGraph final : public Graph {
 public:
  RosGraph(std::shared_ptr<Backend> backend, std::unique_ptr<WriterBase> writer, const TransportOptions& o)
      : backend_(std::move(backend)), writer_(std::move(writer)) {
    info_.gid = gidOf(fromHex(backend_->guid()));
    info_.node_entities_info_seq.resize(1);
    info_.node_entities_info_seq[0].node_name = nodeName(o.participant_name);
    info_.node_entities_info_seq[0].node_namespace = nodeNamespace(o.ns);
    publishLocked();
  }

  void add(const WriterId& guid, bool reader) override {
    if (guid.empty()) return;
    std::lock_guard lock(mutex_);
    if ((reader ? readers_ : writers_).insert(guid).second) publishLocked();
  }
  void remove(const WriterId& guid, bool reader) override {
    std::lock_guard lock(mutex_);
    if ((reader ? readers_ : writers_).erase(guid) > 0) publishLocked();
  }

 private:
  void publishLocked() {
    auto& node = info_.node_entities_info_seq[0];
    node.reader_gid_seq.clear();
    node.writer_gid_seq.clear();
    for (const auto& r : readers_) node.reader_gid_seq.push_back(gidOf(r));
    for (const auto& w : writers_) node.writer_gid_seq.push_back(gidOf(w));
    if (auto s = writer_->write(&info_); !s) spdlog::debug("transport: ros_discovery_info: {}", s.error());
  }

  std::shared_ptr<Backend> backend_;
  std::unique_ptr<WriterBase> writer_;
  std::mutex mutex_;
  std::set<WriterId> readers_;
  std::set<WriterId> writers_;
  msgs::rmw_dds_common::ParticipantEntitiesInfo info_;
};

}  // namespace

std::shared_ptr<Graph> makeRosGraph(const std::shared_ptr<Backend>& backend,
                                    const TransportOptions& options) {
  if (!options.ros_graph) return nullptr;
  // rmw's own writer: reliable, transient-local, keep-last 1, outside every namespace.
  QosSettings q;
  q.durability = Durability::kTransientLocal;
  EndpointSpec spec{msgs::MessageType::rmw_dds_common_ParticipantEntitiesInfo, "ros_discovery_info", q};
  auto writer = backend->makeWriter(spec, {});
  if (!writer) {
    // A secure participant whose permissions do not grant it: the node works, unlisted.
    spdlog::warn("transport: this node is left out of `ros2 node list` (no writer on ros_discovery_info: {})",
                 writer.error());
    return nullptr;
  }
  return std::make_shared<RosGraph>(backend, std::move(writer.value()), options);
}

}  // namespace dtrrt::transport::detail
