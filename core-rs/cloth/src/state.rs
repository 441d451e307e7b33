//! One instance's particles ([`ClothState`]) and the fixed-step simulation ([`step`]).

use crate::def::{Solve, Tether};
use crate::{ClothDef, ClothError, MAX_COORD};
use gelenk_lanes::F4;

/// Smallest and largest skeleton scale magnitude [`step`] accepts (others are clamped).
pub const SCALE_RANGE: (f32, f32) = (1.0e-3, 1.0e3);

/// Below this squared length a link has no direction and is left alone for that iteration.
const MIN_LENGTH_SQUARED: f32 = 1.0e-20;

/// A sub-step is run when the accumulator is within this fraction of a step of it, so that
/// rounding in `dt` (1/144 s in `f32`) does not shift sub-steps into the next frame.
const STEP_SLACK: f64 = 1.0e-4;

/// The particles of one cloth instance. Made for one [`ClothDef`] (use it with that one; a cloth
/// with another particle or pin count is an error, one with the same counts is not detected).
#[derive(Debug, Clone)]
pub struct ClothState {
    /// Positions after the last sub-step.
    positions: Vec<[f32; 2]>,
    /// Positions one sub-step earlier: Verlet's implicit velocity is `positions − previous`.
    previous: Vec<[f32; 2]>,
    /// Pin positions given to the last call, one per pinned particle.
    pins_then: Vec<[f32; 2]>,
    /// Pin positions of the current call (scratch, so a step allocates nothing).
    pins_now: Vec<[f32; 2]>,
    /// Simulated time not yet run as a sub-step, in seconds (0 ≤ it < one sub-step).
    accumulator: f64,
    /// The sub-step length of the last call, for [`ClothState::write_display`].
    step_length: f64,
    /// Not placed yet: the first [`step`] resets the cloth onto its pins.
    fresh: bool,
}

/// What one [`step`] call did.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StepReport {
    /// Sub-steps run.
    pub steps: u32,
    /// Seconds of simulated time dropped because the call would have run more than
    /// [`Params::max_steps`](crate::Params::max_steps) sub-steps.
    pub dropped: f32,
    /// The pins jumped farther than [`ClothDef::teleport_distance`] × scale, and the whole cloth
    /// was moved with them.
    pub teleported: bool,
}

impl ClothState {
    /// A state at the rest shape. It is not placed: the first [`step`] calls
    /// [`reset`](Self::reset) with that step's pins, so a new instance starts hanging from its
    /// pins wherever they are.
    pub fn new(def: &ClothDef) -> Self {
        let pinned = def.pinned().len();
        Self {
            positions: def.rest().to_vec(),
            previous: def.rest().to_vec(),
            pins_then: vec![[0.0; 2]; pinned],
            pins_now: vec![[0.0; 2]; pinned],
            accumulator: 0.0,
            step_length: 1.0 / def.params().step_rate as f64,
            fresh: true,
        }
    }

    /// Puts the cloth at rest relative to its pins, with no velocity.
    ///
    /// `pins` is either one position per particle (the mesh skinned without physics: the
    /// cloth takes exactly that shape, which also covers mirrored and non-uniformly scaled
    /// skeletons), or one per pinned particle in [`ClothDef::pinned`] order (the rest shape
    /// is scaled by `scale` and rotated and moved to best fit the pins, weighted by pin weight;
    /// without pins it is the rest shape times `scale`).
    pub fn reset(&mut self, def: &ClothDef, pins: &[[f32; 2]], scale: f32) -> Result<(), ClothError> {
        self.check(def)?;
        let scale = check_scale(scale)?;
        let full = load_pins(def, pins, &mut self.pins_now)?;
        self.place(def, pins, full, scale);
        Ok(())
    }

