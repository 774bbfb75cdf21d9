//! The net excitation of a planetary set on its central members (docs/model.md §26.4): the
//! meshes' excitation forces, each delayed by its phase, summed along their lines of action into
//! a torque and two force components on the sun, the ring and the carrier, and their spectrum in
//! orders of the mesh frequency.
//!
//! Each mesh contributes the force its transmission error drives through its mean stiffness,
//! f(τ) = k̄ (δ_LSTE(τ) − mean δ_LSTE) (N, along its line of action), the right-hand side of the
//! set's dynamic model (Lin & Parker 1999). As a Fourier series over one mesh cycle,
//! f(τ) = Σ_l C_l e^{2πilτ} + c.c., a lag γ multiplies C_l by e^{−2πilγ}, so the phased sums
//! are exact for any phases. With the mesh deflections of Lin & Parker (1999, Eq. (1)), a mesh
//! force f acts on the sun along −(−sin ψ_sn, cos ψ_sn) and as a torque −f r_bs, on the ring
//! along −(−sin ψ_rn, cos ψ_rn) and −f r_br, and reaches the carrier through planet n's pin
//! (the planet rigid in translation): f_s (sin α_s, cos α_s) + f_r (−sin α_r, cos α_r) in the
//! planet's radial/tangential frame, the tangential part times r_c its torque.
//!
//! The phasing rules that follow (Kahraman 1994, "Planetary gear train dynamics", J. Mech. Des.
//! 116:713–720; Parker 2000, J. Sound Vib. 236:561–573; Parker & Lin 2004): for N equally spaced
//! planets, harmonic l reaches a central member's rotation only if l z_s/N is an integer and
//! its translation only if l z_s ± 1 ≡ 0 (mod N) (tested in `tests/planetary.rs`).

use std::f64::consts::PI;

/// A complex number (re, im): a Fourier coefficient.
pub type Coefficient = [f64; 2];

/// The central members of a set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Member {
    /// The sun.
    Sun,
    /// The ring.
    Ring,
    /// The carrier.
    Carrier,
}

impl Member {
    /// The name in tables: `sun`, `ring`, `carrier`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Sun => "sun",
            Self::Ring => "ring",
            Self::Carrier => "carrier",
        }
    }
}

/// The direction of a net excitation: the torque about the member's axis or a force component.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Direction {
    /// Torque (N·m).
    Torque,
    /// Force along x (N): x toward planet 1.
    X,
    /// Force along y (N).
    Y,
}

impl Direction {
    /// The name in tables: `torque`, `x`, `y`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Torque => "torque",
            Self::X => "x",
            Self::Y => "y",
        }
    }

    /// The unit of its amplitude.
    pub fn unit(self) -> &'static str {
        match self {
            Self::Torque => "N·m",
            Self::X | Self::Y => "N",
        }
    }
}

/// One line of the net excitation spectrum.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct NetHarmonic {
    /// The member.
    pub member: Member,
    /// The direction.
    pub direction: Direction,
    /// The order l of the mesh frequency (1, 2, …).
    pub mesh_order: usize,
    /// The amplitude 2|Σ C_l …| of the harmonic (N·m for torque, N for forces).
    pub amplitude: f64,
}

/// The geometry the sums need.
#[derive(Debug, Clone, PartialEq)]
pub struct SetGeometry {
    /// Planet angles ψ_n (rad).
    pub angles: Vec<f64>,
    /// Working pressure angles α_s, α_r (rad).
    pub alpha_sun: f64,
    /// See `alpha_sun`.
    pub alpha_ring: f64,
    /// Base radii of the sun and the ring and the carrier radius (centre distance) (m).
    pub sun_base_radius: f64,
    /// See `sun_base_radius`.
    pub ring_base_radius: f64,
    /// See `sun_base_radius`.
    pub carrier_radius: f64,
}

/// The complex Fourier coefficients C_1 … C_L of one period of `samples` (equally spaced,
/// the period's end excluded): C_l = (1/n) Σ_j f_j e^{−2πilj/n}; L is clipped below n/2.
pub fn coefficients(samples: &[f64], orders: usize) -> Vec<Coefficient> {
    let n = samples.len();
    let top = orders.min(n.saturating_sub(1) / 2);
    (1..=top)
        .map(|l| {
            let (mut re, mut im) = (0.0, 0.0);
            for (j, f) in samples.iter().enumerate() {
                let a = -2.0 * PI * (l * j % n) as f64 / n as f64;
                re += f * a.cos();
                im += f * a.sin();
            }
            [re / n as f64, im / n as f64]
        })
        .collect()
}

