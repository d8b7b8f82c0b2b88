//! The sun's position seen from a place on Earth at a local date and time: the PSA algorithm
//! (M. Blanco-Muriel, D. C. Alarcón-Padilla, T. López-Moratalla, M. Lara-Coira, "Computing the
//! solar vector", Solar Energy 70(5), 2001), the one Mitsuba 0.6 and Mitsuba 3 use, with
//! Mitsuba's parallax correction. Accurate to about 0.01° between 1999 and 2015, and within a
//! fraction of a degree for decades either side.

use crate::math::Vec3;

/// Where the observer stands: degrees north and east, and the offset of local clock time from
/// UTC in hours (Mitsuba's defaults are Tokyo's).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Location {
    pub latitude: f64,
    pub longitude: f64,
    pub timezone: f64,
}

/// A local civil date and time (Gregorian calendar).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DateTime {
    pub year: i64,
    pub month: i64,
    pub day: i64,
    pub hour: f64,
    pub minute: f64,
    pub second: f64,
}

impl Default for Location {
    /// Mitsuba's defaults.
    fn default() -> Self {
        Location {
            latitude: 35.6894,
            longitude: 139.6917,
            timezone: 9.0,
        }
    }
}

impl Default for DateTime {
    /// Mitsuba's defaults: 10 July 2010, 15:00.
    fn default() -> Self {
        DateTime {
            year: 2010,
            month: 7,
            day: 10,
            hour: 15.0,
            minute: 0.0,
            second: 0.0,
        }
    }
}

const EARTH_MEAN_RADIUS_KM: f64 = 6371.01;
const ASTRONOMICAL_UNIT_KM: f64 = 149_597_890.0;

/// The sun's zenith angle and azimuth (radians, azimuth clockwise from north).
pub fn sun_zenith_azimuth(t: &DateTime, loc: &Location) -> (f64, f64) {
    use std::f64::consts::TAU;
    let dec_hours = t.hour - loc.timezone + (t.minute + t.second / 60.0) / 60.0;
    // Julian day number by integer arithmetic (truncating division, as in the paper's C code).
    let aux1 = (t.month - 14) / 12;
    let aux2 = (1461 * (t.year + 4800 + aux1)) / 4 + (367 * (t.month - 2 - 12 * aux1)) / 12
        - (3 * ((t.year + 4900 + aux1) / 100)) / 4
        + t.day
        - 32075;
    let julian_date = aux2 as f64 - 0.5 + dec_hours / 24.0;
    let n = julian_date - 2_451_545.0;

    // Ecliptic coordinates.
    let omega = 2.1429 - 0.001_039_459_4 * n;
    let mean_longitude = 4.895_063_0 + 0.017_202_791_698 * n;
    let anomaly = 6.240_060_0 + 0.017_201_969_9 * n;
    let ecliptic_longitude =
        mean_longitude + 0.033_416_07 * anomaly.sin() + 0.000_348_94 * (2.0 * anomaly).sin()
            - 0.000_113_4
            - 0.000_020_3 * omega.sin();
    let obliquity = 0.409_092_8 - 6.2140e-9 * n + 0.000_039_6 * omega.cos();

    // Celestial coordinates.
    let sin_l = ecliptic_longitude.sin();
    let mut right_ascension = (obliquity.cos() * sin_l).atan2(ecliptic_longitude.cos());
    if right_ascension < 0.0 {
        right_ascension += TAU;
    }
    let declination = (obliquity.sin() * sin_l).asin();

    // Local coordinates.
    let gmst = 6.697_424_324_2 + 0.065_709_828_3 * n + dec_hours;
    let lmst = (gmst * 15.0 + loc.longitude).to_radians();
    let lat = loc.latitude.to_radians();
    let hour_angle = lmst - right_ascension;
    let mut zenith = (lat.cos() * hour_angle.cos() * declination.cos()
        + declination.sin() * lat.sin())
    .clamp(-1.0, 1.0)
    .acos();
    let mut azimuth =
        (-hour_angle.sin()).atan2(declination.tan() * lat.cos() - lat.sin() * hour_angle.cos());
    if azimuth < 0.0 {
        azimuth += TAU;
    }
    // Parallax: the observer is on the Earth's surface, not at its centre.
    zenith += EARTH_MEAN_RADIUS_KM / ASTRONOMICAL_UNIT_KM * zenith.sin();
    (zenith, azimuth)
}

/// Direction towards the sun in Mitsuba 3's sky frame: +Z up (zenith), +X south, +Y west
/// (Mitsuba stores the azimuth as φ = azimuth − π in `sph_to_dir(θ, φ)`).
pub fn direction_from_zenith_azimuth(zenith: f64, azimuth: f64) -> Vec3 {
    let phi = azimuth - std::f64::consts::PI;
    Vec3::new(
        (zenith.sin() * phi.cos()) as f32,
        (zenith.sin() * phi.sin()) as f32,
        zenith.cos() as f32,
    )
}

/// [`sun_zenith_azimuth`] as a direction in the sky frame.
pub fn sun_direction(t: &DateTime, loc: &Location) -> Vec3 {
    let (zenith, azimuth) = sun_zenith_azimuth(t, loc);
    direction_from_zenith_azimuth(zenith, azimuth)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn date(year: i64, month: i64, day: i64, hour: f64, minute: f64) -> DateTime {
        DateTime {
            year,
            month,
            day,
            hour,
            minute,
            second: 0.0,
        }
    }

    fn place(latitude: f64, longitude: f64, timezone: f64) -> Location {
        Location {
            latitude,
            longitude,
            timezone,
        }
    }

    fn close(a: Vec3, b: Vec3, tol: f32) {
        assert!((a - b).length() < tol, "{a:?} vs {b:?}");
    }

    /// Mitsuba 3.9.1's own values, printed with
    /// `mi.traverse(mi.load_dict({'type': 'sunsky', ...}))['sun_direction']` (scalar_rgb).
    #[test]
    fn matches_mitsuba_sun_direction() {
        close(
            sun_direction(&DateTime::default(), &Location::default()),
            Vec3::new(0.0513854, 0.691748, 0.720308),
            2e-4,
        );
        let london = place(51.5, -0.12, 0.0);
        let t = date(2020, 3, 20, 12.0, 0.0);
        close(
            sun_direction(&t, &london),
            Vec3::new(0.780706, -0.0340287, 0.623972),
            2e-4,
        );
        let sydney = place(-33.87, 151.21, 10.0);
        let t = date(2021, 12, 21, 9.0, 30.0);
        close(
            sun_direction(&t, &sydney),
            Vec3::new(-0.0846322, -0.536337, 0.83975),
            2e-4,
        );
    }

    /// Geometry, independent of Mitsuba: on the March equinox (declination ≈ 0) the sun at
    /// Greenwich near noon stands at 90° − latitude, due south (the equation of time, −7.5 min
    /// that day, moves it by under 2.5° in azimuth).
    #[test]
    fn equinox_noon_at_greenwich() {
        let loc = place(51.4769, 0.0, 0.0);
        let t = date(2020, 3, 20, 12.0, 7.5);
        let (zenith, azimuth) = sun_zenith_azimuth(&t, &loc);
        let elevation = 90.0 - zenith.to_degrees();
        assert!(
            (elevation - (90.0 - 51.4769)).abs() < 0.3,
            "elevation {elevation}"
        );
        assert!(
            (azimuth.to_degrees() - 180.0).abs() < 1.0,
            "azimuth {}",
            azimuth.to_degrees()
        );
    }
}
