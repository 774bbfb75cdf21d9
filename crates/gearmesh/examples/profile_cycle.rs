//! A fixed workload for profilers (callgrind): prepare once, solve the issue-5 case 50 times.
use gearmesh::deviations::PreparedDeviations;
use gearmesh::mesh_cycle::for_each_position;
use gearmesh::spec::{HarmonicSpec, ProfileErrorSpec, TipReliefSpec};
use gearmesh::{Analysis, InputSpec};

fn main() {
    let mut s = InputSpec::paper_table1();
    let r = TipReliefSpec {
        amplitude_um: 12.0,
        length_mm: 0.3,
        ..Default::default()
    };
    s.pinion.tip_relief = Some(r.clone());
    s.gear.tip_relief = Some(r);
    s.profile_error = Some(ProfileErrorSpec {
        harmonics: [(2, 3.0, 0.25), (4, 2.0, 0.5), (8, 1.5, 1.0)]
            .map(|(order, a, p)| HarmonicSpec {
                order,
                amplitude_um: a,
                phase_rad: p * std::f64::consts::PI,
            })
            .to_vec(),
    });
    s.sweep.positions_per_cycle = 1000;
    let a = Analysis::try_from(&s).unwrap();
    let reps: usize = std::env::args()
        .nth(1)
        .and_then(|v| v.parse().ok())
        .unwrap_or(50);
    let t = std::time::Instant::now();
    let p = a.prepare();
    let tp = t.elapsed();
    println!(
        "degrees pinion {:?} gear {:?}",
        p.interpolant_degrees(gearmesh::geometry::Side::Pinion),
        p.interpolant_degrees(gearmesh::geometry::Side::Gear)
    );
    let d = PreparedDeviations::new(&a.pair, &a.deviations);
    let t = std::time::Instant::now();
    let mut acc = 0.0;
    let mut iters = 0u64;
    for _ in 0..reps {
        for_each_position(&p, &d, a.force(), &a.sweep, |x| {
            acc += x.result.k_mesh;
            iters += u64::from(x.result.newton_iterations);
        })
        .unwrap();
    }
    let dt = t.elapsed();
    println!("prepare {tp:?}; {reps} cycles: {:?} per cycle, {:.1} Newton iterations per position ({acc:.3e})", dt / reps as u32, iters as f64 / (reps * 1000) as f64);
}
