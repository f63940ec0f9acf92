#include "clutter/library.h"

#include <cmath>
#include <string>

#include "clutter/errors.h"
#include "hull.h"

namespace clutter {

namespace {

std::string displayPath(const std::string& path) { return path.empty() ? "the library root" : "'" + path + "'"; }

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw InvalidInput("library node " + displayPath(path) + ": " + what);
}

void checkFinite(const std::string& path, const char* field, const Vec3& v) {
  if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
    fail(path, std::string(field) + " has a NaN or infinite component");
}

void checkParams(const std::string& path, const ClassParams& p) {
  auto check = [&](const std::optional<double>& value, const char* field, bool ok, const char* rule) {
    if (value && !ok) fail(path, std::string(field) + " is " + std::to_string(*value) + "; it must be " + rule);
  };
  const auto finiteAtLeast0 = [](const std::optional<double>& v) { return v && std::isfinite(*v) && *v >= 0; };
  const auto unit = [](const std::optional<double>& v) { return v && *v >= 0 && *v <= 1; };  // false for NaN
  check(p.edgeWeight, "edge weight", finiteAtLeast0(p.edgeWeight), "finite and >= 0");
  check(p.neatness, "neatness", unit(p.neatness), "in [0, 1]");
  check(p.batchLikelihood, "batch likelihood", unit(p.batchLikelihood), "in [0, 1]");
  check(p.notionalScale, "notional scale", p.notionalScale && std::isfinite(*p.notionalScale) && *p.notionalScale > 0,
        "finite and > 0");
  if (p.facingAxis && (*p.facingAxis < 0 || *p.facingAxis > 5))
    fail(path, "facing axis is " + std::to_string(*p.facingAxis) + "; it must be 0..5 (+X, -X, +Y, -Y, +Z, -Z)");
  const auto range = [&](const std::optional<std::array<double, 2>>& r, const char* field, bool positive, double widest,
                         const char* rule) {
    if (!r) return;
    const double lo = (*r)[0], hi = (*r)[1];
    const std::string text = std::string(field) + " is [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    if (!std::isfinite(lo) || !std::isfinite(hi)) fail(path, text + "; both ends must be finite");
    if (lo > hi) fail(path, text + "; its low end must not exceed its high end");
    if (positive && !(lo > 0)) fail(path, text + "; both ends must be > 0");
    if (hi - lo > widest) fail(path, text + "; " + rule);
  };
  range(p.scaleRange, "scale range", true, INFINITY, "");
  range(p.yawRange, "yaw range", false, 360.0, "it may span at most 360 degrees");
  const ClassParams::Patterns& c = p.patterns;
  const std::pair<const std::optional<double>*, const char*> coefficients[] = {
      {&c.containment, "containment coefficient"},
      {&c.positional, "positional conformity coefficient"},
      {&c.defaultOrientation, "default orientation coefficient"},
      {&c.orientationConformity, "orientation conformity coefficient"},
      {&c.boundaryAlignment, "boundary alignment coefficient"},
      {&c.disruption, "disruption coefficient"},
      {&c.attractor, "attractor coefficient"},
      {&c.facing, "facing coefficient"}};
  for (const auto& [value, field] : coefficients) check(*value, field, finiteAtLeast0(*value), "finite and >= 0");
}

void checkNode(int node, std::size_t count) {
  if (node < 0 || static_cast<std::size_t>(node) >= count)
    throw InvalidInput("library node " + std::to_string(node) + " does not exist");
}

void apply(const ClassParams& p, ResolvedParams& r) {
  if (p.neatness) r.neatness = *p.neatness;
  if (p.batchLikelihood) r.batchLikelihood = *p.batchLikelihood;
  if (p.notionalScale) r.notionalScale = *p.notionalScale;
  if (p.facingAxis) r.facingAxis = *p.facingAxis;
  if (p.carries) r.carries = p.carries;
  if (p.scaleRange) r.scaleRange = p.scaleRange;
  if (p.yawRange) r.yawRange = p.yawRange;
  const ClassParams::Patterns& c = p.patterns;
  PatternWeights& w = r.patterns;
  if (c.containment) w.containment = *c.containment;
  if (c.positional) w.positional = *c.positional;
  if (c.defaultOrientation) w.defaultOrientation = *c.defaultOrientation;
  if (c.orientationConformity) w.orientationConformity = *c.orientationConformity;
  if (c.boundaryAlignment) w.boundaryAlignment = *c.boundaryAlignment;
  if (c.disruption) w.disruption = *c.disruption;
  if (c.attractor) w.attractor = *c.attractor;
  if (c.facing) w.facing = *c.facing;
}

}  // namespace

