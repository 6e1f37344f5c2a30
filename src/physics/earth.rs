//! Earth models for round-Earth flight: the WGS-84 ellipsoid rotating at ω_E with J2
//! gravitation, and a sphere with 1/r² gravitation (rotating or not). Geodesy (geodetic ↔
//! ECEF), gravitation, the local NED frame, and the translational equations of motion
//! relative to the rotating Earth. The flat, non-rotating Earth of `physics::eom` is not
//! modelled here: it has its own state (NED position) and stays exactly as it was.
//!
//! Frames (`docs/conventions.md`): ECEF (Earth-centred, Earth-fixed) has z along the
//! rotation axis (north), x through the equator at the prime meridian, y completing the
//! right-handed set; it coincides with the inertial frame (ECI) at t = 0. The local NED
//! frame at geodetic latitude φ and longitude λ has "down" along the ellipsoid normal.
//!
//! Constants: WGS-84 (NIMA TR8350.2, 3rd ed., 2000, Tables 3.1 and 3.2) with the J2 used by
//! the NASA NESC check-cases (NASA/TM-2015-218675; it reproduces their local gravitation to
//! 3e-11 relative, see the tests); the sphere of NESC cases 4 and 5 has the WGS-84 authalic radius.
//! Equations: `docs/theory.md` §3 and §20.

use nalgebra::{Matrix3, Vector3, Vector4};

/// WGS-84 semi-major axis a, m (NIMA TR8350.2 Table 3.1).
pub const WGS84_A_M: f64 = 6_378_137.0;
/// WGS-84 flattening f = 1/298.257223563 (Table 3.1).
pub const WGS84_F: f64 = 1.0 / 298.257_223_563;
/// WGS-84 gravitational parameter GM (with the atmosphere), m³/s² (Table 3.1).
pub const WGS84_GM_M3_S2: f64 = 3.986_004_418e14;
/// WGS-84 nominal rotation rate ω_E, rad/s (Table 3.1).
pub const WGS84_OMEGA_RAD_S: f64 = 7.292_115e-5;
/// Second zonal harmonic J2 as the NESC check-cases and JSBSim use it (the WGS-84 EGM96
/// value −√5·C̄20 = 1.08262998905e-3 differs by 1.6e-10 and changes g by 4e-12 relative).
pub const NESC_J2: f64 = 1.082_629_82e-3;
/// Radius of the WGS-84 authalic sphere (the sphere of equal area), m (TR8350.2 Table 3.5);
/// the sphere of NESC cases 4 and 5.
pub const AUTHALIC_RADIUS_M: f64 = 6_371_007.180_9;

/// Geodetic coordinates on an [`Earth`]: latitude φ (geodetic: the angle of the ellipsoid
/// normal to the equator), longitude λ (east of the prime meridian), height h above the
/// ellipsoid along the normal. On the WGS-84 ellipsoid h is the "altitude MSL" of the NESC
/// check-cases (no geoid undulation is modelled).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Geodetic {
    pub latitude_rad: f64,
    pub longitude_rad: f64,
    pub altitude_m: f64,
}

/// A rotating ellipsoid (or sphere) with zonal gravitation. Build one with
/// [`Earth::WGS84`], [`Earth::SPHERE`], [`Earth::SPHERE_FIXED`] or the fields.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Earth {
    /// Equatorial radius a, m.
    pub equatorial_radius_m: f64,
    /// Flattening f = (a − b)/a; 0 for a sphere.
    pub flattening: f64,
    /// Gravitational parameter GM, m³/s².
    pub gm_m3_s2: f64,
    /// Second zonal harmonic J2 (0: point-mass gravitation GM/r²).
    pub j2: f64,
    /// Rotation rate about ECEF z, rad/s (0: a non-rotating Earth, ECEF = ECI).
    pub rotation_rad_s: f64,
}

