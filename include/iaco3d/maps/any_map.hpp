// iaco3d — a type-erased map (the map concept behind one type), so a front end can hold whichever
// map source a file names (bathymetry grid, OctoMap, ...). Costs one virtual call per check.
#pragma once

#include <memory>
#include <string>
#include <utility>

#include "iaco3d/search/lattice.hpp"

namespace iaco3d {

/// Models the map concept (isFree, isSegmentFree, whyNotFree) for any map type it wraps.
class AnyMap {
 public:
  template <class M>
  explicit AnyMap(M map) : self_(std::make_shared<Model<M>>(std::move(map))) {
    static_assert(IsMap<M>::value, "AnyMap needs a type that models the iaco3d map concept");
  }
  bool isFree(const Vec3& p) const { return self_->isFree(p); }
  bool isSegmentFree(const Vec3& a, const Vec3& b) const { return self_->isSegmentFree(a, b); }
  std::string whyNotFree(const Vec3& p) const { return self_->whyNotFree(p); }

 private:
  struct Concept {
    virtual ~Concept() = default;
    virtual bool isFree(const Vec3& p) const = 0;
    virtual bool isSegmentFree(const Vec3& a, const Vec3& b) const = 0;
    virtual std::string whyNotFree(const Vec3& p) const = 0;
  };
  template <class M>
  struct Model final : Concept {
    explicit Model(M m) : map(std::move(m)) {}
    bool isFree(const Vec3& p) const override { return map.isFree(p); }
    bool isSegmentFree(const Vec3& a, const Vec3& b) const override {
      return map.isSegmentFree(a, b);
    }
    std::string whyNotFree(const Vec3& p) const override { return map.whyNotFree(p); }
    M map;
  };
  std::shared_ptr<const Concept> self_;
};

}  // namespace iaco3d
