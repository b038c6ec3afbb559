//! `std::ops` operators for [`Expr`], by reference and by value.
//!
//! The operators are thin wrappers around the named methods ([`Expr::add`], [`Expr::sub`],
//! [`Expr::mul`], [`Expr::neg`]). Division is fallible and therefore only a method
//! ([`Expr::div`]).

use std::ops::{Add, Mul, Neg, Sub};

use super::Expr;

macro_rules! binary_op {
    ($trait:ident, $method:ident) => {
        impl $trait<&Expr> for &Expr {
            type Output = Expr;
            fn $method(self, o: &Expr) -> Expr {
                Expr::$method(self, o)
            }
        }
        impl $trait<Expr> for &Expr {
            type Output = Expr;
            fn $method(self, o: Expr) -> Expr {
                Expr::$method(self, &o)
            }
        }
        impl $trait<&Expr> for Expr {
            type Output = Expr;
            fn $method(self, o: &Expr) -> Expr {
                Expr::$method(&self, o)
            }
        }
        impl $trait<Expr> for Expr {
            type Output = Expr;
            fn $method(self, o: Expr) -> Expr {
                Expr::$method(&self, &o)
            }
        }
    };
}

binary_op!(Add, add);
binary_op!(Sub, sub);
binary_op!(Mul, mul);

impl Neg for &Expr {
    type Output = Expr;
    fn neg(self) -> Expr {
        Expr::neg(self)
    }
}

impl Neg for Expr {
    type Output = Expr;
    fn neg(self) -> Expr {
        Expr::neg(&self)
    }
}
