//! `contact simulate`, `train`, `estimate`, `atlas` and `domains` on a spatial task
//! file, run as a user runs them.

use crate::common::{contact, text, utf8};
use std::path::{Path, PathBuf};

fn cube() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/tasks/cube-corner.toml")
}

fn simulate(task: &Path, out: &Path) -> std::process::Output {
    contact(&[
        "simulate",
        "--task",
        task.to_str().expect("utf-8 path"),
        "--per-state",
        "1",
        "--seed",
        "4",
        "--out",
        out.to_str().expect("utf-8 path"),
    ])
}

#[test]
fn a_spatial_task_simulates_one_row_per_formation_the_same_on_every_run() {
    let d = tempfile::tempdir().expect("temp dir");
    let (a, b) = (d.path().join("a.csv"), d.path().join("b.csv"));
    let r = simulate(&cube(), &a);
    assert!(r.status.success(), "{}", text(&r.stderr));
    assert!(
        text(&r.stdout).contains("252 formations"),
        "{}",
        text(&r.stdout)
    );
    let csv = std::fs::read_to_string(&a).expect("written");
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], "state,x,y,z,rx,ry,rz,fx,fy,fz,tx,ty,tz");
    assert_eq!(lines.len(), 1 + 252);
    assert!(lines[1].starts_with("1,") && lines[252].starts_with("252,"));
    assert!(lines[1..].iter().all(|l| l.split(',').count() == 13));
    assert!(simulate(&cube(), &b).status.success());
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
}

#[test]
fn a_bad_spatial_task_is_refused_naming_its_field_and_writes_nothing() {
    let d = tempfile::tempdir().expect("temp dir");
    let bad = d.path().join("bad.toml");
    let good = std::fs::read_to_string(cube()).expect("the task");
    let text_bad = good.replacen("vertex_radius = 0.1", "vertex_radius = -0.1", 1);
    assert_ne!(text_bad, good, "the fixture changed nothing");
    std::fs::write(&bad, text_bad).expect("written");
    let out = d.path().join("x.csv");
    let r = simulate(&bad, &out);
    assert_eq!(r.status.code(), Some(2));
    let err = text(&r.stderr);
    assert!(err.contains("vertex_radius"), "{err}");
    assert!(!out.exists());
}

