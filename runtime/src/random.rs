//! The C library's `rand()` as glibc computes it, so that `(random)` and the random conflict
//! strategy give CLIPS's numbers for the same seed (CLIPS calls `rand()`, seeded by
//! `(seed n)`, once per activation).

/// glibc's TYPE_3 additive feedback generator (`srand`/`rand`).
#[derive(Clone, Debug)]
pub struct CRand {
    state: Vec<u32>,
    index: usize,
}

impl CRand {
    /// `srand(seed)`.
    pub fn new(seed: u32) -> CRand {
        let mut r = vec![0u32; 34];
        r[0] = if seed == 0 { 1 } else { seed };
        for i in 1..31 {
            // r[i] = 16807 * r[i-1] % 2147483647, computed as glibc does (signed, no overflow).
            let prev = r[i - 1] as i32 as i64;
            let hi = prev / 127773;
            let lo = prev % 127773;
            let mut word = 16807 * lo - 2836 * hi;
            if word < 0 {
                word += 2147483647;
            }
            r[i] = word as u32;
        }
        for i in 31..34 {
            r[i] = r[i - 31];
        }
        let mut g = CRand {
            state: r,
            index: 34,
        };
        for _ in 0..310 {
            g.step();
        }
        g
    }

    fn step(&mut self) -> u32 {
        let i = self.index;
        let value = self.state[i - 31].wrapping_add(self.state[i - 3]);
        self.state.push(value);
        self.index += 1;
        if self.state.len() > 1024 {
            // Only the last 34 words are ever read again.
            let keep = self.state.split_off(self.state.len() - 34);
            self.state = keep;
            self.index = self.state.len();
        }
        value
    }

    /// The next `rand()`: a value in 0..=2147483647.
    pub fn next(&mut self) -> i32 {
        (self.step() >> 1) as i32
    }
}

impl Default for CRand {
    fn default() -> CRand {
        CRand::new(1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_glibc() {
        // glibc: srand(1); rand() -> 1804289383, 846930886, 1681692777, 1714636915, 1957747793
        let mut g = CRand::new(1);
        let first: Vec<i32> = (0..5).map(|_| g.next()).collect();
        assert_eq!(
            first,
            [1804289383, 846930886, 1681692777, 1714636915, 1957747793]
        );
        // srand(42) -> 71876166, 708592740, 1483128881 (values CLIPS's random strategy used)
        let mut g = CRand::new(42);
        assert_eq!(
            (0..3).map(|_| g.next()).collect::<Vec<_>>(),
            [71876166, 708592740, 1483128881]
        );
    }
}
