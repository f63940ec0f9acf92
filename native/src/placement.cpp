// The only translation unit that includes GAlib: its headers declare a catch-all operator!= that
// would hijack comparisons anywhere else.
#include "placement.h"

#include <ga/GARealGenome.h>
#include <ga/GASelector.h>
#include <ga/GASimpleGA.h>
#include <ga/garandom.h>

#include <ga/GARealGenome.C>  // without it every real gene silently stays at its lower bound

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <mutex>

#include "clutter/errors.h"
#include "detail/parallel.h"

namespace clutter {

namespace {

void scaleRests(std::array<FaceRest, 6>& rests, double factor) {
  for (FaceRest& r : rests) {
    r.inside *= factor;
    r.lying *= factor;
    r.height *= factor;
  }
}

}  // namespace

ItemBody itemBody(const Library& library, int item, double scale) {
  const ItemShape& shape = library.shape(item);
  ItemBody body;
  body.halfExtents = shape.size * (0.5 * scale);
  for (const Vec3& p : shape.hull) body.hull.push_back((p - shape.centreOffset) * scale);
  body.params = library.resolve(item);
  body.scale = scale;
  const ShapeFacts& facts = library.facts(item);
  body.collider = facts.collider;
  body.collider.radius *= scale;
  body.collider.massCentre = body.collider.massCentre * scale;
  body.carries = library.carries(item);
  body.rests = facts.rests;
  scaleRests(body.rests, scale);
  for (std::size_t face = 0; face < 6; ++face)
    for (const Vec3& v : facts.baseVertices[face]) body.baseVertices[face].push_back(v * scale);
  body.defaultFace = defaultFace(body);
  return body;
}

BatchState::BatchState(std::vector<OrientedBox> boxes, double neatness, std::vector<OrientedBox> kin,
                       std::vector<char> carrying)
    : boxes_(std::move(boxes)),
      neatness_(neatness),
      kin_(std::move(kin)),
      carrying_(std::move(carrying)),
      hull_(patterns::batchHull(boxes_)) {
  std::vector<Quat> rotations;
  for (const OrientedBox& b : boxes_) rotations.push_back(b.rotation);
  orientation_ = patterns::batchOrientation(rotations);
}

bool BatchState::keepsTogether(const OrientedBox& box) const {
  if (boxes_.empty() || !(neatness_ > 0)) return true;
  const auto radius = [](const OrientedBox& b) {
    return std::max({b.halfExtents.x, b.halfExtents.y, b.halfExtents.z});
  };
  return std::any_of(boxes_.begin(), boxes_.end(), [&](const OrientedBox& mate) {
    return std::hypot(box.centre.x - mate.centre.x, box.centre.y - mate.centre.y) * neatness_ <=
           radius(box) + radius(mate);
  });
}

Placer::Placer(PhysicsWorld& world, const RayScene& rays, const PlacementSettings& settings)
    : world_(world), rays_(rays), settings_(settings), pool_(std::make_unique<detail::WorkerPool>(settings.threads)) {}

Placer::~Placer() = default;

namespace {

// A candidate is settled only when its prediction beats the best settled pose by more than this
// (of fitness, in [0, 1]): closer, the settle cannot change which pose is placed by a margin
// anyone would see, and each costs a physics run.
constexpr double kWorthSettling = 0.01;

// What the GA's callbacks reach through the genome's user data.
struct Search {
  Placer* placer;
  const ItemBody* item;
  const RegionSite* site;
  const BatchState* batch;
  Random* random;
  Bounds area;
  bool screening;
  struct Seen {
    Genome genome;
    Body spawn;
    Evaluation evaluation;
    SettleResult settled;
  };
  std::vector<Seen> seen;
  int evaluations = 0;  // genomes scored
  detail::WorkerPool* pool;
  bool queueing = false;
  std::vector<GARealGenome*> queued;  // genomes waiting for their prediction
  const Context* context = nullptr;   // polled between predictions and settles
  bool acceptableSeen = false;        // a prediction that stands and rests on its face
};

// The position genes are float32 (GAlib's real genome) and relative to the region's lowest
// corner, so they keep their precision however far the region lies from the world's origin: at
// 1e6 m a float32 world coordinate is only good to 6 cm.
Genome decode(const GARealGenome& g) {
  const Bounds& area = static_cast<const Search*>(g.userData())->area;
  Genome out;
  out.x = area.min.x + g.gene(0);
  out.y = area.min.y + g.gene(1);
  out.face = std::clamp(static_cast<int>(std::lround(g.gene(2))), 0, 5);
  out.yawDegrees = g.gene(3);
  return out;
}

// Takes a genome's prediction into the search: the best face is written back into the genome
// (see evaluatePopulation) and the pose kept for the settles; returns its fitness.
float takePrediction(Search& s, GARealGenome& g, const std::optional<Placer::Prediction>& best) {
  ++s.evaluations;
  if (!best) return 0.0f;
  g.gene(2, static_cast<float>(best->genome.face));
  s.acceptableSeen |= best->evaluation.acceptable;
  s.seen.push_back({best->genome, best->spawn, best->evaluation, {}});
  return static_cast<float>(best->evaluation.fitness);
}

// The genome's objective. While a population is evaluated, screening only queues the genome
// with a placeholder score (see evaluatePopulation); settling every candidate settles it here.
float objective(GAGenome& genome) {
  auto& g = static_cast<GARealGenome&>(genome);
  auto* s = static_cast<Search*>(g.userData());
  checkCancelled(s->context);
  const Genome decoded = decode(g);
  if (s->screening) {
    if (s->queueing) {
      s->queued.push_back(&g);
      return 0.0f;
    }
    return takePrediction(*s, g, s->placer->predictBestFace(*s->item, *s->site, *s->batch, decoded));
  }
  ++s->evaluations;
  const std::optional<Placer::Landing> landing = s->placer->land(*s->item, *s->site, decoded);
  if (!landing) return 0.0f;
  Search::Seen seen{decoded, landing->body, {}, {}};
  seen.evaluation = s->placer->settleAndScore(*s->item, *s->site, *s->batch, landing->body, seen.settled);
  if (!seen.evaluation.acceptable) seen.evaluation.fitness = 0;
  const float fitness = static_cast<float>(seen.evaluation.fitness);
  s->seen.push_back(std::move(seen));
  return fitness;
}

// GAlib's population evaluation. Predictions are pure functions of the genome and the world
// snapshot, so those of a generation run on several threads; they are taken in population
// order, which keeps the result the same whatever the thread count. The face is a gene of six
// values and a prediction is cheap, so every face is predicted and the best is written back into
// the genome (a Lamarckian step): drawn at random, one face in six rarely meets the right
// position in a small population, which settling every candidate hides, as items dropped on a
// poor face often fall onto a good one.
void evaluatePopulation(GAPopulation& population) {
  auto* s = static_cast<Search*>(population.individual(0).userData());
  s->queueing = s->screening;
  for (int i = 0; i < population.size(); ++i) population.individual(i).evaluate();  // queues the stale
  s->queueing = false;
  if (s->queued.empty()) return;
  std::vector<std::optional<Placer::Prediction>> predictions(s->queued.size());
  s->pool->run(s->queued.size(), [&](std::size_t i) {
    if (s->context && s->context->cancelled()) return;  // thrown below, on this thread
    predictions[i] = s->placer->predictBestFace(*s->item, *s->site, *s->batch, decode(*s->queued[i]));
  });
  if (s->context && s->context->cancelled()) {
    s->queued.clear();
    checkCancelled(s->context);
  }
  for (std::size_t i = 0; i < predictions.size(); ++i) {
    GARealGenome& g = *s->queued[i];
    g.score(takePrediction(*s, g, predictions[i]));  // after the face is written, which marks it stale
  }
  s->queued.clear();
}

// Mostly local steps rather than GAlib's default jumps, so the search refines what it has found:
// the position moves by a few percent of the region's extent (now and then by a quarter), the
// yaw by about 15 degrees (now and then by quarter turns), and the face sometimes changes outright.
int mutate(GAGenome& genome, float probability) {
  auto& g = static_cast<GARealGenome&>(genome);
  auto* s = static_cast<Search*>(g.userData());
  Random& r = *s->random;
  const double spanX = s->area.max.x - s->area.min.x, spanY = s->area.max.y - s->area.min.y;
  int changed = 0;
  const double step = r.uniform() < 0.25 ? 0.25 : 0.04;
  auto normal = [&] { return std::sqrt(-2.0 * std::log(1.0 - r.uniform())) * std::cos(2 * M_PI * r.uniform()); };
  if (r.uniform() < probability) {
    g.gene(0, static_cast<float>(std::clamp(g.gene(0) + step * spanX * normal(), 0.0, spanX)));
    ++changed;
  }
  if (r.uniform() < probability) {
    g.gene(1, static_cast<float>(std::clamp(g.gene(1) + step * spanY * normal(), 0.0, spanY)));
    ++changed;
  }
  if (r.uniform() < 0.3 * probability) {
    g.gene(2, static_cast<float>(r.below(6)));
    ++changed;
  }
  if (r.uniform() < probability) {
    // Now and then a quarter or half turn: a box's sides then line up as before, but a spine or
    // a handle faces the other way, which small steps would have to climb a valley to reach.
    const double turn = r.uniform() < 0.2 ? 90.0 * static_cast<double>(1 + r.below(3)) : 15.0 * normal();
    const double yaw = g.gene(3) + turn;
    const auto& range = s->item->params.yawRange;  // a class's yaw range bounds the search
    g.gene(3, static_cast<float>(range ? std::clamp(yaw, (*range)[0], (*range)[1]) : std::fmod(yaw + 360.0, 360.0)));
    ++changed;
  }
  return changed;
}

// A class's scale range gives each placement its own size, drawn from the placement's seed (on a
// stream of its own, so the search's draws stay as they were); none leaves the item as it is.
std::optional<ItemBody> sizedForPlacement(const ItemBody& item, std::uint64_t seed) {
  const auto& range = item.params.scaleRange;
  if (!range) return std::nullopt;
  Random random(deriveSeed(seed, 0x5CA1Eull));
  const double factor = random.uniform((*range)[0], (*range)[1]);
  ItemBody out = item;
  out.halfExtents = item.halfExtents * factor;
  for (Vec3& p : out.hull) p = p * factor;
  out.collider.radius *= factor;
  out.collider.massCentre = item.collider.massCentre * factor;
  scaleRests(out.rests, factor);
  out.scale = item.scale * factor;
  return out;
}

// An initial genome anywhere: a position uniform in the region (paper figure 5), any face, any
// yaw (in the class's yaw range, when it has one).
void initialiseAnywhere(GARealGenome& g, Search& s) {
  const Vec3 p = s.site->sampler->sample(*s.random);
  g.gene(0, static_cast<float>(p.x - s.area.min.x));
  g.gene(1, static_cast<float>(p.y - s.area.min.y));
  g.gene(2, static_cast<float>(s.random->below(6)));
  const auto& range = s.item->params.yawRange;
  g.gene(3, static_cast<float>(range ? s.random->uniform((*range)[0], (*range)[1]) : s.random->uniform(0, 360)));
}

// Of the initial genomes at neatness 1, the share that start from a preset pattern (presetGenome),
// where the batch has mates placed; the presets go on from its latest kPresetMates.
constexpr double kPresetShare = 1.0;
constexpr std::size_t kPresetMates = 3;

// Initial genomes: anywhere, or a preset pattern from one of the batch's latest mates. A batch's
// first item has no mates: it starts from its kin instead, on them, so that books go on the
// books of an earlier batch. Before, only books drawn in one batch piled: on the shared room at
// 150, seeds 1-6, 22 of 23 books placed after a mate lying flat went on it, and none of the 28
// that began a batch went on a book. With kin, 3 of the 5 that had any went on them, and items
// on their own kind went from 27 to 32.
void initialise(GAGenome& genome) {
  auto& g = static_cast<GARealGenome&>(genome);
  auto* s = static_cast<Search*>(g.userData());
  const auto& range = s->item->params.yawRange;
  const bool fromKin = s->batch->boxes().empty();
  const std::vector<OrientedBox>& mates = fromKin ? s->batch->kin() : s->batch->boxes();
  // A batch of neatness 0 draws as it did before there were presets.
  const double share = kPresetShare * s->batch->neatness();
  const std::size_t latest = std::min(kPresetMates, mates.size());
  if (latest > 0 && share > 0 && s->random->uniform() < share) {
    const std::size_t index = mates.size() - 1 - static_cast<std::size_t>(s->random->below(static_cast<int>(latest)));
    const OrientedBox& mate = mates[index];
    const std::vector<Preset> presets =
        fromKin ? std::vector<Preset>{Preset::Stack} : presetsFor(*s->item, mate, s->batch->carries(index));
    if (presets.empty()) return initialiseAnywhere(g, *s);
    const Preset preset = presets[static_cast<std::size_t>(s->random->below(static_cast<int>(presets.size())))];
    Genome p = presetGenome(preset, *s->item, mate, s->random->uniform() < 0.5 ? 1 : -1);
    const Bounds& a = s->area;
    g.gene(0, static_cast<float>(std::clamp(p.x - a.min.x, 0.0, a.max.x - a.min.x)));
    g.gene(1, static_cast<float>(std::clamp(p.y - a.min.y, 0.0, a.max.y - a.min.y)));
    g.gene(2, static_cast<float>(p.face));
    if (range)  // the heading is in [0, 360), a range's low end may be below 0
      p.yawDegrees =
          std::min((*range)[0] + std::fmod(std::fmod(p.yawDegrees - (*range)[0], 360.0) + 360.0, 360.0), (*range)[1]);
    g.gene(3, static_cast<float>(p.yawDegrees));
    return;
  }
  initialiseAnywhere(g, *s);
}

}  // namespace

namespace {

// The GA's genes: x and y relative to the region's lowest corner (see decode), the die face, and
// the yaw in the class's yaw range (any yaw without one).
GARealAlleleSetArray allelesFor(const ItemBody& item, const Bounds& area) {
  // Made with its first set: adding one to an empty array memcpy's from a null pointer
  // (GAAllele.C:478), undefined behaviour that UBSan reports (scripts/test.sh --sanitize).
  GARealAlleleSetArray alleles(GARealAlleleSet(0.0f, static_cast<float>(area.max.x - area.min.x)));
  alleles.add(0.0f, static_cast<float>(area.max.y - area.min.y));
  float faces[6] = {0, 1, 2, 3, 4, 5};
  alleles.add(6, faces);
  if (const auto& yaw = item.params.yawRange)
    alleles.add(static_cast<float>((*yaw)[0]), static_cast<float>((*yaw)[1]), GAAllele::INCLUSIVE, GAAllele::INCLUSIVE);
  else
    alleles.add(0.0f, 360.0f, GAAllele::INCLUSIVE, GAAllele::EXCLUSIVE);
  return alleles;
}

// One item's settles: each candidate settled once, the best acceptable result kept in `out`.
class Settles {
 public:
  Settles(Placer& placer, const ItemBody& item, const RegionSite& site, const BatchState& batch, PlacementOutcome& out,
          int giveUpAfter, double failedNear)
      : placer_(placer),
        item_(item),
        site_(site),
        batch_(batch),
        out_(out),
        giveUpAfter_(giveUpAfter),
        near_(0.3 * std::min(item.halfExtents.x, item.halfExtents.y) + 0.002),
        failedNear_(failedNear * sortedComponents(item.halfExtents)[1]) {}

