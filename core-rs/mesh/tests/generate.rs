//! A generated mesh keeps its promises on every kind of image: every visible pixel (centre and
//! corners) is inside, nothing farther than padding + 2 px from a visible pixel is covered,
//! holes stay open, triangles are positive and exactly tile the contours, the count follows
//! Euler's formula, and the same input gives the same mesh. Images are drawn by the code below.

use gelenk_mesh::generate::{generate, Alpha, GeneratedMesh, MeshError, Params, MAX_INTERIOR};
use proptest::prelude::*;

/// An alpha image with a painter's helpers.
#[derive(Clone)]
struct Img {
    w: u32,
    h: u32,
    a: Vec<u8>,
}

impl Img {
    fn new(w: u32, h: u32) -> Self {
        Img { w, h, a: vec![0; (w * h) as usize] }
    }

    fn set(&mut self, x: i64, y: i64, v: u8) {
        if x >= 0 && y >= 0 && x < i64::from(self.w) && y < i64::from(self.h) {
            self.a[(y as u32 * self.w + x as u32) as usize] = v;
        }
    }

    fn get(&self, x: i64, y: i64) -> u8 {
        if x >= 0 && y >= 0 && x < i64::from(self.w) && y < i64::from(self.h) {
            self.a[(y as u32 * self.w + x as u32) as usize]
        } else {
            0
        }
    }

    /// Pixels whose centre is within `r` of (cx, cy) get `v`.
    fn disc(mut self, cx: f64, cy: f64, r: f64, v: u8) -> Self {
        for y in 0..self.h as i64 {
            for x in 0..self.w as i64 {
                let (dx, dy) = (x as f64 + 0.5 - cx, y as f64 + 0.5 - cy);
                if dx * dx + dy * dy <= r * r {
                    self.set(x, y, v);
                }
            }
        }
        self
    }

    fn rect(mut self, x0: i64, y0: i64, x1: i64, y1: i64, v: u8) -> Self {
        for y in y0..y1 {
            for x in x0..x1 {
                self.set(x, y, v);
            }
        }
        self
    }

    fn alpha(&self) -> Alpha<'_> {
        Alpha { width: self.w, height: self.h, alpha: &self.a }
    }
}

/// A tiny deterministic generator for noisy test images.
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn params(padding: f32, detail: f32) -> Params {
    Params { padding, detail, ..Params::default() }
}

