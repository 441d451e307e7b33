//! Bone weights keep their promise: after any operation, on any input, every vertex has at
//! most four bones summing to 1 in a fixed order. Auto weights bend an arm: the upper arm
//! follows bone 0, the forearm bone 1, and the elbow blends smoothly between them.

use gelenk_mesh::weights::{AutoOptions, BoneSegment, Influence, WeightError, Weights, MAX_INFLUENCES};
use proptest::prelude::*;

/// A strip `columns` vertices long and three rows high (y = -10, 0, 10), ten units between
/// vertices, two triangles per cell. Vertex `column * 3 + row`.
fn strip(columns: usize) -> (Vec<[f32; 2]>, Vec<[u32; 3]>) {
    let mut vertices = Vec::new();
    for column in 0..columns {
        for row in 0..3 {
            vertices.push([column as f32 * 10.0, row as f32 * 10.0 - 10.0]);
        }
    }
    let mut triangles = Vec::new();
    for column in 0..columns as u32 - 1 {
        for row in 0..2 {
            let (a, b) = (column * 3 + row, (column + 1) * 3 + row);
            triangles.push([a, b, b + 1]);
            triangles.push([a, b + 1, a + 1]);
        }
    }
    (vertices, triangles)
}

/// Upper arm from x = 0 to the elbow at x = 100, forearm from there to x = 200.
fn arm() -> [BoneSegment; 2] {
    [
        BoneSegment { bone: 0, start: [0.0, 0.0], end: [100.0, 0.0] },
        BoneSegment { bone: 1, start: [100.0, 0.0], end: [200.0, 0.0] },
    ]
}

fn influences(pairs: &[(usize, f32)]) -> Vec<Influence> {
    pairs.iter().map(|&(bone, weight)| Influence { bone, weight }).collect()
}

fn assert_valid(weights: &Weights) {
    if let Err(error) = weights.validate() {
        panic!("{error}: {weights:?}");
    }
}

#[test]
fn auto_weights_follow_the_upper_arm_then_the_forearm_and_blend_at_the_elbow() {
    let (vertices, triangles) = strip(21);
    let weights = Weights::auto(&vertices, &triangles, &arm()).unwrap();
    assert_valid(&weights);
    for (index, &[x, _]) in vertices.iter().enumerate() {
        let (upper, fore) = (weights.weight(index, 0), weights.weight(index, 1));
        assert!((upper + fore - 1.0).abs() < 1e-6, "vertex {index} has another bone");
        if x <= 40.0 {
            assert!(upper > 0.99, "x = {x} is deep on the upper arm, but bone 0 has {upper}");
        }
        if x >= 160.0 {
            assert!(fore > 0.99, "x = {x} is deep on the forearm, but bone 1 has {fore}");
        }
        if (80.0..=120.0).contains(&x) {
            assert!(upper > 0.05 && fore > 0.05, "x = {x} is at the elbow, but the weights are {upper} / {fore}");
        }
        if x == 100.0 {
            assert!((upper - 0.5).abs() < 0.05, "the elbow itself should be shared 50/50, got {upper}");
        }
    }
    // Along each row the forearm's share only grows, and never in one big jump.
    for row in 0..3 {
        let shares: Vec<f32> = (0..21).map(|column| weights.weight(column * 3 + row, 1)).collect();
        for (column, pair) in shares.windows(2).enumerate() {
            assert!(pair[1] >= pair[0], "row {row}: the forearm's share drops at column {column}: {shares:?}");
            assert!(pair[1] - pair[0] < 0.35, "row {row}: the forearm's share jumps at column {column}: {shares:?}");
        }
    }
}

