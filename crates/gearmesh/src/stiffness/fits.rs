//! The polynomial fit forms of Eqs. (6) and (7) in (hf, θf) and their coefficient tables
//! (docs/model.md §4, Tables A.1–A.3, Xie et al. 2018; Sainsot et al. 2004).

/// Coefficients A…I of one row of Tables A.1–A.3.
pub type Row9 = [f64; 9];

/// Eq. (6): X = A θf³ + B/hf³ + C θf² + D/hf² + E θf/hf² + F θf/hf + G θf²/hf + H/hf + I.
pub fn eq6(c: &Row9, hf: f64, theta_f: f64) -> f64 {
    let [a, b, cc, d, e, f, g, h, i] = *c;
    let t = theta_f;
    a * t.powi(3)
        + b / hf.powi(3)
        + cc * t * t
        + d / (hf * hf)
        + e * t / (hf * hf)
        + f * t / hf
        + g * t * t / hf
        + h / hf
        + i
}

/// Eq. (7): X = A/θf³ + B hf³ + C/θf² + D hf² + E hf²/θf + F hf/θf + G hf/θf² + H hf + I.
pub fn eq7(c: &Row9, hf: f64, theta_f: f64) -> f64 {
    let [a, b, cc, d, e, f, g, h, i] = *c;
    let t = theta_f;
    a / t.powi(3)
        + b * hf.powi(3)
        + cc / (t * t)
        + d * hf * hf
        + e * hf * hf / t
        + f * hf / t
        + g * hf / (t * t)
        + h * hf
        + i
}

/// Fitted domain of Table A.1–A.3 (Xie et al. 2018): 2 ≤ hf ≤ 5, 0.04 ≤ θf ≤ 0.08.
pub const XIE_HF: (f64, f64) = (2.0, 5.0);
/// θf range of the Xie et al. fits.
pub const XIE_THETA_F: (f64, f64) = (0.04, 0.08);
/// Fitted domain of Sainsot et al. (2004): 1.4 ≤ hf ≤ 7, 0.01 ≤ θf ≤ 0.12.
pub const SAINSOT_HF: (f64, f64) = (1.4, 7.0);
/// θf range of the Sainsot et al. fit.
pub const SAINSOT_THETA_F: (f64, f64) = (0.01, 0.12);

/// Table A.1, rows L, M, P, Q (fillet-foundation, Xie et al. 2018, plane strain).
pub const TABLE_A1: [Row9; 4] = [
    [
        -3.785e-5, 1.931e-3, 1.293e-3, -2.254e-2, 9.922e-5, -1.306e-2, 2.6e-4, 0.2451, 3.5260,
    ],
    [
        -8.177e-5, 4.312e-3, 2.547e-3, 3.4e-2, -2.184e-3, -4.419e-2, 1.095e-3, 0.6473, 0.5298,
    ],
    [
        -4.415e-5, 1.669e-2, 2.053e-3, -8.121e-3, -2.115e-4, 6.338e-3, -1.318e-4, 0.9658, 0.4352,
    ],
    [
        50.15, 2.190, -4.765, -4.636, 5.705, -7.071, 11.26, 3.4580, -0.1916,
    ],
];