fn cross(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

fn seg_dist(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let l2 = dx * dx + dy * dy;
    let t = if l2 > 0.0 { (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2).clamp(0.0, 1.0) } else { 0.0 };
    ((a[0] + t * dx - p[0]).powi(2) + (a[1] + t * dy - p[1]).powi(2)).sqrt()
}

/// Which points of the half-pixel lattice (corners and centres) some triangle covers; a point
/// within 1e-6 of a triangle's edge counts as covered (shared edges between triangles).
fn coverage(m: &GeneratedMesh) -> Vec<bool> {
    let (lw, lh) = (2 * m.width as usize + 1, 2 * m.height as usize + 1);
    let mut covered = vec![false; lw * lh];
    for t in &m.triangles {
        let [a, b, c] = t.map(|i| m.vertices[i as usize].map(f64::from));
        let x0 = (2.0 * a[0].min(b[0]).min(c[0])).floor().max(0.0) as usize;
        let x1 = ((2.0 * a[0].max(b[0]).max(c[0])).ceil() as usize).min(lw - 1);
        let y0 = (2.0 * a[1].min(b[1]).min(c[1])).floor().max(0.0) as usize;
        let y1 = ((2.0 * a[1].max(b[1]).max(c[1])).ceil() as usize).min(lh - 1);
        let inside = |p: [f64; 2]| {
            [(a, b), (b, c), (c, a)].iter().all(|&(u, v)| {
                let len = ((v[0] - u[0]).powi(2) + (v[1] - u[1]).powi(2)).sqrt();
                cross(u, v, p) / len >= -1e-6
            })
        };
        for ly in y0..=y1 {
            for lx in x0..=x1 {
                if inside([lx as f64 / 2.0, ly as f64 / 2.0]) {
                    covered[ly * lw + lx] = true;
                }
            }
        }
    }
    covered
}

/// Runs `generate` and checks every promise; returns the mesh for case-specific checks.
fn check(img: &Img, p: &Params) -> GeneratedMesh {
    let m = generate(img.alpha(), p).expect("a mesh");
    assert_eq!(m, generate(img.alpha(), p).unwrap(), "deterministic");
    let (w, h) = (m.width as usize, m.height as usize);
    let thr = p.alpha_threshold;
    let visible = |x: i64, y: i64| img.get(x, y) > thr;

    // Shape of the data.
    assert_eq!(m.uvs.len(), m.vertices.len());
    assert_eq!(m.hull, m.contours.iter().map(Vec::len).sum::<usize>());
    assert_eq!(m.contours.concat(), m.vertices[..m.hull].to_vec(), "the hull is the contours in order");
    for (v, uv) in m.vertices.iter().zip(&m.uvs) {
        assert!(v[0] >= 0.0 && v[1] >= 0.0 && v[0] <= w as f32 && v[1] <= h as f32, "{v:?} inside the image");
        assert_eq!(*uv, [v[0] / w as f32, v[1] / h as f32]);
    }

    // Triangles: positive, not degenerate, exactly tiling the contours, as many as Euler says.
    let mut tri_area = 0.0;
    let mut used = vec![false; m.vertices.len()];
    for t in &m.triangles {
        let [a, b, c] = t.map(|i| m.vertices[i as usize].map(f64::from));
        let area = cross(a, b, c) / 2.0;
        assert!(area > 1e-5, "triangle {t:?} has area {area}");
        tri_area += area;
        for &i in t {
            used[i as usize] = true;
        }
    }
    assert!(used.iter().all(|&u| u), "every vertex is used");
    let mut outer = 0;
    let mut holes = 0;
    let mut contour_area = 0.0;
    for c in &m.contours {
        let mut a = 0.0;
        for i in 0..c.len() {
            let (p, q) = (c[i].map(f64::from), c[(i + 1) % c.len()].map(f64::from));
            a += (p[0] * q[1] - q[0] * p[1]) / 2.0;
        }
        assert!(a.abs() > 0.1, "contour area {a}");
        if a > 0.0 {
            outer += 1;
        } else {
            holes += 1;
        }
        contour_area += a;
    }
    assert!((tri_area - contour_area).abs() < 1e-6 * contour_area.max(1.0), "{tri_area} vs {contour_area}");
    let interior = m.vertices.len() - m.hull;
    assert!(interior <= 2 * MAX_INTERIOR);
    assert_eq!(m.triangles.len() as i64, m.hull as i64 + 2 * interior as i64 + 2 * holes - 2 * outer, "Euler");

    // Visible pixels inside, strictly unless they touch the image border.
    let cov = coverage(&m);
    let lw = 2 * w + 1;
    for y in 0..h as i64 {
        for x in 0..w as i64 {
            if !visible(x, y) {
                continue;
            }
            for (lx, ly) in
                [(2 * x, 2 * y), (2 * x + 2, 2 * y), (2 * x, 2 * y + 2), (2 * x + 2, 2 * y + 2), (2 * x + 1, 2 * y + 1)]
            {
                assert!(
                    cov[ly as usize * lw + lx as usize],
                    "visible pixel ({x}, {y}) point ({lx}/2, {ly}/2) uncovered"
                );
            }
        }
    }
    for c in &m.contours {
        for i in 0..c.len() {
            let (a, b) = (c[i].map(f64::from), c[(i + 1) % c.len()].map(f64::from));
            let x0 = (a[0].min(b[0]) - 1.0).floor() as i64;
            let x1 = (a[0].max(b[0]) + 1.0).ceil() as i64;
            let y0 = (a[1].min(b[1]) - 1.0).floor() as i64;
            let y1 = (a[1].max(b[1]) + 1.0).ceil() as i64;
            for ly in 2 * y0..=2 * y1 {
                for lx in 2 * x0..=2 * x1 {
                    let (px, py) = (lx as f64 / 2.0, ly as f64 / 2.0);
                    let is_visible_point = if lx % 2 == 1 && ly % 2 == 1 {
                        visible(lx / 2, ly / 2)
                    } else if lx % 2 == 0 && ly % 2 == 0 {
                        let (cx, cy) = (lx / 2, ly / 2);
                        visible(cx - 1, cy - 1) || visible(cx, cy - 1) || visible(cx - 1, cy) || visible(cx, cy)
                    } else {
                        false
                    };
                    let on_border = px == 0.0 || py == 0.0 || px == w as f64 || py == h as f64;
                    if is_visible_point && !on_border {
                        let d = seg_dist([px, py], a, b);
                        assert!(d >= 0.1, "visible point ({px}, {py}) only {d} px from the boundary");
                    }
                }
            }
        }
    }

    // Nothing far covered.
    let reach = f64::from(p.padding) + 2.0;
    let r = reach.ceil() as i64 + 1;
    for y in 0..h as i64 {
        for x in 0..w as i64 {
            let mut near = false;
            'search: for v in y - r..=y + r {
                for u in x - r..=x + r {
                    if visible(u, v) && (((u - x).pow(2) + (v - y).pow(2)) as f64) <= reach * reach {
                        near = true;
                        break 'search;
                    }
                }
            }
            if !near {
                let (lx, ly) = (2 * x as usize + 1, 2 * y as usize + 1);
                assert!(!cov[ly * lw + lx], "pixel ({x}, {y}) is farther than {reach} px from anything visible");
            }
        }
    }
    m
}

