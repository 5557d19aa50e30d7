#include <gtest/gtest.h>

#include <filesystem>

#include "io/gps.h"
#include "tests/io/test_util.h"

namespace certigeo::io {
namespace {

using testing::SharedData;
using testing::TempDir;
using testing::WriteText;

void ExpectError(const Result<std::vector<GpsRecord>>& r, const std::string& where, const std::string& what) {
  ASSERT_FALSE(r.ok()) << "expected an error containing '" << what << "'";
  EXPECT_NE(r.error().find(where), std::string::npos) << r.error();
  EXPECT_NE(r.error().find(what), std::string::npos) << r.error();
}

TEST(GpsCsv, ParsesSampleWithHeaderCommentsQuotesAndBlanks) {
  const std::string text =
      "# exported positions\n"
      "image_name, latitude, longitude, altitude\n"
      "\n"
      "  img_001.jpg ,  48.858370 , 2.294481, 35.5  \r\n"
      "\"dir, with comma/img \"\"2\"\".jpg\",-33.8568,151.2153,-4   # Sydney\n"
      "\t# indented comment\n"
      "last.png,90,-180,0\n";
  auto r = ParseGpsCsv(text, "sample.csv");
  ASSERT_TRUE(r.ok()) << r.error();
  ASSERT_EQ(r->size(), 3u);
  EXPECT_EQ((*r)[0], (GpsRecord{"img_001.jpg", 48.858370, 2.294481, 35.5}));
  EXPECT_EQ((*r)[1], (GpsRecord{"dir, with comma/img \"2\".jpg", -33.8568, 151.2153, -4}));
  EXPECT_EQ((*r)[2], (GpsRecord{"last.png", 90, -180, 0}));
}

TEST(GpsCsv, HeaderIsOptional) {
  auto r = ParseGpsCsv("a.jpg,1,2,3\nb.jpg,4,5,6\n", "x.csv");
  ASSERT_TRUE(r.ok()) << r.error();
  ASSERT_EQ(r->size(), 2u);
  EXPECT_EQ((*r)[0].name, "a.jpg");
  // An empty file is zero records, not an error.
  auto e = ParseGpsCsv("# nothing\n", "e.csv");
  ASSERT_TRUE(e.ok());
  EXPECT_TRUE(e->empty());
}

TEST(GpsCsv, FileRoundTrip) {
  TempDir tmp;
  const std::vector<GpsRecord> in = {{"a b.jpg", 52.51891666666666, 13.400294444444445, 27.0},
                                     {" lead", -0.1, -179.999999999, 1e-7},
                                     {"q\"#,", 1.0 / 3.0, 2.0 / 3.0, -100.25}};
  ASSERT_TRUE(WriteGpsCsv(in, tmp.File("gps.csv")).ok());
  auto out = ReadGpsCsv(tmp.File("gps.csv"));
  ASSERT_TRUE(out.ok()) << out.error();
  EXPECT_EQ(*out, in);
}

TEST(GpsCsv, Errors) {
  ExpectError(ParseGpsCsv("a.jpg,1,2,3\nb.jpg,1,2\n", "f.csv"), "f.csv:2:", "expected 4 fields");
  ExpectError(ParseGpsCsv("a.jpg,1,2,3,4\n", "f.csv"), "f.csv:1:", "found 5");
  ExpectError(ParseGpsCsv("name,lat,lon,alt\na.jpg,1,two,3\n", "f.csv"), "f.csv:2:", "longitude: 'two' is not a number");
  ExpectError(ParseGpsCsv("a.jpg,1,x,3\n", "f.csv"), "f.csv:1:", "longitude: 'x' is not a number");
  ExpectError(ParseGpsCsv("a.jpg,nan,2,3\n", "f.csv"), "f.csv:1:", "latitude: 'nan' is not finite");
  ExpectError(ParseGpsCsv("a.jpg,1,2,inf\n", "f.csv"), "f.csv:1:", "altitude: 'inf' is not finite");
  ExpectError(ParseGpsCsv("\n\na.jpg,90.5,2,3\n", "f.csv"), "f.csv:3:", "latitude 90.5 outside [-90, 90]");
  ExpectError(ParseGpsCsv("a.jpg,-90.01,2,3\n", "f.csv"), "f.csv:1:", "outside [-90, 90]");
  ExpectError(ParseGpsCsv("a.jpg,1,-180.5,3\n", "f.csv"), "f.csv:1:", "longitude -180.5 outside [-180, 180]");
  ExpectError(ParseGpsCsv("a.jpg,1,2,3\n# c\na.jpg,4,5,6\n", "f.csv"), "f.csv:3:",
              "duplicate image name 'a.jpg' (first on line 1)");
  ExpectError(ParseGpsCsv("\"a.jpg,1,2,3\n", "f.csv"), "f.csv:1:", "unterminated quoted field");
  ExpectError(ParseGpsCsv("\"a\"b,1,2,3\n", "f.csv"), "f.csv:1:", "after a closing quote");
  ExpectError(ParseGpsCsv(",1,2,3\n", "f.csv"), "f.csv:1:", "empty image name");
  ExpectError(ParseGpsCsv("a.jpg,1e,2,3\n", "f.csv"), "f.csv:1:", "latitude: '1e'");
  ExpectError(ReadGpsCsv("/nonexistent/gps.csv"), "/nonexistent/gps.csv", "file not found");
}

TEST(KaptureGnss, ParsesRecordsWithLongitudeFirst) {
  TempDir tmp;
  WriteText(tmp.File("records_gnss.txt"),
            "# kapture format: 1.1\n# timestamp, device_id, x, y, z, utc, dop\n"
            "5, gps, 2.5, 45.25, 100.5, 1600000000, 3.5\n"
            "6, gps, -3, -10, 0\n");
  auto g = ReadKaptureGnss(tmp.File("records_gnss.txt"));
  ASSERT_TRUE(g.ok()) << g.error();
  ASSERT_EQ(g->size(), 2u);
  EXPECT_EQ((*g)[0].timestamp, 5u);
  EXPECT_EQ((*g)[0].device_id, "gps");
  EXPECT_DOUBLE_EQ((*g)[0].longitude, 2.5);
  EXPECT_DOUBLE_EQ((*g)[0].latitude, 45.25);
  EXPECT_DOUBLE_EQ((*g)[0].altitude, 100.5);
  EXPECT_EQ((*g)[0].utc, 1600000000);
  EXPECT_DOUBLE_EQ((*g)[0].dop, 3.5);
  EXPECT_EQ((*g)[1].utc, 0);
  // x is longitude: a latitude-range check applies to y.
  WriteText(tmp.File("bad.txt"), "1, gps, 120, 95, 0\n");
  auto b = ReadKaptureGnss(tmp.File("bad.txt"));
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.error().find("bad.txt:1: latitude 95"), std::string::npos) << b.error();
  WriteText(tmp.File("bad.txt"), "1, gps, 1, 2\n");
  b = ReadKaptureGnss(tmp.File("bad.txt"));
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.error().find("bad.txt:1: expected 5-7 fields"), std::string::npos) << b.error();
  WriteText(tmp.File("bad.txt"), "1, gps, 1, 2, 3\n1, gps, 1, 2, 3\n");
  b = ReadKaptureGnss(tmp.File("bad.txt"));
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.error().find("bad.txt:2: duplicate record"), std::string::npos) << b.error();
}