fn delayed(c: Coefficient, order: usize, lag: f64, weight: f64) -> Coefficient {
    let a = -2.0 * PI * order as f64 * lag;
    let (s, co) = a.sin_cos();
    [
        weight * (c[0] * co - c[1] * s),
        weight * (c[0] * s + c[1] * co),
    ]
}

/// Per planet n: the sun-mesh and ring-mesh coefficients and their lags (mesh cycles).
#[derive(Debug, Clone, PartialEq)]
pub struct PhasedMeshes<'a> {
    /// C_l of each planet's sun–planet excitation force.
    pub sun: &'a [Vec<Coefficient>],
    /// C_l of each planet's planet–ring excitation force.
    pub ring: &'a [Vec<Coefficient>],
    /// γ_sn.
    pub sun_lag: &'a [f64],
    /// γ_rs + γ_rn.
    pub ring_lag: &'a [f64],
}

/// The weights of one planet's two mesh forces in each member direction (sun mesh, ring mesh).
fn weights(g: &SetGeometry, n: usize) -> [(Member, Direction, f64, f64); 9] {
    let psi = g.angles[n];
    let (ps, pr) = (psi - g.alpha_sun, psi + g.alpha_ring);
    // Carrier: radial and tangential pin force of each mesh, rotated to x, y.
    let (ar, at) = (psi.cos(), psi.sin());
    let (s_rad, s_tan) = (g.alpha_sun.sin(), g.alpha_sun.cos());
    let (r_rad, r_tan) = (-g.alpha_ring.sin(), g.alpha_ring.cos());
    use Direction::{Torque, X, Y};
    use Member::{Carrier, Ring, Sun};
    [
        (Sun, Torque, -g.sun_base_radius, 0.0),
        (Sun, X, ps.sin(), 0.0),
        (Sun, Y, -ps.cos(), 0.0),
        (Ring, Torque, 0.0, -g.ring_base_radius),
        (Ring, X, 0.0, pr.sin()),
        (Ring, Y, 0.0, -pr.cos()),
        (
            Carrier,
            Torque,
            g.carrier_radius * s_tan,
            g.carrier_radius * r_tan,
        ),
        (Carrier, X, s_rad * ar - s_tan * at, r_rad * ar - r_tan * at),
        (Carrier, Y, s_rad * at + s_tan * ar, r_rad * at + r_tan * ar),
    ]
}

/// The net excitation spectrum: for each member and direction, orders 1 … L (L the shortest
/// coefficient list), amplitude 2|Σ_n (w_s,n C_l,sn e^{−2πilγ_sn} + w_r,n C_l,rn e^{−2πilγ_rn})|.
pub fn net_excitation(g: &SetGeometry, meshes: &PhasedMeshes<'_>) -> Vec<NetHarmonic> {
    let planets = g.angles.len();
    let orders = meshes
        .sun
        .iter()
        .chain(meshes.ring)
        .map(Vec::len)
        .min()
        .unwrap_or(0);
    let mut sums: Vec<Vec<Coefficient>> = vec![vec![[0.0; 2]; orders]; 9];
    let mut labels = [(Member::Sun, Direction::Torque); 9];
    for n in 0..planets {
        for (k, (m, d, ws, wr)) in weights(g, n).into_iter().enumerate() {
            labels[k] = (m, d);
            for l in 0..orders {
                let a = delayed(meshes.sun[n][l], l + 1, meshes.sun_lag[n], ws);
                let b = delayed(meshes.ring[n][l], l + 1, meshes.ring_lag[n], wr);
                sums[k][l][0] += a[0] + b[0];
                sums[k][l][1] += a[1] + b[1];
            }
        }
    }
    let mut out = Vec::with_capacity(9 * orders);
    for (k, (member, direction)) in labels.into_iter().enumerate() {
        for (l, c) in sums[k].iter().enumerate() {
            out.push(NetHarmonic {
                member,
                direction,
                mesh_order: l + 1,
                amplitude: 2.0 * c[0].hypot(c[1]),
            });
        }
    }
    out
}
