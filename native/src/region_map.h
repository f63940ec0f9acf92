#pragma once
// A region's map (DESIGN.md data flow step 4): a 2.5D grid over a kept region holding, per cell,
// the support height, the ceiling above it and what stands there, kept as items are committed.
// It answers whether an item can still find room on the region, and how many items it holds,
// without a physics step.
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "clutter/geometry.h"
#include "clutter/pose.h"
#include "clutter/region_shape.h"

namespace clutter {

class RayScene;

class RegionMap {
 public:
  static constexpr int kOutside = -2;    // the cell's centre lies off the region
  static constexpr int kFurniture = -1;  // the region's own surface is the support
  struct Cell {
    double support = 0;  // the height an item put here stands on
    double ceiling = 0;  // the height of the scene above the region's surface (+infinity: open)
    int standing = kOutside;
    bool carries = true;  // whether what stands here carries others
  };
  // Cells of side `cell` over `bounds` grown by `margin` (an item may hang over the region's
  // edge), those whose centre lies in `shape` on the region. The support is the region's plane,
  // or with `rays` the surface found near it; the ceiling the region's `clearance` above it,
  // lowered per cell by an upward ray against `rays` (lifted `offset` off the surface).
  // `maxPileHeight` bounds piles over the surface, as Placer::ceiling does.
  RegionMap(const RegionShape& shape, const Bounds& bounds, double cell, double margin, double clearance,
            double maxPileHeight, const RayScene* rays = nullptr, double offset = 0);

  // A committed item's outline in plan and its height span, from the points of its settled hull
  // (or box) in the world: made once, and given to every map it may stand in.
  struct Footprint {
    std::vector<std::array<double, 2>> hull;  // counter-clockwise; fewer than 3 points: no area
    double top = -INFINITY, bottom = INFINITY;
    Bounds plan;  // the hull's bounds (z unused)
    static Footprint of(const std::vector<Vec3>& points);
  };
  // The cells under the footprint take its top as their support where it is higher, and the item
  // as what stands there. An item wholly above a cell's ceiling (on the shelf over this one)
  // leaves it alone.
  void commit(const Footprint& footprint, int id, bool carries);

  // Whether an item of box `size` may still find room here, lying on its largest side as the
  // analysis's fit test has it (dropRegionsNoItemFits): a square of cells, some of them open
  // (room for its thickness under the ceiling, on the surface or on clutter that carries) and the
  // rest open or off the region (it may hang over the edge). The square is the one inscribed in
  // the circle of its narrower side, which its footprint holds at any yaw: false means full for
  // sure.
  bool roomFor(const Vec3& size) const;
  // That square's side: the most of it that may lie off the region, for the grid's margin.
  static double squareFor(const Vec3& size);

  // The most items of these box sizes the region takes side by side: its open area over the
  // smallest footprint any of them stands on where it fits under the ceiling (a bottle upright,
  // a book on its spine), as a square packing fills it. One layer: that is already more than
  // the piles of larger items it could hold instead.
  std::int64_t capacity(const std::vector<Vec3>& sizes) const;

  double cellSize() const { return cell_; }
  int columns() const { return columns_; }
  int rows() const { return rows_; }
  const Cell& at(int column, int row) const { return cells_[static_cast<std::size_t>(row * columns_ + column)]; }
  // The cell whose square holds (x, y); nullptr off the grid.
  const Cell* cellAt(double x, double y) const;

 private:
  bool open(const Cell& c, double thickness) const;
  double surface_;
  double pileTop_;  // the highest a pile reaches over the surface
  double cell_;
  double x0_, y0_;
  int columns_ = 0, rows_ = 0;
  std::vector<Cell> cells_;
};

// The cell side for a library's items in the world: a third of the median of their smallest
// sides, so the narrower side of most items spans three cells or more, and no region's grid
// holds more than kMaxCells cells (the side grows on a large region).
constexpr std::int64_t kMaxRegionCells = 1 << 18;
double regionMapCell(const std::vector<Vec3>& itemSizes, const Bounds& regionBounds);

}  // namespace clutter
