#pragma once
// The mesh of `cinemesh run --mesh`: the bench, the master and each drone in a
// network namespace of its own, each joined by a veth pair to a router namespace
// (the mesh radio; these kernels have no bridge module), so that the nodes talk
// over a real network stack as on separate machines. Needs root and iproute2;
// makes only its own namespaces and removes them when destroyed.

#include <string>
#include <vector>

namespace cinemesh::cli {

class MeshNetwork {
 public:
  /// Makes the namespaces and links of a team of @p drones; throws std::runtime_error
  /// naming what is missing (root, the ip command) or which ip call failed.
  explicit MeshNetwork(int drones);
  ~MeshNetwork();
  MeshNetwork(const MeshNetwork&) = delete;
  MeshNetwork& operator=(const MeshNetwork&) = delete;

  /// What runs a program in @p node's namespace ("bench", "master", "drone-I"): prepend it to the program's argv.
  std::vector<std::string> exec_in(const std::string& node) const;
  /// @p node's address on the mesh.
  std::string address(const std::string& node) const;
  /// Takes @p node's link to the router down (a partition) or up again.
  void set_link(const std::string& node, bool up) const;
  /// The Cyclone DDS configuration of the nodes: the mesh interface only, unicast discovery to every node.
  std::string dds_config() const;

 private:
  void remove();                                       // deletes the namespaces made
  std::string name_of(const std::string& node) const;  // the node's namespace
  std::string prefix_;                                 // of this run's namespaces and links
  std::vector<std::string> nodes_;
};

}  // namespace cinemesh::cli
