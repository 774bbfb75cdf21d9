//! Slice-convergence study of a sliced pair: K_mesh mean, LSTE p-p, face load, timing.
//! `cargo run --release -p gearmesh --example slice_study -- FILE.toml 10 20 40`
use gearmesh::{Analysis, SweepPoint};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let text = std::fs::read_to_string(&args[1]).unwrap();
    for n in &args[2..] {
        let t = text.replace("[model]\n", &format!("[model]\nslices = {n}\n"));
        let a = Analysis::from_toml(&t).unwrap();
        let mut p = a.prepare();
        let d = gearmesh::deviations::PreparedDeviations::new(a.pair(), a.deviations());
        let t0 = std::time::Instant::now();
        let (mut kmax_flf, mut wmax, mut khb) = (0.0_f64, 0.0_f64, 0.0_f64);
        let (mut lmin, mut lmax) = (f64::INFINITY, f64::NEG_INFINITY);
        let mut ks = 0.0;
        let mut cnt = 0;
        let nn: usize = n.parse().unwrap();
        let b = a.pair().face_width;
        let rep = a
            .driver_with(&p, &d, a.force())
            .parallel(false)
            .run(&mut |pt: &SweepPoint| {
                let r = &pt.result;
                kmax_flf = kmax_flf.max(r.face_load_factor());
                let mut w = vec![0.0; nn];
                for pr in r.pairs() {
                    w[pr.slice as usize] += pr.force;
                    wmax = wmax.max(pr.force / (b / nn as f64));
                }
                // strips of b/20
                let ns = 20usize;
                let mut st = vec![0.0; ns];
                for (j, f) in w.iter().enumerate() {
                    let (lo, hi) = (
                        j as f64 / nn as f64 * ns as f64,
                        (j + 1) as f64 / nn as f64 * ns as f64,
                    );
                    let mut x = lo;
                    while x < hi - 1e-12 {
                        let k = (x.floor() as usize).min(ns - 1);
                        let e = ((k + 1) as f64).min(hi);
                        st[k] += f * (e - x) / (hi - lo);
                        x = e;
                    }
                }
                let m = st.iter().cloned().fold(0.0, f64::max);
                khb = khb.max(m * ns as f64 / a.force());
                lmin = lmin.min(r.lste);
                lmax = lmax.max(r.lste);
                ks += r.k_mesh;
                cnt += 1;
            })
            .unwrap();
        let dt = t0.elapsed().as_secs_f64();
        let _ = (&mut p, rep);
        println!(
            "n={n:4} K={:.5e} lste_pp={:.4}um flf={:.3} khb={:.3} wmax={:.1}N/mm  {:.1}us/pos",
            ks / cnt as f64,
            (lmax - lmin) * 1e6,
            kmax_flf,
            khb,
            wmax * 1e-3,
            dt / cnt as f64 * 1e6
        );
    }
}