#[test]
fn auto_weights_bend_an_elbow_at_a_right_angle() {
    // An L-shaped mesh, 30 units thick: the cells of an 11 x 11 grid (step 10) in the first
    // three columns or the first three rows. Bone 0 runs down the vertical arm to the corner,
    // bone 1 from there along the horizontal arm; the picture is mirror symmetric about x = y.
    let n = 11;
    let vertices: Vec<[f32; 2]> = (0..n * n).map(|k| [(k % n) as f32 * 10.0, (k / n) as f32 * 10.0]).collect();
    let mut triangles = Vec::new();
    for row in 0..n - 1 {
        for column in 0..n - 1 {
            if column < 3 || row < 3 {
                let a = (row * n + column) as u32;
                let above = a + n as u32;
                triangles.push([a, a + 1, above + 1]);
                triangles.push([a, above + 1, above]);
            }
        }
    }
    let bones = [
        BoneSegment { bone: 0, start: [15.0, 100.0], end: [15.0, 15.0] },
        BoneSegment { bone: 1, start: [15.0, 15.0], end: [100.0, 15.0] },
    ];
    let weights = Weights::auto(&vertices, &triangles, &bones).unwrap();
    assert_valid(&weights);
    let at = |column: usize, row: usize| row * n + column;
    for row in 0..n {
        for column in 0..4.min(n) {
            let (v, mirror) = (at(column, row), at(row, column));
            let (a, b) = (weights.weight(v, 0), weights.weight(mirror, 1));
            assert!((a - b).abs() < 1e-5, "({column}, {row}) has {a} of bone 0, its mirror {b} of bone 1");
        }
    }
    // The outer corner is as far from both bones: shared equally. The arms' ends are one bone's.
    assert!((weights.weight(at(0, 0), 0) - 0.5).abs() < 1e-5);
    assert_eq!(weights.vertices[at(1, 10)], influences(&[(0, 1.0)]));
    assert_eq!(weights.vertices[at(10, 1)], influences(&[(1, 1.0)]));
}

#[test]
fn auto_weights_do_not_cross_a_gap_in_the_mesh() {
    // Two legs side by side, ten units wide with a gap of twenty between them, joined only by
    // one bridge triangle at the top (y = 100). Leg vertices: two per step of ten upwards.
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    for x0 in [0.0f32, 30.0] {
        let base = vertices.len() as u32;
        for step in 0..=10 {
            vertices.push([x0, step as f32 * 10.0]);
            vertices.push([x0 + 10.0, step as f32 * 10.0]);
        }
        for step in 0..10 {
            let (a, b) = (base + step * 2, base + step * 2 + 2);
            triangles.push([a, a + 1, b + 1]);
            triangles.push([a, b + 1, b]);
        }
    }
    vertices.push([20.0, 110.0]);
    triangles.push([21, 42, 44]); // left leg's inner top, right leg's inner top, the bridge tip
    let bones = [
        BoneSegment { bone: 0, start: [5.0, 100.0], end: [5.0, 0.0] },
        BoneSegment { bone: 1, start: [35.0, 100.0], end: [35.0, 0.0] },
    ];
    let weights = Weights::auto(&vertices, &triangles, &bones).unwrap();
    assert_valid(&weights);
    // The inner foot of the left leg (x = 10, y = 0) is closer to the right bone (25) than a
    // quarter of the bone's length, yet along the mesh it is far away.
    let inner_left_foot = 1;
    assert_eq!(vertices[inner_left_foot], [10.0, 0.0]);
    assert!(weights.weight(inner_left_foot, 0) > 0.99, "{:?}", weights.vertices[inner_left_foot]);
}

#[test]
fn auto_weights_limit_to_four_bones() {
    let (vertices, triangles) = strip(11);
    // Eight short bones in a row over a 100-unit strip: every vertex is near many of them.
    let bones: Vec<BoneSegment> = (0..8)
        .map(|k| BoneSegment { bone: 7 - k, start: [k as f32 * 12.5, 0.0], end: [k as f32 * 12.5 + 12.5, 0.0] })
        .collect();
    let options = AutoOptions { blend: 2.0, prune: 0.0 };
    let weights = Weights::auto_with(&vertices, &triangles, &bones, &options).unwrap();
    assert_valid(&weights);
    assert!(weights.vertices.iter().all(|list| list.len() == MAX_INFLUENCES));
}

