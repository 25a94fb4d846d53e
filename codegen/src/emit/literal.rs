//! Literals: the scalar type a module computes in, and its numbers written as the shortest
//! decimal that round-trips, digits grouped by three.

use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

/// The floating-point type the generated code computes in.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Scalar {
    /// `f64`, the default.
    #[default]
    F64,
    /// `f32`.
    F32,
}

impl Scalar {
    /// The size of one value.
    pub(super) fn bytes(self) -> usize {
        match self {
            Scalar::F64 => 8,
            Scalar::F32 => 4,
        }
    }

    /// The lanes of the batch functions: a 256-bit register's worth.
    pub(super) fn lanes(self) -> usize {
        32 / self.bytes()
    }

    pub(super) fn ty(self) -> TokenStream {
        match self {
            Scalar::F64 => quote!(f64),
            Scalar::F32 => quote!(f32),
        }
    }

    pub(super) fn literal(self, value: f64) -> TokenStream {
        let consts = match self {
            Scalar::F64 => quote!(core::f64::consts),
            Scalar::F32 => quote!(core::f32::consts),
        };
        // Constants a reader (and clippy's `approx_constant`) knows by name, compared in the
        // module's scalar: a value an ulp off π in `f64` is π in `f32`, whose literal
        // `3.141_592_7` clippy denies. Not handled: a value that is not the constant in its
        // scalar but whose shortest decimal is the constant rounded (the `f32` after π,
        // `3.141_593`), which clippy denies as well; a longer decimal of the same value draws
        // `excessive_precision` instead.
        use std::f64::consts as c;
        let named = [
            (c::PI, "PI"),
            (c::TAU, "TAU"),
            (c::FRAC_PI_2, "FRAC_PI_2"),
            (c::FRAC_PI_3, "FRAC_PI_3"),
            (c::FRAC_PI_4, "FRAC_PI_4"),
            (c::FRAC_PI_6, "FRAC_PI_6"),
            (c::FRAC_PI_8, "FRAC_PI_8"),
            (c::FRAC_1_PI, "FRAC_1_PI"),
            (c::FRAC_2_PI, "FRAC_2_PI"),
            (c::SQRT_2, "SQRT_2"),
            (c::FRAC_1_SQRT_2, "FRAC_1_SQRT_2"),
            (c::E, "E"),
            (c::LN_2, "LN_2"),
            (c::LN_10, "LN_10"),
            (c::LOG2_E, "LOG2_E"),
            (c::LOG10_E, "LOG10_E"),
        ];
        let same = |constant: f64| match self {
            Scalar::F64 => constant == value,
            Scalar::F32 => constant as f32 == value as f32,
        };
        if let Some((_, name)) = named.iter().find(|(constant, _)| same(*constant)) {
            let name = format_ident!("{}", name);
            return quote!(#consts::#name);
        }
        let literal = match self {
            Scalar::F64 => Literal::f64_unsuffixed(value),
            Scalar::F32 => Literal::f32_unsuffixed(value as f32),
        };
        let literal = syn::LitFloat::new(&grouped(&literal.to_string()), proc_macro2::Span::call_site());
        quote!(#literal)
    }
}

/// A decimal literal with its digits in groups of three from the point (`0.000_290_518_8`,
/// `12_345.678_9`) once either side has more than five, as clippy's `unreadable_literal` asks:
/// the magnitude reads at a glance and the digits, hence the value, are unchanged.
pub(super) fn grouped(literal: &str) -> String {
    let (integer, fraction) = literal.split_once('.').unwrap_or((literal, ""));
    if integer.len() <= 5 && fraction.len() <= 5 {
        return literal.to_string();
    }
    let join = |groups: Vec<&[u8]>| groups.into_iter().map(String::from_utf8_lossy).collect::<Vec<_>>().join("_");
    let integer = join(integer.as_bytes().rchunks(3).rev().collect());
    if fraction.is_empty() { integer } else { format!("{integer}.{}", join(fraction.as_bytes().chunks(3).collect())) }
}

#[cfg(test)]
mod tests {
    use super::Scalar;

    /// A mass of `π + 1 ulp` (the Gymnasium pusher's second link, from its geoms at 300 kg/m³) is a
    /// literal in `f64` and `PI` in `f32`, where the two are one number.
    #[test]
    fn named_constants_are_matched_in_the_modules_scalar() {
        let off_pi = f64::from_bits(std::f64::consts::PI.to_bits() + 1);
        assert_eq!(Scalar::F64.literal(off_pi).to_string(), "3.141_592_653_589_793_6");
        assert_eq!(Scalar::F32.literal(off_pi).to_string(), "core :: f32 :: consts :: PI");
        assert_eq!(Scalar::F64.literal(std::f64::consts::PI).to_string(), "core :: f64 :: consts :: PI");
        assert_eq!(Scalar::F32.literal(3.0).to_string(), "3.0");
    }
}
