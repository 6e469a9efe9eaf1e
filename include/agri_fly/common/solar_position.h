#pragma once
// Where the sun is, from a place and a time: the NOAA Solar Calculator's low-precision series
// (after Meeus, Astronomical Algorithms, 2nd ed. 1998, ch. 25 and 28), good to about 0.01 deg in
// declination and 0.1 min in the equation of time between 1800 and 2100. Geometric: no
// atmospheric refraction (under 0.6 deg, and only near the horizon). docs/renderer.md, "Light".
#include <Eigen/Core>
#include <string>

namespace agri_fly {

struct SolarPosition {
  double elevation_deg = 0.0;        ///< above the horizon (negative: below it)
  double azimuth_deg = 0.0;          ///< clockwise from true north, in [0, 360)
  double declination_deg = 0.0;      ///< of the sun
  double equation_of_time_min = 0.0; ///< apparent minus mean solar time [min]

  /// Unit vector towards the sun in east-north-up axes (REP 103's world frame: x east, y north).
  Eigen::Vector3d towardsSunEnu() const;
};

/// The sun seen from latitude_deg (north +) and longitude_deg (east +) at utc_unix_s (seconds
/// since 1970-01-01T00:00:00Z, leap seconds ignored). Throws std::invalid_argument for a latitude
/// outside [-90, 90], a longitude outside [-180, 180] or a non-finite value.
SolarPosition solarPosition(double latitude_deg, double longitude_deg, double utc_unix_s);

/// Seconds since 1970-01-01T00:00:00Z of an ISO 8601 date and time: "YYYY-MM-DDTHH:MM[:SS[.s]]"
/// followed by "Z" or an offset "+HH:MM" / "-HH:MM" (local time = UTC + offset). Throws
/// std::invalid_argument naming what is wrong (no zone, a month 13, Feb 30, ...).
double parseIso8601Utc(const std::string& text);

}  // namespace agri_fly
