#include "batches.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>

#include "clutter/errors.h"

namespace clutter {

namespace {

// A volume this many items cannot reach is a mistake (units, say), not a request to wait forever.
constexpr std::size_t kMaxDraws = 1000000;
constexpr double kSameItem = 0.5;

// The draw sequence shared by both entry points: one call per item, in a fixed pattern of random
// numbers so that a seed fixes the result.
class Drawer {
 public:
  Drawer(const ResolvedComposition& composition, const Library& library, Random& random,
         const std::function<bool(int)>& eligible)
      : composition_(composition),
        library_(library),
        random_(random),
        eligible_(eligible),
        exhausted_(composition.nodes.size(), false) {
    if (composition.nodes.size() != composition.weights.size())
      throw InvalidInput("composition has " + std::to_string(composition.nodes.size()) + " classes but " +
                         std::to_string(composition.weights.size()) + " weights");
    for (std::size_t i = 0; i < composition.nodes.size(); ++i) {
      const int node = composition.nodes[i];
      if (node < 0 || static_cast<std::size_t>(node) >= library.nodeCount())
        throw InvalidInput("composition class " + std::to_string(node) + " is not a library node");
      if (!std::isfinite(composition.weights[i]) || composition.weights[i] < 0)
        throw InvalidInput("composition weight " + std::to_string(i) + " must be finite and >= 0");
    }
  }

  // False when no composition class has an eligible item left.
  bool next(Draw& out) {
    if (havePrevious_ && random_.uniform() < previousLikelihood_) {
      const int kind = kindOf(previous_);
      // A kind that piles goes on as the same item half the time: a pile of one box or pad.
      const bool same = kind != previous_.classNode && kind == library_.parent(previous_.item) &&
                        random_.uniform() < kSameItem && (!eligible_ || eligible_(previous_.item));
      const int item = same ? previous_.item : pick(kind);
      if (item >= 0) return finish(item, previous_.classNode, previous_.batch, out);
    }
    while (true) {
      double total = 0;
      for (std::size_t i = 0; i < exhausted_.size(); ++i)
        if (!exhausted_[i]) total += composition_.weights[i];
      if (!(total > 0)) return false;
      double r = random_.uniform() * total;
      std::size_t chosen = exhausted_.size();
      for (std::size_t i = 0; i < exhausted_.size(); ++i) {
        if (exhausted_[i] || !(composition_.weights[i] > 0)) continue;
        chosen = i;
        if ((r -= composition_.weights[i]) < 0) break;
      }
      const int classNode = composition_.nodes[chosen];
      const int item = pick(classNode);
      if (item >= 0) return finish(item, classNode, havePrevious_ ? previous_.batch + 1 : 0, out);
      exhausted_[chosen] = true;  // nothing eligible below it: never try it again
    }
  }

 private:
  int pick(int classNode) {
    return library_.pickItem(classNode, random_, [this](int item) { return !eligible_ || eligible_(item); });
  }

  // Where a batch's next item comes from. A batch of a kind that piles is of that kind (paper
  // 4.2.1: "clutter of the same type"), so that books pile on books: from the composition class,
  // which by default is the library's root, a batch of books took glasses. It stays so after an
  // item of the kind that carries nothing (a sticky note), so that the batch may still take a
  // pad. A batch of a kind that does not pile draws from the composition class: of one kind,
  // glasses stood apart from the books and pads that carried them (on the shared room at 150,
  // seeds 1-6, 77 items on items fell to 47).
  int kindOf(const Draw& d) const { return batchKind(library_, d.item, d.classNode); }

  bool finish(int item, int classNode, int batch, Draw& out) {
    out = Draw{item, classNode, batch};
    previous_ = out;
    previousLikelihood_ = library_.resolve(item).batchLikelihood;
    havePrevious_ = true;
    return true;
  }

  const ResolvedComposition& composition_;
  const Library& library_;
  Random& random_;
  const std::function<bool(int)>& eligible_;
  std::vector<bool> exhausted_;
  bool havePrevious_ = false;
  Draw previous_;
  double previousLikelihood_ = 0;
};

}  // namespace

bool carriesOnAnyFace(const Library& library, int item) {
  const std::array<bool, 6> carries = library.carries(item);
  return std::any_of(carries.begin(), carries.end(), [](bool c) { return c; });
}

bool piles(const Library& library, int node) {
  if (library.isItem(node)) return carriesOnAnyFace(library, node);
  const std::vector<int>& children = library.children(node);
  return std::any_of(children.begin(), children.end(), [&](int c) { return piles(library, c); });
}

void carriersFirst(std::vector<Draw>& draws, const Library& library) {
  for (auto begin = draws.begin(); begin != draws.end();) {
    const auto end = std::find_if(begin, draws.end(), [&](const Draw& d) { return d.batch != begin->batch; });
    std::stable_partition(begin, end, [&](const Draw& d) { return carriesOnAnyFace(library, d.item); });
    begin = end;
  }
}

int batchKind(const Library& library, int previous, int classNode) {
  if (previous == classNode) return previous;
  const int kind = library.parent(previous);
  return piles(library, kind) ? kind : classNode;
}

std::vector<Draw> drawItems(const ResolvedComposition& composition, const Library& library, std::size_t count,
                            Random& random, const std::function<bool(int)>& eligible) {
  if (count > kMaxDraws)
    throw InvalidInput("count is " + std::to_string(count) + "; at most " + std::to_string(kMaxDraws) +
                       " items can be drawn");
  Drawer drawer(composition, library, random, eligible);
  std::vector<Draw> out;
  out.reserve(std::min<std::size_t>(count, 4096));  // the draws may run out long before count
  Draw d;
  while (out.size() < count && drawer.next(d)) out.push_back(d);
  return out;
}

std::vector<Draw> drawItemsByVolume(const ResolvedComposition& composition, const Library& library, double volume,
                                    Random& random, const std::function<bool(int)>& eligible) {
  if (!std::isfinite(volume) || volume < 0)
    throw InvalidInput("the clutter volume is " + std::to_string(volume) + "; it must be finite and >= 0");
  Drawer drawer(composition, library, random, eligible);
  std::vector<Draw> out;
  double total = 0;
  Draw d;
  while (total < volume && drawer.next(d)) {
    if (out.size() == kMaxDraws)
      throw InvalidInput("a volume of " + std::to_string(volume) + " needs more than " + std::to_string(kMaxDraws) +
                         " items; check the units of the volume and of the library");
    out.push_back(d);
    const Vec3& s = library.shape(d.item).size;
    total += s.x * s.y * s.z;
  }
  return out;
}

Budget budgetFor(double neatness, const Budget& minimum, const Budget& maximum) {
  if (minimum.population < 1 || minimum.generations < 1 || maximum.population < 1 || maximum.generations < 1)
    throw InvalidInput("GA budget populations and generations must be at least 1");
  if (minimum.population > maximum.population || minimum.generations > maximum.generations)
    throw InvalidInput("the minimum GA budget (population " + std::to_string(minimum.population) + ", generations " +
                       std::to_string(minimum.generations) + ") exceeds the maximum (population " +
                       std::to_string(maximum.population) + ", generations " + std::to_string(maximum.generations) +
                       ")");
  if (std::isnan(neatness)) throw InvalidInput("the neatness for the GA budget is NaN");
  const double t = std::fmin(1.0, std::fmax(0.0, neatness));
  const auto lerp = [t](int lo, int hi) { return static_cast<int>(std::lround(lo + t * (hi - lo))); };
  return {lerp(minimum.population, maximum.population), lerp(minimum.generations, maximum.generations)};
}

}  // namespace clutter
