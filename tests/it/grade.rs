//! Your own model (`scene::user_model`) and `phong-lab grade`: the shipped
//! examples match the built-ins, each classic mistake is caught by the case
//! docs/your-model.md names, and a bad file is refused with its place.

use std::collections::BTreeSet;
use std::sync::Arc;

use phong_lab::bench::grade::{self, Options, Report};
use phong_lab::metric;
use phong_lab::model::Lobe;
use phong_lab::scene::user_model::UserModel;
use phong_lab::scene::{Scene, Shading};

use crate::common;

fn example(name: &str) -> Arc<UserModel> {
    let path = format!("{}/examples/models/{name}", env!("CARGO_MANIFEST_DIR"));
    UserModel::new(name, &std::fs::read_to_string(path).unwrap()).unwrap()
}

fn graded(name: &str, against: Lobe) -> Report {
    let options = Options {
        strict: false,
        time: false,
    };
    grade::grade(common::gpu(), &example(name), against, options).unwrap()
}

/// The deciding cases that failed, as "case (scheme)".
fn failed(r: &Report) -> BTreeSet<String> {
    r.cases
        .iter()
        .filter(|c| c.decides && !c.pass)
        .map(|c| format!("{} ({})", c.case, c.scheme))
        .collect()
}

#[test]
fn the_shipped_phong_and_blinn_render_within_a_level_of_the_built_ins() {
    let ctx = common::gpu();
    for (file, lobe) in [("phong.wgsl", Lobe::Phong), ("blinn.wgsl", Lobe::Blinn)] {
        let model = example(file);
        for &shading in Shading::ALL {
            let mut builtin = Scene::seed();
            builtin.shading = shading;
            builtin.material.specular = lobe;
            let mut user = builtin.clone();
            user.user = Some(model.choice());
            let a = metric::from_rgba8(&common::render_rgba8(ctx, &builtin, 256, 192));
            let b = metric::from_rgba8(&common::render_rgba8(ctx, &user, 256, 192));
            let c = metric::compare(&b, &a);
            // The seed's own bound against the f64 reference is 1 level; two
            // f32 evaluations of the same formulas agree to rounding.
            // (1e-9: the levels are computed in f64 from 8-bit values, 1.0000000000000107 seen.)
            assert!(
                c.shading.max <= 1.0 + 1e-9,
                "{file} ({}): {c:?}",
                shading.name()
            );
            assert_eq!(
                c.geometric_pixels(),
                0,
                "{file}: same triangles, same coverage"
            );
        }
        let r = graded(file, lobe);
        assert!(r.pass, "{file}: {:?}\n{}", failed(&r), r.text());
    }
}

#[test]
fn each_classic_mistake_fails_on_the_case_that_names_it() {
    let all = |case: &str| -> BTreeSet<String> {
        Shading::ALL
            .iter()
            .map(|s| format!("{case} ({})", s.name()))
            .collect()
    };
    let phong_only = |case: &str| BTreeSet::from([format!("{case} (phong)")]);
    // R reflected the wrong way: the highlight leaves the mirror point, on
    // the seed itself in every scheme.
    assert!(failed(&graded("mistake_r_sign.wgsl", Lobe::Phong)).is_superset(&all("seed")));
    // (R·V)^(n+1): up to 4 levels off on the seed's highlight.
    assert!(failed(&graded("mistake_exponent.wgsl", Lobe::Phong)).is_superset(&all("seed")));
    // No N·L gate: only a light behind the surface shows it.
    assert_eq!(
        failed(&graded("mistake_no_gate.wgsl", Lobe::Phong)),
        all("light behind")
    );
    // Not renormalized: only Phong interpolation shortens the normal on the
    // seed; Flat and Gouraud hand it over unit.
    for file in ["mistake_no_renormalize.wgsl", "seed_as_written.wgsl"] {
        let f = failed(&graded(file, Lobe::Phong));
        assert!(f.is_superset(&phong_only("seed")), "{file}: {f:?}");
        assert!(
            !f.contains("seed (flat)") && !f.contains("seed (gouraud)"),
            "{file}: {f:?}"
        );
    }
    // N·L unclamped: a light behind subtracts.
    let f = failed(&graded("mistake_diffuse_unclamped.wgsl", Lobe::Phong));
    assert!(f.is_superset(&all("light behind")), "{f:?}");
}

use crate::common::phong_lab;

