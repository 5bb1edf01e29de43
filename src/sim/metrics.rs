//! Run metrics (`metrics.json`): per robot, measured on the true motion at the control rate.

use serde::Serialize;

/// A |y| below this fraction of the constraint circle's radius counts as "not turning" and
/// neither starts nor ends a turn. 10 % of `T1 amax` is 0.005 m/s: at
/// Vmax a turn rate of 0.1 rad/s, a heading change of 0.01 rad in a period. Below it a wobble
/// neither bends the path visibly nor costs speed (two robots flying side by side at a relative
/// speed of a few mm/s nudge each other's exact cones by ±0.001 m/s every period); chattering
/// between band edges uses the whole circle, |y| near `T1 amax`.
pub const TURN_THRESHOLD_FRACTION: f64 = 0.1;

/// Sign changes of the decision's y (the turn rate, (24)) whose |y| is above
/// [`TURN_THRESHOLD_FRACTION`] of the constraint circle's radius, however small the turn that
/// follows: the one definition behind `metrics.json`'s `turn_sign_changes` and the count the
/// claims report beside the heading reversals.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct TurnSigns {
    last: f64,
    changes: u32,
}

impl TurnSigns {
    /// Takes one period's decision `y` with the constraint circle's `radius`.
    pub fn observe(&mut self, y: f64, radius: f64) {
        if y.abs() > TURN_THRESHOLD_FRACTION * radius {
            let sign = y.signum();
            if self.last != 0.0 && sign != self.last {
                self.changes += 1;
            }
            self.last = sign;
        }
    }

    /// The sign changes so far.
    pub fn changes(&self) -> u32 {
        self.changes
    }
}

/// Metrics of one robot.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RobotMetrics {
    /// Name.
    pub name: String,
    /// Whether it is at its goal (within the tolerance) at the end of the run.
    pub reached_goal: bool,
    /// When it arrived for good: the start of its last stay within the tolerance, which lasted
    /// to the end (`null`: not at its goal at the end).
    pub time_to_goal_s: Option<f64>,
    /// Distance from its centre to its goal at the end of the run.
    pub final_distance_to_goal_m: f64,
    /// Distance travelled until it arrived for good (or until the run ended).
    pub path_length_m: f64,
    /// Its first contact with an obstacle or another robot (`null`: none). See
    /// `[sim] on_contact`.
    pub contact: Option<super::Contact>,
    /// Least clearance between its true disc and any true obstacle or robot within sensor
    /// range (`null`: nothing ever came within range); negative: overlap.
    pub min_clearance_m: Option<f64>,
    /// Number of collision events (a new touch with an obstacle or robot: closer than 1 µm).
    pub collisions: u32,
    /// Largest speed.
    pub max_speed_mps: f64,
    /// Largest acceleration (mean over each control step; a step in which a contact stopped or
    /// pushed the robot is an impact, not its control, and is left out).
    pub max_accel_mps2: f64,
    /// Planning periods that ended in the braking emergency.
    pub emergency_steps: u32,
    /// Mean |Δq̈d| / T1 over the periods.
    pub mean_abs_jerk_mps3: f64,
    /// Sign changes of the heading's turn rate, per period (chattering measure).
    pub turn_sign_changes: u32,
}

/// Timing of `decide` calls, microseconds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DecideTiming {
    /// Median.
    pub median: f64,
    /// 99th percentile.
    pub p99: f64,
}

/// Metrics of a whole run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Metrics {
    /// Scenario name.
    pub scenario: String,
    /// Planner settings used.
    pub planner: crate::model::PlannerParams,
    /// Simulated time at the end.
    pub sim_time_s: f64,
    /// Per robot.
    pub robots: Vec<RobotMetrics>,
    /// Wall-clock timing of the planner (varies between runs; not part of determinism).
    pub decide_time_us: DecideTiming,
}

