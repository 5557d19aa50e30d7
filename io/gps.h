// certigeo::io — per-image GPS positions: a simple CSV format and kapture's GNSS records.
//
// GPS CSV (ReadGpsCsv), one record per line:
//     image_name, latitude, longitude, altitude        (degrees WGS84, metres ellipsoidal)
//   * an optional header line (the first non-comment line whose three numeric fields are all
//     non-numeric, e.g. "name,lat,lon,alt");
//   * '#' starts a comment (whole line, or the rest of a line outside quotes); blank lines skipped;
//   * blanks around fields are ignored; a name may be double-quoted ("a, b.jpg"; "" is a quote).
// Errors give "path:line: ..." for: wrong field count, non-numeric or non-finite numbers, latitude
// outside [-90, 90], longitude outside [-180, 180], empty or duplicate names, unterminated quotes.
//
// kapture (https://github.com/naver/kapture, format 1.1) keeps GNSS fixes in
// sensors/records_gnss.txt as  "timestamp, device_id, x, y, z[, utc[, dop]]"  with x = LONGITUDE,
// y = latitude, z = altitude (EPSG:4326), and images in sensors/records_camera.txt as
// "timestamp, device_id, image_path".  ReadKaptureGps joins them on the timestamp.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "io/result.h"

namespace certigeo::io {

struct GpsRecord {
  std::string name;        ///< image name
  double latitude = 0.0;   ///< degrees, [-90, 90]
  double longitude = 0.0;  ///< degrees, [-180, 180]
  double altitude = 0.0;   ///< metres
  bool operator==(const GpsRecord&) const = default;
};

/// Reads a GPS CSV file (format above).  Records keep file order.
Result<std::vector<GpsRecord>> ReadGpsCsv(const std::string& path);
/// Same, from text in memory; `source` names it in messages.
Result<std::vector<GpsRecord>> ParseGpsCsv(const std::string& text, const std::string& source);
/// Writes records as "name,latitude,longitude,altitude" with a header line and round-trip
/// precision; names containing ',', '"', '#' or blanks at the ends are quoted.
Status WriteGpsCsv(const std::vector<GpsRecord>& records, const std::string& path);

/// One line of kapture records_gnss.txt.
struct KaptureGnssRecord {
  std::uint64_t timestamp = 0;
  std::string device_id;
  double longitude = 0.0;  ///< kapture x
  double latitude = 0.0;   ///< kapture y
  double altitude = 0.0;   ///< kapture z
  std::int64_t utc = 0;    ///< 0 if absent
  double dop = 0.0;        ///< 0 if absent
};

/// One line of kapture records_camera.txt.
struct KaptureCameraRecord {
  std::uint64_t timestamp = 0;
  std::string device_id;
  std::string image_path;
};

/// Reads kapture records_gnss.txt (range checks as for the CSV; duplicate (timestamp, device) rejected).
Result<std::vector<KaptureGnssRecord>> ReadKaptureGnss(const std::string& path);
/// Reads kapture records_camera.txt.
Result<std::vector<KaptureCameraRecord>> ReadKaptureCameraRecords(const std::string& path);
/// Reads `sensors_dir`/records_gnss.txt and records_camera.txt and gives each image the GNSS fix
/// with the same timestamp (records in records_camera order).  Fails if an image has no fix, or
/// if a timestamp has fixes from more than one GNSS device.
Result<std::vector<GpsRecord>> ReadKaptureGps(const std::string& sensors_dir);

}  // namespace certigeo::io