impl Earth {
    /// WGS-84, rotating, J2 gravitation (NESC cases 1–3, 6–13).
    pub const WGS84: Earth = Earth {
        equatorial_radius_m: WGS84_A_M,
        flattening: WGS84_F,
        gm_m3_s2: WGS84_GM_M3_S2,
        j2: NESC_J2,
        rotation_rad_s: WGS84_OMEGA_RAD_S,
    };
    /// Sphere of the authalic radius, rotating at ω_E, gravitation GM/r² (NESC case 5).
    pub const SPHERE: Earth = Earth {
        equatorial_radius_m: AUTHALIC_RADIUS_M,
        flattening: 0.0,
        gm_m3_s2: WGS84_GM_M3_S2,
        j2: 0.0,
        rotation_rad_s: WGS84_OMEGA_RAD_S,
    };
    /// The same sphere, not rotating (NESC case 4).
    pub const SPHERE_FIXED: Earth = Earth {
        rotation_rad_s: 0.0,
        ..Earth::SPHERE
    };

    /// Check the constants: positive radius and GM, 0 ≤ f < 1, finite J2 and ω.
    pub fn validate(&self) -> Result<(), String> {
        let ok = self.equatorial_radius_m.is_finite()
            && self.equatorial_radius_m > 0.0
            && self.gm_m3_s2.is_finite()
            && self.gm_m3_s2 > 0.0
            && (0.0..1.0).contains(&self.flattening)
            && self.j2.is_finite()
            && self.rotation_rad_s.is_finite();
        if ok {
            Ok(())
        } else {
            Err(format!(
                "invalid Earth constants {self:?}: need a > 0, GM > 0, 0 ≤ f < 1, finite J2 and ω"
            ))
        }
    }

    /// Polar radius b = a(1 − f), m.
    pub fn polar_radius_m(&self) -> f64 {
        self.equatorial_radius_m * (1.0 - self.flattening)
    }

    /// First eccentricity squared e² = f(2 − f).
    pub fn eccentricity_squared(&self) -> f64 {
        self.flattening * (2.0 - self.flattening)
    }

    /// Earth rotation vector in ECEF axes, rad/s: (0, 0, ω_E).
    pub fn omega_ecef_rad_s(&self) -> Vector3<f64> {
        Vector3::new(0.0, 0.0, self.rotation_rad_s)
    }

    /// ECEF position of geodetic coordinates (NIMA TR8350.2 eq. 4-14):
    /// x = (N + h) cos φ cos λ, y = (N + h) cos φ sin λ, z = (N(1 − e²) + h) sin φ,
    /// with the prime-vertical radius N = a/√(1 − e² sin²φ).
    pub fn ecef_from_geodetic(&self, g: &Geodetic) -> Vector3<f64> {
        let e2 = self.eccentricity_squared();
        let (sp, cp) = g.latitude_rad.sin_cos();
        let (sl, cl) = g.longitude_rad.sin_cos();
        let n = self.equatorial_radius_m / (1.0 - e2 * sp * sp).sqrt();
        Vector3::new(
            (n + g.altitude_m) * cp * cl,
            (n + g.altitude_m) * cp * sl,
            (n * (1.0 - e2) + g.altitude_m) * sp,
        )
    }