fn covers(m: &GeneratedMesh, p: [f64; 2]) -> bool {
    m.triangles.iter().any(|t| {
        let [a, b, c] = t.map(|i| m.vertices[i as usize].map(f64::from));
        cross(a, b, p) >= 0.0 && cross(b, c, p) >= 0.0 && cross(c, a, p) >= 0.0
    })
}

#[test]
fn a_disc_is_one_contour_with_interior_points() {
    let img = Img::new(96, 96).disc(48.0, 48.0, 36.0, 255);
    for detail in [0.0, 0.5, 1.0, 2.0, 4.0, 8.0] {
        let m = check(&img, &params(2.0, detail));
        assert_eq!(m.contours.len(), 1);
        assert!(m.vertices.len() > m.hull, "interior points at detail {detail}");
    }
    // A spacing wider than the disc splits no boundary edge, so the hull is the contour alone.
    let coarse = check(&img, &Params { density: 200.0, ..params(2.0, 4.0) });
    let fine = check(&img, &Params { density: 200.0, ..params(2.0, 0.5) });
    assert!(coarse.hull < fine.hull, "more detail, more boundary points: {} vs {}", coarse.hull, fine.hull);
}

#[test]
fn a_ring_keeps_its_hole() {
    let img = Img::new(90, 90).disc(45.0, 45.0, 38.0, 255).disc(45.0, 45.0, 16.0, 0);
    for (padding, detail) in [(0.0, 2.0), (2.0, 2.0), (2.0, 6.0), (5.0, 3.0)] {
        let m = check(&img, &params(padding, detail));
        assert_eq!(m.contours.len(), 2, "outer contour and hole");
        let signed = |c: &Vec<[f32; 2]>| {
            (0..c.len())
                .map(|i| {
                    let (p, q) = (c[i], c[(i + 1) % c.len()]);
                    f64::from(p[0] * q[1] - q[0] * p[1])
                })
                .sum::<f64>()
        };
        assert!(signed(&m.contours[0]) > 0.0 && signed(&m.contours[1]) < 0.0, "holes wind the other way");
        assert!(!covers(&m, [45.0, 45.0]), "the hole's middle stays open (padding {padding})");
    }
}