/// Table A.2, rows L1, M1, P1, Q1, R1, S1, T1, U1, V1 (coupling, Eq. 8). The C cells of T1 and U1
/// are −61.51 and 60.86 (docs/model.md §5: their exponent was lost in extraction; FE confirms).
pub const TABLE_A2: [Row9; 9] = [
    [
        -2.42e-5, 1.607e-3, 8.513e-4, -1.614e-2, -4.55e-5, -1.001e-2, 2.076e-4, 0.1931, -0.8056,
    ],
    [
        40.21, -0.3763, -8.284, 0.5267, -5.404, 3.073, -12.77, -0.2074, 0.5662,
    ],
    [
        -3.620e-5, 1.967e-3, 1.074e-3, 1.940e-2, -1.100e-3, -2.254e-2, 5.622e-4, 0.3177, -0.2317,
    ],
    [
        -39.58, 0.3751, 8.117, -0.5241, 5.376, -3.019, 12.47, 0.2050, -0.5785,
    ],
    [
        -3.610e-5, 1.960e-3, 1.070e-3, 1.952e-2, -1.101e-3, -2.252e-2, 5.621e-4, 0.3170, -0.2305,
    ],
    [
        -3.570e-5, 1.099e-2, 1.689e-3, -0.1434, -3.802e-4, 8.386e-3, -1.440e-4, 0.6640, -0.7143,
    ],
    [
        3.597e2, 9.839e-2, -61.51, -0.1819, -2.452, 0.8327, 22.93, 0.1655, 0.1135,
    ],
    [
        -3.564e2, -9.638e-2, 60.86, 0.1778, 2.503, -0.8984, -22.53, -0.1627, -0.1146,
    ],
    [
        -4.210e-5, 1.638e-2, 1.962e-3, -3.132e-3, -2.771e-4, 7.486e-3, -1.463e-4, 0.9336, -0.5324,
    ],
];

/// Table A.3, rows L2 … V2 (coupling, Eq. 9), as printed in the paper with its sign correction of
/// the last row. It is the mirror image of Table A.2 (a test checks it cell by cell).
pub const TABLE_A3: [Row9; 9] = [
    [
        -2.42e-5, 1.607e-3, 8.513e-4, -1.614e-2, -4.55e-5, -1.001e-2, 2.076e-4, 0.1931, -0.8056,
    ],
    [
        -40.21, 0.3763, 8.284, -0.5267, 5.404, -3.073, 12.77, 0.2074, -0.5662,
    ],
    [
        -3.620e-5, 1.967e-3, 1.074e-3, 1.940e-2, -1.100e-3, -2.254e-2, 5.622e-4, 0.3177, -0.2317,
    ],
    [
        39.58, -0.3751, -8.117, 0.5241, -5.376, 3.019, -12.47, -0.2050, 0.5785,
    ],
    [
        -3.610e-5, 1.960e-3, 1.070e-3, 1.952e-2, -1.101e-3, -2.252e-2, 5.621e-4, 0.3170, -0.2305,
    ],
    [
        -3.570e-5, 1.099e-2, 1.689e-3, -0.1434, -3.802e-4, 8.386e-3, -1.440e-4, 0.6640, -0.7143,
    ],
    [
        -3.597e2, -9.839e-2, 61.51, 0.1819, 2.452, -0.8327, -22.93, -0.1655, -0.1135,
    ],
    [
        3.564e2, 9.638e-2, -60.86, -0.1778, -2.503, 0.8984, 22.53, 0.1627, 0.1146,
    ],
    [
        -4.210e-5, 1.638e-2, 1.962e-3, -3.132e-3, -2.771e-4, 7.486e-3, -1.463e-4, 0.9336, -0.5324,
    ],
];

/// Sainsot et al. (2004) rows L*, M*, P*, Q*: X* = A/θf² + B hf² + C hf/θf + D/θf + E hf + F.
pub const SAINSOT: [[f64; 6]; 4] = [
    [-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045],
    [60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086],
    [-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236],
    [
        -6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904,
    ],
];

/// The Sainsot et al. (2004) fit form X* = A/θf² + B hf² + C hf/θf + D/θf + E hf + F.
pub fn sainsot_form(c: &[f64; 6], hf: f64, theta_f: f64) -> f64 {
    let [a, b, cc, d, e, f] = *c;
    a / (theta_f * theta_f) + b * hf * hf + cc * hf / theta_f + d / theta_f + e * hf + f
}

/// True when (hf, θf) lies inside a fitted domain.
pub fn in_domain(hf: f64, theta_f: f64, hf_range: (f64, f64), theta_range: (f64, f64)) -> bool {
    (hf_range.0..=hf_range.1).contains(&hf) && (theta_range.0..=theta_range.1).contains(&theta_f)
}
