// certigeo::io — geodetic (WGS84 latitude, longitude, ellipsoidal height) <-> local
// East-North-Up Cartesian metres, via GeographicLib::LocalCartesian (exact, no flat-earth
// approximation).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "io/gps.h"
#include "io/result.h"

namespace certigeo::io {

struct GeodeticPoint {
  double latitude = 0.0;   ///< degrees
  double longitude = 0.0;  ///< degrees
  double altitude = 0.0;   ///< metres above the WGS84 ellipsoid
};

enum class EnuOriginChoice {
  kFirstRecord,  ///< the first record's position
  kMean,         ///< centroid of the records' ECEF positions, at their mean altitude
};

struct EnuResult {
  GeodeticPoint origin;
  std::vector<Eigen::Vector3d> enu;  ///< (east, north, up) metres, one per record, same order
};

/// Origin chosen from the records (fails on an empty list or invalid coordinates).
Result<GeodeticPoint> ChooseEnuOrigin(const std::vector<GpsRecord>& records, EnuOriginChoice choice);

/// Converts records to ENU about an origin chosen from them (default: the first record).
Result<EnuResult> GpsToEnu(const std::vector<GpsRecord>& records,
                           EnuOriginChoice choice = EnuOriginChoice::kFirstRecord);
/// Converts records to ENU about an explicit origin.
Result<EnuResult> GpsToEnu(const std::vector<GpsRecord>& records, const GeodeticPoint& origin);

/// Single-point conversions about `origin` (inputs are not range-checked).
Eigen::Vector3d GeodeticToEnu(const GeodeticPoint& p, const GeodeticPoint& origin);
GeodeticPoint EnuToGeodetic(const Eigen::Vector3d& enu, const GeodeticPoint& origin);
/// Inverse of GpsToEnu for a list of ENU points.
std::vector<GeodeticPoint> EnuToGeodetic(const std::vector<Eigen::Vector3d>& enu, const GeodeticPoint& origin);

}  // namespace certigeo::io
