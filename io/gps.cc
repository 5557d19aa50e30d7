#include "io/gps.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <utility>

#include "io/text_util.h"

namespace certigeo::io {
namespace {

using detail::LineError;
using detail::Trim;

// Splits one CSV line into trimmed fields; handles double quotes and '#' comments outside quotes.
// Returns false with *why on an unterminated quote or text after a closing quote.
bool SplitCsv(std::string_view line, std::vector<std::string>* fields, std::string* why) {
  fields->clear();
  std::size_t i = 0;
  const std::size_t n = line.size();
  auto skip_blanks = [&] {
    while (i < n && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
  };
  skip_blanks();
  if (i == n || line[i] == '#') return true;  // blank or comment line: no fields
  while (true) {
    skip_blanks();
    std::string field;
    if (i < n && line[i] == '"') {
      ++i;
      bool closed = false;
      while (i < n) {
        if (line[i] == '"') {
          if (i + 1 < n && line[i + 1] == '"') {
            field.push_back('"');
            i += 2;
            continue;
          }
          ++i;
          closed = true;
          break;
        }
        field.push_back(line[i++]);
      }
      if (!closed) {
        *why = "unterminated quoted field";
        return false;
      }
      skip_blanks();
      if (i < n && line[i] != ',' && line[i] != '#') {
        *why = "unexpected text after a closing quote";
        return false;
      }
    } else {
      const std::size_t b = i;
      while (i < n && line[i] != ',' && line[i] != '#') ++i;
      field = std::string(Trim(line.substr(b, i - b)));
    }
    fields->push_back(std::move(field));
    if (i < n && line[i] == ',') {
      ++i;
      continue;
    }
    return true;  // end of line or comment
  }
}

// Parses a finite number into *out, or sets *why.
bool ParseNumber(const std::string& tok, std::string_view field, double* out, std::string* why) {
  return detail::ParseFinite(tok, out, why, field);
}

bool CheckLatLon(double lat, double lon, std::string* why) {
  std::ostringstream os;
  if (lat < -90.0 || lat > 90.0) {
    os << "latitude " << lat << " outside [-90, 90]";
    *why = os.str();
    return false;
  }
  if (lon < -180.0 || lon > 180.0) {
    os << "longitude " << lon << " outside [-180, 180]";
    *why = os.str();
    return false;
  }
  return true;
}

// Comma-separated kapture line: fields trimmed, no quoting; '#' lines are comments.
std::vector<std::string_view> SplitKapture(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (true) {
    const std::size_t j = line.find(',', i);
    out.push_back(Trim(line.substr(i, j == std::string_view::npos ? std::string_view::npos : j - i)));
    if (j == std::string_view::npos) break;
    i = j + 1;
  }
  return out;
}

bool NeedsQuotes(const std::string& s) {
  return s.empty() || s.find_first_of(",\"#\n\r") != std::string::npos || Trim(s).size() != s.size();
}

}  // namespace

Result<std::vector<GpsRecord>> ParseGpsCsv(const std::string& text, const std::string& source) {
  std::vector<GpsRecord> out;
  std::map<std::string, std::size_t> seen;  // name -> line
  std::vector<std::string> f;
  std::string why;
  bool first = true;
  const auto lines = detail::SplitLines(text);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::size_t ln = i + 1;
    if (!SplitCsv(lines[i], &f, &why)) return LineError(source, ln, why);
    if (f.empty()) continue;
    if (f.size() != 4) {
      std::ostringstream os;
      os << "expected 4 fields (image_name, latitude, longitude, altitude), found " << f.size();
      return LineError(source, ln, os.str());
    }
    if (first) {
      first = false;
      bool any_numeric = false;
      for (int k = 1; k < 4; ++k) any_numeric |= detail::ParseDouble(f[static_cast<std::size_t>(k)]).has_value();
      if (!any_numeric) continue;  // header line
    }
    GpsRecord r;
    r.name = f[0];
    if (r.name.empty()) return LineError(source, ln, "empty image name");
    if (!ParseNumber(f[1], "latitude", &r.latitude, &why) || !ParseNumber(f[2], "longitude", &r.longitude, &why) ||
        !ParseNumber(f[3], "altitude", &r.altitude, &why) || !CheckLatLon(r.latitude, r.longitude, &why)) {
      return LineError(source, ln, why);
    }
    if (auto [it, inserted] = seen.emplace(r.name, ln); !inserted) {
      std::ostringstream os;
      os << "duplicate image name '" << r.name << "' (first on line " << it->second << ")";
      return LineError(source, ln, os.str());
    }
    out.push_back(std::move(r));
  }
  return out;
}

Result<std::vector<GpsRecord>> ReadGpsCsv(const std::string& path) {
  std::string why;
  const auto text = detail::ReadFile(path, &why);
  if (!text) return Result<std::vector<GpsRecord>>::Error(why);
  return ParseGpsCsv(*text, path);
}

Status WriteGpsCsv(const std::vector<GpsRecord>& records, const std::string& path) {
  std::ostringstream os;
  os << "image_name,latitude,longitude,altitude\n";
  for (const auto& r : records) {
    if (NeedsQuotes(r.name)) {
      os << '"';
      for (char c : r.name) {
        if (c == '"') os << '"';
        os << c;
      }
      os << '"';
    } else {
      os << r.name;
    }
    os << ',' << detail::FormatDouble(r.latitude) << ',' << detail::FormatDouble(r.longitude) << ','
       << detail::FormatDouble(r.altitude) << '\n';
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) {
    std::ostringstream e;
    e << path << ": cannot open for writing";
    return Status::Error(e.str());
  }
  out << os.str();
  out.close();
  if (!out) {
    std::ostringstream e;
    e << path << ": write failed";
    return Status::Error(e.str());
  }
  return Status::Ok();
}

Result<std::vector<KaptureGnssRecord>> ReadKaptureGnss(const std::string& path) {
  std::string why;
  const auto text = detail::ReadFile(path, &why);
  if (!text) return Result<std::vector<KaptureGnssRecord>>::Error(why);
  std::vector<KaptureGnssRecord> out;
  std::set<std::pair<std::uint64_t, std::string>> seen;
  const auto lines = detail::SplitLines(*text);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::size_t ln = i + 1;
    const auto t = Trim(lines[i]);
    if (t.empty() || t.front() == '#') continue;
    const auto f = SplitKapture(t);
    if (f.size() < 5 || f.size() > 7) {
      std::ostringstream os;
      os << "expected 5-7 fields (timestamp, device_id, x, y, z[, utc[, dop]]), found " << f.size();
      return LineError(path, ln, os.str());
    }
    KaptureGnssRecord r;
    const auto ts = detail::ParseUint64(f[0]);
    if (!ts) {
      std::ostringstream os;
      os << "timestamp: '" << f[0] << "' is not an unsigned integer";
      return LineError(path, ln, os.str());
    }
    r.timestamp = *ts;
    r.device_id = std::string(f[1]);
    if (r.device_id.empty()) return LineError(path, ln, "empty device_id");
    if (!ParseNumber(std::string(f[2]), "x (longitude)", &r.longitude, &why) ||
        !ParseNumber(std::string(f[3]), "y (latitude)", &r.latitude, &why) ||
        !ParseNumber(std::string(f[4]), "z (altitude)", &r.altitude, &why) ||
        !CheckLatLon(r.latitude, r.longitude, &why)) {
      return LineError(path, ln, why);
    }
    if (f.size() >= 6 && !f[5].empty()) {
      const auto utc = detail::ParseInt64(f[5]);
      if (!utc) {
        std::ostringstream os;
        os << "utc: '" << f[5] << "' is not an integer";
        return LineError(path, ln, os.str());
      }
      r.utc = *utc;
    }
    if (f.size() == 7 && !f[6].empty() && !ParseNumber(std::string(f[6]), "dop", &r.dop, &why)) {
      return LineError(path, ln, why);
    }
    if (!seen.emplace(r.timestamp, r.device_id).second) {
      std::ostringstream os;
      os << "duplicate record for timestamp " << r.timestamp << " and device '" << r.device_id << "'";
      return LineError(path, ln, os.str());
    }
    out.push_back(std::move(r));
  }
  return out;
}

