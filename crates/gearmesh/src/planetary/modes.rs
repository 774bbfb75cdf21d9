//! Free vibration of a planetary set: the rotational–translational lumped model of Lin & Parker
//! (1999), "Analytical characterization of the unique properties of planetary gear free
//! vibration", J. Vib. Acoust. 121:316–321 (docs/model.md §26.5).
//!
//! Degrees of freedom, in Lin & Parker's order: carrier, ring, sun, planets 1 … N, each with
//! x, y and u (for a central member x, y fixed in space and u = θ r, r the base radius, the
//! carrier's radius its centre distance; for a planet the radial ζ_n and tangential η_n of its
//! centre in the carrier frame and u_n = θ_n r_bp). The stiffness matrix is the Hessian of the
//! springs' energy ½ Σ k δ², δ = bᵀq:
//!
//!   δ_sn = −x_s sin ψ_sn + y_s cos ψ_sn − ζ_n sin α_s − η_n cos α_s + u_s + u_n,  ψ_sn = ψ_n − α_s
//!   δ_rn = −x_r sin ψ_rn + y_r cos ψ_rn + ζ_n sin α_r − η_n cos α_r + u_r − u_n,  ψ_rn = ψ_n + α_r
//!   pin:  ζ_n − (x_c cos ψ_n + y_c sin ψ_n),   η_n − (−x_c sin ψ_n + y_c cos ψ_n + u_c)
//!
//! plus each central member's bearing (k on x and y) and torsional support (k_u on u). No
//! gyroscopic or centripetal terms (the carrier's speed is small against the modes). For
//! identical, equally spaced planets Lin & Parker prove every mode is one of: rotational
//! (multiplicity 1, the central members only rotate), translational (multiplicity 2, the central
//! members only translate) or planet (multiplicity N − 3, the central members still).

use std::f64::consts::PI;

use crate::numerics::eigen::symmetric_eigen;

/// The lumped parameters of a set (SI).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LumpedSet {
    /// Planet angles ψ_n (rad).
    pub angles: Vec<f64>,
    /// Working pressure angles of the sun–planet and planet–ring meshes (rad).
    pub alpha_sun: f64,
    /// See `alpha_sun`.
    pub alpha_ring: f64,
    /// Mean mesh stiffnesses k_sp, k_rp (N/m).
    pub k_sun_mesh: f64,
    /// See `k_sun_mesh`.
    pub k_ring_mesh: f64,
    /// Planet bearing (pin) stiffness k_p, radial and tangential (N/m).
    pub k_planet_bearing: f64,
    /// Bearing stiffness (x and y) of carrier, ring, sun (N/m); 0 for a floating sun.
    pub k_bearing: [f64; 3],
    /// Torsional support, as a stiffness on u (N/m), of carrier, ring, sun.
    pub k_torsion: [f64; 3],
    /// Masses of carrier, ring, sun, planet (kg).
    pub mass: [f64; 4],
    /// I/r² of carrier, ring, sun, planet (kg).
    pub inertia_mass: [f64; 4],
}

/// What a support spring holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SupportKind {
    /// A central member's bearing along x.
    X,
    /// A central member's bearing along y.
    Y,
    /// A central member's torsional support (on u).
    Torsion,
    /// A planet pin, radial.
    PinRadial,
    /// A planet pin, tangential.
    PinTangential,
}

/// A support spring of the lumped model: stiffness k on the deflection bᵀq.
#[derive(Debug, Clone, PartialEq)]
pub struct Support {
    /// Stiffness (N/m).
    pub k: f64,
    /// Deflection coefficients (DOF index, value).
    pub b: Vec<(usize, f64)>,
    /// The mass it carries (kg): the member's m, or I/r² for a torsional support.
    pub mass: f64,
    /// Carrier 0, ring 1, sun 2, planet n at 3 + n − 1.
    pub member: usize,
    /// What it holds.
    pub kind: SupportKind,
}

/// The type of a mode (Lin & Parker 1999).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ModeType {
    /// The central members only rotate.
    Rotational,
    /// The central members only translate.
    Translational,
    /// The central members do not move.
    Planet,
}