#[test]
fn auto_weights_with_no_bones_leave_every_vertex_unbound() {
    let (vertices, triangles) = strip(3);
    let weights = Weights::auto(&vertices, &triangles, &[]).unwrap();
    assert_eq!(weights, Weights::unbound(vertices.len()));
}

#[test]
fn auto_weights_bind_a_point_bone_and_an_untriangulated_vertex() {
    // Vertex 3 is in no triangle; bone 5 is a point (a zero-length bone) outside the mesh.
    let vertices = [[0.0, 0.0], [10.0, 0.0], [0.0, 10.0], [50.0, 50.0]];
    let bones = [BoneSegment { bone: 5, start: [-5.0, -5.0], end: [-5.0, -5.0] }];
    let weights = Weights::auto(&vertices, &[[0, 1, 2]], &bones).unwrap();
    assert_eq!(weights, Weights::rigid(4, 5));
}

#[test]
fn auto_weights_are_deterministic() {
    let (vertices, triangles) = strip(15);
    let bones = [
        BoneSegment { bone: 2, start: [0.0, 0.0], end: [60.0, 5.0] },
        BoneSegment { bone: 0, start: [60.0, 5.0], end: [140.0, -5.0] },
        BoneSegment { bone: 1, start: [60.0, 5.0], end: [60.0, 5.0] },
    ];
    let first = Weights::auto(&vertices, &triangles, &bones).unwrap();
    assert_valid(&first);
    assert_eq!(first, Weights::auto(&vertices, &triangles, &bones).unwrap());
}

#[test]
fn auto_weights_reject_bad_input() {
    let (vertices, triangles) = strip(3);
    let bones = arm();
    let mut nan = vertices.clone();
    nan[4] = [f32::NAN, 0.0];
    assert!(matches!(Weights::auto(&nan, &triangles, &bones), Err(WeightError::VertexNotFinite { index: 4, .. })));
    let bad = [BoneSegment { bone: 3, start: [0.0, f32::INFINITY], end: [1.0, 1.0] }];
    assert!(matches!(Weights::auto(&vertices, &triangles, &bad), Err(WeightError::BoneNotFinite { bone: 3, .. })));
    let error = Weights::auto(&vertices, &[[0, 1, 99]], &bones).unwrap_err();
    assert!(matches!(error, WeightError::TriangleOutOfRange { triangle: 0, index: 99, count: 9 }));
    assert_eq!(error.to_string(), "triangle 0 uses vertex 99, but the mesh has 9 vertices");
    let options = AutoOptions { blend: f32::NAN, ..AutoOptions::default() };
    assert!(matches!(
        Weights::auto_with(&vertices, &triangles, &bones, &options),
        Err(WeightError::NotFinite { what: "blend width", .. })
    ));
}

#[test]
fn set_scales_the_other_bones_to_keep_the_sum() {
    let mut weights = Weights { vertices: vec![influences(&[(0, 0.6), (1, 0.3), (2, 0.1)])] };
    weights.set(&[0], 1, 0.5).unwrap();
    assert_valid(&weights);
    assert!((weights.weight(0, 1) - 0.5).abs() < 1e-6);
    // Bones 0 and 2 share the other half in their old proportion 6 : 1.
    assert!((weights.weight(0, 0) - 0.5 * 6.0 / 7.0).abs() < 1e-6);
    assert!((weights.weight(0, 2) - 0.5 / 7.0).abs() < 1e-6);

    weights.set(&[0], 3, 1.0).unwrap();
    assert_eq!(weights.vertices[0], influences(&[(3, 1.0)]));
}

#[test]
fn set_and_add_keep_a_lone_bone_at_one() {
    let mut weights = Weights::rigid(2, 4);
    weights.set(&[0], 4, 0.3).unwrap();
    weights.add(&[1], 4, -0.5).unwrap();
    assert_eq!(weights, Weights::rigid(2, 4));
    // An unbound vertex given a bone follows it fully.
    let mut unbound = Weights::unbound(1);
    unbound.set(&[0], 2, 0.0).unwrap();
    assert_eq!(unbound, Weights::unbound(1), "weight 0 of a bone the vertex lacks changes nothing");
    unbound.set(&[0], 2, 0.25).unwrap();
    assert_eq!(unbound, Weights::rigid(1, 2));
}

