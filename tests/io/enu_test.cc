#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/colmap_model.h"
#include "io/enu.h"
#include "tests/io/test_util.h"

namespace certigeo::io {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kA = 6378137.0;               // WGS84 semi-major axis
constexpr double kF = 1.0 / 298.257223563;     // WGS84 flattening
constexpr double kE2 = kF * (2 - kF);

// Meridian radius of curvature M(phi) = a (1 - e^2) / (1 - e^2 sin^2 phi)^(3/2).
double MeridianRadius(double lat_deg) {
  const double s = std::sin(lat_deg * kPi / 180);
  return kA * (1 - kE2) / std::pow(1 - kE2 * s * s, 1.5);
}

TEST(Enu, RoundTripGeodeticEnuGeodetic) {
  const std::vector<GpsRecord> recs = {{"a", 52.51891666666666, 13.400294444444445, 27.0},
                                       {"b", 52.519, 13.401, 35.0},
                                       {"c", 52.6, 13.2, -12.0},
                                       {"d", 52.0, 14.5, 1000.0}};
  for (auto choice : {EnuOriginChoice::kFirstRecord, EnuOriginChoice::kMean}) {
    auto enu = GpsToEnu(recs, choice);
    ASSERT_TRUE(enu.ok()) << enu.error();
    ASSERT_EQ(enu->enu.size(), recs.size());
    const auto back = EnuToGeodetic(enu->enu, enu->origin);
    for (std::size_t i = 0; i < recs.size(); ++i) {
      EXPECT_NEAR(back[i].latitude, recs[i].latitude, 1e-9);
      EXPECT_NEAR(back[i].longitude, recs[i].longitude, 1e-9);
      EXPECT_NEAR(back[i].altitude, recs[i].altitude, 1e-6);
    }
  }
  // Hard places: southern hemisphere, near a pole, across the antimeridian.
  for (const GeodeticPoint& o : {GeodeticPoint{-33.9, 151.2, 10}, GeodeticPoint{89.99, 45, 0},
                                GeodeticPoint{0.0, 179.9999, 5}}) {
    for (const Eigen::Vector3d& d : {Eigen::Vector3d(120, -340, 15), Eigen::Vector3d(-5000, 2500, -30)}) {
      const GeodeticPoint p = EnuToGeodetic(d, o);
      const Eigen::Vector3d d2 = GeodeticToEnu(p, o);
      EXPECT_LT((d2 - d).norm(), 1e-6);
    }
  }
}

TEST(Enu, FirstRecordOriginIsZero) {
  auto enu = GpsToEnu({{"a", 45, 7, 300}, {"b", 45.001, 7, 300}});
  ASSERT_TRUE(enu.ok()) << enu.error();
  EXPECT_DOUBLE_EQ(enu->origin.latitude, 45);
  EXPECT_LT(enu->enu[0].norm(), 1e-9);
}

TEST(Enu, ThousandthDegreeOfLatitudeIsAbout111MetresNorth) {
  for (double lat : {0.0, 45.0, 52.5, -70.0}) {
    auto enu = GpsToEnu({{"a", lat, 10, 50}, {"b", lat + 0.001, 10, 50}});
    ASSERT_TRUE(enu.ok()) << enu.error();
    const Eigen::Vector3d d = enu->enu[1];
    const double expected = MeridianRadius(lat + 0.0005) * 0.001 * kPi / 180;
    EXPECT_NEAR(d.y(), 111.2, 0.7) << "lat " << lat;  // 110.57 m (equator) .. 111.69 m (pole)
    EXPECT_NEAR(d.y(), expected, 1e-3) << "lat " << lat;
    EXPECT_NEAR(d.x(), 0.0, 1e-6);
    EXPECT_NEAR(d.z(), -d.y() * d.y() / (2 * MeridianRadius(lat)), 1e-4);  // earth curvature drop
  }
  // 0.001 deg of longitude at the equator: a * 0.001 * pi / 180 = 111.32 m east.
  auto enu = GpsToEnu({{"a", 0, 10, 0}, {"b", 0, 10.001, 0}});
  ASSERT_TRUE(enu.ok());
  EXPECT_NEAR(enu->enu[1].x(), kA * 0.001 * kPi / 180, 1e-3);
  EXPECT_NEAR(enu->enu[1].y(), 0.0, 1e-6);
}

TEST(Enu, MeanOriginCentresTheRecords) {
  const std::vector<GpsRecord> recs = {{"a", 10.0, 20.0, 0}, {"b", 10.01, 20.0, 10}, {"c", 10.0, 20.01, 20},
                                       {"d", 10.01, 20.01, 30}};
  auto enu = GpsToEnu(recs, EnuOriginChoice::kMean);
  ASSERT_TRUE(enu.ok()) << enu.error();
  EXPECT_NEAR(enu->origin.latitude, 10.005, 1e-6);
  EXPECT_NEAR(enu->origin.longitude, 20.005, 1e-6);
  EXPECT_DOUBLE_EQ(enu->origin.altitude, 15.0);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& e : enu->enu) sum += e;
  EXPECT_LT(sum.head<2>().norm() / 4, 0.05);  // horizontal centroid within 5 cm of the origin
}

