//! The symbol table of a derivation: one [`Symbol`] per spec name.
//!
//! Layout, with P parameters, n coordinates, k quasi-velocities and s shape variables:
//! `[params | q | q_dot | nu | shapes | t]`.

use crate::symbolic::Symbol;
use model_spec::{Name, Spec};

/// The symbols of one spec's derivation, numbered in the layout of the module docs, with their
/// names for display.
#[derive(Clone, Debug)]
pub struct SymbolTable {
    params: usize,
    coords: usize,
    velocities: usize,
    shapes: usize,
    dim: usize,
    names: Vec<String>,
}

impl SymbolTable {
    /// The table of `spec`'s names, the rate of coordinate `NAME` being `NAME_dot`.
    pub fn new(spec: &Spec) -> Self {
        let params = spec.parameters.len();
        let coords = spec.coordinates.len();
        let velocities = spec.reduction.velocities.len();
        let shapes = spec.reduction.shape.len();
        let dim = velocities + shapes;
        let mut names = Vec::new();
        names.extend(spec.parameters.iter().map(|p| p.name.clone()));
        names.extend(spec.coordinates.iter().map(|q| q.name.clone()));
        names.extend(spec.coordinates.iter().map(|q| format!("{}_dot", q.name)));
        names.extend(spec.reduction.velocities.iter().map(|v| v.name.clone()));
        names.extend(spec.reduction.shape.iter().map(|s| s.name.clone()));
        names.push("t".to_string());
        SymbolTable {
            params,
            coords,
            velocities,
            shapes,
            dim,
            names,
        }
    }

    fn at(offset: usize) -> Symbol {
        Symbol(offset as u32)
    }

    /// Parameter `i`, in spec order.
    pub fn param(&self, i: usize) -> Symbol {
        Self::at(i)
    }
    /// Coordinate `q_i`.
    pub fn coord(&self, i: usize) -> Symbol {
        Self::at(self.params + i)
    }
    /// The coordinate rate `q_dot_i`.
    pub fn coord_rate(&self, i: usize) -> Symbol {
        Self::at(self.params + self.coords + i)
    }
    /// Quasi-velocity `nu_i`, in `[reduction] velocities` order.
    pub fn velocity(&self, i: usize) -> Symbol {
        Self::at(self.params + 2 * self.coords + i)
    }
    /// Shape variable `i`, in `[reduction] shape` order.
    pub fn shape(&self, i: usize) -> Symbol {
        Self::at(self.params + 2 * self.coords + self.velocities + i)
    }
    /// The time `t`.
    pub fn time(&self) -> Symbol {
        Self::at(self.params + 2 * self.coords + self.velocities + self.shapes)
    }

    /// The number of parameters.
    pub fn param_count(&self) -> usize {
        self.params
    }
    /// The dimension of the reduced state: quasi-velocities plus shape variables.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Whether `s` is a parameter (a symbol that stays constant along a solution).
    pub fn is_param(&self, s: Symbol) -> bool {
        (s.0 as usize) < self.params
    }

    /// The name `s` is displayed by; "?" for a symbol of another table.
    pub fn name(&self, s: Symbol) -> &str {
        self.names.get(s.0 as usize).map(String::as_str).unwrap_or("?")
    }

    /// The symbol of a resolved spec name; definitions have none (they are substituted), nor has
    /// the constant pi.
    pub fn of(&self, name: Name) -> Option<Symbol> {
        Some(match name {
            Name::Parameter(i) => self.param(i),
            Name::Coordinate(i) => self.coord(i),
            Name::CoordinateRate(i) => self.coord_rate(i),
            Name::Velocity(i) => self.velocity(i),
            Name::Shape(i) => self.shape(i),
            Name::Time => self.time(),
            Name::Definition(_) | Name::Pi => return None,
        })
    }
}