  // Settles a candidate, keeping the best acceptable result; returns its settled fitness.
  double settle(const Genome& candidate, const Body& spawn) {
    tried_.push_back(candidate);
    ++out_.candidatesSettled;
    SettleResult settled;
    const Evaluation e = placer_.settleAndScore(item_, site_, batch_, spawn, settled);
    if (e.acceptable && (!out_.placed || e.fitness > out_.evaluation.fitness)) {
      out_.placed = true;
      out_.genome = candidate;
      out_.spawn = spawn;
      out_.settled = settled;
      out_.evaluation = e;
    } else if (!out_.placed && out_.reason.empty()) {
      out_.reason = e.problem;
    }
    if (!e.acceptable) failed_.push_back(candidate);
    failures_ += e.acceptable ? 0 : 1;
    return e.acceptable ? e.fitness : 0.0;
  }
  // Whether the pose lies near one whose settle failed (failedNear): it is then not settled, and
  // counts as a failure itself.
  bool nearFailure(const Genome& g) {
    const bool near = std::any_of(failed_.begin(), failed_.end(),
                                  [&](const Genome& f) { return std::hypot(f.x - g.x, f.y - g.y) < failedNear_; });
    failures_ += near ? 1 : 0;
    return near;
  }
  // Near-copies of a pose already settled would settle alike: spend the settles on variety.
  bool alreadyTried(const Genome& g) const {
    return std::any_of(tried_.begin(), tried_.end(), [&](const Genome& t) {
      const double turn = std::fabs(std::remainder(t.yawDegrees - g.yawDegrees, 360.0));
      return std::hypot(t.x - g.x, t.y - g.y) < near_ && t.face == g.face && turn < 10.0;
    });
  }
  bool hopeless() const { return !out_.placed && failures_ >= giveUpAfter_; }