Result<std::vector<KaptureCameraRecord>> ReadKaptureCameraRecords(const std::string& path) {
  std::string why;
  const auto text = detail::ReadFile(path, &why);
  if (!text) return Result<std::vector<KaptureCameraRecord>>::Error(why);
  std::vector<KaptureCameraRecord> out;
  const auto lines = detail::SplitLines(*text);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::size_t ln = i + 1;
    const auto t = Trim(lines[i]);
    if (t.empty() || t.front() == '#') continue;
    const auto f = SplitKapture(t);
    if (f.size() != 3) {
      std::ostringstream os;
      os << "expected 3 fields (timestamp, device_id, image_path), found " << f.size();
      return LineError(path, ln, os.str());
    }
    const auto ts = detail::ParseUint64(f[0]);
    if (!ts) {
      std::ostringstream os;
      os << "timestamp: '" << f[0] << "' is not an unsigned integer";
      return LineError(path, ln, os.str());
    }
    if (f[1].empty() || f[2].empty()) return LineError(path, ln, "empty device_id or image_path");
    out.push_back({*ts, std::string(f[1]), std::string(f[2])});
  }
  return out;
}

Result<std::vector<GpsRecord>> ReadKaptureGps(const std::string& sensors_dir) {
  namespace fs = std::filesystem;
  const std::string gnss_path = (fs::path(sensors_dir) / "records_gnss.txt").string();
  const std::string cam_path = (fs::path(sensors_dir) / "records_camera.txt").string();
  auto gnss = ReadKaptureGnss(gnss_path);
  if (!gnss) return gnss.status();
  auto cams = ReadKaptureCameraRecords(cam_path);
  if (!cams) return cams.status();
  std::map<std::uint64_t, const KaptureGnssRecord*> by_time;
  for (const auto& g : *gnss) {
    auto [it, inserted] = by_time.emplace(g.timestamp, &g);
    if (!inserted) {
      std::ostringstream os;
      os << gnss_path << ": timestamp " << g.timestamp << " has fixes from several devices ('"
         << it->second->device_id << "', '" << g.device_id << "'); cannot assign images";
      return Result<std::vector<GpsRecord>>::Error(os.str());
    }
  }
  std::vector<GpsRecord> out;
  std::set<std::string> names;
  for (const auto& c : *cams) {
    auto it = by_time.find(c.timestamp);
    if (it == by_time.end()) {
      std::ostringstream os;
      os << sensors_dir << ": image '" << c.image_path << "' (timestamp " << c.timestamp << ") has no GNSS fix";
      return Result<std::vector<GpsRecord>>::Error(os.str());
    }
    if (!names.insert(c.image_path).second) {
      std::ostringstream os;
      os << cam_path << ": duplicate image '" << c.image_path << "'";
      return Result<std::vector<GpsRecord>>::Error(os.str());
    }
    out.push_back({c.image_path, it->second->latitude, it->second->longitude, it->second->altitude});
  }
  return out;
}

}  // namespace certigeo::io
