#include "popup90/csg/node_key.hpp"

#include <bit>
#include <cstring>

#include "popup90/base/error.hpp"

namespace popup90::csg {

namespace {

// Two independent 64-bit streams over the same words (splitmix64's finaliser and a
// multiply-rotate): a collision needs both to collide.
class Hasher {
 public:
  void add(uint64_t v) {
    a_ = mix(a_ ^ v);
    b_ = std::rotl(b_ ^ (v * 0x9fb21c651e98df25ULL), 29) * 0xff51afd7ed558ccdULL + 0x2545f4914f6cdd1dULL;
  }
  void add(double d) { add(std::bit_cast<uint64_t>(d == 0 ? 0.0 : d)); }  // -0 is 0
  void add(const Expr& e) {
    add(e.c);
    for (double k : e.k) add(k);
  }
  void add(const Key& k) { add(k.hi), add(k.lo); }
  Key key() const { return {mix(a_ ^ b_), b_ ^ (a_ >> 1)}; }

 private:
  static uint64_t mix(uint64_t x) {
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
  }
  uint64_t a_ = 0x243f6a8885a308d3ULL, b_ = 0x13198a2e03707344ULL;
};

}  // namespace

const NodeP& NodeKeys::body(const std::string& name) {
  if (modules_.empty())
    for (const Module& m : prog_.modules) modules_[m.name] = &m;
  const auto it = modules_.find(name);
  if (it == modules_.end()) throw Error("internal: the program has no module " + name);
  return it->second->body;
}

Key node_key(const Node& n, const std::vector<Key>& kids) {
  Hasher h;
  h.add(static_cast<uint64_t>(n.op));
  for (const Key& k : kids) h.add(k);
  h.add(static_cast<uint64_t>(kids.size()));
  const Slab& s = n.slab;
  for (double v : {s.x0, s.x1, s.y_concave, s.y_far, s.lip[0], s.lip[1]}) h.add(v);
  h.add(s.hinge_concave), h.add(s.hinge_far), h.add(static_cast<uint64_t>(s.bevel));
  for (const Expr* e : {&n.cut.x0, &n.cut.x1, &n.cut.y0, &n.cut.y1}) h.add(*e);
  for (const Expr* e : {&n.box.x0, &n.box.x1, &n.box.y0, &n.box.y1, &n.box.z0, &n.box.z1}) h.add(*e);
  h.add(static_cast<uint64_t>(n.kind));
  h.add(n.pivot.x), h.add(n.pivot.y), h.add(n.pivot.z), h.add(n.top);
  h.add(static_cast<uint64_t>(n.fill.size()));
  for (const auto& ring : n.fill) {
    h.add(static_cast<uint64_t>(ring.size()));
    for (const auto& p : ring) h.add(p[0]), h.add(p[1]);
  }
  return h.key();
}

Key combine(const Key& a, const Key& b, uint64_t tag) {
  Hasher h;
  h.add(tag), h.add(a), h.add(b);
  return h.key();
}

Key NodeKeys::key(const NodeP& np) {
  const Node& n = *np;
  if (auto it = memo_.find(&n); it != memo_.end()) return it->second.second;
  std::vector<Key> kids;
  if (n.op == Node::Op::call) {
    kids.push_back(key(body(n.name)));  // what it names now, not its name
  } else {
    for (const NodeP& k : n.kids) kids.push_back(key(k));
  }
  const Key k = node_key(n, kids);
  memo_[&n] = {np, k};
  return k;
}

}  // namespace popup90::csg