    /// Geodetic coordinates of an ECEF position. A sphere: φ = atan2(z, p), h = |r| − a.
    /// An ellipsoid: Heikkinen's closed form (M. Heikkinen, "Geschlossene Formeln zur
    /// Berechnung räumlicher geodätischer Koordinaten aus rechtwinkligen Koordinaten",
    /// Z. Vermessungswesen 107, 1982; as given by J. Zhu, "Conversion of Earth-centered
    /// Earth-fixed coordinates to geodetic coordinates", IEEE Trans. AES 30(3), 1994), exact
    /// to rounding for any point farther than ~43 km from the centre; then one fixed-point
    /// step φ ← atan2(z + e²N sin φ, p), which removes the closed form's cancellation error
    /// (the round trip is within 1e-9 m and 1e-15 rad; unit test).
    pub fn geodetic_from_ecef(&self, r: &Vector3<f64>) -> Geodetic {
        let (x, y, z) = (r.x, r.y, r.z);
        let p = x.hypot(y);
        let lon = if p > 0.0 { y.atan2(x) } else { 0.0 };
        let a = self.equatorial_radius_m;
        if self.flattening == 0.0 {
            return Geodetic {
                latitude_rad: z.atan2(p),
                longitude_rad: lon,
                altitude_m: r.norm() - a,
            };
        }
        let b = self.polar_radius_m();
        let e2 = self.eccentricity_squared();
        let ep2 = (a * a - b * b) / (b * b);
        let z2 = z * z;
        let f = 54.0 * b * b * z2;
        let g = p * p + (1.0 - e2) * z2 - e2 * (a * a - b * b);
        let c = e2 * e2 * f * p * p / (g * g * g);
        let s = (1.0 + c + (c * c + 2.0 * c).sqrt()).cbrt();
        let k = s + 1.0 + 1.0 / s;
        let pp = f / (3.0 * k * k * g * g);
        let q = (1.0 + 2.0 * e2 * e2 * pp).sqrt();
        let r0 = -pp * e2 * p / (1.0 + q)
            + (0.5 * a * a * (1.0 + 1.0 / q)
                - pp * (1.0 - e2) * z2 / (q * (1.0 + q))
                - 0.5 * pp * p * p)
                .max(0.0)
                .sqrt();
        let dp = p - e2 * r0;
        let v = (dp * dp + (1.0 - e2) * z2).sqrt();
        let z0 = b * b * z / (a * v);
        let lat0 = (z + ep2 * z0).atan2(p);
        // One fixed-point step on the exact relation tan φ = (z + e² N sin φ)/p.
        let s0 = lat0.sin();
        let n0 = a / (1.0 - e2 * s0 * s0).sqrt();
        let lat = (z + e2 * n0 * s0).atan2(p);
        let (sp, cp) = lat.sin_cos();
        let n = a / (1.0 - e2 * sp * sp).sqrt();
        // h from the better-conditioned of the two projections.
        let h = if cp.abs() > 0.5 {
            p / cp - n
        } else {
            z / sp - n * (1.0 - e2)
        };
        Geodetic {
            latitude_rad: lat,
            longitude_rad: lon,
            altitude_m: h,
        }
    }

    /// Gravitational acceleration (mass attraction only, no centrifugal term) in ECEF axes,
    /// m/s², of the point mass plus the J2 zonal term (Vallado, *Fundamentals of
    /// Astrodynamics and Applications*, 4th ed., 2013, §8.7; Stevens, Lewis & Johnson 3rd ed.,
    /// ch. 1, "gravitation"): with r = |r| and k = 3/2 J2 (a/r)²,
    /// g_x,y = −GM x,y/r³ · (1 + k(1 − 5z²/r²)),  g_z = −GM z/r³ · (1 + k(3 − 5z²/r²)).
    /// This is the "localGravity" of the NESC check-cases (its magnitude).
    pub fn gravitation_ecef_m_s2(&self, r: &Vector3<f64>) -> Vector3<f64> {
        let r2 = r.norm_squared();
        let rn = r2.sqrt();
        let mu_r3 = self.gm_m3_s2 / (r2 * rn);
        if self.j2 == 0.0 {
            return -mu_r3 * r;
        }
        let a = self.equatorial_radius_m;
        let k = 1.5 * self.j2 * a * a / r2;
        let s = 5.0 * r.z * r.z / r2;
        Vector3::new(
            -mu_r3 * r.x * (1.0 + k * (1.0 - s)),
            -mu_r3 * r.y * (1.0 + k * (1.0 - s)),
            -mu_r3 * r.z * (1.0 + k * (3.0 - s)),
        )
    }

    /// Gravity (gravitation plus the centrifugal acceleration −ω × (ω × r)) in ECEF axes,
    /// m/s²: what a plumb line at rest on the Earth shows.
    pub fn gravity_ecef_m_s2(&self, r: &Vector3<f64>) -> Vector3<f64> {
        let w = self.omega_ecef_rad_s();
        self.gravitation_ecef_m_s2(r) - w.cross(&w.cross(r))
    }

