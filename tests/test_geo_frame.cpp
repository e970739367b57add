// The local planning frame: the rotation of east/north vectors into the frame is
// checked against the frame's own forward projection, not against itself.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "auvplan/geo.hpp"

namespace auvplan {
namespace {

double bearing_deg(Vec2 v) { return std::atan2(v.x, v.y) * 180.0 / std::numbers::pi; }

double angle_between_deg(Vec2 a, Vec2 b) {
  double d = bearing_deg(a) - bearing_deg(b);
  while (d > 180.0) d -= 360.0;
  while (d < -180.0) d += 360.0;
  return d;
}

// The direction in the frame of a short segment through p, from p - d to p + d
// (degrees of longitude and latitude): a symmetric difference of to_frame.
Vec2 frame_direction(const LocalFrame& f, GeoPoint p, double dlon, double dlat) {
  const Vec2 a = f.to_frame({p.lon - dlon, p.lat - dlat});
  const Vec2 b = f.to_frame({p.lon + dlon, p.lat + dlat});
  return {b.x - a.x, b.y - a.y};
}

struct FrameCase {
  double lon0, lat0, lon, lat;
};

// Several latitudes, both sides of the central meridian, up to 6 degrees off it.
const FrameCase kCases[] = {
    {14.0, 67.0, 15.6, 68.7}, {14.0, 67.0, 12.3, 66.7}, {20.0, 73.0, 26.0, 78.0}, {20.0, 73.0, 14.0, 70.0},
    {0.0, 0.5, 3.0, 10.0},    {0.0, 0.5, -3.0, -10.0},  {-70.0, 38.0, -66.0, 40.0}, {-70.0, 38.0, -74.0, 35.0},
    {150.0, -40.0, 154.0, -45.0}};

TEST(LocalFrame, NorthRotatesToTheDirectionOfTheMeridianInTheFrame) {
  for (const FrameCase& c : kCases) {
    SCOPED_TRACE(testing::Message() << "frame at " << c.lon0 << "," << c.lat0 << ", point " << c.lon << "," << c.lat);
    const LocalFrame frame(c.lon0, c.lat0);
    const GeoPoint p{c.lon, c.lat};
    const Vec2 meridian = frame_direction(frame, p, 0.0, 1e-5);  // about 1 m each way
    const Vec2 north = frame.east_north_to_frame(p, {0.0, 1.0});
    EXPECT_NEAR(angle_between_deg(north, meridian), 0.0, 1e-5);
    EXPECT_NEAR(std::hypot(north.x, north.y), 1.0, 1e-12);
  }
}

TEST(LocalFrame, EastRotatesToTheDirectionOfTheParallelInTheFrame) {
  for (const FrameCase& c : kCases) {
    SCOPED_TRACE(testing::Message() << "frame at " << c.lon0 << "," << c.lat0 << ", point " << c.lon << "," << c.lat);
    const LocalFrame frame(c.lon0, c.lat0);
    const GeoPoint p{c.lon, c.lat};
    const Vec2 parallel = frame_direction(frame, p, 1e-5, 0.0);
    const Vec2 east = frame.east_north_to_frame(p, {1.0, 0.0});
    EXPECT_NEAR(angle_between_deg(east, parallel), 0.0, 1e-5);
  }
}

TEST(LocalFrame, TrueNorthLiesAtMinusTheConvergenceEastOfTheCentralMeridian) {
  // Regression: the rotation once used +gamma. East of the central meridian in
  // the northern hemisphere, meridians converge toward the pole, so true north
  // points west of frame north (negative frame bearing), and east of it on the
  // other side of the central meridian.
  const LocalFrame frame(14.0, 67.0);
  const double east_side = bearing_deg(frame.east_north_to_frame({15.6, 68.7}, {0.0, 1.0}));
  const double west_side = bearing_deg(frame.east_north_to_frame({12.4, 68.7}, {0.0, 1.0}));
  EXPECT_LT(east_side, -1.0);
  EXPECT_GT(west_side, 1.0);
  // gamma ~ (lon - lon0) sin(lat) for a transverse Mercator projection.
  EXPECT_NEAR(east_side, -1.6 * std::sin(68.7 * std::numbers::pi / 180.0), 0.05);
  EXPECT_NEAR(west_side, 1.6 * std::sin(68.7 * std::numbers::pi / 180.0), 0.05);
}

TEST(LocalFrame, OnTheCentralMeridianNorthIsFrameNorth) {
  const LocalFrame frame(14.0, 67.0);
  const Vec2 north = frame.east_north_to_frame({14.0, 69.0}, {0.0, 1.0});
  EXPECT_NEAR(north.x, 0.0, 1e-12);
  EXPECT_NEAR(north.y, 1.0, 1e-12);
}

}  // namespace
}  // namespace auvplan
