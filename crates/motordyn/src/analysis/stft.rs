//! The short-time Fourier transform of a non-stationary record (docs/model.md §11.3): Hann
//! segments of the largest power of two of samples within one second, 75 % overlap (a hop of a
//! quarter segment), lengthened for a long record so that it holds at most
//! [`MAX_FRAMES`] frames; each frame is the amplitude spectrum of its segment (mean removed,
//! divided by the Hann window's coherent gain 1/2). It runs as the record streams, holding one
//! segment.

use realfft::RealFftPlanner;
use serde::Serialize;
use std::collections::VecDeque;
use std::f64::consts::PI;
use std::sync::Arc;

/// The most frames a spectrogram keeps.
pub const MAX_FRAMES: u64 = 2000;

/// Segment, hop and frequency range.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StftSettings {
    /// Samples per segment.
    pub segment: usize,
    /// Samples between the starts of successive segments.
    pub hop: usize,
    /// The highest frequency kept, Hz.
    pub max_hz: f64,
}

impl StftSettings {
    /// The documented choice for a record of `samples` at `sample_rate_hz`, kept to `max_hz`.
    pub fn for_record(sample_rate_hz: f64, samples: u64, max_hz: f64) -> Self {
        let within_second = (sample_rate_hz.floor() as u64).clamp(16, samples.max(16));
        let segment = 1usize << (63 - within_second.leading_zeros());
        let quarter = (segment / 4).max(1) as u64;
        let hop = quarter.max(samples.saturating_sub(segment as u64).div_ceil(MAX_FRAMES));
        StftSettings {
            segment,
            hop: hop as usize,
            max_hz,
        }
    }
}

/// The spectrogram of x and y.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Spectrogram {
    /// The settings it was made with.
    pub settings: StftSettings,
    /// Each frame's centre, s.
    pub times_s: Vec<f64>,
    /// Bin frequencies, Hz.
    pub frequency_hz: Vec<f64>,
    /// Amplitudes per frame and bin, x then y, in the signals' unit.
    pub amplitudes: [Vec<Vec<f32>>; 2],
}

/// The streaming STFT: push samples in time order, then [`StftBuilder::finish`].
pub struct StftBuilder {
    settings: StftSettings,
    window: Vec<f64>,
    buffer: VecDeque<(f64, f64, f64)>,
    since_frame: usize,
    bins: usize,
    fft: Arc<dyn realfft::RealToComplex<f64>>,
    out: Spectrogram,
}

impl std::fmt::Debug for StftBuilder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("StftBuilder")
            .field("settings", &self.settings)
            .finish()
    }
}

impl StftBuilder {
    /// A builder for a record sampled at `sample_rate_hz`.
    pub fn new(settings: StftSettings, sample_rate_hz: f64) -> Self {
        let n = settings.segment;
        let bins =
            (n / 2 + 1).min((settings.max_hz * n as f64 / sample_rate_hz).floor() as usize + 1);
        let mut planner = RealFftPlanner::<f64>::new();
        StftBuilder {
            settings,
            window: (0..n)
                .map(|i| 0.5 - 0.5 * (2.0 * PI * i as f64 / n as f64).cos())
                .collect(),
            buffer: VecDeque::with_capacity(n),
            since_frame: 0,
            bins,
            fft: planner.plan_fft_forward(n),
            out: Spectrogram {
                settings,
                times_s: Vec::new(),
                frequency_hz: (0..bins)
                    .map(|k| k as f64 * sample_rate_hz / n as f64)
                    .collect(),
                amplitudes: [Vec::new(), Vec::new()],
            },
        }
    }

    /// One sample at time `t` (s).
    pub fn push(&mut self, t: f64, x: f64, y: f64) {
        let n = self.settings.segment;
        if self.buffer.len() == n {
            self.buffer.pop_front();
        }
        self.buffer.push_back((t, x, y));
        self.since_frame += 1;
        let first = self.out.times_s.is_empty();
        if self.buffer.len() == n && (first || self.since_frame >= self.settings.hop) {
            self.since_frame = 0;
            self.frame();
        }
    }

    fn frame(&mut self) {
        let n = self.settings.segment;
        let mid = 0.5 * (self.buffer[0].0 + self.buffer[n - 1].0);
        self.out.times_s.push(mid);
        let mut output = self.fft.make_output_vec();
        for axis in 0..2 {
            let value = |s: &(f64, f64, f64)| if axis == 0 { s.1 } else { s.2 };
            let mean = self.buffer.iter().map(value).sum::<f64>() / n as f64;
            let mut input: Vec<f64> = self
                .buffer
                .iter()
                .zip(&self.window)
                .map(|(s, w)| (value(s) - mean) * w)
                .collect();
            self.fft
                .process(&mut input, &mut output)
                .expect("buffers come from the plan");
            self.out.amplitudes[axis].push(
                output[..self.bins]
                    .iter()
                    .enumerate()
                    .map(|(k, c)| {
                        let one_sided = if k == 0 || k == n / 2 { 1.0 } else { 2.0 };
                        (c.norm() * one_sided / (0.5 * n as f64)) as f32
                    })
                    .collect(),
            );
        }
    }

    /// The frames so far.
    pub fn finish(self) -> Spectrogram {
        self.out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_line_on_a_bin_reads_its_amplitude_and_frames_follow_the_hop() {
        let rate = 1024.0;
        let s = StftSettings::for_record(rate, 10 * 1024, 200.0);
        assert_eq!((s.segment, s.hop), (1024, 256));
        let mut b = StftBuilder::new(s, rate);
        for i in 0..10 * 1024 {
            let t = i as f64 / rate;
            b.push(t, 2.0 * (2.0 * PI * 50.0 * t).cos(), 0.5);
        }
        let g = b.finish();
        // (10240 - 1024)/256 + 1 frames.
        assert_eq!(g.times_s.len(), 37);
        let peak = g.amplitudes[0][5][50];
        assert!((peak as f64 - 2.0).abs() < 1e-6, "{peak}");
        assert!(g.amplitudes[1][5].iter().all(|a| a.abs() < 1e-9));
        // A long record keeps at most MAX_FRAMES frames.
        let long = StftSettings::for_record(2049.0, 7_376_400, 225.0);
        assert!((7_376_400 - long.segment as u64) / (long.hop as u64) < MAX_FRAMES);
    }
}