Library::Library() { nodes_.push_back(Node{}); }

int Library::add(int parent, const std::string& name, const ClassParams& params) {
  checkNode(parent, nodes_.size());
  const std::string parentPath = path(parent);
  const std::string full = parentPath.empty() ? name : parentPath + "/" + name;
  if (nodes_[static_cast<std::size_t>(parent)].item)
    fail(full, "its parent " + displayPath(parentPath) + " is an item, and only classes have children");
  if (name.empty()) throw InvalidInput("library node under " + displayPath(parentPath) + ": the name is empty");
  if (name.find('/') != std::string::npos) fail(full, "the name '" + name + "' contains '/'");
  for (int c : children(parent))
    if (nodes_[static_cast<std::size_t>(c)].name == name) fail(full, "the name is already used by a sibling");
  checkParams(full, params);
  Node node;
  node.name = name;
  node.parent = parent;
  node.params = params;
  // A yaw range is of headings: its low end is taken to [-180, 180), so (720, 740) is (0, 20).
  if (auto& yaw = node.params.yawRange) {
    const double turns = std::floor(((*yaw)[0] + 180.0) / 360.0) * 360.0;
    *yaw = {(*yaw)[0] - turns, (*yaw)[1] - turns};
  }
  const int id = static_cast<int>(nodes_.size());
  nodes_.push_back(std::move(node));
  nodes_[static_cast<std::size_t>(parent)].children.push_back(id);
  return id;
}

int Library::addClass(int parent, const std::string& name, const ClassParams& params) {
  return add(parent, name, params);
}

int Library::addItem(int parent, const std::string& name, const ItemShape& shape, const ClassParams& params,
                     const ItemMesh& mesh) {
  // Checked and measured before adding, so that a rejected item leaves the library as it was.
  ShapeFacts facts;
  if (parent >= 0 && static_cast<std::size_t>(parent) < nodes_.size()) {
    const std::string parentPath = path(parent);
    const std::string full = parentPath.empty() ? name : parentPath + "/" + name;
    checkFinite(full, "size", shape.size);
    if (!(shape.size.x > 0 && shape.size.y > 0 && shape.size.z > 0)) fail(full, "every size must be > 0");
    checkFinite(full, "centre offset", shape.centreOffset);
    for (std::size_t i = 0; i < shape.hull.size(); ++i)
      checkFinite(full, ("hull point " + std::to_string(i)).c_str(), shape.hull[i]);
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
      checkFinite(full, ("mesh vertex " + std::to_string(i)).c_str(), mesh.vertices[i]);
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
      for (Index k : mesh.triangles[i])
        if (k >= mesh.vertices.size())
          fail(full, "mesh triangle " + std::to_string(i) + " names vertex " + std::to_string(k) + " of " +
                         std::to_string(mesh.vertices.size()));
    // Measured about the box's centre, once per item: settles reuse it.
    std::vector<Vec3> hull, vertices;
    for (const Vec3& p : shape.hull) hull.push_back(p - shape.centreOffset);
    for (const Vec3& p : mesh.vertices) vertices.push_back(p - shape.centreOffset);
    try {
      facts = measureShape(shape.size, hull, vertices, mesh.triangles);
    } catch (const InvalidInput& e) {
      fail(full, e.what());  // a hull with no volume, say: named by the item it belongs to
    }
  }
  const int id = add(parent, name, params);
  Node& node = nodes_[static_cast<std::size_t>(id)];
  node.item = true;
  node.shape = shape;
  // Hull points that span no volume (a sheet of paper's outline) leave the item its box, as
  // measureShape judged: a hull collider could not be built from them.
  if (!shape.hull.empty() && !(convexHullVolume(shape.hull) > 0)) node.shape.hull.clear();
  node.facts = facts;
  for (int n = id; n >= 0; n = nodes_[static_cast<std::size_t>(n)].parent) ++nodes_[static_cast<std::size_t>(n)].items;
  return id;
}

