// A test field with two bands whose current swaps between them half way
// (tests/test_refine.cpp, tests/test_guidance.cpp: the band-change cost).
#pragma once

#include <string>

#include "auvplan/field.hpp"

namespace auvplan::testing {

// Two bands and a current that changes band half way: along x, `a` in the
// shallow band (dive-to <= 100 m) before x = X and in the deep band after it;
// none at the surface (a drift-free surfacing).
class BandSwapField final : public CurrentField {
 public:
  BandSwapField(double X, double a) : X_(X), a_(a) {}
  Vec2 velocity(double x, double y, double z, double t) const override { return band_mean(x, y, z, z, t); }
  Vec2 band_mean(double x, double, double top, double bottom, double) const override {
    if (bottom <= top) return {0.0, 0.0};
    const bool shallow = bottom <= 100.0;
    return {(x < X_) == shallow ? a_ : 0.0, 0.0};
  }
  double speed_bound(const Region&) const override { return a_; }
  DepthRange depth_range() const override { return {0.0, 200.0}; }
  std::string model_name() const override { return "band-swap"; }

 private:
  double X_;
  double a_;
};

}  // namespace auvplan::testing
