//! The event loop on a system that is not the wrist: a ball dropped from rest onto a floor
//! that returns a fraction `e` of its speed. Its closed form (uniform acceleration between
//! impacts, each flight `e` times as fast as the last) is the independent fact the
//! integration is held to.

use super::*;

const G: f64 = 9.81;
const DROP: f64 = 1.0;
const RESTITUTION: f64 = 0.8;

/// Impacts so far and the time of the last one.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Bounces {
    count: u32,
    last: f64,
}

/// Height and velocity `[h, v]`; the one indicator is the height.
struct Ball;

struct NoInputs;

impl InputSignal<()> for NoInputs {
    fn at(&self, _t: f64) {}
}

impl EventModel<2, 1, 1> for Ball {
    type Discrete = Bounces;
    type Hold = ();
    type Input = ();
    fn active(&self) -> usize {
        2
    }
    fn indicator_span(&self, _i: usize) -> (usize, usize) {
        (0, 2)
    }
    fn holds(&self, _s: &State<2, 1, Bounces>, _at: &()) -> [(); 1] {
        [()]
    }
    fn derivatives_held(
        &self,
        y: &[f64; 2],
        _: &[Bounces; 1],
        _: &(),
        _: &[(); 1],
        dy: &mut [f64; 2],
    ) {
        *dy = [y[1], -G];
    }
    fn event_indicators(
        &self,
        _t: f64,
        y: &[f64; 2],
        _: &[Bounces; 1],
        _: &(),
        _: &[(); 1],
    ) -> [f64; 1] {
        [y[0]]
    }
    fn event_indicator(
        &self,
        _i: usize,
        _t: f64,
        y: &[f64; 2],
        _: &[Bounces; 1],
        _: &(),
        _: &[(); 1],
    ) -> f64 {
        y[0]
    }
    fn switches_dynamics(_i: usize) -> bool {
        true
    }
    fn apply_events(&self, t: f64, s: &mut State<2, 1, Bounces>, _: &(), _: &[(); 1]) {
        if s.y[0] <= 0.0 && s.y[1] < 0.0 {
            s.y = [0.0, -RESTITUTION * s.y[1]];
            s.discrete[0] = Bounces {
                count: s.discrete[0].count + 1,
                last: t,
            };
        }
    }
    fn update_discrete(&self, _t: f64, _s: &mut State<2, 1, Bounces>, _: &()) {}
    fn same_dynamics(&self, a: &State<2, 1, Bounces>, b: &State<2, 1, Bounces>) -> bool {
        a == b
    }
    fn next_scheduled_event(&self, _d: &[Bounces; 1]) -> Option<f64> {
        None
    }
    fn next_indicator_kink(&self, _t: f64) -> f64 {
        f64::INFINITY
    }
    fn confine(&self, y: &mut [f64; 2]) {
        y[0] = y[0].max(0.0);
    }
    fn state_scales(&self) -> [f64; 2] {
        [1.0, 1.0]
    }
}

/// The closed form at `t`: impacts so far, the last one's time, height and velocity.
fn closed_form(t: f64) -> (u32, f64, f64, f64) {
    let mut impact = (2.0 * DROP / G).sqrt();
    if t < impact {
        return (0, 0.0, DROP - 0.5 * G * t * t, -G * t);
    }
    let mut speed = RESTITUTION * (2.0 * G * DROP).sqrt();
    let mut count = 1;
    loop {
        let flight = 2.0 * speed / G;
        if t < impact + flight {
            let s = t - impact;
            return (count, impact, speed * s - 0.5 * G * s * s, speed - G * s);
        }
        impact += flight;
        speed *= RESTITUTION;
        count += 1;
    }
}

/// Six impacts in 3 s at the closed form's times (within 1e-9 s) and the state between them
/// within 1e-9 m and m/s: DP5 integrates the parabola exactly but for rounding, so what is
/// left is the root search's.
#[test]
fn a_bouncing_ball_bounces_when_and_as_high_as_its_closed_form_says() {
    let mut core: Core<2, 1, Bounces, ()> = Core::new();
    let start = State {
        y: [DROP, 0.0],
        discrete: [Bounces::default()],
    };
    core.restart(&Ball, 0.0, start, &());
    let (mut y, mut d, mut copied) = ([0.0; 2], [Bounces::default()], [false]);
    for k in 1..=60 {
        let t = 0.05 * k as f64;
        core.advance_to(&Ball, &NoInputs, 1e-9, t).unwrap();
        core.write_state_at(&Ball, t, &mut y, &mut d, &mut copied);
        let (count, last, h, v) = closed_form(t);
        assert_eq!(d[0].count, count, "impacts by t = {t}");
        assert!(
            (d[0].last - last).abs() < 1e-9,
            "impact at {} s, not {last} s",
            d[0].last
        );
        assert!(
            (y[0] - h).abs() < 1e-9 && (y[1] - v).abs() < 1e-9,
            "t = {t}: {y:?}, not [{h}, {v}]"
        );
    }
    assert_eq!(d[0].count, 6, "six impacts in 3 s");
}
