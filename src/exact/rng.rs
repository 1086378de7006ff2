//! The portable pseudo-random generator behind everything that follows from a seed:
//! xoshiro256** (Blackman and Vigna, 2018) seeded through SplitMix64, as published.
//!
//! `seed_from_u64(s)`: the state words `s[0]`, `s[1]`, `s[2]`, `s[3]` are SplitMix64's outputs 0, 1, 2, 3
//! from state s, in that order. "The top b bits" of an output x means `x >> (64 - b)`.
//!
//! Only integer operations on u64 (wrapping), so every machine gives the same stream; the
//! reference-vector test pins it. Values are turned into exact rationals by the callers (never
//! through floating-point arithmetic).

/// xoshiro256** state.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Xoshiro256StarStar {
    s: [u64; 4],
}

fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Output number `i` (from 0) of SplitMix64 started at `seed`, computed directly: SplitMix64's
/// state after i + 1 steps is `seed + (i + 1) * 0x9E3779B97F4A7C15` (wrapping).
pub fn splitmix64_output(seed: u64, i: u64) -> u64 {
    let mut state = seed.wrapping_add(i.wrapping_mul(0x9E37_79B9_7F4A_7C15));
    splitmix64(&mut state)
}

impl Xoshiro256StarStar {
    /// The generator whose state is the first four SplitMix64 outputs from `seed`.
    pub fn seed_from_u64(seed: u64) -> Self {
        let mut sm = seed;
        Xoshiro256StarStar {
            s: std::array::from_fn(|_| splitmix64(&mut sm)),
        }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let result = s[1].wrapping_mul(5).rotate_left(7).wrapping_mul(9);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// A uniform integer in `[0, 2^bits)` (the top bits of the next output), `bits <= 64`.
    pub fn next_bits(&mut self, bits: u32) -> u64 {
        if bits == 0 {
            0
        } else {
            self.next_u64() >> (64 - bits)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix64_output_is_the_sequence() {
        let mut state = 0xDEAD_BEEF_u64;
        for i in 0..5 {
            assert_eq!(splitmix64_output(0xDEAD_BEEF, i), splitmix64(&mut state));
        }
    }

    /// Reference vectors from an independent Python implementation of the published algorithms.
    #[test]
    fn reference_vectors() {
        for (seed, first) in [
            (
                0,
                [
                    0x99ec5f36cb75f2b4,
                    0xbf6e1f784956452a,
                    0x1a5f849d4933e6e0,
                    0x6aa594f1262d2d2c,
                ],
            ),
            (
                42,
                [
                    0x15780b2e0c2ec716,
                    0x6104d9866d113a7e,
                    0xae17533239e499a1,
                    0xecb8ad4703b360a1,
                ],
            ),
        ] {
            let mut g = Xoshiro256StarStar::seed_from_u64(seed);
            let v: Vec<u64> = (0..4).map(|_| g.next_u64()).collect();
            assert_eq!(v, first, "seed {seed}");
        }
    }
}