    fn place(&mut self, def: &ClothDef, pins: &[[f32; 2]], full: bool, scale: f32) {
        if full {
            for (p, q) in self.positions.iter_mut().zip(pins) {
                *p = clamp_point(*q);
            }
        } else {
            let (cr, cp, cos, sin) = fit(def, &self.pins_now);
            let s = scale as f64;
            for (p, r) in self.positions.iter_mut().zip(def.rest()) {
                let (x, y) = ((r[0] as f64 - cr[0]) * s, (r[1] as f64 - cr[1]) * s);
                *p = clamp_point([(cp[0] + x * cos - y * sin) as f32, (cp[1] + x * sin + y * cos) as f32]);
            }
        }
        for (&i, q) in def.pinned().iter().zip(&self.pins_now) {
            if def.pin_weights()[i as usize] >= 1.0 {
                self.positions[i as usize] = *q;
            }
        }
        self.previous.copy_from_slice(&self.positions);
        self.pins_then.copy_from_slice(&self.pins_now);
        self.accumulator = 0.0;
        self.fresh = false;
    }

    /// Positions after the last sub-step, in particle order.
    pub fn positions(&self) -> &[[f32; 2]] {
        &self.positions
    }

    /// Positions one sub-step before that.
    pub fn previous(&self) -> &[[f32; 2]] {
        &self.previous
    }

    /// Simulated time not yet run as a sub-step, in seconds.
    pub fn accumulator(&self) -> f64 {
        self.accumulator
    }

    /// Writes the positions to draw now into `out` (one per particle): the last sub-step carried
    /// forward by its velocity over the time not yet simulated, and hard pins exactly at the pin
    /// positions of the last call. Sub-steps land on some display frames and not on others;
    /// this keeps the cloth moving smoothly at any frame rate, in step with the bones.
    pub fn write_display(&self, def: &ClothDef, out: &mut [[f32; 2]]) -> Result<(), ClothError> {
        self.check(def)?;
        if out.len() != self.positions.len() {
            return Err(ClothError::OutputCount { count: out.len(), particles: self.positions.len() });
        }
        let ahead = (self.accumulator / self.step_length).clamp(0.0, 1.0) as f32;
        for ((o, p), q) in out.iter_mut().zip(&self.positions).zip(&self.previous) {
            *o = clamp_point([p[0] + (p[0] - q[0]) * ahead, p[1] + (p[1] - q[1]) * ahead]);
        }
        if !self.fresh {
            for (&i, q) in def.pinned().iter().zip(&self.pins_then) {
                if def.pin_weights()[i as usize] >= 1.0 {
                    out[i as usize] = *q;
                }
            }
        }
        Ok(())
    }

    fn check(&self, def: &ClothDef) -> Result<(), ClothError> {
        if self.positions.len() != def.len() || self.pins_then.len() != def.pinned().len() {
            return Err(ClothError::StateMismatch {
                state: self.positions.len(),
                state_pinned: self.pins_then.len(),
                cloth: def.len(),
                cloth_pinned: def.pinned().len(),
            });
        }
        Ok(())
    }
}