#[test]
fn a_new_fifth_bone_keeps_its_share_and_the_weakest_makes_room() {
    let mut weights = Weights { vertices: vec![influences(&[(0, 0.4), (1, 0.3), (2, 0.2), (3, 0.1)])] };
    weights.set(&[0], 9, 0.05).unwrap();
    assert_valid(&weights);
    assert!((weights.weight(0, 9) - 0.05).abs() < 1e-6);
    assert_eq!(weights.weight(0, 3), 0.0, "the weakest bone should have made room");
}

#[test]
fn add_clamps_and_removes_a_bone_taken_to_zero() {
    let mut weights = Weights { vertices: vec![influences(&[(0, 0.7), (1, 0.3)])] };
    weights.add(&[0, 0], 1, 0.5).unwrap();
    assert!((weights.weight(0, 1) - 0.8).abs() < 1e-6, "a vertex listed twice gets the amount once");
    weights.add(&[0], 1, -5.0).unwrap();
    assert_eq!(weights.vertices[0], influences(&[(0, 1.0)]));
    // A weight beyond [0, 1] is clamped as a slider would.
    weights.set(&[0], 1, 7.0).unwrap();
    assert_eq!(weights.vertices[0], influences(&[(1, 1.0)]));
}

#[test]
fn a_vertex_bound_fully_to_one_bone_stays_so() {
    let mut weights = Weights::rigid(3, 7);
    weights.normalize();
    weights.prune(0.5).unwrap();
    weights.prune(1.0).unwrap();
    weights.limit(1);
    weights.limit(0);
    weights.limit(99);
    assert_eq!(weights, Weights::rigid(3, 7));
}

#[test]
fn prune_drops_small_shares_but_never_the_last_bone() {
    let mut weights = Weights { vertices: vec![influences(&[(0, 0.5), (1, 0.45), (2, 0.05)])] };
    weights.prune(0.1).unwrap();
    assert_valid(&weights);
    assert_eq!(weights.weight(0, 2), 0.0);
    assert!((weights.weight(0, 0) - 0.5 / 0.95).abs() < 1e-6);
    weights.prune(2.0).unwrap();
    assert_eq!(weights.vertices[0], influences(&[(0, 1.0)]));
}

#[test]
fn limit_keeps_the_largest_and_breaks_ties_by_bone() {
    let mut weights = Weights { vertices: vec![influences(&[(3, 0.25), (1, 0.25), (2, 0.25), (0, 0.25)])] };
    weights.limit(2);
    assert_eq!(weights.vertices[0], influences(&[(0, 0.5), (1, 0.5)]));
}

#[test]
fn normalize_repairs_anything() {
    let mut weights = Weights {
        vertices: vec![
            influences(&[(1, 2.0), (0, 2.0), (1, 4.0)]),
            influences(&[(0, f32::NAN), (1, -3.0), (2, 1.0)]),
            influences(&[(5, 0.0), (4, 0.0)]),
            influences(&[(0, f32::INFINITY), (1, 1.0)]),
            influences(&[(0, 1.0), (1, 1.0), (2, 1.0), (3, 1.0), (4, 1.0), (5, 2.0)]),
            Vec::new(),
        ],
    };
    weights.normalize();
    assert_valid(&weights);
    assert_eq!(weights.vertices[0], influences(&[(1, 0.75), (0, 0.25)]));
    assert_eq!(weights.vertices[1], influences(&[(2, 1.0)]));
    assert_eq!(weights.vertices[2], influences(&[(4, 0.5), (5, 0.5)]), "bound but unweighted: shared equally");
    assert_eq!(weights.vertices[3], influences(&[(0, 1.0)]));
    assert_eq!(weights.vertices[4], influences(&[(5, 0.4), (0, 0.2), (1, 0.2), (2, 0.2)]));
    assert!(weights.vertices[5].is_empty());
}

