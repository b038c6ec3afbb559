//! The symbol table of a derivation: one [`Symbol`] per spec name, plus the internal symbols the
//! mechanics needs (accelerations of the quasi-velocities, components of a solved right-hand side).
//!
//! Layout, with P parameters, n coordinates, k quasi-velocities and s shape variables:
//! `[params | q | q_dot | nu | shapes | t | nu' | r]`, `r` having one entry per reduced state.

use crate::symbolic::Symbol;
use model_spec::{Name, Spec, StateEntry};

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
        names.extend(spec.reduction.velocities.iter().map(|v| format!("{}_rate", v.name)));
        names.extend(
            spec.reduction
                .state
                .iter()
                .map(|(entry, _)| match entry {
                    StateEntry::Velocity(i) => &spec.reduction.velocities[*i].name,
                    StateEntry::Shape(i) => &spec.reduction.shape[*i].name,
                })
                .map(|n| format!("{n}_rhs")),
        );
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

    pub fn param(&self, i: usize) -> Symbol {
        Self::at(i)
    }
    pub fn coord(&self, i: usize) -> Symbol {
        Self::at(self.params + i)
    }
    pub fn coord_rate(&self, i: usize) -> Symbol {
        Self::at(self.params + self.coords + i)
    }
    pub fn velocity(&self, i: usize) -> Symbol {
        Self::at(self.params + 2 * self.coords + i)
    }
    pub fn shape(&self, i: usize) -> Symbol {
        Self::at(self.params + 2 * self.coords + self.velocities + i)
    }
    pub fn time(&self) -> Symbol {
        Self::at(self.params + 2 * self.coords + self.velocities + self.shapes)
    }
    pub fn velocity_rate(&self, i: usize) -> Symbol {
        Self::at(self.params + 2 * self.coords + self.velocities + self.shapes + 1 + i)
    }
    /// Component `i` (state order) of a solved right-hand side, used to build contractions.
    pub fn rhs_component(&self, i: usize) -> Symbol {
        Self::at(self.params + 2 * self.coords + 2 * self.velocities + self.shapes + 1 + i)
    }

    pub fn param_count(&self) -> usize {
        self.params
    }
    pub fn dim(&self) -> usize {
        self.dim
    }

    pub fn is_param(&self, s: Symbol) -> bool {
        (s.0 as usize) < self.params
    }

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
