//! A minimal timing harness for the bench binaries: medians over repeated batches, so that one
//! noisy batch on a shared 2-core machine does not move the figure.
#![allow(dead_code)]

use std::hint::black_box;
use std::time::Instant;

/// Median time per call in nanoseconds: `batches` batches of `per_batch` calls each.
pub fn median_ns<F: FnMut()>(batches: usize, per_batch: usize, mut f: F) -> f64 {
    for _ in 0..per_batch.min(1000) {
        f();
    }
    let mut samples: Vec<f64> = (0..batches)
        .map(|_| {
            let start = Instant::now();
            for _ in 0..per_batch {
                f();
            }
            start.elapsed().as_nanos() as f64 / per_batch as f64
        })
        .collect();
    samples.sort_by(f64::total_cmp);
    samples[samples.len() / 2]
}

pub fn consume<T>(x: T) -> T {
    black_box(x)
}
