//! The pitch-point position of ../shared/fe3d (Table 1 pair, b = 20 mm, r_int = 6 mm, 40 N·m,
//! 15 µm misalignment): K and K_Hβ at several slice counts, for a model preset.
use gearmesh::deviations::PreparedDeviations;
use gearmesh::Analysis;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let fidelity = args.get(1).cloned().unwrap_or("high".into());
    let ext = args.get(2).cloned().unwrap_or("true".into());
    let coupled = args.get(3).cloned().unwrap_or("true".into());
    for n in [20, 40, 80, 160] {
        let t = format!("[pair]\nmodule_mm = 1.0\nface_width_mm = 20.0\n[pair.misalignment]\nslope_um = 15.0\n\
            [pinion]\nteeth = 40\nbore_radius_mm = 6.0\n[gear]\nteeth = 40\nbore_radius_mm = 6.0\n\
            [load]\ntorque_nm = 40.0\n[model]\nfidelity = \"{fidelity}\"\nextended_contact = {ext}\nslice_coupling = {coupled}\nslices = {n}\n");
        let a = Analysis::from_toml(&t).unwrap();
        let p = a.prepare();
        let d = PreparedDeviations::new(a.pair(), a.deviations());
        let g = a.pair();
        let s_p = g.pinion.base_radius * g.working_pressure_angle.tan();
        let mut th = (s_p - g.s_a) / g.pinion.base_radius;
        let cyc = g.mesh_cycle_angle();
        while th >= cyc {
            th -= cyc;
        }
        let r = p.evaluate(th, &d, a.force()).unwrap();
        let w = g.face_width / n as f64;
        let mut per = vec![0.0; n];
        for pr in r.pairs() {
            per[pr.slice as usize] += pr.force;
        }
        let nodal = per.iter().cloned().fold(0.0, f64::max) / w / (a.force() / g.face_width);
        // 0.5 mm strips (40)
        let mut st = vec![0.0; 40];
        for (j, f) in per.iter().enumerate() {
            let (lo, hi) = (j as f64 * 40.0 / n as f64, (j + 1) as f64 * 40.0 / n as f64);
            let mut x = lo;
            while x < hi - 1e-12 {
                let k = (x.floor() as usize).min(39);
                let e = ((k + 1) as f64).min(hi);
                st[k] += f * (e - x) / (hi - lo);
                x = e;
            }
        }
        let half = st.iter().cloned().fold(0.0, f64::max) * 40.0 / a.force();
        let len = per.iter().filter(|&&f| f > 0.0).count() as f64 * w;
        println!("n={n:3} K={:.4e} K_Hb(b/20)={:.4} K_Hb(0.5mm)={:.4} K_Hb(slice)={:.4} contact {:.2} mm F={:.1}", r.k_mesh, r.k_h_beta, half, nodal, len * 1e3, a.force());
    }
}
