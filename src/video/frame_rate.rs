//! Frame rates and how each format stores a frame's duration.

use super::VideoError;

/// Frames per second of a video: finite and positive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameRate {
    fps: f64,
}

impl FrameRate {
    /// The paper's real time: one frame per planning period T1 = 0.1 s.
    pub const PAPER_REAL_TIME: FrameRate = FrameRate { fps: 10.0 };

    /// The highest rate accepted, frames/s.
    pub const MAX_FPS: f64 = 1000.0;

    /// `fps` frames per second (at most [`FrameRate::MAX_FPS`]).
    pub fn new(fps: f64) -> Result<FrameRate, VideoError> {
        if !(fps.is_finite() && fps > 0.0) {
            Err(VideoError::BadFrameRate { fps })
        } else if fps > Self::MAX_FPS {
            Err(VideoError::FrameRateTooHigh { fps, max: Self::MAX_FPS })
        } else {
            Ok(FrameRate { fps })
        }
    }

    /// Real time for one frame every `frame_interval_s` of simulated time (a planning period,
    /// or `every` periods).
    pub fn real_time(frame_interval_s: f64) -> Result<FrameRate, VideoError> {
        FrameRate::new(1.0 / frame_interval_s)
    }

    /// Frames per second.
    pub fn fps(self) -> f64 {
        self.fps
    }

    /// The APNG frame delay `numerator / denominator` seconds: exact where the rate is a
    /// fraction with a denominator up to 1000 (10, 7.5, 29.97 frames/s), else the nearest
    /// millisecond.
    pub fn apng_delay(self) -> (u16, u16) {
        for seconds in 1..=1000u16 {
            let frames = self.fps * f64::from(seconds);
            if (frames - frames.round()).abs() < 1e-9 * frames && (1.0..=65535.0).contains(&frames.round()) {
                return (seconds, frames.round() as u16);
            }
        }
        let ms = (1000.0 / self.fps).round().clamp(1.0, 65535.0) as u16;
        let g = gcd(ms, 1000);
        (ms / g, 1000 / g)
    }

    /// The GIF frame delay in centiseconds (GIF's unit), at least 2: browsers show shorter
    /// delays as 10 cs, so a GIF plays at most 50 frames/s.
    pub fn gif_delay_cs(self) -> u16 {
        (100.0 / self.fps).round().clamp(2.0, 65535.0) as u16
    }
}

fn gcd(mut a: u16, mut b: u16) -> u16 {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a.max(1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn delays() {
        let ten = FrameRate::new(10.0).expect("10 fps");
        assert_eq!(ten.apng_delay(), (1, 10), "exact for whole rates");
        assert_eq!(ten.gif_delay_cs(), 10, "10 cs");
        let odd = FrameRate::new(7.5).expect("7.5 fps");
        assert_eq!(odd.apng_delay(), (2, 15), "7.5 frames/s is 2/15 s a frame");
        assert_eq!(FrameRate::new(1000.0 / 7.0).expect("ms").apng_delay(), (7, 1000), "nearest ms otherwise");
        assert_eq!(FrameRate::new(100.0).expect("100 fps").gif_delay_cs(), 2, "GIF floor of 2 cs");
        assert_eq!(FrameRate::real_time(0.1).expect("T1").apng_delay(), (1, 10), "1/0.1 rounds to 10");
        assert!(FrameRate::new(0.0).is_err() && FrameRate::new(f64::NAN).is_err(), "rejects 0 and NaN");
    }
}