#[test]
fn a_disc_inside_a_ring_is_an_island_in_a_hole() {
    let img = Img::new(100, 100).disc(50.0, 50.0, 44.0, 255).disc(50.0, 50.0, 28.0, 0).disc(50.0, 50.0, 10.0, 255);
    let m = check(&img, &Params::default());
    assert_eq!(m.contours.len(), 3);
    assert!(!covers(&m, [50.0, 30.5]), "between the island and the ring");
    assert!(covers(&m, [50.0, 50.0]));
}

#[test]
fn two_islands_stay_two() {
    let img = Img::new(120, 60).disc(30.0, 30.0, 20.0, 255).disc(90.0, 30.0, 20.0, 255);
    for padding in [0.0, 2.0, 6.0] {
        let m = check(&img, &params(padding, 2.0));
        assert_eq!(m.contours.len(), 2);
        assert!(!covers(&m, [60.0, 30.0]));
    }
}

#[test]
fn thin_lines_in_every_direction() {
    let mut horizontal = Img::new(60, 20);
    let mut vertical = Img::new(20, 60);
    let mut diagonal = Img::new(50, 50);
    let mut steep = Img::new(40, 60);
    for i in 5..55 {
        horizontal.set(i, 10, 255);
        vertical.set(10, i, 255);
        if i < 45 {
            diagonal.set(i, i, 255);
            diagonal.set(i, 49 - i, 255);
        }
        steep.set(5 + i / 2, i, 255);
    }
    for img in [&horizontal, &vertical, &diagonal, &steep] {
        for (padding, detail) in [(0.0, 0.0), (0.0, 1.0), (0.0, 3.0), (1.0, 2.0), (2.0, 2.0), (3.0, 10.0)] {
            check(img, &params(padding, detail));
        }
    }
}

#[test]
fn a_noisy_edge_with_specks() {
    let mut img = Img::new(120, 120);
    let mut rng = Lcg(7);
    let bumps: Vec<f64> = (0..64).map(|_| rng.next() * 6.0).collect();
    for y in 0..120i64 {
        for x in 0..120i64 {
            let (dx, dy) = (x as f64 + 0.5 - 60.0, y as f64 + 0.5 - 60.0);
            let angle = dy.atan2(dx) + std::f64::consts::PI;
            let bump = bumps[((angle / std::f64::consts::TAU * 64.0) as usize).min(63)];
            if (dx * dx + dy * dy).sqrt() < 40.0 + bump {
                img.set(x, y, 255);
            }
        }
    }
    for _ in 0..60 {
        let (x, y) = ((rng.next() * 120.0) as i64, (rng.next() * 120.0) as i64);
        img.set(x, y, 255);
    }
    for (padding, detail) in [(0.0, 1.0), (0.0, 3.0), (2.0, 2.0), (2.0, 5.0), (4.0, 3.0)] {
        check(&img, &params(padding, detail));
    }
}

#[test]
fn a_pixel_art_sprite_with_soft_alpha() {
    // '#' opaque, '+' half transparent, '.' faint, ' ' clear.
    const SPRITE: [&str; 16] = [
        "                ",
        "     ######     ",
        "   ##++++++##   ",
        "  #++......++#  ",
        "  #+..#..#..+#  ",
        " #+...#..#...+# ",
        " #+..........+# ",
        " #+.#......#.+# ",
        " #+..######..+# ",
        "  #+........+#  ",
        "  #++......++#  ",
        "   ##++++++##   ",
        "     ######     ",
        "    #  ##  #    ",
        "   #   ##   #   ",
        "  ##   ##   ##  ",
    ];
    let mut img = Img::new(16, 16);
    for (y, row) in SPRITE.iter().enumerate() {
        for (x, ch) in row.chars().enumerate() {
            img.set(
                x as i64,
                y as i64,
                match ch {
                    '#' => 255,
                    '+' => 128,
                    '.' => 20,
                    _ => 0,
                },
            );
        }
    }
    for threshold in [0, 19, 20, 127, 128] {
        for (padding, detail) in [(0.0, 0.0), (0.0, 1.0), (1.0, 1.0), (2.0, 2.0)] {
            check(&img, &Params { alpha_threshold: threshold, padding, detail, density: 0.0 });
        }
    }
    let m = check(&img, &Params { alpha_threshold: 20, padding: 0.0, detail: 1.0, density: 0.0 });
    assert!(m.contours.len() >= 2, "the face has holes at threshold 20 (eyes and mouth are clear)");
}

