#include "io/enu.h"

#include <cmath>
#include <sstream>

#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/LocalCartesian.hpp>

namespace certigeo::io {
namespace {

Status CheckPoint(const GpsRecord& r, std::size_t index) {
  const bool ok = std::isfinite(r.latitude) && std::isfinite(r.longitude) && std::isfinite(r.altitude) &&
                  r.latitude >= -90 && r.latitude <= 90 && r.longitude >= -180 && r.longitude <= 180;
  if (ok) return Status::Ok();
  std::ostringstream os;
  os << "GPS record " << index << " ('" << r.name << "'): invalid coordinates (" << r.latitude << ", "
     << r.longitude << ", " << r.altitude << ")";
  return Status::Error(os.str());
}

}  // namespace

Result<GeodeticPoint> ChooseEnuOrigin(const std::vector<GpsRecord>& records, EnuOriginChoice choice) {
  if (records.empty()) return Result<GeodeticPoint>::Error("GpsToEnu: no GPS records");
  for (std::size_t i = 0; i < records.size(); ++i) {
    if (auto s = CheckPoint(records[i], i); !s) return s;
  }
  if (choice == EnuOriginChoice::kFirstRecord) {
    return GeodeticPoint{records[0].latitude, records[0].longitude, records[0].altitude};
  }
  // Mean in ECEF (robust to the +-180 deg seam), then back to latitude/longitude.
  const GeographicLib::Geocentric& earth = GeographicLib::Geocentric::WGS84();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double alt = 0.0;
  for (const auto& r : records) {
    double x = 0, y = 0, z = 0;
    earth.Forward(r.latitude, r.longitude, r.altitude, x, y, z);
    sum += Eigen::Vector3d(x, y, z);
    alt += r.altitude;
  }
  const double n = static_cast<double>(records.size());
  sum /= n;
  GeodeticPoint o;
  double h = 0;
  earth.Reverse(sum.x(), sum.y(), sum.z(), o.latitude, o.longitude, h);
  o.altitude = alt / n;
  return o;
}

Result<EnuResult> GpsToEnu(const std::vector<GpsRecord>& records, EnuOriginChoice choice) {
  auto origin = ChooseEnuOrigin(records, choice);
  if (!origin) return origin.status();
  return GpsToEnu(records, *origin);
}

Result<EnuResult> GpsToEnu(const std::vector<GpsRecord>& records, const GeodeticPoint& origin) {
  if (!std::isfinite(origin.latitude) || !std::isfinite(origin.longitude) || !std::isfinite(origin.altitude) ||
      std::abs(origin.latitude) > 90 || std::abs(origin.longitude) > 180) {
    return Result<EnuResult>::Error("GpsToEnu: invalid origin");
  }
  for (std::size_t i = 0; i < records.size(); ++i) {
    if (auto s = CheckPoint(records[i], i); !s) return s;
  }
  EnuResult out;
  out.origin = origin;
  const GeographicLib::LocalCartesian lc(origin.latitude, origin.longitude, origin.altitude,
                                         GeographicLib::Geocentric::WGS84());
  out.enu.reserve(records.size());
  for (const auto& r : records) {
    double e = 0, nn = 0, u = 0;
    lc.Forward(r.latitude, r.longitude, r.altitude, e, nn, u);
    out.enu.emplace_back(e, nn, u);
  }
  return out;
}

Eigen::Vector3d GeodeticToEnu(const GeodeticPoint& p, const GeodeticPoint& origin) {
  const GeographicLib::LocalCartesian lc(origin.latitude, origin.longitude, origin.altitude,
                                         GeographicLib::Geocentric::WGS84());
  double e = 0, n = 0, u = 0;
  lc.Forward(p.latitude, p.longitude, p.altitude, e, n, u);
  return {e, n, u};
}

GeodeticPoint EnuToGeodetic(const Eigen::Vector3d& enu, const GeodeticPoint& origin) {
  const GeographicLib::LocalCartesian lc(origin.latitude, origin.longitude, origin.altitude,
                                         GeographicLib::Geocentric::WGS84());
  GeodeticPoint p;
  lc.Reverse(enu.x(), enu.y(), enu.z(), p.latitude, p.longitude, p.altitude);
  return p;
}

std::vector<GeodeticPoint> EnuToGeodetic(const std::vector<Eigen::Vector3d>& enu, const GeodeticPoint& origin) {
  const GeographicLib::LocalCartesian lc(origin.latitude, origin.longitude, origin.altitude,
                                         GeographicLib::Geocentric::WGS84());
  std::vector<GeodeticPoint> out(enu.size());
  for (std::size_t i = 0; i < enu.size(); ++i) {
    lc.Reverse(enu[i].x(), enu[i].y(), enu[i].z(), out[i].latitude, out[i].longitude, out[i].altitude);
  }
  return out;
}

}  // namespace certigeo::io