/// Advances `state` by `dt · time_scale` seconds of simulated time, in whole sub-steps of
/// `1 / step_rate` (the rest carries over to the next call), with the pins at `pins` (see
/// [`ClothState::reset`] for the two accepted lengths) and lengths and accelerations multiplied
/// by the skeleton `scale` (its magnitude: a mirrored skeleton has the same gravity).
///
/// Within one call the pins move linearly from the last call's positions to these, so a
/// frame that runs several sub-steps does not jerk. If the pins' mean moved farther than the
/// cloth's size ([`ClothDef::teleport_distance`] × scale) since the last call, every particle is first moved
/// by that mean (velocities kept): a teleport, not a fling. When no whole sub-step is due
/// (time scale 0, or a frame shorter than a sub-step) the particles stay put; hard pins still
/// show at their new positions in [`ClothState::write_display`]. Negative `dt` or `time_scale`
/// count as 0; non-finite numbers are an error and leave the state untouched.
pub fn step(
    def: &ClothDef,
    state: &mut ClothState,
    pins: &[[f32; 2]],
    dt: f32,
    time_scale: f32,
    scale: f32,
) -> Result<StepReport, ClothError> {
    state.check(def)?;
    let dt = check_finite("dt", dt)?.max(0.0);
    let time_scale = check_finite("time scale", time_scale)?.max(0.0);
    let scale = check_scale(scale)?;
    let full = load_pins(def, pins, &mut state.pins_now)?;
    if state.fresh {
        state.place(def, pins, full, scale);
    }
    let params = def.params();
    let mut report = StepReport::default();

    if let Some(moved) = mean_jump(&state.pins_then, &state.pins_now) {
        if (moved[0] as f64).hypot(moved[1] as f64) > def.teleport_distance() as f64 * scale as f64 {
            for p in state.positions.iter_mut().chain(state.previous.iter_mut()) {
                *p = clamp_point([p[0] + moved[0], p[1] + moved[1]]);
            }
            state.pins_then.copy_from_slice(&state.pins_now);
            report.teleported = true;
        }
    }

    let h = 1.0 / params.step_rate as f64;
    let span = dt as f64 * time_scale as f64;
    let before = state.accumulator;
    let total = before + span;
    let wanted = (total / h + STEP_SLACK).floor().max(0.0);
    let capped = wanted > params.max_steps as f64;
    let steps = if capped { params.max_steps } else { wanted as u32 };
    if capped {
        report.dropped = (total - steps as f64 * h) as f32;
        state.accumulator = 0.0;
    } else {
        state.accumulator = (total - steps as f64 * h).max(0.0);
    }
    state.step_length = h;

    let keep = (1.0 - params.damping as f64).powf(h) as f32;
    let h2 = (h * h) as f32 * scale;
    let accel = [(params.gravity[0] + params.wind[0]) * h2, (params.gravity[1] + params.wind[1]) * h2];
    for i in 1..=steps {
        // Where this sub-step ends within the call's time span, 0 (last call) ..= 1 (now).
        let along = if capped {
            i as f64 / steps as f64
        } else if span > 0.0 {
            ((i as f64 * h - before) / span).clamp(0.0, 1.0)
        } else {
            1.0
        };
        integrate(&mut state.positions, &mut state.previous, keep, accel);
        follow_pins(def, &mut state.positions, &state.pins_then, &state.pins_now, along as f32);
        relax(&mut state.positions, def, scale, params.iterations);
        if params.tethers {
            tether(&mut state.positions, def.tethers(), scale);
        }
    }
    state.pins_then.copy_from_slice(&state.pins_now);
    report.steps = steps;
    Ok(report)
}

/// Verlet with the thesis's garbled update fixed: `x' = x + (x − x_prev)·keep + a·dt²`.
fn integrate(positions: &mut [[f32; 2]], previous: &mut [[f32; 2]], keep: f32, accel: [f32; 2]) {
    for (p, q) in positions.iter_mut().zip(previous.iter_mut()) {
        let (x, v) = (*p, [(p[0] - q[0]) * keep, (p[1] - q[1]) * keep]);
        *q = x;
        *p = clamp_point([x[0] + v[0] + accel[0], x[1] + v[1] + accel[1]]);
    }
}

/// Hard pins jump to their pin position (so their velocity is the pin's); soft pins are pulled
/// their weight's fraction of the way there.
fn follow_pins(def: &ClothDef, positions: &mut [[f32; 2]], then: &[[f32; 2]], now: &[[f32; 2]], along: f32) {
    let weights = def.pin_weights();
    for ((&i, a), b) in def.pinned().iter().zip(then).zip(now) {
        let target = [a[0] + (b[0] - a[0]) * along, a[1] + (b[1] - a[1]) * along];
        let w = weights[i as usize];
        let p = &mut positions[i as usize];
        *p = if w >= 1.0 { target } else { [p[0] + (target[0] - p[0]) * w, p[1] + (target[1] - p[1]) * w] };
    }
}

/// Gauss–Seidel (Jakobsen) relaxation: each link in turn moves its ends along the link to
/// remove its share of the length error, weighted by inverse mass (hard pins do not move).
/// Four links that share no particle are solved side by side (the compiler turns the lanes
/// into SIMD: square root and division dominate a link), with the result of solving them in
/// turn.
fn relax(positions: &mut [[f32; 2]], def: &ClothDef, scale: f32, iterations: u32) {
    let solve = def.solve();
    for _ in 0..iterations {
        for block in def.blocks() {
            let start = block.start as usize;
            let quads = start + 4 * block.quads as usize;
            for quad in solve[start..quads].chunks_exact(4) {
                relax_quad(positions, quad, scale);
            }
            for s in &solve[quads..quads + block.singles as usize] {
                relax_link(positions, s, scale);
            }
        }
    }
}