#[test]
fn shapes_touching_the_image_border_stay_inside_the_image() {
    let full = Img::new(12, 7).rect(0, 0, 12, 7, 255);
    let m = check(&full, &Params::default());
    let rectangle = vec![[0.0, 0.0], [6.0, 0.0], [12.0, 0.0], [12.0, 7.0], [6.0, 7.0], [0.0, 7.0]];
    assert_eq!(m.contours, vec![rectangle], "the image rectangle, its long sides split at the 8 px spacing");
    let corner = Img::new(30, 30).disc(0.0, 0.0, 12.0, 255).disc(30.0, 30.0, 9.0, 255).rect(0, 25, 30, 26, 255);
    check(&corner, &params(2.0, 3.0));
    check(&Img::new(1, 1).rect(0, 0, 1, 1, 9), &Params::default());
    check(&Img::new(9, 1).rect(3, 0, 4, 1, 9), &params(0.0, 2.0));
}

#[test]
fn density_sets_the_interior_spacing() {
    let img = Img::new(128, 128).disc(64.0, 64.0, 60.0, 255);
    let sparse = check(&img, &Params { density: 40.0, ..Params::default() });
    let dense = check(&img, &Params { density: 8.0, ..Params::default() });
    let (si, di) = (sparse.vertices.len() - sparse.hull, dense.vertices.len() - dense.hull);
    assert!(si < di, "{si} vs {di}");
    // A lattice of side s holds one point per (√3/2) s²; the clearance band keeps fewer.
    let area = std::f64::consts::PI * 62.0 * 62.0;
    assert!((di as f64) < area / (0.866 * 64.0) && di > 100, "{di} interior points at spacing 8");
    // The spacing grows instead of exceeding the interior budget.
    let tiny = check(&img, &Params { density: 1.0, padding: 0.0, ..Params::default() });
    assert!(tiny.vertices.len() - tiny.hull <= 2 * MAX_INTERIOR);
}

#[test]
fn bad_input_is_an_error_with_a_message() {
    let p = Params::default();
    let e = generate(Alpha { width: 0, height: 0, alpha: &[] }, &p).unwrap_err();
    assert!(matches!(e, MeshError::BadImage(_)), "{e}");
    let e = generate(Alpha { width: 4, height: 4, alpha: &[255; 15] }, &p).unwrap_err();
    assert_eq!(e.to_string(), "bad image: a 4×4 image needs 16 alpha bytes (one per pixel), got 15");
    let e = generate(Alpha { width: 3, height: 3, alpha: &[7; 9] }, &Params { alpha_threshold: 7, ..p.clone() })
        .unwrap_err();
    assert_eq!(e, MeshError::NothingVisible { threshold: 7 });
    assert_eq!(e.to_string(), "nothing visible: every pixel's alpha is at or below the threshold 7");
    let one = Alpha { width: 1, height: 1, alpha: &[255] };
    for bad in [
        Params { padding: -1.0, ..p.clone() },
        Params { padding: f32::NAN, ..p.clone() },
        Params { detail: 101.0, ..p.clone() },
        Params { detail: f32::INFINITY, ..p.clone() },
        Params { density: 0.5, ..p.clone() },
        Params { density: -3.0, ..p.clone() },
        Params { alpha_threshold: 255, ..p.clone() },
    ] {
        let e = generate(one, &bad).unwrap_err();
        assert!(matches!(e, MeshError::BadParameter(_)), "{bad:?}: {e}");
        assert_eq!(bad.validate().unwrap_err(), e);
    }
    assert_eq!(
        Params { padding: -1.0, ..p.clone() }.validate().unwrap_err().to_string(),
        "bad mesh parameter: padding -1 is out of range: use 0 to 100 px"
    );
    let e = generate(Alpha { width: 20000, height: 1, alpha: &[0; 20000] }, &p).unwrap_err();
    assert!(matches!(e, MeshError::BadImage(_)), "{e}");
}

