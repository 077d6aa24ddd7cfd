//! Playback: which frame is shown, whether it plays, and how fast. Plain data,
//! so it is tested without a window.

/// The slowest and fastest playback, in steps a second.
pub const SPEEDS: [f64; 6] = [0.25, 0.5, 1.0, 2.0, 4.0, 8.0];

#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Player {
    frame: usize,
    frames: usize,
    playing: bool,
    /// An index into [`SPEEDS`].
    speed: usize,
    /// Seconds played since the last step.
    carry: f64,
    /// The wall-clock time of the last tick while playing.
    #[serde(skip)]
    clock: Option<f64>,
}

impl Default for Player {
    fn default() -> Self {
        Player::new(1)
    }
}

impl Player {
    /// A player over `frames` frames (at least one), on the first, paused, at
    /// 2 steps a second.
    pub fn new(frames: usize) -> Self {
        Player {
            frame: 0,
            frames: frames.max(1),
            playing: false,
            speed: 3,
            carry: 0.0,
            clock: None,
        }
    }

    pub fn frame(&self) -> usize {
        self.frame
    }

    pub fn frames(&self) -> usize {
        self.frames
    }

    pub fn is_playing(&self) -> bool {
        self.playing
    }

    pub fn is_last(&self) -> bool {
        self.frame + 1 == self.frames
    }

    /// Steps a second.
    pub fn speed(&self) -> f64 {
        SPEEDS[self.speed]
    }

    pub fn seek(&mut self, f: usize) {
        self.frame = f.min(self.frames - 1);
        self.carry = 0.0;
        if self.is_last() {
            self.playing = false;
        }
    }

    pub fn pause(&mut self) {
        self.playing = false;
    }

    pub fn first(&mut self) {
        self.playing = false;
        self.seek(0);
    }

    pub fn last(&mut self) {
        self.playing = false;
        self.seek(self.frames - 1);
    }

    pub fn forward(&mut self) {
        self.playing = false;
        self.seek(self.frame + 1);
    }

    pub fn back(&mut self) {
        self.playing = false;
        self.seek(self.frame.saturating_sub(1));
    }

    /// Play from here (from the start if at the end), or pause.
    pub fn toggle(&mut self) {
        if self.playing {
            self.playing = false;
        } else {
            if self.is_last() {
                self.seek(0);
            }
            self.playing = true;
            self.carry = 0.0;
            self.clock = None;
        }
    }

    pub fn faster(&mut self) {
        self.speed = (self.speed + 1).min(SPEEDS.len() - 1);
    }

    pub fn slower(&mut self) {
        self.speed = self.speed.saturating_sub(1);
    }

    /// Advances playback by `dt` seconds; returns whether the frame changed.
    pub fn tick(&mut self, dt: f64) -> bool {
        if !self.playing {
            return false;
        }
        self.carry += dt.max(0.0);
        let period = 1.0 / self.speed();
        let mut moved = false;
        while self.carry >= period && !self.is_last() {
            self.carry -= period;
            self.frame += 1;
            moved = true;
        }
        if self.is_last() {
            self.playing = false;
            self.carry = 0.0;
        }
        moved
    }

    /// Advances playback to the wall-clock time `now`, in seconds: as many
    /// steps as the time since the last tick holds, however irregular the
    /// wake-ups, so that playback keeps to its speed. A gap of over two
    /// seconds (the window was asleep) counts as two.
    pub fn tick_at(&mut self, now: f64) -> bool {
        if !self.playing {
            self.clock = None;
            return false;
        }
        let dt = self.clock.map_or(0.0, |t| (now - t).clamp(0.0, 2.0));
        self.clock = Some(now);
        self.tick(dt)
    }

    /// Seconds until the next step while playing (to schedule a repaint).
    pub fn until_next(&self) -> Option<f64> {
        self.playing.then(|| (1.0 / self.speed() - self.carry).max(0.0))
    }