/// One link's correction factor: the share of the link vector by which its ends move, or 0
/// for a link too short to have a direction.
#[inline(always)]
fn correction(s: &Solve, length_squared: f32, scale: f32) -> f32 {
    let length = length_squared.max(MIN_LENGTH_SQUARED).sqrt();
    let error = length - s.rest * scale;
    let k = (s.mid + s.half.copysign(error)) * error / length;
    if length_squared > MIN_LENGTH_SQUARED {
        k
    } else {
        0.0
    }
}

fn relax_link(positions: &mut [[f32; 2]], s: &Solve, scale: f32) {
    let (a, b) = (s.a as usize, s.b as usize);
    let (pa, pb) = (positions[a], positions[b]);
    let (dx, dy) = (pb[0] - pa[0], pb[1] - pa[1]);
    let k = correction(s, dx * dx + dy * dy, scale);
    let (ka, kb) = (k * s.share, k - k * s.share);
    positions[a] = [pa[0] + dx * ka, pa[1] + dy * ka];
    positions[b] = [pb[0] - dx * kb, pb[1] - dy * kb];
}

/// Four links with eight distinct particles, as SIMD lanes: the same arithmetic as
/// [`relax_link`], with the sign choice and the short-link guard as selects.
fn relax_quad(positions: &mut [[f32; 2]], quad: &[Solve], scale: f32) {
    let [s0, s1, s2, s3] = quad else { return };
    let links = [s0, s1, s2, s3];
    let lanes = |f: &dyn Fn(&Solve) -> f32| F4::new(links.map(f));
    let (ax, ay) = (lanes(&|s| positions[s.a as usize][0]), lanes(&|s| positions[s.a as usize][1]));
    let (bx, by) = (lanes(&|s| positions[s.b as usize][0]), lanes(&|s| positions[s.b as usize][1]));
    let (dx, dy) = (bx.sub(ax), by.sub(ay));
    let length_squared = dx.mul(dx).add(dy.mul(dy));
    let min = F4::splat(MIN_LENGTH_SQUARED);
    let length = min.or_where(min.lt(length_squared), length_squared).sqrt();
    let error = length.sub(lanes(&|s| s.rest).mul(F4::splat(scale)));
    let (mid, half) = (lanes(&|s| s.mid), lanes(&|s| s.half));
    let zero = F4::splat(0.0);
    let stiffness = mid.sub(half).or_where(zero.lt(error), mid.add(half));
    let k = zero.or_where(min.lt(length_squared), stiffness.mul(error).div(length));
    let share = lanes(&|s| s.share);
    let (ka, kb) = (k.mul(share), k.sub(k.mul(share)));
    let (ax, ay, bx, by) = (ax.add(dx.mul(ka)), ay.add(dy.mul(ka)), bx.sub(dx.mul(kb)), by.sub(dy.mul(kb)));
    let (ax, ay, bx, by) = (ax.to_array(), ay.to_array(), bx.to_array(), by.to_array());
    for (l, s) in links.iter().enumerate() {
        positions[s.a as usize] = [ax[l], ay[l]];
        positions[s.b as usize] = [bx[l], by[l]];
    }
}

/// Copies the pin positions into `out` (one per pinned particle), checked and clamped.
/// Returns whether `pins` had one position per particle.
fn load_pins(def: &ClothDef, pins: &[[f32; 2]], out: &mut [[f32; 2]]) -> Result<bool, ClothError> {
    let (particles, pinned) = (def.len(), def.pinned().len());
    let full = pins.len() == particles;
    if !full && pins.len() != pinned {
        return Err(ClothError::PinCount { count: pins.len(), particles, pinned });
    }
    if let Some(index) = pins.iter().position(|p| !(p[0].is_finite() && p[1].is_finite())) {
        return Err(ClothError::BadPin { index, x: pins[index][0], y: pins[index][1] });
    }
    for (j, o) in out.iter_mut().enumerate() {
        *o = clamp_point(if full { pins[def.pinned()[j] as usize] } else { pins[j] });
    }
    Ok(full)
}

/// The mean displacement from `then` to `now`, or `None` without pins.
fn mean_jump(then: &[[f32; 2]], now: &[[f32; 2]]) -> Option<[f32; 2]> {
    if then.is_empty() {
        return None;
    }
    let mut sum = [0.0f64; 2];
    for (a, b) in then.iter().zip(now) {
        sum[0] += b[0] as f64 - a[0] as f64;
        sum[1] += b[1] as f64 - a[1] as f64;
    }
    let n = then.len() as f64;
    Some([(sum[0] / n) as f32, (sum[1] / n) as f32])
}

