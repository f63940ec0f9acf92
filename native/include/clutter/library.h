#pragma once
// The clutter library: a class hierarchy whose leaves are items (paper 2.1, 4). Parameters set on
// a node are inherited by everything below it unless overridden there.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "clutter/patterns.h"
#include "clutter/random.h"
#include "clutter/shape.h"

namespace clutter {

// An item's shape in its own (local) frame, as measured from its mesh.
struct ItemShape {
  Vec3 size;               // bounding-box size, all > 0
  Vec3 centreOffset;       // bounding-box centre relative to the item's origin
  std::vector<Vec3> hull;  // optional convex hull points, in the local frame
};

// An item's mesh in its local frame, optional: it tells which sides are flat faces.
struct ItemMesh {
  std::vector<Vec3> vertices;
  std::vector<Triangle> triangles;
};

// Parameters a node may set; unset ones are inherited.
struct ClassParams {
  std::optional<double> edgeWeight;       // weight of the edge from the parent to this node
  std::optional<double> neatness;         // C_N in [0, 1]
  std::optional<double> batchLikelihood;  // in [0, 1]: chance the next item joins this one's batch
  std::optional<double> notionalScale;    // > 0
  std::optional<int> facingAxis;          // 0..5 = +X, -X, +Y, -Y, +Z, -Z in the item's frame
  std::optional<bool> carries;            // whether items may rest on it; unset: its mesh says
  // Variation within a class: each placement draws its size factor uniformly in scaleRange
  // (both > 0) and the GA searches yaw, degrees about world up, only within yawRange.
  std::optional<std::array<double, 2>> scaleRange, yawRange;
  struct Patterns {
    std::optional<double> containment, positional, defaultOrientation, orientationConformity, boundaryAlignment,
        disruption, attractor, facing;
  } patterns;
};

// Every parameter, resolved by walking up to the root.
struct ResolvedParams {
  double neatness = 0.5;
  double batchLikelihood = 0.5;
  double notionalScale = 1.0;
  int facingAxis = -1;                                        // none
  std::optional<bool> carries;                                // unset: inferred from the mesh (ShapeFacts::topCover)
  std::optional<std::array<double, 2>> scaleRange, yawRange;  // unset: size 1, any yaw
  PatternWeights patterns;
};

class Library {
 public:
  static constexpr int kRoot = 0;

  Library();  // just the root class, whose path is ""

  // Names are non-empty, contain no '/', and are unique among siblings. Throw InvalidInput.
  int addClass(int parent, const std::string& name, const ClassParams& params = {});
  // The item's ShapeFacts are measured here, once.
  int addItem(int parent, const std::string& name, const ItemShape& shape, const ClassParams& params = {},
              const ItemMesh& mesh = {});

  // "stationery/books" -> node, or -1. "" is the root.
  int find(const std::string& path) const;
  std::string path(int node) const;
  const std::string& name(int node) const;
  int parent(int node) const;  // -1 for the root
  const std::vector<int>& children(int node) const;
  bool isItem(int node) const;
  const ItemShape& shape(int item) const;
  const ShapeFacts& facts(int item) const;
  // Per die face up, whether other items may rest on the item: its class says, else its mesh.
  std::array<bool, 6> carries(int item) const;
  std::size_t nodeCount() const;
  std::size_t itemCount(int node) const;  // items in the subtree

  ResolvedParams resolve(int node) const;
  // An item's size in the (notional) world over its size here: one over its notional scale.
  double worldScale(int item) const { return 1 / resolve(item).notionalScale; }
  // The edge weight from a node's parent: explicit, or the subtree's item count.
  double edgeWeight(int node) const;
  // Whether pickItem can reach an item from `node`: through edges of positive weight.
  bool drawable(int node) const;
  // Walks down from `node` to an item, each step biased by edge weights; subtrees with no item
  // that `eligible` accepts are skipped. Returns -1 when none is eligible.
  template <class Eligible>
  int pickItem(int node, Random& random, Eligible&& eligible) const;
  int pickItem(int node, Random& random) const {
    return pickItem(node, random, [](int) { return true; });
  }

 private:
  struct Node {
    std::string name;
    int parent = -1;
    std::vector<int> children;
    bool item = false;
    ItemShape shape;
    ShapeFacts facts;
    ClassParams params;
    std::size_t items = 0;
  };
  int add(int parent, const std::string& name, const ClassParams& params);
  template <class Eligible>
  bool anyEligible(int node, Eligible& eligible) const;
  std::vector<Node> nodes_;
};

template <class Eligible>
bool Library::anyEligible(int node, Eligible& eligible) const {
  if (nodes_[static_cast<std::size_t>(node)].item) return eligible(node);
  for (int c : nodes_[static_cast<std::size_t>(node)].children)
    if (anyEligible(c, eligible)) return true;
  return false;
}

template <class Eligible>
int Library::pickItem(int node, Random& random, Eligible&& eligible) const {
  while (!nodes_[static_cast<std::size_t>(node)].item) {
    const auto& kids = nodes_[static_cast<std::size_t>(node)].children;
    std::vector<double> weights(kids.size(), 0.0);
    double total = 0;
    for (std::size_t i = 0; i < kids.size(); ++i)
      if (anyEligible(kids[i], eligible)) total += weights[i] = edgeWeight(kids[i]);
    if (!(total > 0)) return -1;
    double pick = random.uniform() * total;
    std::size_t chosen = kids.size();
    for (std::size_t i = 0; i < kids.size(); ++i) {
      if (weights[i] <= 0) continue;
      chosen = i;
      if ((pick -= weights[i]) < 0) break;
    }
    node = kids[chosen];
  }
  return eligible(node) ? node : -1;
}

}  // namespace clutter
