//! Exact rationals at the edges: parsing the case-file number forms, writing lowest-terms strings,
//! and the one place where an exact value becomes an `f64`.
//!
//! Exact: everything here except [`rational_to_f64`], which rounds to nearest, ties to even
//! (IEEE 754 `roundTiesToEven`), subnormals included. `rug::Rational::to_f64` truncates and must
//! not be used for outputs.

use rug::float::Round;
use rug::{Float, Integer, Rational};
use serde_json::Value;
use std::borrow::Borrow;

/// Why a number in an input file could not be read.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum NumberError {
    /// A JSON number whose nearest f64 is infinite (e.g. `1e400`).
    NotFinite(String),
    /// A string that is not `"p"` or `"p/q"` with decimal digits.
    BadRationalString(String),
    /// A `"p/0"` string.
    ZeroDenominator(String),
    /// Neither a JSON number nor a string.
    WrongType,
}

impl std::fmt::Display for NumberError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            NumberError::NotFinite(s) => write!(f, "number {s} is not a finite f64"),
            NumberError::BadRationalString(s) => {
                write!(f, "string {s:?} is not an exact rational \"p\" or \"p/q\"")
            }
            NumberError::ZeroDenominator(s) => write!(f, "rational {s:?} has a zero denominator"),
            NumberError::WrongType => write!(f, "expected a number or a \"p/q\" string"),
        }
    }
}

impl std::error::Error for NumberError {}

/// Parses a JSON number's decimal text as the nearest f64 (Rust's `str::parse::<f64>` is correctly
/// rounded), then returns that binary value exactly.
pub fn parse_json_number(text: &str) -> Result<Rational, NumberError> {
    let x: f64 = text
        .parse()
        .map_err(|_| NumberError::BadRationalString(text.to_string()))?;
    if !x.is_finite() {
        return Err(NumberError::NotFinite(text.to_string()));
    }
    Ok(Rational::from_f64(x).expect("finite f64 converts exactly"))
}

/// Parses a decimal number exactly (`37.5`, `-2`, `1e-3`, `2.5E2`) or a rational `p/q`: the
/// value as written, not its nearest f64 (for command-line lengths and factors).
pub fn parse_decimal_exact(s: &str) -> Result<Rational, NumberError> {
    if s.contains('/') {
        return parse_rational_string(s);
    }
    let bad = || NumberError::BadRationalString(s.to_string());
    let (mantissa, exp) = match s.find(['e', 'E']) {
        Some(i) => (&s[..i], s[i + 1..].parse::<i32>().map_err(|_| bad())?),
        None => (s, 0),
    };
    let (neg, m) = match mantissa.strip_prefix('-') {
        Some(m) => (true, m),
        None => (false, mantissa),
    };
    let (int, frac) = m.split_once('.').unwrap_or((m, ""));
    let digits = |t: &str| t.bytes().all(|b| b.is_ascii_digit());
    if int.is_empty() && frac.is_empty() || !digits(int) || !digits(frac) || exp.abs() > 4000 {
        return Err(bad());
    }
    let n: Integer = format!("{int}{frac}").parse().map_err(|_| bad())?;
    let e = exp - frac.len() as i32;
    let pow10 = |k: u32| Integer::from(Integer::u_pow_u(10, k));
    let q = if e >= 0 {
        Rational::from(n * pow10(e as u32))
    } else {
        Rational::from((n, pow10((-e) as u32)))
    };
    Ok(if neg { -q } else { q })
}

/// Parses `"p"` or `"p/q"`: optional `-`, decimal digits, `q > 0`. No spaces, no `+`, no decimals.
pub fn parse_rational_string(s: &str) -> Result<Rational, NumberError> {
    let bad = || NumberError::BadRationalString(s.to_string());
    let digits = |t: &str| !t.is_empty() && t.bytes().all(|b| b.is_ascii_digit());
    let (num, den) = match s.split_once('/') {
        Some((n, d)) => (n, Some(d)),
        None => (s, None),
    };
    let unsigned = num.strip_prefix('-').unwrap_or(num);
    if !digits(unsigned) || den.is_some_and(|d| !digits(d)) {
        return Err(bad());
    }
    let n: Integer = num.parse().map_err(|_| bad())?;
    let d: Integer = match den {
        Some(d) => d.parse().map_err(|_| bad())?,
        None => Integer::from(1),
    };
    if d == 0 {
        return Err(NumberError::ZeroDenominator(s.to_string()));
    }
    Ok(Rational::from((n, d)))
}

/// The canonical output form `"p/q"`: lowest terms, sign on the numerator, `q` always written.
pub fn rational_string(q: &Rational) -> String {
    format!("{}/{}", q.numer(), q.denom())
}

/// `q` as a JSON string in the form of [`rational_string`].
pub fn rational_json(q: &Rational) -> Value {
    Value::String(rational_string(q))
}

/// Exact points (vertices) as JSON, `[[x, y, z], ...]`, every coordinate written by
/// `coord`: [`rational_json`] for scene files and checkpoints, a format's own rule elsewhere.
pub fn points_json(
    points: impl IntoIterator<Item = impl Borrow<[Rational; 3]>>,
    coord: impl Fn(&Rational) -> Value,
) -> Value {
    Value::Array(
        points
            .into_iter()
            .map(|p| Value::Array(p.borrow().iter().map(&coord).collect()))
            .collect(),
    )
}

/// The f64 nearest to `q`, ties to even, with IEEE subnormals and overflow to infinity.
///
/// MPFR rounds once to 53 bits with an unbounded exponent; `subnormalize_ieee_round` then redoes
/// the rounding in the subnormal range using the first rounding's direction, so there is no
/// double-rounding error. Zero is +0.0.
pub fn rational_to_f64(q: &Rational) -> f64 {
    if q.is_zero() {
        return 0.0;
    }
    let (mut f, dir) = Float::with_val_round(53, q, Round::Nearest);
    f.subnormalize_ieee_round(dir, Round::Nearest);
    f.to_f64()
}

