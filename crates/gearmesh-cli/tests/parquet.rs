//! `--format parquet` writes the CSV tables as Parquet with the same columns and the same
//! numbers (read back with the parquet crate and compared value by value with the CSV run), and
//! `--no-components` leaves out the components table.

mod common;
use common::{data, gearmesh, text};

use std::path::Path;

use arrow_array::{Array, Float64Array, Int64Array, StringArray};

/// Every column of a Parquet file as text in the CSV's form (blank for null).
fn parquet_as_rows(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let file = std::fs::File::open(path).unwrap();
    let reader = parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder::try_new(file)
        .unwrap()
        .build()
        .unwrap();
    let mut names = Vec::new();
    let mut rows = Vec::new();
    for batch in reader {
        let b = batch.unwrap();
        names = b
            .schema()
            .fields()
            .iter()
            .map(|f| f.name().clone())
            .collect();
        for r in 0..b.num_rows() {
            let row = b
                .columns()
                .iter()
                .map(|c| {
                    if c.is_null(r) {
                        String::new()
                    } else if let Some(f) = c.as_any().downcast_ref::<Float64Array>() {
                        gearmesh_report::table::format_float(f.value(r))
                    } else if let Some(i) = c.as_any().downcast_ref::<Int64Array>() {
                        i.value(r).to_string()
                    } else {
                        let s = c.as_any().downcast_ref::<StringArray>().unwrap();
                        s.value(r).to_string()
                    }
                })
                .collect();
            rows.push(row);
        }
    }
    (names, rows)
}

fn csv_as_rows(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_path(path).unwrap();
    let names = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r
        .records()
        .map(|rec| rec.unwrap().iter().map(String::from).collect())
        .collect();
    (names, rows)
}

fn run(cfg: &str, out: &str, extra: &[&str], dir: &Path) {
    let cfg = data(cfg);
    let mut args = vec!["run", cfg.to_str().unwrap(), "-o", out, "--no-plots", "-q"];
    args.extend(extra);
    let o = gearmesh(&args, dir);
    assert!(o.status.success(), "{}", text(&o.stderr));
}

#[test]
fn parquet_tables_equal_the_csv_tables() {
    let dir = tempfile::tempdir().unwrap();
    run("small.toml", "c", &[], dir.path());
    run("small.toml", "p", &["--format", "parquet"], dir.path());
    for table in ["mesh", "components"] {
        let csv = csv_as_rows(&dir.path().join("c").join(format!("{table}.csv")));
        let pq = parquet_as_rows(&dir.path().join("p").join(format!("{table}.parquet")));
        assert_eq!(csv.0, pq.0, "{table}: the same columns");
        assert!(!csv.1.is_empty());
        assert_eq!(csv.1, pq.1, "{table}: the same values");
    }
    assert!(!dir.path().join("p/mesh.csv").exists());
    // A study too, with its text column.
    run("small_study.toml", "sc", &[], dir.path());
    run(
        "small_study.toml",
        "sp",
        &["--format", "parquet"],
        dir.path(),
    );
    let csv = csv_as_rows(&dir.path().join("sc/study.csv"));
    let pq = parquet_as_rows(&dir.path().join("sp/study.parquet"));
    assert_eq!(csv, pq);
}

#[test]
fn tolerance_table_as_parquet() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("tol.toml");
    let base = std::fs::read_to_string(data("small.toml")).unwrap();
    std::fs::write(
        &input,
        format!(
            "{base}\n[pinion.tip_relief]\namplitude_um = 10.0\nlength_mm = 0.3\n\
             [tolerance]\nsamples = 20\nseed = 3\nvary = [{{ parameter = \"pinion.tip_relief.amplitude_um\", distribution = \"uniform\", low = 5.0, high = 15.0 }}]\n"
        ),
    )
    .unwrap();
    for (out, fmt) in [("tc", "csv"), ("tp", "parquet")] {
        let o = gearmesh(
            &[
                "run",
                input.to_str().unwrap(),
                "-o",
                out,
                "--no-plots",
                "-q",
                "--format",
                fmt,
            ],
            dir.path(),
        );
        assert!(o.status.success(), "{}", text(&o.stderr));
    }
    let csv = csv_as_rows(&dir.path().join("tc/tolerance.csv"));
    let pq = parquet_as_rows(&dir.path().join("tp/tolerance.parquet"));
    assert_eq!(csv.0[1], "pinion.tip_relief.amplitude_um");
    assert_eq!(csv.1.len(), 20);
    assert_eq!(csv, pq);
}

#[test]
fn no_components_skips_only_the_components_table() {
    let dir = tempfile::tempdir().unwrap();
    run("small.toml", "full", &[], dir.path());
    run("small.toml", "lean", &["--no-components"], dir.path());
    assert!(dir.path().join("full/components.csv").is_file());
    assert!(!dir.path().join("lean/components.csv").exists());
    let read = |d: &str| std::fs::read_to_string(dir.path().join(d).join("mesh.csv")).unwrap();
    assert_eq!(read("full"), read("lean"));
}
