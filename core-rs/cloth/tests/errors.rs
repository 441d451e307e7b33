//! Bad input is a `ClothError` with a message a user can act on, never a panic (in wasm a
//! panic kills the module), and finite input never produces NaN however wild it is.

mod common;

use common::*;
use gelenk_cloth::{step, ClothDef, ClothError, ClothState, Link, MeshOptions, Params, Stiffness};
use proptest::prelude::*;

fn square() -> (Vec<[f32; 2]>, Vec<[u32; 3]>) {
    (vec![[0.0, 0.0], [10.0, 0.0], [10.0, -10.0], [0.0, -10.0]], vec![[0, 3, 2], [0, 2, 1]])
}

fn mesh(rest: &[[f32; 2]], triangles: &[[u32; 3]], pins: &[f32]) -> Result<ClothDef, ClothError> {
    ClothDef::from_mesh(rest, triangles, pins, MeshOptions::default(), Params::default())
}

fn message(result: Result<impl std::fmt::Debug, ClothError>) -> String {
    result.expect_err("should be an error").to_string()
}

#[test]
fn mesh_errors_name_the_triangle_vertex_or_particle() {
    let (rest, _) = square();
    assert_eq!(
        message(mesh(&rest, &[[0, 1, 2], [0, 2, 99]], &[])),
        "triangle 1 uses vertex 99, but the mesh has only 4 vertices"
    );
    assert_eq!(message(mesh(&rest, &[[0, 2, 2]], &[])), "triangle 0 uses vertex 2 more than once");
    let mut bad = rest.clone();
    bad[2][1] = f32::NAN;
    assert_eq!(
        message(mesh(&bad, &[[0, 1, 2]], &[])),
        "particle 2 has rest position (10, NaN); coordinates must be finite and within ±10000000"
    );
    assert_eq!(message(mesh(&[], &[], &[])), "a cloth needs at least one particle");
    assert_eq!(
        message(mesh(&rest, &[[0, 1, 2]], &[1.0, 0.0])),
        "2 pin weights given for 4 particles (give one per particle, or none)"
    );
    assert_eq!(
        message(mesh(&rest, &[[0, 1, 2]], &[1.0, f32::NAN, 0.0, 0.0])),
        "particle 1 has pin weight NaN; a pin weight is a number from 0 (free) to 1 (hard)"
    );
    let options = MeshOptions { bend: Stiffness { stretch: f32::INFINITY, compress: 0.1 }, ..MeshOptions::default() };
    assert_eq!(
        message(ClothDef::from_mesh(&rest, &[[0, 1, 2]], &[], options, Params::default())),
        "bend stretch stiffness is inf; it must be a finite number"
    );
}

#[test]
fn link_errors_name_the_link() {
    let (rest, _) = square();
    let link = |a, b, rest| Link { a, b, rest, stiffness: Stiffness::both(1.0) };
    let new = |links| ClothDef::new(&rest, &[], links, Params::default());
    assert_eq!(
        message(new(vec![link(0, 1, 10.0), link(1, 7, 10.0)])),
        "link 1 joins particle 7, but the cloth has only 4 particles"
    );
    assert_eq!(message(new(vec![link(3, 3, 0.0)])), "link 0 joins particle 3 to itself");
    assert_eq!(
        message(new(vec![link(0, 1, -1.0)])),
        "link 0 has rest length -1; it must be a finite number, 0 or more"
    );
    let soft = Link { stiffness: Stiffness { stretch: 1.0, compress: f32::NAN }, ..link(0, 1, 10.0) };
    assert_eq!(
        message(new(vec![soft])),
        "link 0 has stiffness NaN; a stiffness is a number from 0 (slack) to 1 (rigid)"
    );
}

#[test]
fn parameters_must_be_finite_and_are_clamped_like_sliders() {
    let (rest, triangles) = square();
    let with = |params| ClothDef::from_mesh(&rest, &triangles, &[], MeshOptions::default(), params);
    assert_eq!(
        message(with(Params { gravity: [0.0, f32::NAN], ..Params::default() })),
        "gravity y is NaN; it must be a finite number"
    );
    let def =
        with(Params { iterations: 0, damping: 3.0, step_rate: 1.0e6, max_steps: 1000, ..Params::default() }).unwrap();
    let p = def.params();
    assert_eq!((p.iterations, p.damping, p.step_rate, p.max_steps), (1, 1.0, 1000.0, 64));
    let mut def = def;
    assert!(def.set_params(Params { step_rate: f32::NAN, ..Params::default() }).is_err());
    assert_eq!(def.params().step_rate, 1000.0, "a rejected change leaves the parameters as they were");
}

