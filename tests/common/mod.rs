//! Shared by the property tests.

use proptest::test_runner::{Config, RngSeed};

/// A proptest configuration with a fixed seed, so that every run (and CI)
/// tests the same scenes, and no failure files are written.
pub fn seeded(seed: u64, cases: u32) -> Config {
    Config {
        cases,
        rng_seed: RngSeed::Fixed(seed),
        failure_persistence: None,
        ..Config::default()
    }
}