/// Common-denominator form of rationals: `(n, l)` with `q[i] = n[i] / l`, `l > 0` the lcm of the
/// denominators. Exact.
pub fn over_common_denominator<const N: usize>(q: &[Rational; N]) -> ([Integer; N], Integer) {
    let mut l = Integer::from(1);
    for x in q {
        l.lcm_mut(x.denom());
    }
    let n = std::array::from_fn(|i| q[i].numer() * Integer::from(&l / q[i].denom()));
    (n, l)
}

/// Exact value of a finite f64.
pub fn f64_to_rational(x: f64) -> Option<Rational> {
    Rational::from_f64(x)
}

/// The exact value of an f64 that is finite by construction (a checked input, a coordinate the
/// engine computed, a rounded output): the one place where a float becomes an exact rational
/// without a check. Panics on NaN or an infinity, which would be a bug upstream; input readers
/// use `f64_to_rational` or their own checks and report the field instead.
pub fn exact_f64(x: f64) -> Rational {
    Rational::from_f64(x).expect("an f64 of the engine is finite")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimals_are_parsed_exactly() {
        let q = |s: &str| parse_decimal_exact(s).unwrap();
        assert_eq!(q("37.5"), Rational::from((75, 2)));
        assert_eq!(q("0.1"), Rational::from((1, 10)));
        assert_eq!(q("-2"), Rational::from(-2));
        assert_eq!(q("1e-3"), Rational::from((1, 1000)));
        assert_eq!(q("2.5E2"), Rational::from(250));
        assert_eq!(q(".5"), Rational::from((1, 2)));
        assert_eq!(q("3/80"), Rational::from((3, 80)));
        for bad in ["", ".", "1.2.3", "1e", "abc", "1,5", "--1", "1e99999"] {
            assert!(parse_decimal_exact(bad).is_err(), "{bad}");
        }
    }

    /// Independent check of round-to-nearest-even: the result is an f64 `f` with no f64 strictly
    /// closer to `q`, and on a tie its significand is even.
    fn check_rne(q: &Rational) {
        let f = rational_to_f64(q);
        assert!(f.is_finite());
        let fr = Rational::from_f64(f).unwrap();
        let err = Rational::from(&fr - q).abs();
        for nb in [f.next_up(), f.next_down()] {
            if !nb.is_finite() {
                continue;
            }
            let e2 = Rational::from(&Rational::from_f64(nb).unwrap() - q).abs();
            assert!(err <= e2, "{q} -> {f} but {nb} is closer");
            if err == e2 {
                assert_eq!(f.to_bits() & 1, 0, "tie at {q} not to even");
            }
        }
    }

    #[test]
    fn parse_forms() {
        assert_eq!(
            parse_rational_string("-3/6").unwrap(),
            Rational::from((-1, 2))
        );
        assert_eq!(parse_rational_string("7").unwrap(), Rational::from(7));
        for bad in [
            "", "-", "1/", "/2", "+1", "1.5", "1/-2", " 1", "1/2/3", "0x1",
        ] {
            assert!(parse_rational_string(bad).is_err(), "{bad:?}");
        }
        assert_eq!(
            parse_rational_string("1/0"),
            Err(NumberError::ZeroDenominator("1/0".into()))
        );
        assert_eq!(
            parse_json_number("0.1").unwrap(),
            Rational::from((3602879701896397u64, 36028797018963968u64))
        );
        assert!(matches!(
            parse_json_number("1e400"),
            Err(NumberError::NotFinite(_))
        ));
    }

    #[test]
    fn output_string_form() {
        assert_eq!(rational_string(&Rational::from(3)), "3/1");
        assert_eq!(rational_string(&Rational::from(0)), "0/1");
        assert_eq!(rational_string(&Rational::from((4, -6))), "-2/3");
    }

    #[test]
    fn rounding_is_nearest_even() {
        // 1/3 truncates and rounds differently.
        let third = Rational::from((1, 3));
        check_rne(&third);
        // Exact tie between 1 and 1 + 2^-52: rounds to the even one (1.0).
        let tie = Rational::from(1) + Rational::from((1, 1u64 << 53));
        assert_eq!(rational_to_f64(&tie), 1.0);
        let tie_up = Rational::from(1) + Rational::from((3, 1u64 << 53));
        assert_eq!(rational_to_f64(&tie_up), 1.0 + 2.0 * f64::EPSILON);
        // Subnormal range: 3/2 of the smallest subnormal is a tie between 1 and 2 ulps -> 2.
        let tiny = Rational::from_f64(f64::from_bits(1)).unwrap();
        assert_eq!(
            rational_to_f64(&(tiny.clone() * Rational::from((3, 2)))),
            f64::from_bits(2)
        );
        assert_eq!(
            rational_to_f64(&(tiny * Rational::from((5, 4)))),
            f64::from_bits(1)
        );
        // Truncation differs from rounding here:
        let q = Rational::from((1, 10));
        assert_ne!(q.to_f64(), rational_to_f64(&q));
        // A pseudo-random sweep (fixed LCG: portable).
        let mut s: u64 = 0x9E3779B97F4A7C15;
        for _ in 0..2000 {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let n = (s >> 11) as i64 - (1 << 52);
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let d = (s >> 40) | 1;
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let shift = (s >> 58) as i32 * 20 - 600;
            let mut q = Rational::from((n, d));
            if shift >= 0 {
                q <<= shift as u32;
            } else {
                q >>= (-shift) as u32;
            }
            check_rne(&q);
        }
    }
}
