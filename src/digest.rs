//! A numeric golden: a 64-bit FNV-1a digest of a trajectory's exact bits, so that any drift in
//! the simulation is caught without a GPU.

/// Running FNV-1a over the IEEE-754 bits of the values added.
#[derive(Debug, Clone, Copy)]
pub struct TrajectoryDigest(u64);

impl Default for TrajectoryDigest {
    fn default() -> Self {
        TrajectoryDigest(0xcbf2_9ce4_8422_2325)
    }
}

impl TrajectoryDigest {
    /// Adds values.
    pub fn add(&mut self, values: &[f64]) {
        for v in values {
            for b in v.to_bits().to_le_bytes() {
                self.0 ^= u64::from(b);
                self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
            }
        }
    }

    /// The digest so far.
    pub fn value(&self) -> u64 {
        self.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_bit_changes_the_digest() {
        let mut a = TrajectoryDigest::default();
        let mut b = TrajectoryDigest::default();
        a.add(&[1.0, 2.0]);
        b.add(&[1.0, f64::from_bits(2.0f64.to_bits() + 1)]);
        assert_ne!(a.value(), b.value(), "last-bit change is caught");
    }
}