impl ModeType {
    /// `rotational`, `translational`, `planet`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Rotational => "rotational",
            Self::Translational => "translational",
            Self::Planet => "planet",
        }
    }
}

/// A natural frequency with its multiplicity and type.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Mode {
    /// Natural frequency (Hz).
    pub frequency_hz: f64,
    /// The type, from the kinetic energy shares of the mode's eigenspace.
    #[serde(rename = "type")]
    pub kind: ModeType,
    /// Number of modes at this frequency.
    pub multiplicity: usize,
    /// Share of the kinetic energy in the central members' rotation, and in their translation.
    pub central_rotation_share: f64,
    /// See `central_rotation_share`.
    pub central_translation_share: f64,
}

/// Two frequencies within this relative distance are one (repeated) frequency.
pub const REPEATED: f64 = 1e-6;
/// An eigenvalue ω² below this fraction of the largest is a rigid-body mode (0 Hz).
pub const RIGID: f64 = 1e-12;
/// An energy share below this is no motion (the classification's tolerance).
pub const STILL: f64 = 1e-6;

impl LumpedSet {
    /// Number of degrees of freedom 3(N + 3).
    pub fn dof(&self) -> usize {
        3 * (self.angles.len() + 3)
    }

    /// Adds k b bᵀ for the spring with coefficients `b` (index, value).
    pub(crate) fn spring(k_mat: &mut [f64], n: usize, k: f64, b: &[(usize, f64)]) {
        for &(i, bi) in b {
            for &(j, bj) in b {
                k_mat[i * n + j] += k * bi * bj;
            }
        }
    }

    /// The mesh deflection vectors b (δ = bᵀq, compression positive): the sun–planet meshes of
    /// planets 1 … N, then the planet–ring meshes (the module doc's δ_sn, δ_rn).
    pub fn mesh_vectors(&self) -> Vec<[(usize, f64); 6]> {
        let (r, s) = (3, 6);
        let (a_s, a_r) = (self.alpha_sun, self.alpha_ring);
        let sun = self.angles.iter().enumerate().map(|(i, &psi)| {
            let (p, ps) = (9 + 3 * i, psi - a_s);
            [
                (s, -ps.sin()),
                (s + 1, ps.cos()),
                (s + 2, 1.0),
                (p, -a_s.sin()),
                (p + 1, -a_s.cos()),
                (p + 2, 1.0),
            ]
        });
        let ring = self.angles.iter().enumerate().map(|(i, &psi)| {
            let (p, pr) = (9 + 3 * i, psi + a_r);
            [
                (r, -pr.sin()),
                (r + 1, pr.cos()),
                (r + 2, 1.0),
                (p, a_r.sin()),
                (p + 1, -a_r.cos()),
                (p + 2, -1.0),
            ]
        });
        sun.chain(ring).collect()
    }

    /// The supports: each central member's bearing (x, y) and torsional spring, then each
    /// planet's pin, radial and tangential (the module doc's pin deflections), with the mass
    /// each spring carries (for its damping ratio) and its kind.
    pub fn supports(&self) -> Vec<Support> {
        let mut out = Vec::with_capacity(9 + 2 * self.angles.len());
        for m in 0..3 {
            let o = 3 * m;
            for (d, kind) in [(0, SupportKind::X), (1, SupportKind::Y)] {
                out.push(Support {
                    k: self.k_bearing[m],
                    b: vec![(o + d, 1.0)],
                    mass: self.mass[m],
                    member: m,
                    kind,
                });
            }
            out.push(Support {
                k: self.k_torsion[m],
                b: vec![(o + 2, 1.0)],
                mass: self.inertia_mass[m],
                member: m,
                kind: SupportKind::Torsion,
            });
        }
        let c = 0;
        for (i, &psi) in self.angles.iter().enumerate() {
            let p = 9 + 3 * i;
            out.push(Support {
                k: self.k_planet_bearing,
                b: vec![(p, 1.0), (c, -psi.cos()), (c + 1, -psi.sin())],
                mass: self.mass[3],
                member: 3 + i,
                kind: SupportKind::PinRadial,
            });
            out.push(Support {
                k: self.k_planet_bearing,
                b: vec![
                    (p + 1, 1.0),
                    (c, psi.sin()),
                    (c + 1, -psi.cos()),
                    (c + 2, -1.0),
                ],
                mass: self.mass[3],
                member: 3 + i,
                kind: SupportKind::PinTangential,
            });
        }
        out
    }