#[test]
fn triangle_counts_stay_modest_at_default_settings() {
    let img = Img::new(256, 256).disc(128.0, 128.0, 100.0, 255).disc(128.0, 128.0, 40.0, 0);
    let m = check(&img, &Params::default());
    assert!(m.triangles.len() < 400, "{} triangles", m.triangles.len());
}

#[test]
fn sparse_noise_makes_many_tiny_islands() {
    let mut rng = Lcg(3);
    let mut img = Img::new(64, 64);
    for a in img.a.iter_mut() {
        if rng.next() < 0.08 {
            *a = 255;
        }
    }
    for (padding, detail) in [(0.0, 0.0), (0.0, 2.0), (0.0, 10.0), (1.0, 2.0), (2.5, 4.0)] {
        check(&img, &params(padding, detail));
    }
    assert!(check(&img, &params(0.0, 2.0)).contours.len() > 50);
}

#[test]
fn a_checkerboard_is_one_rectangle() {
    let mut img = Img::new(24, 16);
    for y in 0..16 {
        for x in 0..24 {
            if (x + y) % 2 == 0 {
                img.set(x, y, 255);
            }
        }
    }
    let m = check(&img, &params(0.0, 2.0));
    assert_eq!(m.contours.len(), 1, "diagonal neighbours share corners, so every corner is inside");
}

/// A few overlapping discs and holes at random, specks, and optionally a one-pixel line.
fn blob(seed: u64, size: u32, line: bool) -> Img {
    let mut rng = Lcg(seed);
    let mut img = Img::new(size, size);
    let s = f64::from(size);
    for i in 0..6 {
        let (x, y, r) = (rng.next() * s, rng.next() * s, 1.0 + rng.next() * s / 4.0);
        img = img.disc(x, y, r, if i % 3 == 2 { 0 } else { 200 });
    }
    for _ in 0..(rng.next() * 8.0) as usize {
        let (x, y) = ((rng.next() * s) as i64, (rng.next() * s) as i64);
        img.set(x, y, 255);
    }
    // A one-pixel line at a random slope.
    let (x0, y0, x1, y1) = (rng.next() * s, rng.next() * s, rng.next() * s, rng.next() * s);
    for i in (0..=size * 2).filter(|_| line) {
        let t = f64::from(i) / f64::from(size * 2);
        img.set((x0 + (x1 - x0) * t) as i64, (y0 + (y1 - y0) * t) as i64, 255);
    }
    img
}

#[test]
fn a_lattice_row_through_a_contour_vertex_still_pairs_its_crossings() {
    // Found by the property below: a row of interior points passed exactly through a contour
    // vertex, lost one crossing to rounding and put points outside the shape.
    let img = blob(118_880, 40, false);
    check(&img, &Params { alpha_threshold: 200, padding: 4.809_448_7, detail: 5.038_130_8, density: 5.817_526_3 });
}

proptest! {
    // 48 cases by default; PROPTEST_CASES=5000 for a longer hunt.
    #![proptest_config(ProptestConfig {
        cases: std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(48),
        ..ProptestConfig::default()
    })]

    #[test]
    fn random_blobs_keep_every_promise(
        seed in 0u64..1_000_000,
        padding in 0.0f32..6.0,
        detail in 0.0f32..12.0,
        threshold in prop_oneof![Just(0u8), Just(199u8), Just(200u8)],
        density in prop_oneof![Just(0.0f32), 2.0f32..30.0],
    ) {
        let img = blob(seed, std::env::var("BLOB_SIZE").ok().and_then(|v| v.parse().ok()).unwrap_or(40), true);
        let p = Params { alpha_threshold: threshold, padding, detail, density };
        if img.a.iter().any(|&a| a > threshold) {
            check(&img, &p);
        } else {
            prop_assert_eq!(generate(img.alpha(), &p), Err(MeshError::NothingVisible { threshold }));
        }
    }
}