    /// After an edit the trace changes length. Stay at the same place within
    /// the same phase: the same build step, or the same query step, clamped.
    /// `old` and `new` are (build steps, query steps). The last frame stays
    /// the last: the end of what the edit changed.
    pub fn retarget(&mut self, old: (usize, usize), new: (usize, usize)) {
        let f = self.frame;
        let target = if f == 0 {
            0
        } else if f == old.0 + old.1 {
            new.0 + new.1
        } else if f <= old.0 {
            // In the build: keep the build step if the build still has it.
            f.min(new.0.max(1)).min(new.0 + new.1)
        } else {
            // In the query: keep the offset into the query.
            new.0 + (f - old.0).min(new.1)
        };
        self.frames = 1 + new.0 + new.1;
        self.frame = target.min(self.frames - 1);
        if self.is_last() {
            self.playing = false;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_and_clamps() {
        let mut p = Player::new(5);
        p.back();
        assert_eq!(p.frame(), 0);
        p.forward();
        p.forward();
        assert_eq!(p.frame(), 2);
        p.last();
        assert_eq!(p.frame(), 4);
        p.forward();
        assert_eq!(p.frame(), 4);
        p.first();
        assert_eq!(p.frame(), 0);
        p.seek(99);
        assert_eq!(p.frame(), 4);
    }

    #[test]
    fn plays_at_its_speed_and_stops_at_the_end() {
        let mut p = Player::new(10);
        assert_eq!(p.speed(), 2.0);
        p.toggle();
        assert!(p.is_playing());
        assert!(!p.tick(0.4));
        assert!(p.tick(0.2)); // 0.6 s at 2 steps a second: one step
        assert_eq!(p.frame(), 1);
        p.faster(); // 4 a second
        p.tick(1.0);
        assert_eq!(p.frame(), 5);
        p.tick(100.0);
        assert_eq!(p.frame(), 9);
        assert!(!p.is_playing(), "it stops at the last frame");
        p.toggle();
        assert_eq!(p.frame(), 0, "play at the end starts again");
        for _ in 0..10 {
            p.slower();
        }
        assert_eq!(p.speed(), 0.25);
        for _ in 0..10 {
            p.faster();
        }
        assert_eq!(p.speed(), 8.0);
        // Any manual step pauses.
        p.forward();
        assert!(!p.is_playing());
    }

    /// egui wakes an idle window late and unevenly: playback follows the
    /// clock, not the number of wake-ups.
    #[test]
    fn plays_by_the_wall_clock_whatever_the_wake_ups() {
        let mut p = Player::new(1000);
        p.toggle();
        // Wake-ups 50 to 700 ms apart, from a fixed seed, over 20 s.
        let mut rng = crate::rng::SplitMix64::new(7);
        let mut t = 100.0;
        p.tick_at(t);
        let mut wakeups = 0;
        while t < 120.0 {
            t += 0.05 + 0.65 * rng.unit();
            p.tick_at(t);
            wakeups += 1;
        }
        let want = ((t - 100.0) * 2.0).floor() as usize;
        assert_eq!(p.frame(), want, "{wakeups} wake-ups in {:.1} s", t - 100.0);
        assert!((39..=42).contains(&p.frame()));
        // Paused, the clock does not run; playing again starts from now.
        p.toggle();
        p.tick_at(t + 50.0);
        p.toggle();
        p.tick_at(t + 60.0);
        assert_eq!(p.frame(), want);
        p.tick_at(t + 60.5);
        assert_eq!(p.frame(), want + 1);
        // A long sleep counts as two seconds: four steps, not a jump.
        p.tick_at(t + 600.0);
        assert_eq!(p.frame(), want + 5);
    }

    #[test]
    fn retarget_keeps_the_place_in_its_phase() {
        // Build 10, query 20: frame 15 is query step 5.
        let mut p = Player::new(31);
        p.seek(15);
        p.retarget((10, 20), (12, 30));
        assert_eq!(p.frame(), 17, "same query step after a longer build");
        p.retarget((12, 30), (12, 3));
        assert_eq!(p.frame(), 15, "clamped to the shorter query");
        assert_eq!(p.frames(), 16);
        p.seek(4);
        p.retarget((12, 3), (2, 3));
        assert_eq!(p.frame(), 2, "a build step past the new build's end goes to its end");
        p.seek(0);
        p.retarget((2, 3), (7, 7));
        assert_eq!(p.frame(), 0);
        // The last frame stays the last, longer or shorter, with or without a
        // query (an image quadtree has only a build: 661 of 661 was 661 of 677).
        let mut p = Player::new(661);
        p.last();
        p.retarget((660, 0), (676, 0));
        assert_eq!((p.frame() + 1, p.frames()), (677, 677));
        p.retarget((676, 0), (600, 0));
        assert_eq!((p.frame() + 1, p.frames()), (601, 601));
        let mut p = Player::new(31);
        p.last();
        p.retarget((10, 20), (10, 25));
        assert!(p.is_last());
    }
}
