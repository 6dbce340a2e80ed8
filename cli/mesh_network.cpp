#include "mesh_network.hpp"

#include "dds_config.hpp"
#include "subprocess.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <stdexcept>

namespace cinemesh::cli {
namespace {

/// The third octet of a node's /24: bench 100, master 1, drone I 10 + I.
int subnet(const std::string& node) {
  if (node == "bench") return 100;
  if (node == "master") return 1;
  if (node.rfind("drone-", 0) == 0) return 10 + std::stoi(node.substr(6));
  throw std::invalid_argument("mesh: no node '" + node + "'");
}

void ip(const std::vector<std::string>& arguments) {
  std::vector<std::string> argv{"ip"};
  argv.insert(argv.end(), arguments.begin(), arguments.end());
  run_program(argv);
}

}  // namespace

MeshNetwork::MeshNetwork(int drones) : prefix_(fmt::format("cm{}", getpid())) {
  if (geteuid() != 0) throw std::runtime_error("--mesh needs root (it makes network namespaces)");
  nodes_ = {"bench", "master"};
  for (int i = 0; i < drones; ++i) nodes_.push_back(fmt::format("drone-{}", i));
  const std::string router = prefix_ + "-mesh";
  try {
    ip({"netns", "add", router});
    ip({"netns", "exec", router, "sh", "-c", "echo 1 > /proc/sys/net/ipv4/ip_forward"});
    for (const std::string& node : nodes_) {
      const std::string ns = name_of(node), veth = "v-" + node;
      const int net = subnet(node);
      ip({"netns", "add", ns});
      ip({"-n", ns, "link", "set", "lo", "up"});
      // One veth per node: mesh0 in the node (.2), its peer in the router (.1).
      ip({"-n", ns, "link", "add", "mesh0", "type", "veth", "peer", "name", veth, "netns", router});
      ip({"-n", ns, "addr", "add", fmt::format("10.77.{}.2/24", net), "dev", "mesh0"});
      ip({"-n", ns, "link", "set", "mesh0", "up"});
      ip({"-n", ns, "route", "add", "default", "via", fmt::format("10.77.{}.1", net)});
      ip({"-n", router, "addr", "add", fmt::format("10.77.{}.1/24", net), "dev", veth});
      ip({"-n", router, "link", "set", veth, "up"});
    }
  } catch (...) {
    remove();  // what was made so far goes again
    throw;
  }
}

MeshNetwork::~MeshNetwork() { remove(); }

void MeshNetwork::remove() {
  // Deleting a namespace deletes its end of the veth, and the pair with it.
  for (const std::string& node : nodes_) {
    try {
      ip({"netns", "del", name_of(node)});
    } catch (const std::exception&) {
    }
  }
  try {
    ip({"netns", "del", prefix_ + "-mesh"});
  } catch (const std::exception&) {
  }
  nodes_.clear();
}

std::string MeshNetwork::name_of(const std::string& node) const { return prefix_ + "-" + node; }

std::vector<std::string> MeshNetwork::exec_in(const std::string& node) const {
  return {"ip", "netns", "exec", name_of(node)};
}

std::string MeshNetwork::address(const std::string& node) const { return fmt::format("10.77.{}.2", subnet(node)); }

void MeshNetwork::set_link(const std::string& node, bool up) const {
  ip({"-n", prefix_ + "-mesh", "link", "set", "v-" + node, up ? "up" : "down"});
}

std::string MeshNetwork::dds_config() const {
  // The field mesh's configuration (config/cyclonedds-mesh.xml) on this mesh's interface and addresses.
  std::string config = kMeshDdsConfig;
  const std::string radio = "<NetworkInterface name=\"wlan1\"/>";
  const std::string peers_open = "<Peers>\n", peers_close = "      </Peers>";
  const auto radio_at = config.find(radio), from = config.find(peers_open), to = config.find(peers_close);
  if (radio_at == std::string::npos || from == std::string::npos || to == std::string::npos) {
    throw std::logic_error("config/cyclonedds-mesh.xml lacks the wlan1 interface or the Peers list");
  }
  std::string peers;
  for (const std::string& node : nodes_) peers += fmt::format("        <Peer address=\"{}\"/>\n", address(node));
  config.replace(from + peers_open.size(), to - from - peers_open.size(), peers);
  config.replace(radio_at, radio.size(), "<NetworkInterface name=\"mesh0\"/>");
  return config;
}

}  // namespace cinemesh::cli
