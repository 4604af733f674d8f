// iaco3d — a current's objective on a route's leg lattices (issue 21 item 3, issue 9): a leg
// lattice lives in the leg's own frame (search/leg_lattice.hpp: local x along the leg, local z =
// world z), so the current is seen through the same frame (FramedCurrents: velocities rotated
// into it, positions taken back to the world) and every planner of the plane lattice prices the
// leg's edges, finds its exact optimum and scores its colonies on the objective unchanged.
//
// The frame is a rotation about z and a translation, and a segment's time depends on the current
// only through c·d and |c|, both invariant under it: a leg edge's time is the world segment's (up
// to rounding; a gridded field's segment is cut at the same cells, FramedCurrents::alongCells).
//
// Core header: standard library and Eigen only.
#pragma once

#include <type_traits>
#include <utility>

#include "iaco3d/core/termination.hpp"
#include "iaco3d/maps/currents.hpp"
#include "iaco3d/planners/cost_model.hpp"
#include "iaco3d/planners/optimal_cost.hpp"
#include "iaco3d/planners/travel_cost.hpp"
#include "iaco3d/search/graph.hpp"
#include "iaco3d/search/leg_lattice.hpp"

namespace iaco3d {

namespace detail {

/// A framed field's cell line (HasCellLines): the world field's, its velocities rotated.
template <class Field, class = void>
struct FramedCellLines {};
template <class Field>
struct FramedCellLines<Field, std::enable_if_t<HasCellLines<Field>::value>> {
  class CellLine {
   public:
    CellLine(const typename Field::CellLine& line, const Eigen::Matrix3d& toLocal)
        : line_(&line), toLocal_(&toLocal) {}
    Vec3 at(double l) const { return *toLocal_ * line_->at(l); }

   private:
    const typename Field::CellLine* line_;
    const Eigen::Matrix3d* toLocal_;
  };
};

}  // namespace detail

/// A current field seen in a leg's frame: models the current-field concept of maps/currents.hpp
/// for positions and velocities in local coordinates. bounds(): the world field's time bounds, no
/// bounds in space (the request checks the world lattice's coverage, requireCoverage; outside
/// the field the world field's own outside rule answers). `field` must outlive it.
template <class Field>
class FramedCurrents : public detail::FramedCellLines<Field> {
 public:
  FramedCurrents(const Field& field, const LegFrame& frame)
      : field_(&field), frame_(frame), toLocal_(frame.rotation.transpose()) {}

  Vec3 velocity(const Vec3& p, double t) const {
    return toLocal_ * field_->velocity(frame_.toWorld(p), t);
  }
  bool steady() const { return field_->steady(); }
  CurrentBounds bounds() const {
    const CurrentBounds w = field_->bounds();
    CurrentBounds b;
    b.t_lo = w.t_lo;
    b.t_hi = w.t_hi;
    return b;
  }
  double maxSpeed() const { return field_->maxSpeed(); }
  double cellSize() const { return field_->cellSize(); }
  const LegFrame& frame() const { return frame_; }

  /// The world field's cells along the local line a + ℓ d (GridCurrents::alongCells), each part's
  /// line rotated into the frame.
  template <class Piece, class F = Field, class = std::enable_if_t<HasCellLines<F>::value>>
  void alongCells(const Vec3& a, const Vec3& d, double L, double t, Piece&& piece) const {
    field_->alongCells(frame_.toWorld(a), frame_.rotation * d, L, t,
                       [&](double l0, double l1, const typename F::CellLine& line) {
                         return piece(l0, l1, typename FramedCurrents::CellLine(line, toLocal_));
                       });
  }

 private:
  const Field* field_;
  LegFrame frame_;
  Eigen::Matrix3d toLocal_;
};

/// Prices a leg's graph on the objective of `cost` (its field framed, its departure the leg's):
/// as priceGraph does the plane lattice's — in a steady field the exact optimum's edge costs,
/// and when colonies run their D (a time-varying field frozen at the leg's departure). False
/// when `until` fired while it priced (nothing set).
template <class Field>
bool priceLegGraph(SearchGraph& g, const TravelCost<Field>& cost, bool colonies,
                   const Termination& until) {
  const bool steady = cost.field().steady();
  if (!steady && !colonies) return true;
  LargeVector<double> price = priceEdges(g, cost, until);
  if (price.empty() && g.edgeCount() > 0) return false;
  const Objective unit = steady ? cost.objective() : Objective::kTime;
  if (colonies)
    g.setEdgeLogHeuristic(
        edgeLogHeuristic(g, price, stillWaterMetresPerUnit(cost.options(), unit)));
  if (steady) g.setEdgeCosts(std::move(price));
  return true;
}

/// The vehicle of `v` leaving at `depart_s` (a leg's departure).
inline VehicleOptions departingAt(VehicleOptions v, double depart_s) {
  v.depart_s = depart_s;
  return v;
}

}  // namespace iaco3d