int Library::find(const std::string& path) const {
  int node = kRoot;
  std::size_t start = 0;
  if (path.empty()) return node;
  while (true) {
    const std::size_t end = path.find('/', start);
    const std::string part = path.substr(start, end == std::string::npos ? std::string::npos : end - start);
    int next = -1;
    for (int c : nodes_[static_cast<std::size_t>(node)].children)
      if (nodes_[static_cast<std::size_t>(c)].name == part) {
        next = c;
        break;
      }
    if (next < 0) return -1;  // also catches empty parts, since no name is empty
    node = next;
    if (end == std::string::npos) return node;
    start = end + 1;
  }
}

std::string Library::path(int node) const {
  checkNode(node, nodes_.size());
  std::string out;
  for (int n = node; n > kRoot; n = nodes_[static_cast<std::size_t>(n)].parent)
    out = out.empty() ? nodes_[static_cast<std::size_t>(n)].name : nodes_[static_cast<std::size_t>(n)].name + "/" + out;
  return out;
}

const std::string& Library::name(int node) const {
  checkNode(node, nodes_.size());
  return nodes_[static_cast<std::size_t>(node)].name;
}

int Library::parent(int node) const {
  checkNode(node, nodes_.size());
  return nodes_[static_cast<std::size_t>(node)].parent;
}

const std::vector<int>& Library::children(int node) const {
  checkNode(node, nodes_.size());
  return nodes_[static_cast<std::size_t>(node)].children;
}

bool Library::isItem(int node) const {
  checkNode(node, nodes_.size());
  return nodes_[static_cast<std::size_t>(node)].item;
}

const ItemShape& Library::shape(int item) const {
  checkNode(item, nodes_.size());
  if (!nodes_[static_cast<std::size_t>(item)].item) fail(path(item), "is a class, and only items have a shape");
  return nodes_[static_cast<std::size_t>(item)].shape;
}

const ShapeFacts& Library::facts(int item) const {
  shape(item);  // checks that it is an item
  return nodes_[static_cast<std::size_t>(item)].facts;
}

std::array<bool, 6> Library::carries(int item) const {
  std::array<bool, 6> out = facts(item).carries;
  if (const std::optional<bool> said = resolve(item).carries) out.fill(*said);
  return out;
}

std::size_t Library::nodeCount() const { return nodes_.size(); }

std::size_t Library::itemCount(int node) const {
  checkNode(node, nodes_.size());
  return nodes_[static_cast<std::size_t>(node)].items;
}

ResolvedParams Library::resolve(int node) const {
  checkNode(node, nodes_.size());
  std::vector<int> chain;
  for (int n = node; n >= 0; n = nodes_[static_cast<std::size_t>(n)].parent) chain.push_back(n);
  ResolvedParams r;
  for (auto it = chain.rbegin(); it != chain.rend(); ++it) apply(nodes_[static_cast<std::size_t>(*it)].params, r);
  return r;
}

bool Library::drawable(int node) const {
  checkNode(node, nodes_.size());
  const Node& n = nodes_[static_cast<std::size_t>(node)];
  if (n.item) return true;
  for (int c : n.children)
    if (edgeWeight(c) > 0 && drawable(c)) return true;
  return false;
}

double Library::edgeWeight(int node) const {
  checkNode(node, nodes_.size());
  const Node& n = nodes_[static_cast<std::size_t>(node)];
  return n.params.edgeWeight ? *n.params.edgeWeight : static_cast<double>(n.items);
}

}  // namespace clutter
