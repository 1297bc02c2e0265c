// Content keys of CSG nodes, for caches: two nodes with the same key describe the same solid (at
// the same print parameters, against the same target). A key is a 128-bit hash of the node's
// operation, numbers and fill polygons and of its children's keys; a `call` is keyed by the body
// it names in the program. Comments do not count. As OpenSCAD keys its geometry cache by a node's
// text, not its address: a rebuilt tree finds what an earlier one computed, and a module whose
// body changed is never served its old result.
#pragma once
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "popup90/csg/csg.hpp"

namespace popup90::csg {

struct Key {
  uint64_t hi = 0, lo = 0;
  bool operator==(const Key& o) const { return hi == o.hi && lo == o.lo; }
};
struct KeyHash {
  size_t operator()(const Key& k) const { return static_cast<size_t>(k.lo); }
};

// The key of node `n` whose children (for a call: the body it names) have the keys `kids`; its
// own fields are the operation, numbers, kind, pose and fill polygons (not the comment).
Key node_key(const Node& n, const std::vector<Key>& kids);
// A key made of two others, for results that are no node of the tree (`tag` tells which kind).
Key combine(const Key& a, const Key& b, uint64_t tag);

// The keys of one program's nodes; cheap to make, meant for one question about the program (a
// module's body may change between two).
class NodeKeys {
 public:
  explicit NodeKeys(const Program& prog) : prog_(prog) {}
  Key operator()(const NodeP& n) { return key(n); }
  // The body of module `name` in the program (throws if there is none).
  const NodeP& body(const std::string& name);

 private:
  Key key(const NodeP& n);
  const Program& prog_;
  std::unordered_map<const Node*, std::pair<NodeP, Key>> memo_;  // holds the node: its address stays its own
  std::unordered_map<std::string, const Module*> modules_;
};

}  // namespace popup90::csg