/// `contact atlas` lists a spatial task's formations, and draws them; the
/// cube's listing is the one `docs/tasks.md` shows.
#[test]
fn atlas_lists_the_cube_formations_that_docs_tasks_shows() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let doc = std::fs::read_to_string(root.join("docs/tasks.md")).expect("docs/tasks.md");
    let d = tempfile::tempdir().expect("temp dir");
    let o = contact(&[
        "atlas",
        "--task",
        cube().to_str().expect("utf-8 path"),
        "--out",
        d.path().to_str().expect("utf-8 path"),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let listing = text(&o.stdout);
    assert_eq!(listing.lines().count(), 252);
    assert!(text(&o.stderr).contains("252 formations"));
    let mut written: Vec<String> = std::fs::read_dir(d.path())
        .expect("lists")
        .map(|e| {
            e.expect("an entry")
                .file_name()
                .to_string_lossy()
                .into_owned()
        })
        .collect();
    written.sort();
    assert_eq!(
        written,
        [
            "atlas-1.svg",
            "atlas-2.svg",
            "atlas-3.svg",
            "atlas-4.svg",
            "atlas-5.svg",
            "atlas-6.svg",
            "contiguity.svg"
        ]
    );
    let page = std::fs::read_to_string(d.path().join("atlas-6.svg")).expect("reads");
    assert!(page.contains("241 to 252 of 252") && page.contains("id=\"formation-252\""));
    let section = "## `cube-corner`\n\n```\n";
    let start = doc
        .find(section)
        .expect("docs/tasks.md has a section for cube-corner")
        + section.len();
    let end = start + doc[start..].find("```").expect("closed block");
    assert_eq!(
        &doc[start..end],
        listing,
        "docs/tasks.md is stale for cube-corner: regenerate it with contact atlas"
    );
}

/// `contact atlas` of a spatial task keeps an existing file unless
/// --force: it then writes nothing, lists nothing and names the file.
#[test]
fn atlas_of_a_spatial_task_refuses_to_overwrite_without_force() {
    let d = tempfile::tempdir().expect("temp dir");
    let kept = d.path().join("contiguity.svg");
    std::fs::write(&kept, "precious\n").expect("writes");
    let task = cube();
    let run = |extra: &[&str]| {
        let mut args = vec![
            "atlas",
            "--task",
            task.to_str().expect("utf-8 path"),
            "--out",
            d.path().to_str().expect("utf-8 path"),
        ];
        args.extend_from_slice(extra);
        contact(&args)
    };
    let r = run(&[]);
    assert!(!r.status.success());
    let err = text(&r.stderr);
    assert!(
        err.contains("contiguity.svg") && err.contains("--force"),
        "{err}"
    );
    assert!(text(&r.stdout).is_empty(), "nothing listed");
    assert_eq!(std::fs::read_to_string(&kept).expect("reads"), "precious\n");
    assert_eq!(
        std::fs::read_dir(d.path()).expect("lists").count(),
        1,
        "nothing else written"
    );
    let r = run(&["--force"]);
    assert!(r.status.success(), "{}", text(&r.stderr));
    let matrix = std::fs::read_to_string(&kept).expect("reads");
    assert!(matrix.starts_with("<svg") && matrix.contains("939 contiguous pairs"));
    assert!(d.path().join("atlas-1.svg").exists());
}

/// The rows of a CSV file as maps from column to field.
fn rows(csv: &str) -> Vec<std::collections::HashMap<String, String>> {
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().expect("a header").split(',').collect();
    lines
        .map(|l| {
            head.iter()
                .zip(l.split(','))
                .map(|(h, v)| (h.to_string(), v.to_string()))
                .collect()
        })
        .collect()
}

/// The simulated cube samples through `contact train` and the three
/// methods of `contact estimate`: the analytical sets keep every sample's
/// formation and are far from all 252, the net decides one formation per
/// row, the hybrid decides within the analytical set.
#[test]
fn a_spatial_task_trains_a_net_and_estimates_with_every_method() {
    let d = tempfile::tempdir().expect("temp dir");
    let samples = d.path().join("samples.csv");
    assert!(simulate(&cube(), &samples).status.success());
    let model = d.path().join("net.bin");
    let cube = cube();
    let task = utf8(&cube);
    let r = contact(&[
        "train",
        "--task",
        task,
        "--data",
        utf8(&samples),
        "--preset",
        "modern",
        "--hidden",
        "8",
        "--out",
        utf8(&model),
    ]);
    assert!(r.status.success(), "{}", text(&r.stderr));
    assert!(
        text(&r.stdout).contains("12-8-252 net"),
        "{}",
        text(&r.stdout)
    );
    let truth: Vec<String> = rows(&std::fs::read_to_string(&samples).expect("written"))
        .into_iter()
        .map(|r| r["state"].clone())
        .collect();
    let estimate = |method: &str| {
        let mut args = vec!["estimate", "--task", task, "--method", method];
        args.extend(["--input", utf8(&samples)]);
        if method != "analytic" {
            args.extend(["--model", utf8(&model)]);
        }
        let r = contact(&args);
        assert!(r.status.success(), "{method}: {}", text(&r.stderr));
        let out = rows(&text(&r.stdout));
        assert_eq!(out.len(), truth.len(), "{method}: one row per sample");
        out
    };
    let analytic = estimate("analytic");
    let mut sizes = 0;
    for (t, r) in truth.iter().zip(&analytic) {
        let set: Vec<&str> = r["candidates"].split('|').collect();
        assert!(set.contains(&t.as_str()), "formation {t} excluded: {:?}", r);
        assert_eq!(r["state"].is_empty(), set.len() > 1);
        sizes += set.len();
    }
    let mean = sizes as f64 / truth.len() as f64;
    assert!(
        mean < 60.0,
        "the analytical sets are near everything: {mean:.1} of 252"
    );
    for r in estimate("net") {
        assert!(
            !r["state"].is_empty() && r["candidates"] == r["state"],
            "{r:?}"
        );
    }
    for (h, a) in estimate("hybrid").iter().zip(&analytic) {
        assert_eq!(h["candidates"], a["candidates"]);
        assert!(h["candidates"].split('|').any(|c| c == h["state"]), "{h:?}");
    }
}

#[test]
fn a_planar_motions_file_is_refused_for_a_spatial_task_naming_the_file() {
    let task = cube();
    let motions = crate::common::data("motions/block-corner.toml");
    let r = contact(&[
        "estimate",
        "--task",
        utf8(&task),
        "--method",
        "analytic",
        "--motions",
        utf8(&motions),
        "--input",
        "-",
    ]);
    assert_eq!(r.status.code(), Some(2));
    let e = text(&r.stderr);
    assert!(e.contains("block-corner.toml") && e.contains("goal"), "{e}");
}

/// `v` turned by the rotation vector `r` (Rodrigues' formula).
fn rotate(v: [f64; 3], r: [f64; 3]) -> [f64; 3] {
    let angle = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
    if angle == 0.0 {
        return v;
    }
    let k = [r[0] / angle, r[1] / angle, r[2] / angle];
    let dot = k[0] * v[0] + k[1] * v[1] + k[2] * v[2];
    let cross = [
        k[1] * v[2] - k[2] * v[1],
        k[2] * v[0] - k[0] * v[2],
        k[0] * v[1] - k[1] * v[0],
    ];
    let (s, c) = angle.sin_cos();
    std::array::from_fn(|i| v[i] * c + cross[i] * s + k[i] * dot * (1.0 - c))
}

/// `contact domains` of the cube writes its four CSV files: as many
/// formations as `contact atlas` lists, with the same contacts; each
/// contact's reach and cone as docs/analytic.md derives them from the task
/// file's bounds; each formation's generators at its witness; and the
/// witness configurations, with no wrench, are kept by `contact estimate`.
#[test]
fn domains_of_a_spatial_task_writes_the_estimators_domains_as_csv() {
    let d = tempfile::tempdir().expect("temp dir");
    let out = d.path().join("domains");
    let cube = cube();
    let r = contact(&["domains", "--task", utf8(&cube), "--out", utf8(&out)]);
    assert!(r.status.success(), "{}", text(&r.stderr));
    let said = text(&r.stdout);
    assert_eq!(said.lines().count(), 4, "{said}");
    assert!(said.contains("252 formations") && said.contains("24 basic contacts"));
    let read = |name: &str| rows(&std::fs::read_to_string(out.join(name)).expect("written"));
    let (bounds, contacts) = (read("bounds.csv"), read("contacts.csv"));
    let (formations, generators) = (read("formations.csv"), read("generators.csv"));

    // the formations are the atlas's, in its order
    let atlas = contact(&[
        "atlas",
        "--task",
        utf8(&cube),
        "--out",
        utf8(&d.path().join("atlas")),
    ]);
    assert!(atlas.status.success(), "{}", text(&atlas.stderr));
    let listed: Vec<Vec<String>> = text(&atlas.stdout)
        .lines()
        .map(|l| l.split_whitespace().map(str::to_string).collect())
        .collect();
    assert_eq!(formations.len(), listed.len());
    for (f, l) in formations.iter().zip(&listed) {
        assert_eq!((&f["state"], &f["n_contacts"]), (&l[0], &l[1]));
        assert_eq!(f["contacts"], l[3], "formation {}", f["state"]);
        assert_eq!(
            f["contacts"].split('+').count().to_string(),
            f["n_contacts"]
        );
        // the cube's contacts are all vertex-face: one generator each
        assert_eq!(f["generators"], f["n_contacts"]);
        // each realization is a set of the formation's own contacts
        let own: Vec<&str> = f["contacts"].split('+').collect();
        for r in f["realizations"].split('|') {
            assert!(
                r.split('+').all(|c| own.contains(&c)),
                "formation {}: realization {r} of {}",
                f["state"],
                f["contacts"]
            );
            // more than six contacts over-constrain the part: a
            // realization is a proper subset
            if own.len() > 6 {
                assert!(r.split('+').count() <= 6, "formation {}: {r}", f["state"]);
            }
        }
    }

    // each basic contact's reach and cone from the task file's bounds
    let value = |q: &str| -> f64 {
        let row = bounds.iter().find(|r| r["quantity"] == q).expect(q);
        row["value"].parse().expect("a number")
    };
    let deg = std::f64::consts::PI / 180.0;
    let t = 3f64.sqrt() * (0.1 + 0.2); // |position| + |slip|, mm
    let e = 3f64.sqrt() * (0.1 + 0.2) * deg; // |orientation| + |slip_turn|, rad
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1.0);
    assert!(close(value("sensing_translation"), t) && close(value("sensing_turn"), e));
    assert!(close(value("friction_angle"), 0.25f64.atan()));
    assert_eq!((value("sensor_fz"), value("sensor_tx")), (0.5, 15.0));
    let vertex = |name: &str| -> [f64; 3] {
        let i = "ABCDEFGH".find(name).expect("a cube vertex");
        let bottom = [[0.0, 0.0], [50.0, 0.0], [50.0, 50.0], [0.0, 50.0]][i % 4];
        [bottom[0], bottom[1], if i < 4 { 0.0 } else { 50.0 }]
    };
    let grasp = [25.0, 25.0, 50.0];
    let normal = |face: &str| match face {
        "floor" => [0.0, 0.0, 1.0],
        "wall_x" => [1.0, 0.0, 0.0],
        "wall_y" => [0.0, 1.0, 0.0],
        f => panic!("no face {f}"),
    };
    assert_eq!(contacts.len(), 24);
    for c in &contacts {
        let (v, face) = c["contact"].split_once('-').expect("vertex-face");
        assert_eq!(c["kind"], "vertex-face");
        assert_eq!(
            (c["part_feature"].as_str(), c["env_feature"].as_str()),
            (
                format!("vertex {v}").as_str(),
                format!("face {face}").as_str()
            )
        );
        let q = vertex(v);
        let arm = (0..3)
            .map(|i| (q[i] - grasp[i]).powi(2))
            .sum::<f64>()
            .sqrt();
        let reach: f64 = c["reach_mm"].parse().expect("a number");
        assert!(
            close(reach, 0.1 + t + e * arm + 0.1),
            "{}: reach {reach}",
            c["contact"]
        );
        let half: f64 = c["half_angle_rad"].parse().expect("a number");
        assert!(close(half, 0.25f64.atan() + 0.1 * deg + e), "{half}");
        let n = normal(face);
        for (axis, want) in ["normal_x", "normal_y", "normal_z"].iter().zip(n) {
            assert_eq!(c[*axis].parse::<f64>().expect("a number"), want);
        }
        let uses = formations
            .iter()
            .filter(|f| f["contacts"].split('+').any(|x| x == c["contact"]))
            .count();
        assert_eq!(c["formations"], uses.to_string(), "{}", c["contact"]);
    }

    // the generators at each witness: the vertex relative to the grasp,
    // the face's normal seen from the turned part frame
    assert_eq!(
        generators.len(),
        formations
            .iter()
            .map(|f| f["generators"].parse::<usize>().expect("a count"))
            .sum::<usize>()
    );
    for g in &generators {
        let f = &formations[g["state"].parse::<usize>().expect("a number") - 1];
        assert!(f["contacts"].split('+').any(|x| x == g["contact"]), "{g:?}");
        let (v, face) = g["contact"].split_once('-').expect("vertex-face");
        let num = |k: &str| -> f64 { g[k].parse().expect("a number") };
        let q = vertex(v);
        for (i, k) in ["px", "py", "pz"].iter().enumerate() {
            assert!(close(num(k), q[i] - grasp[i]), "{g:?}");
        }
        let r = ["rx", "ry", "rz"].map(|k| -f[k].parse::<f64>().expect("a number"));
        let want = rotate(normal(face), r);
        for (i, k) in ["nx", "ny", "nz"].iter().enumerate() {
            assert!((num(k) - want[i]).abs() < 1e-12, "{g:?} against {want:?}");
        }
        let slack = num("point_slack_mm");
        assert!(close(
            num("torque_gain_mm"),
            slack / num("half_angle_rad").cos()
        ));
    }

    // the witnesses, sensed without a wrench, keep their formations
    let mut samples = String::from("state,x,y,z,rx,ry,rz,fx,fy,fz,tx,ty,tz\n");
    for f in &formations {
        let pose = ["x", "y", "z", "rx", "ry", "rz"].map(|k| f[k].as_str());
        samples.push_str(&format!("{},{},0,0,0,0,0,0\n", f["state"], pose.join(",")));
    }
    let input = d.path().join("witnesses.csv");
    std::fs::write(&input, samples).expect("written");
    let r = contact(&[
        "estimate",
        "--task",
        utf8(&cube),
        "--method",
        "analytic",
        "--input",
        utf8(&input),
    ]);
    assert!(r.status.success(), "{}", text(&r.stderr));
    let answers = rows(&text(&r.stdout));
    assert_eq!(answers.len(), formations.len());
    for (a, f) in answers.iter().zip(&formations) {
        assert!(
            a["candidates"].split('|').any(|c| c == f["state"]),
            "formation {} not kept at its own witness: {a:?}",
            f["state"]
        );
    }

    // an existing file is refused before anything is written
    std::fs::remove_file(out.join("bounds.csv")).expect("removed");
    std::fs::write(out.join("generators.csv"), "mine").expect("written");
    let r = contact(&["domains", "--task", utf8(&cube), "--out", utf8(&out)]);
    assert_eq!(r.status.code(), Some(2));
    let err = text(&r.stderr);
    assert!(
        err.contains("contacts.csv") && err.contains("--force"),
        "{err}"
    );
    assert!(
        !out.join("bounds.csv").exists(),
        "written before the refusal"
    );
    let kept = std::fs::read_to_string(out.join("generators.csv")).expect("reads");
    assert_eq!(kept, "mine");
    let r = contact(&[
        "domains",
        "--task",
        utf8(&cube),
        "--phi-deg",
        "2",
        "--out",
        utf8(&d.path().join("x")),
    ]);
    assert_eq!(r.status.code(), Some(2));
    assert!(text(&r.stderr).contains("--phi-deg"), "{}", text(&r.stderr));
}
