//! Tests of the symbolic layer: declarative algebraic facts, property tests against numeric
//! evaluation, and mechanics-shaped cases (chains) with their timings.

mod collect;
mod facts;
mod mechanics;
mod props;
mod radicals;
