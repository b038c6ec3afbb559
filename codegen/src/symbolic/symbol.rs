//! Symbols: opaque variable names.
//!
//! A symbol is an index into a table owned by the caller (the mechanics layer names coordinates,
//! velocities and parameters); the symbolic layer only needs identity and a total order. The order
//! of the indices is the order in which symbols are printed and in which terms are sorted.

/// A variable, identified by its index in the caller's name table.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Symbol(pub u32);

impl Symbol {
    /// The index in the caller's name table.
    pub fn index(self) -> u32 {
        self.0
    }
}