TEST(Enu, MeanOriginAcrossTheAntimeridian) {
  auto o = ChooseEnuOrigin({{"a", 0, 179.999, 0}, {"b", 0, -179.999, 0}}, EnuOriginChoice::kMean);
  ASSERT_TRUE(o.ok()) << o.error();
  EXPECT_NEAR(std::abs(o->longitude), 180.0, 1e-9);  // not 0 (a naive mean of longitudes)
  auto enu = GpsToEnu({{"a", 0, 179.999, 0}, {"b", 0, -179.999, 0}}, *o);
  ASSERT_TRUE(enu.ok());
  EXPECT_NEAR((enu->enu[1] - enu->enu[0]).norm(), 2 * kA * 0.001 * kPi / 180, 1e-2);
}

TEST(Enu, Errors) {
  EXPECT_FALSE(GpsToEnu({}).ok());
  EXPECT_FALSE(ChooseEnuOrigin({}, EnuOriginChoice::kMean).ok());
  auto r = GpsToEnu({{"a", 1, 2, 3}, {"bad", 91, 2, 3}});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("GPS record 1 ('bad')"), std::string::npos) << r.error();
  EXPECT_FALSE(GpsToEnu({{"a", 1, 2, 3}}, GeodeticPoint{std::nan(""), 0, 0}).ok());
  EXPECT_FALSE(GpsToEnu({{"a", 1, 2, std::nan("")}}).ok());
}

// Real data: the berlin sample's SfM world frame is OpenSfM's topocentric ENU frame about
// reference_lla.json (altitude 0), so camera centres should lie near the EXIF GPS in ENU.
TEST(Enu, BerlinGpsMatchesGpsAlignedCameraCentres) {
  const std::string base = testing::SharedData("kapture_berlin_gps");
  if (!std::filesystem::exists(base)) GTEST_SKIP() << "shared data not found: " << base;
  auto gps = ReadKaptureGps(base + "/kapture_sensors");
  ASSERT_TRUE(gps.ok()) << gps.error();
  const GeodeticPoint origin{52.51896296296295, 13.400376851851851, 0.0};  // reference_lla.json
  auto enu = GpsToEnu(*gps, origin);
  ASSERT_TRUE(enu.ok()) << enu.error();
  // trajectories.txt: timestamp, device, qw qx qy qz tx ty tz (world-to-camera).
  std::ifstream in(base + "/kapture_sensors/trajectories.txt");
  std::string line;
  std::vector<Eigen::Vector3d> centres;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream ss(line);
    std::string field;
    std::vector<std::string> f;
    while (std::getline(ss, field, ',')) f.push_back(field);
    ASSERT_EQ(f.size(), 9u) << line;
    ColmapImage im;
    for (int k = 0; k < 4; ++k) im.qvec(k) = std::stod(f[2 + static_cast<std::size_t>(k)]);
    for (int k = 0; k < 3; ++k) im.tvec(k) = std::stod(f[6 + static_cast<std::size_t>(k)]);
    centres.push_back(CameraCenter(im));
  }
  ASSERT_EQ(centres.size(), enu->enu.size());
  for (std::size_t i = 0; i < centres.size(); ++i) {
    const Eigen::Vector3d d = centres[i] - enu->enu[i];
    // Measured 1.5-3.5 m horizontally (phone GPS); the GPS altitudes (27-39 m) are not in the
    // SfM frame, whose reference altitude is 0, so only the horizontal offset is checked.
    EXPECT_LT(d.head<2>().norm(), 6.0) << "image " << i << " centre " << centres[i].transpose() << " gps "
                                        << enu->enu[i].transpose();
  }
}

}  // namespace
}  // namespace certigeo::io