#[test]
fn grade_s_exit_status_and_json_tell_pass_from_fail() {
    let dir = env!("CARGO_MANIFEST_DIR");
    let good = format!("{dir}/examples/models/phong.wgsl");
    let o = phong_lab(&["grade", &good, "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["pass"], true);
    assert_eq!(v["against"], "phong");
    let first = &v["cases"][0];
    for key in [
        "case",
        "scheme",
        "decides",
        "non_finite",
        "negative",
        "mean",
        "p99",
        "max",
        "pass",
    ] {
        assert!(!first[key].is_null(), "{key} missing: {first}");
    }
    let bad = format!("{dir}/examples/models/mistake_no_gate.wgsl");
    let o = phong_lab(&["grade", &bad]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        !o.status.success() && out.contains("FAIL: light behind (flat)"),
        "{out}"
    );
}

#[test]
fn a_bad_model_file_is_refused_with_its_file_line_and_column() {
    let dir = std::env::temp_dir().join(format!("phong-lab-grade-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("broken.wgsl");
    std::fs::write(
        &path,
        "fn shade(p: vec3<f32>) -> vec3<f32> {\n    return p +;\n}\n",
    )
    .unwrap();
    let o = phong_lab(&[
        "render",
        "--model",
        path.to_str().unwrap(),
        "--out",
        "/dev/null",
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && err.contains("broken.wgsl:2:"),
        "{err}"
    );
    // 65 KiB of text: refused by its size before it is parsed; grade reports
    // it as a failed grade on stdout (an autograder reads one stream).
    std::fs::write(&path, "// x\n".repeat(13_500)).unwrap();
    let o = phong_lab(&["grade", path.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stdout);
    assert!(
        !o.status.success() && err.contains("at most 65536"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_model_s_parameter_reaches_the_shader() {
    let ctx = common::gpu();
    let model = example("lambert.wgsl");
    let mut s = Scene::seed();
    s.user = Some(model.choice());
    let bright = metric::from_rgba8(&common::render_rgba8(ctx, &s, 64, 48));
    s.user.as_mut().unwrap().values[0] = 0.0;
    let dark = metric::from_rgba8(&common::render_rgba8(ctx, &s, 64, 48));
    // albedo 0 leaves the ambient alone: I_a·k_a = 0.3·0.85 in blue.
    let sum = |img: &metric::CoverageImage| img.iter().flatten().map(|c| c.z).sum::<f64>();
    assert!(
        sum(&dark) < sum(&bright) * 0.8,
        "{} {}",
        sum(&dark),
        sum(&bright)
    );
    let ambient = 0.3 * 0.85;
    assert!(
        dark.iter()
            .flatten()
            .all(|c| (c.z - ambient).abs() < 1.0 / 255.0 + 1e-6)
    );
}

#[test]
fn grade_of_a_folder_grades_every_submission_and_names_the_refused_one() {
    let dir = std::env::temp_dir().join(format!("phong-lab-class-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let models = format!("{}/examples/models", env!("CARGO_MANIFEST_DIR"));
    std::fs::copy(format!("{models}/phong.wgsl"), dir.join("b_phong.wgsl")).unwrap();
    std::fs::copy(
        format!("{models}/mistake_no_gate.wgsl"),
        dir.join("c_gate.wgsl"),
    )
    .unwrap();
    std::fs::write(dir.join("a_broken.wgsl"), "fn shade( {\n").unwrap();
    std::fs::write(dir.join("notes.txt"), "not a model").unwrap();
    let o = phong_lab(&["grade", dir.to_str().unwrap(), "--json"]);
    let _ = std::fs::remove_dir_all(&dir);
    // One failed submission fails the run, as a course's CI needs.
    assert!(!o.status.success());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let all = v
        .as_array()
        .expect("an array, one object per .wgsl in name order");
    let got: Vec<(String, bool)> = all
        .iter()
        .map(|r| {
            (
                r["file"].as_str().unwrap_or("").to_string(),
                r["pass"] == true,
            )
        })
        .collect();
    assert_eq!(got.len(), 3, "{got:?}");
    assert!(got[0].0.ends_with("a_broken.wgsl") && !got[0].1, "{got:?}");
    assert!(
        all[0]["error"]
            .as_str()
            .unwrap_or("")
            .contains("a_broken.wgsl:"),
        "{}",
        all[0]
    );
    assert_eq!((got[1].0.as_str(), got[1].1), ("b_phong.wgsl", true));
    assert_eq!((got[2].0.as_str(), got[2].1), ("c_gate.wgsl", false));
}