#[test]
fn smooth_changes_only_the_selected_vertices() {
    let (vertices, triangles) = strip(5);
    // Left half on bone 0, right half on bone 1.
    let mut weights =
        Weights { vertices: vertices.iter().map(|&[x, _]| influences(&[(usize::from(x >= 20.0), 1.0)])).collect() };
    let before = weights.clone();
    let selected = [6, 7, 8]; // the column at x = 20
    weights.smooth(&selected, &triangles, 1.0).unwrap();
    assert_valid(&weights);
    for index in 0..vertices.len() {
        if selected.contains(&index) {
            assert!(
                weights.weight(index, 0) > 0.1,
                "vertex {index} should have blended: {:?}",
                weights.vertices[index]
            );
        } else {
            assert_eq!(weights.vertices[index], before.vertices[index], "vertex {index} was not selected");
        }
    }
    // Strength 0 changes nothing, and a lone vertex (no neighbours) keeps its weights.
    let mut same = before.clone();
    same.smooth(&selected, &triangles, 0.0).unwrap();
    same.smooth(&selected, &[], 1.0).unwrap();
    assert_eq!(same, before);
}

#[test]
fn smooth_does_not_depend_on_the_selection_order() {
    let (vertices, triangles) = strip(4);
    let mut a = Weights { vertices: (0..vertices.len()).map(|v| influences(&[(v % 3, 1.0)])).collect() };
    let mut b = a.clone();
    a.smooth(&[2, 5, 4, 7], &triangles, 0.6).unwrap();
    b.smooth(&[7, 4, 5, 2, 2], &triangles, 0.6).unwrap();
    assert_eq!(a, b);
}

#[test]
fn bad_indices_and_numbers_are_errors_that_change_nothing() {
    let (_, triangles) = strip(3);
    let mut weights = Weights { vertices: vec![influences(&[(0, 0.5), (1, 0.5)]); 9] };
    let before = weights.clone();

    let error = weights.set(&[0, 9], 1, 0.5).unwrap_err();
    assert!(matches!(error, WeightError::VertexOutOfRange { index: 9, count: 9 }));
    assert_eq!(error.to_string(), "vertex 9 does not exist: the mesh has 9 vertices");
    assert!(matches!(weights.add(&[usize::MAX], 1, 0.1), Err(WeightError::VertexOutOfRange { .. })));
    assert!(matches!(weights.smooth(&[12], &triangles, 0.5), Err(WeightError::VertexOutOfRange { .. })));
    assert!(matches!(weights.smooth(&[0], &[[0, 1, 40]], 0.5), Err(WeightError::TriangleOutOfRange { .. })));

    let error = weights.set(&[0], 1, f32::NAN).unwrap_err();
    assert!(matches!(error, WeightError::NotFinite { what: "weight", .. }));
    assert_eq!(error.to_string(), "the weight is NaN; it must be a finite number");
    assert!(matches!(weights.add(&[0], 1, f32::INFINITY), Err(WeightError::NotFinite { what: "amount", .. })));
    assert!(matches!(weights.smooth(&[0], &triangles, f32::NAN), Err(WeightError::NotFinite { what: "strength", .. })));
    assert!(matches!(weights.prune(f32::NEG_INFINITY), Err(WeightError::NotFinite { what: "threshold", .. })));

    assert_eq!(weights, before);
}

#[test]
fn validate_names_the_broken_vertex() {
    let weights = Weights { vertices: vec![influences(&[(0, 1.0)]), influences(&[(0, 0.5), (0, 0.5)])] };
    let error = weights.validate().unwrap_err();
    assert_eq!(error.to_string(), "vertex 1 has invalid weights: bone 0 is listed twice");
}

/// One editing operation with arbitrary (including hostile) arguments.
#[derive(Debug, Clone)]
enum Op {
    Set(Vec<usize>, usize, f32),
    Add(Vec<usize>, usize, f32),
    Smooth(Vec<usize>, f32),
    Normalize,
    Prune(f32),
    Limit(usize),
}