    /// The stiffness matrix (row-major, `dof`²): the supports and the mesh springs at k_sp, k_rp.
    pub fn stiffness(&self) -> Vec<f64> {
        let n = self.dof();
        let mut k = vec![0.0; n * n];
        for s in self.supports() {
            Self::spring(&mut k, n, s.k, &s.b);
        }
        let planets = self.angles.len();
        for (i, b) in self.mesh_vectors().iter().enumerate() {
            let km = if i < planets {
                self.k_sun_mesh
            } else {
                self.k_ring_mesh
            };
            Self::spring(&mut k, n, km, b);
        }
        k
    }

    /// The diagonal mass matrix: (m, m, I/r²) per member.
    pub fn mass_diagonal(&self) -> Vec<f64> {
        let mut m = Vec::with_capacity(self.dof());
        for b in 0..3 + self.angles.len() {
            let k = b.min(3);
            m.extend([self.mass[k], self.mass[k], self.inertia_mass[k]]);
        }
        m
    }

    /// Natural frequencies (Hz, ascending) and the mass-normalised eigenvectors' kinetic energy
    /// shares per DOF (columns of a row-major dof² matrix, each column summing to 1).
    pub fn eigen(&self) -> (Vec<f64>, Vec<f64>) {
        let n = self.dof();
        let k = self.stiffness();
        let m = self.mass_diagonal();
        let mut a = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                a[i * n + j] = k[i * n + j] / (m[i] * m[j]).sqrt();
            }
        }
        let (vals, vecs) = symmetric_eigen(&a, n);
        // A rigid-body mode (a member free to turn) comes out as ±rounding: 0 Hz below
        // RIGID of the largest eigenvalue.
        let top = vals.last().copied().unwrap_or(0.0).abs();
        let freqs = vals
            .iter()
            .map(|&v| {
                if v <= RIGID * top {
                    0.0
                } else {
                    v.sqrt() / (2.0 * PI)
                }
            })
            .collect();
        // v = M^{1/2} φ: v_i² is DOF i's share of the mode's kinetic energy.
        let shares = vecs.iter().map(|v| v * v).collect();
        (freqs, shares)
    }

    /// The modes: repeated frequencies grouped (relative distance below [`REPEATED`] of the
    /// highest), each group typed by the energy shares summed over its eigenspace (a sum that
    /// does not depend on the basis the solver picked inside a repeated frequency).
    pub fn modes(&self) -> Vec<Mode> {
        let n = self.dof();
        let (freqs, shares) = self.eigen();
        let top = freqs.last().copied().unwrap_or(0.0).max(f64::MIN_POSITIVE);
        let mut out = Vec::new();
        let mut start = 0;
        while start < n {
            let mut end = start + 1;
            while end < n && freqs[end] - freqs[start] <= REPEATED * top {
                end += 1;
            }
            let share = |rows: &[usize]| -> f64 {
                (start..end)
                    .map(|c| rows.iter().map(|&r| shares[r * n + c]).sum::<f64>())
                    .sum::<f64>()
                    / (end - start) as f64
            };
            let rot = share(&[2, 5, 8]);
            let trans = share(&[0, 1, 3, 4, 6, 7]);
            out.push(Mode {
                frequency_hz: freqs[start..end].iter().sum::<f64>() / (end - start) as f64,
                kind: classify(rot, trans),
                multiplicity: end - start,
                central_rotation_share: rot,
                central_translation_share: trans,
            });
            start = end;
        }
        out
    }
}

/// Planet when the central members hold (almost) no energy, else whichever of their rotation
/// and translation holds more (exactly one of them is zero for equally spaced planets).
fn classify(rotation: f64, translation: f64) -> ModeType {
    if rotation + translation < STILL {
        ModeType::Planet
    } else if translation <= rotation {
        ModeType::Rotational
    } else {
        ModeType::Translational
    }
}