/// Wall-clock samples of the planner kept as counts in bins 1 % wide (log-spaced from 1 ns to
/// 1000 s), so that a run of any length or crowd keeps a fixed 17 KB and allocates nothing per
/// sample. The quantiles it gives are within 1 % of the samples' own.
#[derive(Debug, Clone)]
pub struct TimingHistogram {
    bins: Vec<u64>,
    count: u64,
}

/// Bins per factor of 10.
const BINS_PER_DECADE: f64 = 231.0; // 10^(1/231) = 1.0100
/// The lower edge of bin 0, µs.
const SMALLEST_US: f64 = 1e-3;
/// Decades covered, from [`SMALLEST_US`].
const DECADES: f64 = 12.0;
/// The last bin (the bins are `0..=BINS`).
const BINS: usize = (BINS_PER_DECADE * DECADES) as usize;

impl Default for TimingHistogram {
    fn default() -> Self {
        TimingHistogram { bins: vec![0; BINS + 1], count: 0 }
    }
}

impl TimingHistogram {
    /// Counts one sample (µs; below the range it counts in the first bin, above in the last).
    pub fn add(&mut self, us: f64) {
        self.add_to_bin(Self::bin_of(us));
    }

    /// The bin sample `us` counts in ([`TimingHistogram::add`]).
    pub fn bin_of(us: f64) -> u32 {
        let k = if us > SMALLEST_US { (crate::math::log10(us / SMALLEST_US) * BINS_PER_DECADE) as usize } else { 0 };
        k.min(BINS) as u32
    }

    /// Counts one sample in bin `k` (from [`TimingHistogram::bin_of`]).
    pub fn add_to_bin(&mut self, k: u32) {
        self.bins[k as usize] += 1;
        self.count += 1;
    }

    /// Median and p99 (the geometric middle of the bin that holds the sample of that rank;
    /// zero when empty).
    pub fn timing(&self) -> DecideTiming {
        if self.count == 0 {
            return DecideTiming { median: 0.0, p99: 0.0 };
        }
        let at = |q: f64| {
            let rank = ((self.count - 1) as f64 * q).round() as u64;
            let mut seen = 0;
            let k = self
                .bins
                .iter()
                .position(|&c| {
                    seen += c;
                    seen > rank
                })
                .unwrap_or(self.bins.len() - 1);
            SMALLEST_US * crate::math::powf(10.0, (k as f64 + 0.5) / BINS_PER_DECADE)
        };
        DecideTiming { median: at(0.5), p99: at(0.99) }
    }
}

impl DecideTiming {
    /// Median and p99 of samples (zero when empty).
    pub fn from_samples(mut samples: Vec<f64>) -> Self {
        if samples.is_empty() {
            return DecideTiming { median: 0.0, p99: 0.0 };
        }
        samples.sort_by(f64::total_cmp);
        let at = |q: f64| samples[((samples.len() - 1) as f64 * q).round() as usize];
        DecideTiming { median: at(0.5), p99: at(0.99) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_histogram_quantiles_are_within_one_percent() {
        let samples: Vec<f64> = (1..=5000).map(|i| 0.37 * (i as f64).powf(1.7)).collect();
        let mut h = TimingHistogram::default();
        for &x in samples.iter().rev() {
            h.add(x);
        }
        let (exact, binned) = (DecideTiming::from_samples(samples), h.timing());
        for (e, b) in [(exact.median, binned.median), (exact.p99, binned.p99)] {
            assert!((b / e - 1.0).abs() < 0.01, "{b} vs {e}");
        }
        assert_eq!(TimingHistogram::default().timing(), DecideTiming { median: 0.0, p99: 0.0 });
        let mut tiny = TimingHistogram::default();
        for x in [0.0, 0.0, -1.0, 1e9] {
            tiny.add(x);
        }
        assert!(tiny.timing().median < 2e-3 && tiny.timing().p99 > 1e8, "out of range: the end bins");
    }
}
