//! The autosave is never torn: a kill while it is written leaves the old
//! save or the new one, whole.

mod common;

use std::process::Command;
use std::time::Duration;
use treestep::app::state::write_atomic;

/// The save number `i`: a large JSON document that says which it is.
fn save(i: u64) -> Vec<u8> {
    let filler = "x".repeat(2_000_000 + (i as usize % 7) * 100_000);
    format!(r#"{{"save": {i}, "filler": "{filler}"}}"#).into_bytes()
}

/// The child: writes saves 1, 2, 3... over the file until it is killed.
#[test]
fn autosave_writer_child() {
    let Some(path) = std::env::var_os("TREESTEP_AUTOSAVE_CHILD") else {
        return;
    };
    for i in 1.. {
        write_atomic(std::path::Path::new(&path), &save(i)).unwrap();
    }
}

#[test]
fn a_kill_while_saving_leaves_a_whole_save() {
    let dir = common::Scratch::new("autosave-kill");
    let path = dir.join("autosave.json");
    write_atomic(&path, &save(0)).unwrap();
    let mut rng = treestep::rng::SplitMix64::new(3);
    let mut newer = 0;
    for round in 0..16 {
        let mut child = Command::new(std::env::current_exe().unwrap())
            .args(["--exact", "autosave_writer_child", "--nocapture", "--test-threads=1"])
            .env("TREESTEP_AUTOSAVE_CHILD", &path)
            .spawn()
            .unwrap();
        std::thread::sleep(Duration::from_millis(20 + rng.below(200) as u64));
        child.kill().unwrap();
        child.wait().unwrap();
        let bytes = std::fs::read(&path).unwrap();
        let v: serde_json::Value = serde_json::from_slice(&bytes)
            .unwrap_or_else(|e| panic!("round {round}: a torn save ({} bytes): {e}", bytes.len()));
        let i = v["save"].as_u64().unwrap();
        assert_eq!(bytes, save(i), "round {round}: save {i} is not whole");
        newer += (i > 0) as u32;
    }
    assert!(newer > 8, "the kills came too early to test anything: {newer} of 16");
}