    /// Acceleration relative to the Earth, in ECEF axes, of a body at ECEF position r with
    /// Earth-relative velocity v under the specific force f (non-gravitational force per
    /// unit mass, ECEF axes): Newton's law in the rotating frame (the Coriolis theorem;
    /// Stevens, Lewis & Johnson 3rd ed., ch. 1, the ECEF equations of motion; Zipfel,
    /// *Modeling and Simulation of Aerospace Vehicle Dynamics*, 2nd ed., AIAA, 2007, §10.1):
    /// a = f + g(r) − 2 ω_E × v − ω_E × (ω_E × r).
    /// This is the translational equation of every round-Earth flight (aircraft 6-DOF,
    /// rocket point mass).
    pub fn acceleration_ecef_m_s2(
        &self,
        r: &Vector3<f64>,
        v: &Vector3<f64>,
        specific_force_ecef_m_s2: &Vector3<f64>,
    ) -> Vector3<f64> {
        let w = self.omega_ecef_rad_s();
        specific_force_ecef_m_s2 + self.gravitation_ecef_m_s2(r)
            - 2.0 * w.cross(v)
            - w.cross(&w.cross(r))
    }
}

/// Direction-cosine matrix from ECEF to the local NED frame at geodetic latitude φ and
/// longitude λ, v_ned = C v_ecef (Farrell, *Aided Navigation: GPS with High Rate Sensors*,
/// McGraw-Hill, 2008, ch. 2; Stevens, Lewis & Johnson 3rd ed., ch. 1):
///
/// ```text
/// [ −sφ cλ  −sφ sλ   cφ ]
/// [ −sλ      cλ      0  ]
/// [ −cφ cλ  −cφ sλ  −sφ ]
/// ```
pub fn c_ned_from_ecef(latitude_rad: f64, longitude_rad: f64) -> Matrix3<f64> {
    let (sp, cp) = latitude_rad.sin_cos();
    let (sl, cl) = longitude_rad.sin_cos();
    #[rustfmt::skip]
    let c = Matrix3::new(
        -sp * cl, -sp * sl,  cp,
        -sl,       cl,       0.0,
        -cp * cl, -cp * sl, -sp,
    );
    c
}

