// The sun's position against published astronomy: the instants of the 2026 equinox and solstice
// (declination 0 and the obliquity), the equation of time's yearly extremes, the noon elevation
// 90 - |latitude - declination|, the sunrise azimuth, and the calendar against the C library.
#include <gtest/gtest.h>

#include <cmath>
#include <ctime>
#include <stdexcept>

#include "agri_fly/common/solar_position.h"

namespace agri_fly {
namespace {

constexpr double kDay = 86400.0;

// Independent of the parser: the C library's own calendar (UTC).
double unixUtc(int year, int month, int day, int hour, int minute) {
  std::tm t{};
  t.tm_year = year - 1900;
  t.tm_mon = month - 1;
  t.tm_mday = day;
  t.tm_hour = hour;
  t.tm_min = minute;
  return static_cast<double>(timegm(&t));
}

TEST(Iso8601, MatchesTheCLibraryAndTheJ2000Epoch) {
  EXPECT_EQ(parseIso8601Utc("1970-01-01T00:00Z"), 0.0);
  // J2000.0 is JD 2451545.0, 10957.5 days after the Unix epoch (JD 2440587.5).
  EXPECT_EQ(parseIso8601Utc("2000-01-01T12:00:00Z"), 10957.5 * kDay);
  EXPECT_EQ(parseIso8601Utc("2026-12-18T10:30:15+02:00"), unixUtc(2026, 12, 18, 8, 30) + 15);
  EXPECT_EQ(parseIso8601Utc("2024-02-29T23:59-07:30"), unixUtc(2024, 3, 1, 7, 29));
  EXPECT_DOUBLE_EQ(parseIso8601Utc("2026-06-21T08:24:30.5Z"), unixUtc(2026, 6, 21, 8, 24) + 30.5);
  for (int year : {1900, 1999, 2026, 2100})
    for (int month = 1; month <= 12; ++month)
      EXPECT_EQ(parseIso8601Utc(std::to_string(year) + "-" + (month < 10 ? "0" : "") + std::to_string(month) +
                                "-28T06:00Z"),
                unixUtc(year, month, 28, 6, 0));
}

TEST(Iso8601, RefusesWhatIsNotADateAndTime) {
  for (const char* bad : {"2026-06-21T12:00", "2026-02-29T12:00Z", "2026-13-01T00:00Z", "2026-04-31T00:00Z",
                          "2026-06-21T24:00Z", "2026-06-21T12:60Z", "2026-06-21", "noon", "2026-06-21T12:00+2",
                          "2026-06-21T12:00:Z", "2026-06-21T12:00Zulu"})
    EXPECT_THROW(parseIso8601Utc(bad), std::invalid_argument) << bad;
}

TEST(SolarPosition, DeclinationAtThe2026EquinoxAndSolstice) {
  // USNO: March equinox 2026-03-20 14:46 UTC, June solstice 2026-06-21 08:24 UTC, December
  // solstice 2026-12-21 20:50 UTC; the obliquity of the ecliptic in 2026 is 23.436 deg.
  EXPECT_NEAR(solarPosition(0, 0, unixUtc(2026, 3, 20, 14, 46)).declination_deg, 0.0, 0.02);
  EXPECT_NEAR(solarPosition(0, 0, unixUtc(2026, 6, 21, 8, 24)).declination_deg, 23.436, 0.01);
  EXPECT_NEAR(solarPosition(0, 0, unixUtc(2026, 12, 21, 20, 50)).declination_deg, -23.436, 0.01);
}

TEST(SolarPosition, EquationOfTimeExtremes) {
  // The equation of time bottoms at about -14 min 15 s near 11 February and peaks at about
  // +16 min 25 s near 3 November (Astronomical Almanac).
  double lowest = 1e9, highest = -1e9;
  for (int d = 0; d < 365; ++d) {
    const double eot = solarPosition(0, 0, unixUtc(2026, 1, 1, 12, 0) + d * kDay).equation_of_time_min;
    lowest = std::min(lowest, eot);
    highest = std::max(highest, eot);
  }
  EXPECT_NEAR(lowest, -14.25, 0.15);
  EXPECT_NEAR(highest, 16.42, 0.15);
}

struct Place {
  double latitude_deg, longitude_deg;
};

class SolarDay : public ::testing::TestWithParam<Place> {};

TEST_P(SolarDay, NoonElevationAzimuthAndSunrise) {
  const Place place = GetParam();
  for (const double day : {unixUtc(2026, 3, 20, 0, 0), unixUtc(2026, 6, 21, 0, 0), unixUtc(2026, 12, 21, 0, 0)}) {
    // Culmination: the highest sun within 6 h of 12:00 mean solar time; sunrise: the last rise
    // before it (20 s steps).
    const double mean_noon = day + 12 * 3600.0 - place.longitude_deg * 240.0;
    double best_el = -90, best_t = 0;
    for (double t = mean_noon - 6 * 3600.0; t <= mean_noon + 6 * 3600.0; t += 20.0) {
      const double el = solarPosition(place.latitude_deg, place.longitude_deg, t).elevation_deg;
      if (el > best_el) best_el = el, best_t = t;
    }
    double rise_t = -1;
    for (double t = best_t - 12 * 3600.0; t < best_t; t += 20.0)
      if (solarPosition(place.latitude_deg, place.longitude_deg, t).elevation_deg < 0 &&
          solarPosition(place.latitude_deg, place.longitude_deg, t + 20.0).elevation_deg >= 0)
        rise_t = t + 20.0;
    const SolarPosition noon = solarPosition(place.latitude_deg, place.longitude_deg, best_t);
    // Culmination: 90 - |latitude - declination|, due south where the latitude is north of the
    // declination (north where it is south of it).
    EXPECT_NEAR(best_el, 90.0 - std::abs(place.latitude_deg - noon.declination_deg), 0.01);
    // (Near the zenith the azimuth swings through 180 deg in seconds: not tested there.)
    const double noon_azimuth = place.latitude_deg > noon.declination_deg ? 180.0 : 0.0;
    if (std::abs(place.latitude_deg - noon.declination_deg) > 2.0) {
      EXPECT_LT(std::abs(std::remainder(noon.azimuth_deg - noon_azimuth, 360.0)), 1.0);
    }
    // Local solar noon is at 12:00 - longitude / 15 h - the equation of time.
    const double expected_noon = day + 12 * 3600.0 - place.longitude_deg * 240.0 - noon.equation_of_time_min * 60.0;
    EXPECT_LT(std::abs(std::remainder(best_t - expected_noon, kDay)), 60.0);
    // Geometric sunrise: the azimuth has cos A = sin(declination) / cos(latitude).
    if (std::abs(place.latitude_deg) < 60.0) {
      ASSERT_GT(rise_t, 0);
      const SolarPosition rise = solarPosition(place.latitude_deg, place.longitude_deg, rise_t);
      const double expected = std::acos(std::sin(rise.declination_deg * M_PI / 180) /
                                        std::cos(place.latitude_deg * M_PI / 180)) * 180 / M_PI;
      EXPECT_NEAR(rise.azimuth_deg, expected, 0.3);
      // In east-north-up axes the rising sun is east of the observer and on the horizon.
      const Eigen::Vector3d v = rise.towardsSunEnu();
      EXPECT_NEAR(v.norm(), 1.0, 1e-12);
      EXPECT_GT(v.x(), 0.3);
      EXPECT_NEAR(v.z(), 0.0, 0.003);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Places, SolarDay,
                         ::testing::Values(Place{37.76, -121.95}, Place{-33.9, 18.4}, Place{51.5, -0.1},
                                           Place{0.0, 100.0}, Place{10.0, 179.0}));

TEST(SolarPosition, RefusesImpossiblePlaces) {
  EXPECT_THROW(solarPosition(91, 0, 0), std::invalid_argument);
  EXPECT_THROW(solarPosition(0, -181, 0), std::invalid_argument);
  EXPECT_THROW(solarPosition(NAN, 0, 0), std::invalid_argument);
  EXPECT_THROW(solarPosition(0, 0, INFINITY), std::invalid_argument);
}

}  // namespace
}  // namespace agri_fly
