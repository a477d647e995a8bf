#include "core/export/geo_frame.hpp"

#include <GeographicLib/LocalCartesian.hpp>

namespace gmaponet::core::io {

struct GeoFrame::Impl {
  GeographicLib::LocalCartesian enu;
};

GeoFrame::GeoFrame(const GeoOrigin& origin)
    : origin_(origin),
      impl_(std::make_unique<Impl>(
          Impl{GeographicLib::LocalCartesian(origin.latitude_deg, origin.longitude_deg, origin.altitude_m)})) {}

GeoFrame::~GeoFrame() = default;
GeoFrame::GeoFrame(GeoFrame&&) noexcept = default;
GeoFrame& GeoFrame::operator=(GeoFrame&&) noexcept = default;
GeoFrame::GeoFrame(const GeoFrame& other) : origin_(other.origin_), impl_(std::make_unique<Impl>(*other.impl_)) {}
GeoFrame& GeoFrame::operator=(const GeoFrame& other) {
  if (this != &other) {
    origin_ = other.origin_;
    impl_ = std::make_unique<Impl>(*other.impl_);
  }
  return *this;
}

GeoPoint GeoFrame::toGeo(const Vec3& local_m) const {
  GeoPoint g;
  impl_->enu.Reverse(local_m.x(), local_m.y(), local_m.z(), g.latitude_deg, g.longitude_deg, g.altitude_m);
  return g;
}

Vec3 GeoFrame::toLocal(const GeoPoint& geo) const {
  Vec3 p;
  impl_->enu.Forward(geo.latitude_deg, geo.longitude_deg, geo.altitude_m, p.x(), p.y(), p.z());
  return p;
}

}  // namespace gmaponet::core::io