#[test]
fn step_errors_leave_the_state_untouched() {
    let def = default_sheet();
    let mut state = ClothState::new(&def);
    let pins = top_pins(&def, [0.0, 0.0], 1.0);
    run(&def, &mut state, &pins, 1.0 / 60.0, 10, 1.0);
    let before = state.clone();
    let same = |s: &ClothState| s.positions() == before.positions() && s.previous() == before.previous();

    assert_eq!(
        message(step(&def, &mut state, &pins[..3], 0.1, 1.0, 1.0)),
        "3 pin positions given; give one per particle (256) or one per pinned particle (16)"
    );
    let mut nan = pins.clone();
    nan[5] = [1.0, f32::INFINITY];
    assert_eq!(message(step(&def, &mut state, &nan, 0.1, 1.0, 1.0)), "pin position 5 is not a finite number (1, inf)");
    assert_eq!(message(step(&def, &mut state, &pins, f32::NAN, 1.0, 1.0)), "dt is NaN; it must be a finite number");
    assert!(step(&def, &mut state, &pins, 0.1, f32::NAN, 1.0).is_err());
    assert!(step(&def, &mut state, &pins, 0.1, 1.0, f32::NEG_INFINITY).is_err());
    assert!(same(&state));

    let (rest, triangles) = square();
    let other = mesh(&rest, &triangles, &[]).unwrap();
    assert_eq!(
        message(step(&other, &mut state, &[], 0.1, 1.0, 1.0)),
        "this cloth state was made for a cloth of 256 particles (16 pinned), but this cloth has 4 (0 pinned)"
    );
    assert_eq!(
        message(state.write_display(&def, &mut [[0.0; 2]; 3])),
        "3 output positions given for a cloth of 256 particles"
    );
    assert!(same(&state));
}

#[test]
fn negative_time_counts_as_none() {
    let def = default_sheet();
    let mut state = ClothState::new(&def);
    let pins = top_pins(&def, [0.0, 0.0], 1.0);
    assert_eq!(step(&def, &mut state, &pins, -1.0, 1.0, 1.0).unwrap().steps, 0);
    assert_eq!(step(&def, &mut state, &pins, 1.0, -2.0, 1.0).unwrap().steps, 0);
}

#[test]
fn coincident_particles_and_zero_length_links_stay_finite() {
    // Every vertex on one point: no link has a direction, yet nothing turns into NaN.
    let rest = vec![[5.0, 5.0]; 4];
    let def = mesh(&rest, &[[0, 1, 2], [0, 2, 3]], &[1.0, 0.0, 0.0, 0.0]).unwrap();
    let mut state = ClothState::new(&def);
    run(&def, &mut state, &[[5.0, 5.0]], 1.0 / 60.0, 120, 1.0);
    assert!(state.positions().iter().all(|p| p[0].is_finite() && p[1].is_finite()));
}

/// Any finite number, from tiny to the largest `f32`.
fn wild() -> impl Strategy<Value = f32> {
    prop_oneof![-1.0e3f32..1.0e3, -1.0e9f32..1.0e9, Just(f32::MAX), Just(-f32::MAX), Just(0.0), Just(1.0e-30)]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(500))]

    /// Random meshes (a few indices out of range), pin weights, numbers and time steps: either
    /// an error or a cloth whose particles stay finite.
    #[test]
    fn wild_input_is_an_error_or_stays_finite(
        rest in prop::collection::vec((wild(), wild()), 1..12),
        triangles in prop::collection::vec((0u32..1000, 0u32..1000, 0u32..1000), 0..16),
        weights in prop::collection::vec(prop_oneof![Just(0.0f32), Just(1.0), 0.0f32..1.0, -5.0f32..5.0], 12),
        pinned in any::<bool>(),
        gravity in (wild(), wild()),
        frames in prop::collection::vec((prop::collection::vec((wild(), wild()), 12), any::<bool>(), wild(), wild(), wild()), 1..6),
    ) {
        let n = rest.len();
        // Rest positions beyond ±1e7 are an error; one particle in 12 may try it.
        let rest: Vec<[f32; 2]> = rest.into_iter().enumerate()
            .map(|(i, (x, y))| if i == 11 { [x, y] } else { [x.clamp(-1.0e7, 1.0e7), y.clamp(-1.0e7, 1.0e7)] })
            .collect();
        // Mostly valid triangles; the first may repeat a vertex or point past the end.
        let triangles: Vec<[u32; 3]> = triangles
            .into_iter()
            .map(|(a, b, c)| [a, b, c].map(|v| v % (n as u32 + 1)))
            .enumerate()
            .filter(|(i, [a, b, c])| *i == 0 || (a != b && b != c && a != c && [*a, *b, *c].iter().all(|&v| (v as usize) < n)))
            .map(|(_, t)| t)
            .collect();
        let weights = if pinned { &weights[..n] } else { &[][..] };
        let params = Params { gravity: [gravity.0, gravity.1], ..Params::default() };
        let Ok(def) = ClothDef::from_mesh(&rest, &triangles, weights, MeshOptions::default(), params) else {
            return Ok(());
        };
        let mut state = ClothState::new(&def);
        let mut shown = vec![[0.0f32; 2]; def.len()];
        for (pins, full, dt, time_scale, scale) in frames {
            let count = if full { def.len() } else { def.pinned().len() };
            let pins: Vec<[f32; 2]> = pins.into_iter().take(count).map(|(x, y)| [x, y]).collect();
            prop_assert!(step(&def, &mut state, &pins, dt.abs().min(1.0), time_scale, scale).is_ok());
            state.write_display(&def, &mut shown).unwrap();
            for p in state.positions().iter().chain(state.previous()).chain(&shown) {
                prop_assert!(p[0].is_finite() && p[1].is_finite(), "{:?}", p);
            }
        }
    }
}
