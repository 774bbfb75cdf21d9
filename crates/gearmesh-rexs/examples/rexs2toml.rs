//! Prints the gearmesh inputs of a REXS file: `cargo run -p gearmesh-rexs --example rexs2toml FILE`.
fn main() {
    let path = std::env::args().nth(1).expect("usage: rexs2toml FILE.rexs");
    match gearmesh_rexs::read_file(std::path::Path::new(&path)) {
        Ok(unit) => {
            for n in &unit.notes {
                eprintln!("{n}");
            }
            let out = std::env::args().nth(2);
            for k in 1..=unit.stages.len() {
                let text = gearmesh_rexs::toml_out::stage_toml(&unit, k, &path);
                match &out {
                    Some(dir) => {
                        let name = gearmesh_rexs::toml_out::stage_file_name(k, &unit.stages[k - 1]);
                        std::fs::write(std::path::Path::new(dir).join(name), text).expect("write");
                    }
                    None => println!("{text}"),
                }
            }
        }
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(2);
        }
    }
}
