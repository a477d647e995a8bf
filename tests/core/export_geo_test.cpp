// Local ENU <-> WGS84 conversion against closed-form WGS84 geometry.

#include <gtest/gtest.h>

#include <cmath>

#include "core/export/geo_frame.hpp"

namespace gmaponet {
namespace {

using core::Vec3;
using core::io::GeoFrame;
using core::io::GeoPoint;

constexpr double kA = 6378137.0;                   // WGS84 semi-major axis, m
constexpr double kF = 1.0 / 298.257223563;         // WGS84 flattening
constexpr double kE2 = kF * (2.0 - kF);            // first eccentricity squared
constexpr double kDeg = M_PI / 180.0;

TEST(GeoFrame, OriginMapsToTheGeoOrigin) {
  const core::GeoOrigin origin{32.0275, 118.7925, 10.0};
  const GeoFrame frame(origin);
  const GeoPoint g = frame.toGeo(Vec3::Zero());
  EXPECT_NEAR(g.latitude_deg, origin.latitude_deg, 1e-12);
  EXPECT_NEAR(g.longitude_deg, origin.longitude_deg, 1e-12);
  EXPECT_NEAR(g.altitude_m, origin.altitude_m, 1e-9);
  EXPECT_LT(frame.toLocal({origin.latitude_deg, origin.longitude_deg, origin.altitude_m}).norm(), 1e-9);
}

TEST(GeoFrame, SmallOffsetsFollowTheEllipsoidsRadiiOfCurvature) {
  const core::GeoOrigin origin{32.0275, 118.7925, 10.0};
  const GeoFrame frame(origin);
  const double s = std::sin(origin.latitude_deg * kDeg);
  const double w = std::sqrt(1.0 - kE2 * s * s);
  const double meridian = kA * (1.0 - kE2) / (w * w * w);  // M
  const double normal = kA / w;                              // N
  // 100 m north / east: first-order geometry is exact to ~1e-9 degrees at this distance.
  const GeoPoint north = frame.toGeo({0.0, 100.0, 0.0});
  EXPECT_NEAR(north.latitude_deg - origin.latitude_deg, 100.0 / (meridian + origin.altitude_m) / kDeg, 1e-8);
  EXPECT_NEAR(north.longitude_deg, origin.longitude_deg, 1e-12);
  const GeoPoint east = frame.toGeo({100.0, 0.0, 0.0});
  EXPECT_NEAR(east.longitude_deg - origin.longitude_deg,
              100.0 / ((normal + origin.altitude_m) * std::cos(origin.latitude_deg * kDeg)) / kDeg, 1e-8);
  // The tangent plane leaves the curved surface: 1 km away it is d² / 2R higher (≈ 8 cm).
  const GeoPoint far = frame.toGeo({1000.0, 0.0, 0.0});
  EXPECT_NEAR(far.altitude_m - origin.altitude_m, 1000.0 * 1000.0 / (2.0 * normal), 2e-3);
  const GeoPoint up = frame.toGeo({0.0, 0.0, 120.0});
  EXPECT_NEAR(up.altitude_m, origin.altitude_m + 120.0, 1e-6);
  EXPECT_NEAR(up.latitude_deg, origin.latitude_deg, 1e-10);
}

TEST(GeoFrame, RoundTripsOverAFlightArea) {
  for (const core::GeoOrigin origin :
       {core::GeoOrigin{32.0275, 118.7925, 10.0}, core::GeoOrigin{-33.9, 151.2, 58.0}, core::GeoOrigin{64.1, -21.9, 0.0}}) {
    const GeoFrame frame(origin);
    for (const Vec3& p : {Vec3(1000.0, 1000.0, 120.0), Vec3(0.0, 1000.0, 5.0), Vec3(-250.0, 731.5, 64.25)}) {
      const Vec3 back = frame.toLocal(frame.toGeo(p));
      EXPECT_LT((back - p).norm(), 1e-6) << p.transpose();
    }
  }
}

TEST(GeoFrame, CopiesConvertTheSame) {
  const GeoFrame a(core::GeoOrigin{10.0, 20.0, 30.0});
  GeoFrame b(core::GeoOrigin{0.0, 0.0, 0.0});
  b = a;
  const GeoFrame c(a);
  const GeoPoint ga = a.toGeo({5.0, 6.0, 7.0});
  for (const GeoFrame* f : {static_cast<const GeoFrame*>(&b), &c}) {
    const GeoPoint g = f->toGeo({5.0, 6.0, 7.0});
    EXPECT_DOUBLE_EQ(g.latitude_deg, ga.latitude_deg);
    EXPECT_DOUBLE_EQ(g.longitude_deg, ga.longitude_deg);
    EXPECT_DOUBLE_EQ(g.altitude_m, ga.altitude_m);
  }
}

}  // namespace
}  // namespace gmaponet