 private:
  Placer& placer_;
  const ItemBody& item_;
  const RegionSite& site_;
  const BatchState& batch_;
  PlacementOutcome& out_;
  const int giveUpAfter_;
  const double near_;
  const double failedNear_;
  std::vector<Genome> tried_;
  std::vector<Genome> failed_;  // the poses whose settle failed
  int failures_ = 0;            // failed settles, and poses near them
};

// After the GA: fill the quota with the best predictions not yet settled; when nothing settled
// acceptably, half a quota more from further down the list before the item is given up.
void settleBestPredictions(std::vector<Search::Seen>& seen, Settles& settles, PlacementOutcome& out,
                           const PlacementSettings& settings, const Context* context) {
  std::stable_sort(seen.begin(), seen.end(), [](const Search::Seen& a, const Search::Seen& b) {
    return a.evaluation.fitness > b.evaluation.fitness;
  });
  // The share is of the candidates actually scored (GAlib rescored fewer than the budget).
  const int share = std::max(1, settings.settleShare);
  const int fill = std::clamp(out.candidatesEvaluated / share, std::min(settings.minSettles, out.candidatesEvaluated),
                              settings.maxSettles);
  std::size_t next = 0;
  for (int limit = fill; out.candidatesSettled < limit && next < seen.size() && !settles.hopeless(); ++next) {
    checkCancelled(context);
    // Predictions come best first: once one settled acceptably at least as well as the best
    // prediction left, no later one can do better, as far as predictions tell.
    if (out.placed && out.evaluation.fitness + kWorthSettling >= seen[next].evaluation.fitness) break;
    if (settles.alreadyTried(seen[next].genome) || !seen[next].evaluation.acceptable) continue;  // see stands
    if (settles.nearFailure(seen[next].genome)) continue;
    settles.settle(seen[next].genome, seen[next].spawn);
    if (out.candidatesSettled == limit && !out.placed && limit == fill) limit += std::max(1, fill / 2);
  }
}

// Without screening every candidate was settled: take the best acceptable one.
void takeBestSettled(const std::vector<Search::Seen>& seen, PlacementOutcome& out) {
  out.candidatesSettled = static_cast<int>(seen.size());
  const Search::Seen* best = nullptr;
  for (const auto& s : seen)
    if (s.evaluation.acceptable && (!best || s.evaluation.fitness > best->evaluation.fitness)) best = &s;
  if (best) {
    out.placed = true;
    out.genome = best->genome;
    out.spawn = best->spawn;
    out.settled = best->settled;
    out.evaluation = best->evaluation;
  }
}

}  // namespace

PlacementOutcome Placer::place(const ItemBody& given, const RegionSite& site, const BatchState& batch,
                               const Budget& budget, std::uint64_t seed, const Context* context, int giveUpAfter) {
  context_ = context;  // for the settles, which also run outside place()
  const std::optional<ItemBody> varied = sizedForPlacement(given, seed);
  const ItemBody& item = varied ? *varied : given;
  Random random(seed);
  predictions_ = 0;
  Search search{this, &item,       &site, &batch, &random, site.region->bounds, settings_.screening, {},
                0,    pool_.get(), false, {},     context};
  GARealGenome genome(allelesFor(item, search.area), objective, &search);
  genome.initializer(initialise);
  genome.mutator(mutate);
  // GAlib's generator is global: reset it from this item's seed, so every item is reproducible,
  // and hold it while the GA runs, so that a search in another call cannot draw from it meanwhile.
  static std::mutex generator;
  const std::lock_guard<std::mutex> hold(generator);
  GAResetRNG(static_cast<unsigned>(seed % 2147483646u) + 1u);
  GAPopulation population(genome, static_cast<unsigned>(std::max(2, budget.population)));
  population.evaluator(evaluatePopulation);
  GASimpleGA ga(population);
  ga.nGenerations(std::max(1, budget.generations));
  ga.pMutation(0.3);
  ga.pCrossover(0.7);
  ga.elitist(gaTrue);
  ga.selector(GATournamentSelector());
  ga.initialize(0);  // 0: keep the generator as just reset

  PlacementOutcome out;
  Settles settles(*this, item, site, batch, out, giveUpAfter > 0 ? giveUpAfter : settings_.failedSettlesBeforeGivingUp,
                  settings_.failedNear);
  const int share = std::max(1, settings_.settleShare);
  const int expected = std::max(2, budget.population) * std::max(1, budget.generations);
  const int quota = std::clamp(expected / share, settings_.minSettles, settings_.maxSettles);
  const int stalled = static_cast<int>(std::ceil(settings_.stalledSearch * std::max(1, budget.generations)));
  while (!ga.done()) {
    checkCancelled(context);
    ga.step();
    if (settings_.screening && !search.acceptableSeen && ga.generation() >= stalled) break;  // nothing to settle
    // Surrogate correction: each generation's best prediction is settled and scored for real,
    // so the search cannot keep chasing a score that only the prediction believes.
    if (!settings_.screening || out.candidatesSettled >= quota - 2 || settles.hopeless()) continue;
    auto& best = static_cast<GARealGenome&>(ga.population().best());
    // A prediction not clearly better than what has settled acceptably cannot improve on it.
    if (out.placed && best.score() <= out.evaluation.fitness + kWorthSettling) continue;
    const Genome g = decode(best);
    if (settles.alreadyTried(g)) continue;
    if (settles.nearFailure(g)) {  // scored as the failure it is taken for
      best.score(0.0f);
      const_cast<GAPopulation&>(ga.population()).touch();
      continue;
    }
    const std::optional<Landing> landing = land(item, site, g);
    if (!landing || !standsOnWhatHoldsIt(*landing, site) || !restsOn(item, g.face)) continue;
    best.score(static_cast<float>(settles.settle(g, landing->body)));
    const_cast<GAPopulation&>(ga.population()).touch();
  }
  out.candidatesEvaluated = search.evaluations;
  out.posesPredicted = predictions_;
  if (settings_.screening)
    settleBestPredictions(search.seen, settles, out, settings_, context);
  else
    takeBestSettled(search.seen, out);
  if (!out.placed && out.reason.empty())
    out.reason = search.seen.empty() ? "no pose fits under what is above" : "no pose where it stands";
  if (out.placed) out.spawn.hull = item.hull;  // for the commit
  if (out.placed) out.reason.clear();
  out.scale = item.scale;
  return out;
}

}  // namespace clutter