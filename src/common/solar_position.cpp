#include "agri_fly/common/solar_position.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace agri_fly {

namespace {

constexpr double kDeg = M_PI / 180.0;

double wrap360(double deg) {
  const double w = std::fmod(deg, 360.0);
  return w < 0 ? w + 360.0 : w;
}

bool leapYear(long y) { return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0; }

// Days from 1970-01-01 to the proleptic Gregorian date (the civil-from-days inverse, by eras of
// 400 years, each 146,097 days).
long daysFromCivil(long y, int m, int d) {
  y -= m <= 2;
  const long era = (y >= 0 ? y : y - 399) / 400;
  const long yoe = y - era * 400;
  const long doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const long doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + doe - 719468;
}

}  // namespace

Eigen::Vector3d SolarPosition::towardsSunEnu() const {
  const double el = elevation_deg * kDeg, az = azimuth_deg * kDeg;
  return Eigen::Vector3d(std::cos(el) * std::sin(az), std::cos(el) * std::cos(az), std::sin(el));
}

SolarPosition solarPosition(double latitude_deg, double longitude_deg, double utc_unix_s) {
  if (!std::isfinite(latitude_deg) || latitude_deg < -90.0 || latitude_deg > 90.0)
    throw std::invalid_argument("latitude_deg must be in [-90, 90] (got " + std::to_string(latitude_deg) + ")");
  if (!std::isfinite(longitude_deg) || longitude_deg < -180.0 || longitude_deg > 180.0)
    throw std::invalid_argument("longitude_deg must be in [-180, 180] (got " + std::to_string(longitude_deg) + ")");
  if (!std::isfinite(utc_unix_s)) throw std::invalid_argument("the time must be finite");
  // Julian centuries from J2000.0 (JD 2451545.0 = 2000-01-01T12:00:00).
  const double jd = utc_unix_s / 86400.0 + 2440587.5;
  const double T = (jd - 2451545.0) / 36525.0;
  // The sun's mean longitude and anomaly, the orbit's eccentricity, the equation of the centre.
  const double L0 = wrap360(280.46646 + T * (36000.76983 + 0.0003032 * T));
  const double M = 357.52911 + T * (35999.05029 - 0.0001537 * T);
  const double e = 0.016708634 - T * (0.000042037 + 0.0000001267 * T);
  const double Mr = M * kDeg;
  const double C = std::sin(Mr) * (1.914602 - T * (0.004817 + 0.000014 * T)) + std::sin(2 * Mr) * (0.019993 - 0.000101 * T) +
                   std::sin(3 * Mr) * 0.000289;
  // Apparent longitude (nutation and aberration) and the obliquity of the ecliptic.
  const double omega = (125.04 - 1934.136 * T) * kDeg;
  const double lambda = (L0 + C - 0.00569 - 0.00478 * std::sin(omega)) * kDeg;
  const double eps0 = 23.0 + (26.0 + (21.448 - T * (46.815 + T * (0.00059 - T * 0.001813))) / 60.0) / 60.0;
  const double eps = (eps0 + 0.00256 * std::cos(omega)) * kDeg;
  SolarPosition out;
  const double decl = std::asin(std::sin(eps) * std::sin(lambda));
  out.declination_deg = decl / kDeg;
  const double y = std::tan(eps / 2) * std::tan(eps / 2), L0r = L0 * kDeg;
  out.equation_of_time_min =
      4.0 / kDeg *
      (y * std::sin(2 * L0r) - 2 * e * std::sin(Mr) + 4 * e * y * std::sin(Mr) * std::cos(2 * L0r) -
       0.5 * y * y * std::sin(4 * L0r) - 1.25 * e * e * std::sin(2 * Mr));
  // True solar time at the longitude, then the hour angle (0 at local solar noon, + afternoon).
  const double day_min = std::fmod(std::fmod(utc_unix_s, 86400.0) + 86400.0, 86400.0) / 60.0;
  const double solar_min = day_min + out.equation_of_time_min + 4.0 * longitude_deg;
  const double H = (wrap360(solar_min / 4.0) - 180.0) * kDeg;
  const double phi = latitude_deg * kDeg;
  const double sin_el = std::sin(phi) * std::sin(decl) + std::cos(phi) * std::cos(decl) * std::cos(H);
  out.elevation_deg = std::asin(std::clamp(sin_el, -1.0, 1.0)) / kDeg;
  // Clockwise from north: south (180) at solar noon where the sun culminates to the south.
  out.azimuth_deg =
      wrap360(std::atan2(std::sin(H), std::cos(H) * std::sin(phi) - std::tan(decl) * std::cos(phi)) / kDeg + 180.0);
  return out;
}

double parseIso8601Utc(const std::string& text) {
  auto bad = [&text](const std::string& why) {
    return std::invalid_argument("'" + text + "' is not an ISO 8601 time YYYY-MM-DDTHH:MM[:SS] with Z or +HH:MM: " + why);
  };
  int year = 0, month = 0, day = 0, hour = 0, minute = 0, used = 0;
  if (std::sscanf(text.c_str(), "%4d-%2d-%2d%*[Tt ]%2d:%2d%n", &year, &month, &day, &hour, &minute, &used) != 5 ||
      used < 16)
    throw bad("no date and time");
  std::size_t i = static_cast<std::size_t>(used);
  double second = 0.0;
  if (i < text.size() && text[i] == ':') {
    std::size_t end = i + 1;
    while (end < text.size() && (std::isdigit(static_cast<unsigned char>(text[end])) || text[end] == '.')) ++end;
    const std::string digits = text.substr(i + 1, end - i - 1);
    if (digits.empty() || !std::isdigit(static_cast<unsigned char>(digits[0]))) throw bad("no seconds after ':'");
    second = std::stod(digits);
    i = end;
  }
  static const int kDays[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  if (month < 1 || month > 12) throw bad("month " + std::to_string(month));
  const int month_days = kDays[month - 1] + (month == 2 && leapYear(year));
  if (day < 1 || day > month_days) throw bad("day " + std::to_string(day) + " of month " + std::to_string(month));
  if (hour > 23 || minute > 59 || !(second < 60.0)) throw bad("time of day out of range");
  double offset_s = 0.0;
  if (i < text.size() && (text[i] == 'Z' || text[i] == 'z') && i + 1 == text.size()) {
    offset_s = 0.0;
  } else if (i < text.size() && (text[i] == '+' || text[i] == '-')) {
    int oh = 0, om = 0, n = 0;
    if (std::sscanf(text.c_str() + i + 1, "%2d:%2d%n", &oh, &om, &n) != 2 || n != 5 || i + 6 != text.size() ||
        oh > 14 || om > 59)
      throw bad("offset must be +HH:MM or -HH:MM");
    offset_s = (text[i] == '+' ? 1.0 : -1.0) * (oh * 3600.0 + om * 60.0);
  } else {
    throw bad("no time zone (Z or +HH:MM)");
  }
  return daysFromCivil(year, month, day) * 86400.0 + hour * 3600.0 + minute * 60.0 + second - offset_s;
}

}  // namespace agri_fly