fn number() -> impl Strategy<Value = f32> {
    prop_oneof![
        6 => -0.2f32..1.2,
        1 => prop::sample::select(vec![0.0, 1.0, -1.0, 2.0, f32::NAN, f32::INFINITY, 1e-30, 1e30]),
    ]
}

fn op(count: usize) -> impl Strategy<Value = Op> {
    // Indices reach a little past the mesh, so some operations must fail cleanly.
    let selection = prop::collection::vec(0..count + 2, 0..6);
    prop_oneof![
        3 => (selection.clone(), 0usize..8, number()).prop_map(|(v, b, w)| Op::Set(v, b, w)),
        3 => (selection.clone(), 0usize..8, number()).prop_map(|(v, b, a)| Op::Add(v, b, a)),
        2 => (selection, number()).prop_map(|(v, s)| Op::Smooth(v, s)),
        1 => Just(Op::Normalize),
        1 => number().prop_map(Op::Prune),
        1 => (0usize..7).prop_map(Op::Limit),
    ]
}

/// Canonical weights for `count` vertices over bones 0..8, built by normalizing random lists.
fn weights(count: usize) -> impl Strategy<Value = Weights> {
    let list = prop::collection::vec((0usize..8, 0.001f32..1.0), 1..=MAX_INFLUENCES);
    prop::collection::vec(list, count).prop_map(|lists| {
        let mut weights = Weights { vertices: lists.into_iter().map(|l| influences(&l)).collect() };
        weights.normalize();
        weights
    })
}

proptest! {
    #[test]
    fn every_operation_keeps_the_invariant(
        (mut weights, ops) in weights(9).prop_flat_map(|w| (Just(w), prop::collection::vec(op(9), 1..25)))
    ) {
        let (_, triangles) = strip(3);
        for op in ops {
            let before = weights.clone();
            let result = match &op {
                Op::Set(v, b, w) => weights.set(v, *b, *w),
                Op::Add(v, b, a) => weights.add(v, *b, *a),
                Op::Smooth(v, s) => weights.smooth(v, &triangles, *s),
                Op::Normalize => { weights.normalize(); Ok(()) }
                Op::Prune(t) => weights.prune(*t),
                Op::Limit(m) => { weights.limit(*m); Ok(()) }
            };
            if result.is_err() {
                prop_assert_eq!(&weights, &before, "a failed {:?} changed the weights", op);
            }
            prop_assert!(weights.validate().is_ok(), "{:?} broke the invariant: {:?}", op, weights.validate());
            prop_assert!(weights.vertices.iter().all(|list| !list.is_empty()), "{:?} unbound a vertex", op);
        }
    }

    #[test]
    fn normalize_makes_any_list_canonical(
        lists in prop::collection::vec(prop::collection::vec((0usize..6, number()), 0..8), 0..6)
    ) {
        let mut weights = Weights { vertices: lists.iter().map(|l| influences(l)).collect() };
        weights.normalize();
        prop_assert!(weights.validate().is_ok(), "{:?}", weights.validate());
        for (list, raw) in weights.vertices.iter().zip(&lists) {
            prop_assert_eq!(list.is_empty(), raw.is_empty());
        }
        let again = { let mut w = weights.clone(); w.normalize(); w };
        prop_assert!(again.validate().is_ok());
    }

    #[test]
    fn auto_weights_are_canonical_on_random_rigs(
        bones in prop::collection::vec((0usize..6, -20.0f32..120.0, -30.0f32..30.0, -20.0f32..120.0, -30.0f32..30.0), 1..7)
    ) {
        let (vertices, triangles) = strip(11);
        let bones: Vec<BoneSegment> =
            bones.into_iter().map(|(bone, x0, y0, x1, y1)| BoneSegment { bone, start: [x0, y0], end: [x1, y1] }).collect();
        let weights = Weights::auto(&vertices, &triangles, &bones).unwrap();
        prop_assert_eq!(weights.vertices.len(), vertices.len());
        prop_assert!(weights.validate().is_ok(), "{:?}", weights.validate());
        prop_assert!(weights.vertices.iter().all(|list| !list.is_empty()));
    }
}
