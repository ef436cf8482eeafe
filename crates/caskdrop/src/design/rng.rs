//! A counter-based random number generator: the stream of sample `index` under `seed` is a pure
//! function of (seed, index), so a Monte Carlo study gives the same numbers on any number of
//! threads and in any order.

/// SplitMix64 finaliser (Steele, Lea and Flood, "Fast splittable pseudorandom number
/// generators", OOPSLA 2014): z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9;
/// z = (z ^ (z >> 27)) * 0x94d049bb133111eb; z ^ (z >> 31).
pub fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// Random stream of one sample: x_k = mix64(key + k * 0x9e3779b97f4a7c15), with
/// key = mix64(seed) ^ mix64(index + 0x632be59bd9b4e019) (SplitMix64 over a counter).
#[derive(Debug, Clone)]
pub struct CounterRng {
    key: u64,
    counter: u64,
}

impl CounterRng {
    /// The stream of sample `index` under `seed`.
    pub fn new(seed: u64, index: u64) -> Self {
        CounterRng {
            key: mix64(seed) ^ mix64(index.wrapping_add(0x632b_e59b_d9b4_e019)),
            counter: 0,
        }
    }

    /// Next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.counter = self.counter.wrapping_add(1);
        mix64(
            self.key
                .wrapping_add(self.counter.wrapping_mul(0x9e37_79b9_7f4a_7c15)),
        )
    }

    /// Uniform on the open interval (0, 1): u = (top 53 bits + 0.5) / 2^53.
    pub fn next_open01(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_key_same_stream_and_uniform_mean() {
        let mut a = CounterRng::new(7, 3);
        let mut b = CounterRng::new(7, 3);
        for _ in 0..10 {
            assert_eq!(a.next_u64(), b.next_u64());
        }
        assert_ne!(
            CounterRng::new(7, 4).next_u64(),
            CounterRng::new(7, 3).next_u64()
        );
        // mean of 1e5 uniforms: 0.5 within 5 standard errors (sd 1/sqrt(12 n) = 9.1e-4)
        let n = 100_000;
        let mut r = CounterRng::new(1, 0);
        let m: f64 = (0..n).map(|_| r.next_open01()).sum::<f64>() / n as f64;
        assert!((m - 0.5).abs() < 5.0 * 9.13e-4, "mean {m}");
    }
}