TEST(KaptureGnss, JoinErrors) {
  TempDir tmp;
  WriteText(tmp.File("records_gnss.txt"), "1, gps, 1, 2, 3\n");
  WriteText(tmp.File("records_camera.txt"), "1, cam, a.jpg\n2, cam, b.jpg\n");
  auto r = ReadKaptureGps(tmp.str());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("image 'b.jpg' (timestamp 2) has no GNSS fix"), std::string::npos) << r.error();
  WriteText(tmp.File("records_camera.txt"), "1, cam, a.jpg\n");
  r = ReadKaptureGps(tmp.str());
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_EQ((*r)[0], (GpsRecord{"a.jpg", 2, 1, 3}));
}

TEST(KaptureGnss, ReadsBerlinSample) {
  const std::string dir = SharedData("kapture_berlin_gps/kapture_sensors");
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "shared data not found: " << dir << " (needs ../shared/data)";
  auto r = ReadKaptureGps(dir);
  ASSERT_TRUE(r.ok()) << r.error();
  ASSERT_EQ(r->size(), 3u);
  EXPECT_EQ((*r)[0].name, "01.jpg");
  EXPECT_EQ((*r)[2].name, "03.jpg");
  EXPECT_DOUBLE_EQ((*r)[0].latitude, 52.51891666666666);  // Berlin: y is latitude
  EXPECT_DOUBLE_EQ((*r)[0].longitude, 13.400294444444445);
  EXPECT_DOUBLE_EQ((*r)[2].altitude, 39.0);
}

TEST(KaptureGnss, ReadsMaupertuisSample) {
  const std::string dir = SharedData("kapture_maupertuis_colmap/kapture_sensors");
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "shared data not found: " << dir << " (needs ../shared/data)";
  auto r = ReadKaptureGps(dir);
  ASSERT_TRUE(r.ok()) << r.error();
  ASSERT_EQ(r->size(), 4u);
  for (const auto& g : *r) {  // the sample's documented dummy fix, identical for all images
    EXPECT_DOUBLE_EQ(g.latitude, 45.216783);
    EXPECT_DOUBLE_EQ(g.longitude, 5.793155);
  }
}

}  // namespace
}  // namespace certigeo::io
