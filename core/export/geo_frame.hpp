#pragma once
/// @file The local planning frame (ENU, metres) and WGS84 geodetic coordinates.

#include <memory>

#include "core/geometry.hpp"
#include "core/world.hpp"

namespace gmaponet::core::io {

/// A WGS84 position: latitude and longitude in degrees, ellipsoidal height in metres.
///
/// Heights are above the WGS84 ellipsoid, not above mean sea level: no geoid model is applied (a
/// geoid needs data files the build does not have). Mission files use heights relative to home,
/// where the difference cancels.
struct GeoPoint {
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double altitude_m = 0.0;
};

/// Converts between the world's local ENU frame (x east, y north, z up, origin at the grid's minimum
/// corner, GeoOrigin) and WGS84, through GeographicLib::LocalCartesian (exact, no flat-earth
/// approximation). Cheap to copy by move; not thread-safe to share across threads while converting.
class GeoFrame {
 public:
  explicit GeoFrame(const GeoOrigin& origin);
  ~GeoFrame();
  GeoFrame(GeoFrame&&) noexcept;
  GeoFrame& operator=(GeoFrame&&) noexcept;
  GeoFrame(const GeoFrame& other);
  GeoFrame& operator=(const GeoFrame& other);

  /// Local ENU metres -> WGS84.
  GeoPoint toGeo(const Vec3& local_m) const;
  /// WGS84 -> local ENU metres.
  Vec3 toLocal(const GeoPoint& geo) const;
  const GeoOrigin& origin() const { return origin_; }

 private:
  struct Impl;
  GeoOrigin origin_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gmaponet::core::io