/// The rotation (cos, sin) about the weighted rest-pin centroid that best maps the rest pins
/// onto `pins` (2D Kabsch), with both centroids. No pins: identity about the origin.
fn fit(def: &ClothDef, pins: &[[f32; 2]]) -> ([f64; 2], [f64; 2], f64, f64) {
    let (mut sw, mut cr, mut cp) = (0.0f64, [0.0f64; 2], [0.0f64; 2]);
    for (&i, q) in def.pinned().iter().zip(pins) {
        let (w, r) = (def.pin_weights()[i as usize] as f64, def.rest()[i as usize]);
        sw += w;
        for k in 0..2 {
            cr[k] += w * r[k] as f64;
            cp[k] += w * q[k] as f64;
        }
    }
    if sw <= 0.0 {
        return ([0.0; 2], [0.0; 2], 1.0, 0.0);
    }
    for k in 0..2 {
        cr[k] /= sw;
        cp[k] /= sw;
    }
    let (mut c, mut s) = (0.0f64, 0.0f64);
    for (&i, q) in def.pinned().iter().zip(pins) {
        let (w, r) = (def.pin_weights()[i as usize] as f64, def.rest()[i as usize]);
        let (rx, ry) = (r[0] as f64 - cr[0], r[1] as f64 - cr[1]);
        let (qx, qy) = (q[0] as f64 - cp[0], q[1] as f64 - cp[1]);
        c += w * (rx * qx + ry * qy);
        s += w * (rx * qy - ry * qx);
    }
    let norm = c.hypot(s);
    if norm > 1.0e-12 {
        (cr, cp, c / norm, s / norm)
    } else {
        (cr, cp, 1.0, 0.0)
    }
}

fn check_finite(name: &'static str, value: f32) -> Result<f32, ClothError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ClothError::BadParameter { name, value })
    }
}

fn check_scale(scale: f32) -> Result<f32, ClothError> {
    Ok(check_finite("scale", scale)?.abs().clamp(SCALE_RANGE.0, SCALE_RANGE.1))
}

fn clamp_point(p: [f32; 2]) -> [f32; 2] {
    [p[0].clamp(-MAX_COORD, MAX_COORD), p[1].clamp(-MAX_COORD, MAX_COORD)]
}

/// Long-range attachments: a particle farther from its anchor pin than its tether is pulled
/// back onto the tether's circle (only the particle moves; tethers never push).
fn tether(positions: &mut [[f32; 2]], tethers: &[Tether], scale: f32) {
    for t in tethers {
        let (p, q) = (positions[t.particle as usize], positions[t.anchor as usize]);
        let (dx, dy) = (p[0] - q[0], p[1] - q[1]);
        let limit = t.length * scale;
        let length_squared = dx * dx + dy * dy;
        if length_squared > limit * limit {
            let f = limit / length_squared.sqrt();
            positions[t.particle as usize] = [q[0] + dx * f, q[1] + dy * f];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::workload::SwayingSheet;

    /// Solving four independent links side by side gives the bits of solving them in turn.
    #[test]
    fn quads_match_links_solved_one_by_one() {
        let mut sheet = SwayingSheet::new(12).unwrap();
        sheet.run(7).unwrap();
        let def = sheet.def();
        let quads: usize = def.blocks().iter().map(|b| b.quads as usize).sum();
        assert!(quads * 4 > def.solve().len() * 3 / 4, "most links are in quads ({quads} of {})", def.solve().len());
        let start = sheet.state().positions().to_vec();
        let mut side_by_side = start.clone();
        relax(&mut side_by_side, def, 1.3, 3);
        let mut in_turn = start;
        for _ in 0..3 {
            for s in def.solve() {
                relax_link(&mut in_turn, s, 1.3);
            }
        }
        let bits = |p: &[[f32; 2]]| p.iter().flat_map(|q| q.map(f32::to_bits)).collect::<Vec<_>>();
        assert_eq!(bits(&side_by_side), bits(&in_turn));
    }
}
