//! Sharded sweeps: split into 1, 3 or 7 tasks and run on any number of threads, the merged
//! shards are byte-identical to the unsharded sweep; missing, repeated, foreign and truncated
//! shards are refused with messages that say which; `sleigh merge` does the same from files.

use sleigh::sweep::{Axis, Cell, Grid, Sweep, SweepError, Task, merge, merge_texts, shard};
use std::path::PathBuf;
use std::process::Command;

/// A stand-in for a basin map: a cheap deterministic map iterated from each grid point, with
/// a category, a float and a word per point (uneven cost: the iteration count varies).
fn basin(p: &[f64]) -> Vec<Cell> {
    let (mut x, mut y) = (p[0], p[1]);
    let mut k = 0usize;
    while k < 200 && x * x + y * y < 4.0 {
        (x, y) = (x * x - y * y + p[0], 2.0 * x * y + p[1]);
        k += 1;
    }
    let word = if k == 200 { "bounded" } else { "escaped" };
    vec![Cell::from(k), Cell::Float(x.hypot(y)), Cell::from(word)]
}

fn sweep(identity: &str) -> Sweep {
    let grid = Grid::product(vec![
        Axis::linspace("x", -2.0, 0.5, 23),
        Axis::linspace("y", -1.0, 1.0, 19),
    ])
    .unwrap();
    Sweep::new(
        identity,
        grid,
        vec!["iterations".into(), "radius".into(), "fate".into()],
    )
    .unwrap()
}

fn shards(s: &Sweep, tasks: usize, threads: usize) -> Vec<(String, String)> {
    (0..tasks)
        .map(|i| {
            (
                format!("shard-{i}.csv"),
                s.run(Task::new(i, tasks).unwrap(), threads, basin).unwrap(),
            )
        })
        .collect()
}

fn dir(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("sweep").join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn merged_shards_equal_the_unsharded_sweep() {
    let s = sweep("escape-time map, 200 iterations");
    let whole = s.run(Task::whole(), 1, basin).unwrap();
    assert_eq!(whole.lines().count(), 6 + 23 * 19);
    for tasks in [1, 3, 7] {
        for threads in [1, 2, 5, 0] {
            let mut parts = shards(&s, tasks, threads);
            parts.reverse(); // any order of the files
            assert!(
                merge_texts(&parts).unwrap() == whole,
                "{tasks} tasks on {threads} threads"
            );
        }
    }
    // The merged file is the whole sweep: merging it alone gives it back.
    assert_eq!(merge_texts(&[("all.csv".into(), whole.clone())]).unwrap(), whole);
    // More tasks than points: the extra shards are empty and still merge.
    let tiny = Sweep::new(
        "tiny",
        Grid::from_points(vec!["x".into(), "y".into()], vec![vec![0.0, 0.0], vec![0.1, 0.2]]).unwrap(),
        vec!["a".into(), "b".into(), "c".into()],
    )
    .unwrap();
    assert_eq!(shard(2, 4, 5).unwrap(), 2..2);
    assert_eq!(
        merge_texts(&shards(&tiny, 5, 2)).unwrap(),
        tiny.run(Task::whole(), 1, basin).unwrap()
    );
}

#[test]
fn missing_repeated_and_foreign_shards_are_refused() {
    let s = sweep("escape-time map, 200 iterations");
    let parts = shards(&s, 3, 2);

    let missing = merge_texts(&[parts[0].clone(), parts[2].clone()]).unwrap_err();
    assert!(
        matches!(&missing, SweepError::Mismatch(m) if m.contains("missing task 1 of 3")),
        "{missing}"
    );

    let twice = merge_texts(&[parts[0].clone(), parts[1].clone(), parts[1].clone(), parts[2].clone()]).unwrap_err();
    assert!(twice.to_string().contains("task 1 of 3 is given twice"), "{twice}");

    let other = sweep("escape-time map, 100 iterations");
    let foreign = (String::from("other-1.csv"), shards(&other, 3, 1).remove(1).1);
    let e = merge_texts(&[parts[0].clone(), foreign, parts[2].clone()]).unwrap_err();
    assert!(
        e.to_string().contains("other-1.csv is not a shard of the same sweep"),
        "{e}"
    );

    let other_grid = Sweep::new(
        "escape-time map, 200 iterations",
        Grid::product(vec![
            Axis::linspace("x", -2.0, 0.5, 23),
            Axis::linspace("y", -1.0, 1.5, 19),
        ])
        .unwrap(),
        vec!["iterations".into(), "radius".into(), "fate".into()],
    )
    .unwrap();
    let e = merge_texts(&[
        parts[0].clone(),
        ("g.csv".into(), shards(&other_grid, 3, 1).remove(1).1),
        parts[2].clone(),
    ])
    .unwrap_err();
    assert!(e.to_string().contains("grid"), "{e}");

    let e = merge_texts(&[parts[0].clone(), ("split7.csv".into(), shards(&s, 7, 1).remove(1).1)]).unwrap_err();
    assert!(e.to_string().contains("7 tasks instead of 3"), "{e}");

    let cut = parts[1].1[..parts[1].1.len() - 40].to_string();
    let e = merge_texts(&[parts[0].clone(), ("cut.csv".into(), cut), parts[2].clone()]).unwrap_err();
    assert!(
        matches!(&e, SweepError::Format { file, .. } if file == "cut.csv"),
        "{e}"
    );

    let e = merge_texts(&[("notes.txt".into(), "hello\n".into())]).unwrap_err();
    assert!(e.to_string().contains("not a sweep shard"), "{e}");
    assert!(merge_texts(&[]).is_err());
}

#[test]
fn shard_files_and_the_merge_command() {
    let d = dir("cli");
    let s = sweep("escape-time map, 200 iterations");
    let mut files = Vec::new();
    for i in 0..3 {
        let path = d.join(format!("shard-{i}.csv"));
        s.run_to_file(&path, Task::new(i, 3).unwrap(), 0, basin).unwrap();
        files.push(path);
    }
    let whole = s.run(Task::whole(), 0, basin).unwrap();
    assert_eq!(merge(&files).unwrap(), whole);

    let bin = env!("CARGO_BIN_EXE_sleigh");
    let out = d.join("all.csv");
    let run = Command::new(bin)
        .arg("merge")
        .args(&files)
        .arg("-o")
        .arg(&out)
        .output()
        .unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    assert_eq!(std::fs::read_to_string(&out).unwrap(), whole);

    let run = Command::new(bin)
        .arg("merge")
        .args(files.iter().rev())
        .output()
        .unwrap();
    assert!(run.status.success());
    assert_eq!(String::from_utf8(run.stdout).unwrap(), whole, "stdout without -o");

    let run = Command::new(bin)
        .arg("merge")
        .arg(&files[0])
        .arg(&files[2])
        .output()
        .unwrap();
    assert_eq!(run.status.code(), Some(2));
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(err.starts_with("error: missing task 1 of 3"), "{err}");
    assert!(run.stdout.is_empty());

    let run = Command::new(bin).arg("merge").arg(d.join("nope.csv")).output().unwrap();
    assert_eq!(run.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&run.stderr).contains("nope.csv"));

    let run = Command::new(bin).arg("merge").output().unwrap();
    assert_eq!(run.status.code(), Some(2), "no files is a usage error");
}