/// The attitude quaternion of the NED frame relative to ECEF, v_ecef = q ⊗ v_ned ⊗ q*
/// (the convention of `physics::rigid_body`): the NED axes are the ECEF axes turned by λ
/// about z, then by −(φ + π/2) about the new y, so q = q_z(λ) ⊗ q_y(−φ − π/2).
/// `dcm_body_from_ned(q)` of it is [`c_ned_from_ecef`] (unit test).
pub fn quat_ecef_from_ned(latitude_rad: f64, longitude_rad: f64) -> Vector4<f64> {
    crate::physics::rigid_body::quat_from_euler321(
        0.0,
        -latitude_rad - std::f64::consts::FRAC_PI_2,
        longitude_rad,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::rigid_body::dcm_body_from_ned;
    use crate::units::FT_M;
    use approx::assert_relative_eq;

    fn geo(lat_deg: f64, lon_deg: f64, h: f64) -> Geodetic {
        Geodetic {
            latitude_rad: lat_deg.to_radians(),
            longitude_rad: lon_deg.to_radians(),
            altitude_m: h,
        }
    }

    #[test]
    fn geodetic_round_trip_everywhere() {
        let e = Earth::WGS84;
        for lat in [
            -90.0, -89.999, -60.0, -45.0, -10.0, 0.0, 1e-9, 23.4, 45.0, 70.0, 89.9, 90.0,
        ] {
            for lon in [-180.0, -100.0, 0.0, 37.0, 179.0] {
                for h in [-400.0, 0.0, 9144.0, 30_000.0, 400_000.0] {
                    let g = geo(lat, lon, h);
                    let r = e.ecef_from_geodetic(&g);
                    let back = e.geodetic_from_ecef(&r);
                    assert!(
                        (back.latitude_rad - g.latitude_rad).abs() < 2e-15,
                        "lat {lat} lon {lon} h {h}: {back:?}"
                    );
                    assert!(
                        (back.altitude_m - h).abs() < 1e-8,
                        "{lat} {lon} {h}: {back:?}"
                    );
                    if lat.abs() < 90.0 {
                        let dl = (back.longitude_rad - g.longitude_rad)
                            .rem_euclid(std::f64::consts::TAU);
                        assert!(dl.min(std::f64::consts::TAU - dl) < 1e-14);
                    }
                    // and again from the reconstructed geodetic point
                    let r2 = e.ecef_from_geodetic(&back);
                    assert!((r2 - r).norm() < 1e-8);
                }
            }
        }
    }

    #[test]
    fn sphere_geodesy_is_geocentric() {
        let e = Earth::SPHERE;
        let r = Vector3::new(3.0e6, 4.0e6, 5.0e6);
        let g = e.geodetic_from_ecef(&r);
        assert_relative_eq!(g.altitude_m, r.norm() - AUTHALIC_RADIUS_M, epsilon = 1e-8);
        assert_relative_eq!(
            g.latitude_rad,
            (5.0e6f64 / 5.0e6f64).atan(),
            epsilon = 1e-15
        );
        assert_relative_eq!(e.ecef_from_geodetic(&g), r, epsilon = 1e-8);
    }

    /// The NESC check-cases' local gravitation at t = 0 (NASA/TM-2015-218675, files
    /// Atmos_01_sim_03/04/06: 30,000 ft above the equator, 32.1065359518 ft/s²; Atmos_09:
    /// 0 ft, 32.1988102141 ft/s²; Atmos_04/05 (sphere): 32.1263120705 ft/s²). These fix
    /// GM, J2 and the radii: a J2 off by 1e-8 or GM by 1e-9 would miss the printed digits.
    #[test]
    fn nesc_local_gravitation() {
        let cases = [
            (Earth::WGS84, 30_000.0, 32.106_535_951_8),
            (Earth::WGS84, 0.0, 32.198_810_214_1),
            (Earth::SPHERE_FIXED, 30_000.0, 32.126_312_070_5),
        ];
        for (e, h_ft, g_ft_s2) in cases {
            let r = e.ecef_from_geodetic(&geo(0.0, 0.0, h_ft * FT_M));
            let g = e.gravitation_ecef_m_s2(&r).norm() / FT_M;
            assert!((g - g_ft_s2).abs() < 1e-9, "{h_ft} ft: {g} vs {g_ft_s2}");
        }
        // Case 1's initial ECEF x: a + 30,000 ft = 2.09556463255e7 ft (Atmos_01_sim_04).
        let r = Earth::WGS84.ecef_from_geodetic(&geo(0.0, 0.0, 30_000.0 * FT_M));
        assert!((r.x / FT_M - 2.095_564_632_55e7).abs() < 0.01);
        // Case 4's: authalic radius + 30,000 ft = 2.09322545305e7 ft (Atmos_04_sim_04).
        let r = Earth::SPHERE_FIXED.ecef_from_geodetic(&geo(0.0, 0.0, 30_000.0 * FT_M));
        assert!((r.x / FT_M - 2.093_225_453_05e7).abs() < 0.01);
    }

    #[test]
    fn j2_gravitation_is_the_gradient_of_its_potential() {
        // U = −GM/r (1 − J2 (a/r)² P2(z/r)), P2(s) = (3s² − 1)/2; g = −∇U (central differences).
        let e = Earth::WGS84;
        let pot = |r: &Vector3<f64>| {
            let rn = r.norm();
            let s = r.z / rn;
            let a = e.equatorial_radius_m;
            -e.gm_m3_s2 / rn * (1.0 - e.j2 * (a / rn).powi(2) * 0.5 * (3.0 * s * s - 1.0))
        };
        let r = Vector3::new(4.1e6, -2.2e6, 4.4e6);
        let h = 1.0;
        let mut grad = Vector3::zeros();
        for k in 0..3 {
            let mut dp = r;
            let mut dm = r;
            dp[k] += h;
            dm[k] -= h;
            grad[k] = (pot(&dp) - pot(&dm)) / (2.0 * h);
        }
        assert_relative_eq!(e.gravitation_ecef_m_s2(&r), -grad, max_relative = 1e-7);
    }

    #[test]
    fn gravity_at_the_pole_and_equator_matches_somigliana() {
        // Normal gravity on the ellipsoid (TR8350.2 eq. 4-1): γ_e = 9.7803253359,
        // γ_p = 9.8321849378 m/s². The J2-only field reproduces them to ~1e-5 relative (the
        // higher zonal terms of the normal field are missing), and is normal to the
        // ellipsoid to the same order.
        let e = Earth::WGS84;
        for (lat, gamma) in [(0.0, 9.780_325_335_9), (90.0, 9.832_184_937_8)] {
            let r = e.ecef_from_geodetic(&geo(lat, 0.0, 0.0));
            let g = e.gravity_ecef_m_s2(&r);
            assert!(
                (g.norm() - gamma).abs() / gamma < 2e-5,
                "{lat}: {}",
                g.norm()
            );
        }
        let g45 = geo(45.0, 30.0, 0.0);
        let g = e.gravity_ecef_m_s2(&e.ecef_from_geodetic(&g45));
        let down = c_ned_from_ecef(g45.latitude_rad, g45.longitude_rad).transpose()
            * Vector3::new(0.0, 0.0, 1.0);
        let angle = (g.normalize().dot(&down)).clamp(-1.0, 1.0).acos();
        assert!(angle < 1e-5, "plumb line off the normal by {angle} rad");
    }

    #[test]
    fn ned_frame_quaternion_and_dcm_agree() {
        for (lat, lon) in [(0.0, 0.0), (37.6, -122.4), (-80.0, 170.0), (90.0, 0.0)] {
            let (la, lo) = (f64::to_radians(lat), f64::to_radians(lon));
            let c = c_ned_from_ecef(la, lo);
            assert_relative_eq!(
                dcm_body_from_ned(&quat_ecef_from_ned(la, lo)),
                c,
                epsilon = 1e-15
            );
            assert_relative_eq!(c * c.transpose(), Matrix3::identity(), epsilon = 1e-15);
            // Down is the ellipsoid normal: −(cφcλ, cφsλ, sφ) in ECEF.
            let down = c.transpose() * Vector3::z();
            let n = Vector3::new(la.cos() * lo.cos(), la.cos() * lo.sin(), la.sin());
            assert_relative_eq!(down, -n, epsilon = 1e-15);
        }
        // At (0, 0): north = +z, east = +y, down = −x.
        let c = c_ned_from_ecef(0.0, 0.0);
        assert_relative_eq!(c * Vector3::z(), Vector3::x(), epsilon = 1e-15);
        assert_relative_eq!(c * Vector3::y(), Vector3::y(), epsilon = 1e-15);
        assert_relative_eq!(c * Vector3::x(), -Vector3::z(), epsilon = 1e-15);
    }

    #[test]
    fn relative_acceleration_terms() {
        // At rest on the equator of a sphere: a = gravitation + ω²r outward (centrifugal).
        let e = Earth::SPHERE;
        let r = Vector3::new(e.equatorial_radius_m, 0.0, 0.0);
        let a = e.acceleration_ecef_m_s2(&r, &Vector3::zeros(), &Vector3::zeros());
        let g0 = e.gm_m3_s2 / (r.x * r.x);
        assert_relative_eq!(
            a.x,
            -g0 + WGS84_OMEGA_RAD_S.powi(2) * r.x,
            max_relative = 1e-15
        );
        // Moving east at 100 m/s: Coriolis −2ω × v = 2ω·100 outward (x) at the equator.
        let v = Vector3::new(0.0, 100.0, 0.0);
        let a2 = e.acceleration_ecef_m_s2(&r, &v, &Vector3::zeros());
        assert_relative_eq!(
            a2.x - a.x,
            2.0 * WGS84_OMEGA_RAD_S * 100.0,
            max_relative = 1e-12
        );
        assert!(Earth::WGS84.validate().is_ok());
        assert!(Earth {
            flattening: 1.0,
            ..Earth::WGS84
        }
        .validate()
        .is_err());
    }
}
