//! `phong-lab bench --quick` end to end: a well-formed CSV, a plot, the
//! "auto" pick printed last. Checks, not timings.

use std::process::Command;

#[test]
fn quick_bench_writes_a_well_formed_csv_and_plot() {
    let dir = std::env::temp_dir().join(format!("phong-lab-bench-{}", std::process::id()));
    let o = Command::new(env!("CARGO_BIN_EXE_phong-lab"))
        .args(["bench", "--quick", "--out", dir.to_str().unwrap()])
        .env("RUST_LOG", "off")
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{}\n{stdout}",
        String::from_utf8_lossy(&o.stderr)
    );
    let csv = std::fs::read_to_string(dir.join("accuracy.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for col in [
        "scheme",
        "segments",
        "shininess",
        "width",
        "height",
        "gpu_ms_median",
        "ratio_to_null",
        "shading_mean_levels",
        "shading_p99_levels",
        "shading_max_levels",
        "geometric_pixels",
        "highlight_captured",
    ] {
        assert!(header.contains(&col), "missing column {col}");
    }
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    // The quick sweep: 2 models × 3 tessellations × 1 size × (3 schemes × 2 n + null).
    assert_eq!(rows.len(), 2 * 3 * 7);
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    for r in &rows {
        assert_eq!(r.len(), header.len(), "{r:?}");
        let ms: f64 = r[col("gpu_ms_median")].parse().unwrap();
        assert!(ms.is_finite() && ms > 0.0, "{r:?}");
        if r[col("scheme")] != "null" {
            let p99: f64 = r[col("shading_p99_levels")].parse().unwrap();
            assert!((0.0..=255.0).contains(&p99), "{r:?}");
        }
    }
    // Finer meshes are more accurate: Phong's error falls from 8 to 128 segments.
    let p99 = |segs: &str| -> f64 {
        rows.iter()
            .find(|r| {
                r[col("scheme")] == "phong"
                    && r[col("model")] == "sphere"
                    && r[col("segments")] == segs
            })
            .map(|r| r[col("shading_p99_levels")].parse().unwrap())
            .unwrap()
    };
    assert!(
        p99("128") < p99("8") / 10.0,
        "{} vs {}",
        p99("128"),
        p99("8")
    );
    let svg = std::fs::read_to_string(dir.join("accuracy.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("frontier"));
    let last = stdout
        .trim_end()
        .lines()
        .rev()
        .take(5)
        .collect::<Vec<_>>()
        .join("\n");
    assert!(
        stdout.contains("Auto pick") && last.contains("segments"),
        "{last}"
    );
}
