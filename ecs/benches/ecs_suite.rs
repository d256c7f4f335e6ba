//! Criterion benchmarks of walkedit-ecs against hecs (written next).
fn main() {}
