//! The libGDX/Spine text atlas: parsing (new and old keys, errors with lines) and cutting regions
//! back out of page PNGs that these tests paint themselves.

use gelenk_spine::atlas::{parse_atlas, region_images, Atlas, AtlasError, AtlasPage, AtlasRegion};
use image::{imageops, Rgba, RgbaImage};

/// A region as the test means it: its upright packed image is `w`×`h`, stored in the page at
/// (x, y) turned `degrees` counter-clockwise, inside an original of `orig` with `offset` from
/// the original's left/bottom.
struct Spec {
    name: &'static str,
    index: Option<i32>,
    x: u32,
    y: u32,
    w: u32,
    h: u32,
    degrees: u32,
    offset: (u32, u32),
    orig: (u32, u32),
}

const fn spec(name: &'static str, x: u32, y: u32, w: u32, h: u32, degrees: u32) -> Spec {
    Spec { name, index: None, x, y, w, h, degrees, offset: (0, 0), orig: (w, h) }
}

/// Regions of the straight-alpha page (64×32).
const PAGE1: [Spec; 8] = [
    spec("plain", 0, 0, 8, 5, 0),
    spec("turned", 10, 0, 6, 3, 90),
    Spec { offset: (2, 1), orig: (10, 8), ..spec("stripped", 20, 0, 6, 5, 0) },
    spec("upside", 30, 0, 4, 3, 180),
    spec("counter", 40, 0, 5, 3, 270),
    Spec { offset: (1, 2), orig: (8, 9), ..spec("turned_stripped", 50, 0, 5, 4, 90) },
    Spec { index: Some(0), ..spec("frame", 0, 10, 3, 3, 0) },
    Spec { index: Some(1), ..spec("frame", 4, 10, 3, 3, 0) },
];

const NEW_STYLE: &str = "atlas_page.png
size: 64,32
filter: Linear,Linear
pma: false
plain
bounds: 0,0,8,5
turned
bounds: 10,0,6,3
rotate: 90
stripped
bounds: 20,0,6,5
offsets: 2,1,10,8
upside
bounds: 30,0,4,3
rotate: 180
counter
bounds: 40,0,5,3
rotate: 270
turned_stripped
bounds: 50,0,5,4
offsets: 1,2,8,9
rotate: 90
frame
bounds: 0,10,3,3
index: 0
frame
bounds: 4,10,3,3
index: 1

pma_page.png
size: 16,16
format: RGBA8888
filter: Nearest,Nearest
repeat: none
pma: true
scale: 0.5
glow
bounds: 1,1,3,2
split: 1,1,1,1
";

/// Every upright pixel of every region gets its own colour; the alpha varies too.
fn colour(region: usize, ux: u32, uy: u32) -> Rgba<u8> {
    Rgba([(20 + ux * 25) as u8, (20 + uy * 25) as u8, (10 + region * 30) as u8, (255 - ux - uy) as u8])
}

fn upright(i: usize, s: &Spec) -> RgbaImage {
    RgbaImage::from_fn(s.w, s.h, |x, y| colour(i, x, y))
}

/// The page as a packer would write it: each upright image turned counter-clockwise by its
/// degrees (image's `rotateN` turn clockwise), on a background no region uses.
fn page1() -> RgbaImage {
    let mut page = RgbaImage::from_pixel(64, 32, Rgba([1, 2, 3, 255]));
    for (i, s) in PAGE1.iter().enumerate() {
        let up = upright(i, s);
        let stored = match s.degrees {
            90 => imageops::rotate270(&up),
            180 => imageops::rotate180(&up),
            270 => imageops::rotate90(&up),
            _ => up,
        };
        imageops::replace(&mut page, &stored, i64::from(s.x), i64::from(s.y));
    }
    page
}

/// The image an extracted region must be: transparent at the original size, the upright image
/// at offsetX from the left and offsetY from the bottom.
fn expected(i: usize, s: &Spec) -> RgbaImage {
    let mut out = RgbaImage::new(s.orig.0, s.orig.1);
    let top = s.orig.1 - s.offset.1 - s.h;
    imageops::replace(&mut out, &upright(i, s), i64::from(s.offset.0), i64::from(top));
    out
}

fn png(image: &RgbaImage) -> Vec<u8> {
    let mut bytes = std::io::Cursor::new(Vec::new());
    image.write_to(&mut bytes, image::ImageFormat::Png).unwrap();
    bytes.into_inner()
}

fn decode(bytes: &[u8]) -> RgbaImage {
    image::load_from_memory(bytes).unwrap().into_rgba8()
}

/// The premultiplied page: straight colours chosen so that premultiplying is exact.
/// (straight, alpha) → stored (premultiplied).
const GLOW: [[[u8; 4]; 3]; 2] = [
    // alpha 51 = 255/5: channels that are multiples of 5 premultiply exactly.
    [[40, 20, 0, 51], [0, 0, 0, 0], [51, 51, 51, 51]],
    // alpha 85 = 255/3; a stored channel above alpha (invalid) must clamp to 255; alpha 255.
    [[85, 15, 5, 85], [90, 10, 0, 60], [7, 8, 9, 255]],
];
const GLOW_STRAIGHT: [[[u8; 4]; 3]; 2] =
    [[[200, 100, 0, 51], [0, 0, 0, 0], [255, 255, 255, 51]], [[255, 45, 15, 85], [255, 43, 0, 60], [7, 8, 9, 255]]];

fn pma_page() -> RgbaImage {
    let mut page = RgbaImage::from_pixel(16, 16, Rgba([9, 9, 9, 9]));
    for (y, row) in GLOW.iter().enumerate() {
        for (x, px) in row.iter().enumerate() {
            page.put_pixel(1 + x as u32, 1 + y as u32, Rgba(*px));
        }
    }
    page
}

fn pages() -> impl FnMut(&str) -> Result<Vec<u8>, AtlasError> {
    let (a, b) = (png(&page1()), png(&pma_page()));
    move |name| match name {
        "atlas_page.png" => Ok(a.clone()),
        "pma_page.png" => Ok(b.clone()),
        other => Err(AtlasError::Page { page: other.to_string(), message: "no such file".to_string() }),
    }
}

fn region(s: &Spec) -> AtlasRegion {
    AtlasRegion {
        name: s.name.to_string(),
        index: s.index,
        x: s.x,
        y: s.y,
        width: s.w,
        height: s.h,
        offset_x: s.offset.0,
        offset_y: s.offset.1,
        original_width: s.orig.0,
        original_height: s.orig.1,
        degrees: s.degrees,
    }
}

#[test]
fn parses_spine4_pages_and_regions() {
    let atlas = parse_atlas(NEW_STYLE).unwrap();
    let want = Atlas {
        pages: vec![
            AtlasPage {
                name: "atlas_page.png".to_string(),
                width: 64,
                height: 32,
                pma: false,
                scale: 1.0,
                regions: PAGE1.iter().map(region).collect(),
            },
            AtlasPage {
                name: "pma_page.png".to_string(),
                width: 16,
                height: 16,
                pma: true,
                scale: 0.5,
                regions: vec![region(&spec("glow", 1, 1, 3, 2, 0))],
            },
        ],
    };
    assert_eq!(atlas, want);
    let turned = &atlas.pages[0].regions[1];
    assert_eq!(turned.page_size(), (3, 6), "a 90° region occupies height×width of the page");
    assert_eq!(atlas.pages[0].regions[2].offset_top(), 2);
    let (page, frame) = atlas.find_region("frame", Some(1)).unwrap();
    assert_eq!((page.name.as_str(), frame.x), ("atlas_page.png", 4));
    assert!(atlas.find_region("frame", None).is_none());
}

#[test]
fn extracted_regions_are_upright_at_original_size() {
    let atlas = parse_atlas(NEW_STYLE).unwrap();
    let mut asked = Vec::new();
    let mut load = pages();
    let images = region_images(&atlas, |name| {
        asked.push(name.to_string());
        load(name)
    })
    .unwrap();
    assert_eq!(asked, ["atlas_page.png", "pma_page.png"], "each page decoded once");
    let names: Vec<&str> = images.iter().map(|r| r.name.as_str()).collect();
    assert_eq!(
        names,
        ["plain", "turned", "stripped", "upside", "counter", "turned_stripped", "frame_0", "frame_1", "glow"]
    );
    for (i, s) in PAGE1.iter().enumerate() {
        let img = &images[i];
        assert_eq!((img.width, img.height), s.orig, "{}", s.name);
        let got = decode(&img.png);
        assert_eq!(got, expected(i, s), "{} pixels", s.name);
    }
}

#[test]
fn rotated_corners_are_where_libgdx_puts_them() {
    let page = page1();
    let atlas = parse_atlas(NEW_STYLE).unwrap();
    let images = region_images(&atlas, pages()).unwrap();
    // "turned" (6×3 upright, 90°): its upright top-left is stored at the page rectangle's
    // bottom-left, its top-right at the rectangle's top-left.
    let turned = decode(&images[1].png);
    assert_eq!(turned.get_pixel(0, 0), page.get_pixel(10, 5));
    assert_eq!(turned.get_pixel(5, 0), page.get_pixel(10, 0));
    assert_eq!(*turned.get_pixel(0, 0), colour(1, 0, 0));
    // "counter" (5×3, 270°): upright top-left at the rectangle's top-right.
    let counter = decode(&images[4].png);
    assert_eq!(counter.get_pixel(0, 0), page.get_pixel(42, 0));
    // "upside" (4×3, 180°): upright top-left at the rectangle's bottom-right.
    let upside = decode(&images[3].png);
    assert_eq!(upside.get_pixel(0, 0), page.get_pixel(33, 2));
    // "stripped": 2 transparent columns on the left, offsetY 1 from the bottom → 8-1-5 = 2
    // transparent rows on top.
    let stripped = decode(&images[2].png);
    assert_eq!(stripped.get_pixel(1, 4).0[3], 0);
    assert_eq!(stripped.get_pixel(2, 1).0[3], 0);
    assert_eq!(stripped.get_pixel(2, 2), page.get_pixel(20, 0));
    assert_eq!(stripped.get_pixel(7, 6), page.get_pixel(25, 4));
    assert_eq!(stripped.get_pixel(8, 6).0[3], 0);
    assert_eq!(stripped.get_pixel(7, 7).0[3], 0);
}

/// Spine's `MeshAttachment.updateRegion`: a region UV (normalized to the original image, v down)
/// to a page UV, per rotation.
fn spine_uv(r: &AtlasRegion, page: (u32, u32), ru: f64, rv: f64) -> (f64, f64) {
    let (tw, th) = (f64::from(page.0), f64::from(page.1));
    let (ow, oh) = (f64::from(r.original_width), f64::from(r.original_height));
    let (ox, oy) = (f64::from(r.offset_x), f64::from(r.offset_y));
    let (w, h) = (f64::from(r.width), f64::from(r.height));
    let (u, v) = (f64::from(r.x) / tw, f64::from(r.y) / th);
    match r.degrees {
        90 => {
            let u = u - (oh - oy - h) / tw;
            let v = v - (ow - ox - w) / th;
            (u + rv * oh / tw, v + (1.0 - ru) * ow / th)
        }
        180 => {
            let u = u - (ow - ox - w) / tw;
            let v = v - oy / th;
            (u + (1.0 - ru) * ow / tw, v + (1.0 - rv) * oh / th)
        }
        270 => {
            let u = u - oy / tw;
            let v = v - ox / th;
            (u + (1.0 - rv) * oh / tw, v + ru * ow / th)
        }
        _ => {
            let u = u - ox / tw;
            let v = v - (oh - oy - h) / th;
            (u + ru * ow / tw, v + rv * oh / th)
        }
    }
}

/// Sampling the extracted image at a region UV gives what Spine's runtime samples from the page
/// at the UV it computes: the images can replace the page for every rotation and stripping.
#[test]
fn extracted_pixels_match_spine_mesh_uvs() {
    let page = page1();
    let atlas = parse_atlas(NEW_STYLE).unwrap();
    let images = region_images(&atlas, pages()).unwrap();
    for (r, img) in atlas.pages[0].regions.iter().zip(&images) {
        let got = decode(&img.png);
        let mut content = 0;
        for y in 0..got.height() {
            for x in 0..got.width() {
                let px = got.get_pixel(x, y);
                let (ru, rv) =
                    ((f64::from(x) + 0.5) / f64::from(got.width()), (f64::from(y) + 0.5) / f64::from(got.height()));
                let (u, v) = spine_uv(r, (64, 32), ru, rv);
                let (px_u, px_v) = ((u * 64.0).floor() as i64, (v * 32.0).floor() as i64);
                let (pw, ph) = r.page_size();
                let in_rect = (i64::from(r.x)..i64::from(r.x + pw)).contains(&px_u)
                    && (i64::from(r.y)..i64::from(r.y + ph)).contains(&px_v);
                if in_rect {
                    content += 1;
                    assert_eq!(px, page.get_pixel(px_u as u32, px_v as u32), "{} at {x},{y}", r.name);
                } else {
                    assert_eq!(px.0, [0, 0, 0, 0], "{} whitespace at {x},{y}", r.name);
                }
            }
        }
        assert_eq!(content, r.width * r.height, "{}", r.name);
    }
}

#[test]
fn pma_pages_are_unpremultiplied() {
    let atlas = parse_atlas(NEW_STYLE).unwrap();
    let images = region_images(&atlas, pages()).unwrap();
    let glow = decode(&images[8].png);
    assert_eq!(glow.dimensions(), (3, 2));
    for (y, row) in GLOW_STRAIGHT.iter().enumerate() {
        for (x, want) in row.iter().enumerate() {
            assert_eq!(glow.get_pixel(x as u32, y as u32).0, *want, "glow {x},{y}");
        }
    }
}

#[test]
fn old_libgdx_keys_parse_like_new_ones() {
    let old = "
atlas_page.png
size: 64,32
format: RGBA8888
filter: Linear,Linear
repeat: none
plain
  rotate: false
  xy: 0, 0
  size: 8, 5
  orig: 8, 5
  offset: 0, 0
  index: -1
turned
  rotate: true
  xy: 10, 0
  size: 6, 3
  orig: 6, 3
  offset: 0, 0
  index: -1
turned_stripped
  rotate: true
  xy: 50, 0
  size: 5, 4
  orig: 8, 9
  offset: 1, 2
  index: -1
frame
  rotate: false
  xy: 4, 10
  size: 3, 3
  orig: 3, 3
  offset: 0, 0
  index: 1
";
    let new = "atlas_page.png\r\nsize: 64,32\r\nfilter: Linear,Linear\r\nplain\r\nbounds: 0,0,8,5\r\n\
        turned\r\nbounds: 10,0,6,3\r\nrotate: 90\r\nturned_stripped\r\nbounds: 50,0,5,4\r\n\
        offsets: 1,2,8,9\r\nrotate: 90\r\nframe\r\nbounds: 4,10,3,3\r\nindex: 1\r\n";
    let old = parse_atlas(old).unwrap();
    assert_eq!(old, parse_atlas(new).unwrap());
    let names: Vec<&str> = old.pages[0].regions.iter().map(|r| r.name.as_str()).collect();
    assert_eq!(names, ["plain", "turned", "turned_stripped", "frame"]);
    assert_eq!(old.pages[0].regions[2], region(&PAGE1[5]));
    assert_eq!(old.pages[0].regions[3], region(&PAGE1[7]));
}

#[test]
fn errors_name_the_line() {
    let cases = [
        ("p.png\nsize: 8,8\nr\nbounds: a,b\n", "line 4: bounds needs 4 numbers, got 'a,b'"),
        ("p.png\nsize: 8,8\nr\nbounds: 0,0,1,1,1\n", "line 4: bounds needs 4 numbers, got '0,0,1,1,1'"),
        ("p.png\nsize: 8\n", "line 2: size needs 2 numbers, got '8'"),
        (
            "p.png\nsize: 8,8\nr\nbounds: 0,0,2,2\nrotate: 45\n",
            "line 5: unknown rotation '45' (expected true, false, 0, 90, 180 or 270)",
        ),
        (
            "p.png\nsize: 8,8\na\nbounds: 0,0,1,1\nr\nbounds: 4,4,5,2\n",
            "line 5: region 'r' (4,4 size 5x2 in the page) lies outside its page 'p.png' (8x8)",
        ),
        (
            // 8×2 upright is 2×8 in the page when turned: too tall for an 8×4 page.
            "p.png\nsize: 8,4\nr\nbounds: 0,0,8,2\nrotate: true\n",
            "line 3: region 'r' (0,0 size 2x8 in the page) lies outside its page 'p.png' (8x4)",
        ),
        (
            "bounds: 0,0,1,1\np.png\nsize: 8,8\n",
            "line 1: 'bounds' is region data before any page (a page starts with its image file \
             name, then size:)",
        ),
        (
            "p.png\nsize: 8,8\nr\nbounds: 0,0,1,1\n\nxy: 1,1\n",
            "line 6: 'xy' is region data before any page (a page starts with its image file \
             name, then size:)",
        ),
        (
            "p.png\nbounds: 0,0,1,1\n",
            "line 2: 'bounds' is region data before any page (a page starts with its image file \
             name, then size:)",
        ),
        ("p.png\nsize: 8,8\n\nq.png\nfilter: Linear,Linear\nr\n", "line 4: page 'q.png' has no size: line"),
        (
            "p.png\nsize: 8,8\nr\nrotate: 90\ns\nbounds: 0,0,1,1\n",
            "line 3: region 'r' has no bounds: (or xy: and size:) line",
        ),
        ("p.png\nsize: 8,8\nr\nbounds: 0,0,0,1\n", "line 3: region 'r' has zero width or height"),
        ("p.png\nsize: 8,8\npma: yes\n", "line 3: pma must be true or false, got 'yes'"),
        (
            "p.png\nsize: 8,8\nr\nbounds: 0,0,4,4\noffsets: 1,0,4,4\n",
            "line 3: region 'r': its packed 4x4 image at offset 1,0 does not fit its original \
             size 4x4",
        ),
        ("p.png\nsize: 8,8\nr\nbounds: 0,0,1,1\nindex: first\n", "line 5: index needs 1 integer, got 'first'"),
        ("p.png\nsize: 8,-8\n", "line 2: size needs 2 numbers, got '8,-8'"),
        ("p.png\nsize: 8,8\nscale: 0\n", "line 3: scale needs 1 positive number, got '0'"),
    ];
    for (text, want) in cases {
        let err = parse_atlas(text).expect_err(text);
        assert_eq!(err.to_string(), want, "{text:?}");
    }
}

#[test]
fn wrong_page_images_are_refused() {
    let atlas = parse_atlas(NEW_STYLE).unwrap();
    let small = png(&RgbaImage::new(32, 32));
    let err = region_images(&atlas, |_| Ok(small.clone())).unwrap_err();
    assert_eq!(err.to_string(), "page 'atlas_page.png': the image is 32x32 but the atlas says size: 64,32");
    let err = region_images(&atlas, |_| Ok(b"not a png".to_vec())).unwrap_err();
    assert!(err.to_string().starts_with("page 'atlas_page.png': cannot decode the PNG"), "{err}");
    let mut load = pages();
    let err = region_images(&atlas, |name| load(&name.replace("pma_", "missing_"))).unwrap_err();
    assert_eq!(err.to_string(), "page 'missing_page.png': no such file");
}

#[test]
fn hand_built_inconsistent_regions_are_errors_not_panics() {
    let mut atlas = parse_atlas(NEW_STYLE).unwrap();
    atlas.pages[0].regions[0].x = 60;
    let err = region_images(&atlas, pages()).unwrap_err();
    assert_eq!(err.to_string(), "region 'plain': bounds, offsets or rotation are inconsistent");
    let mut atlas = parse_atlas(NEW_STYLE).unwrap();
    atlas.pages[0].regions[0].original_width = u32::MAX;
    assert!(region_images(&atlas, pages()).is_err());
    let mut atlas = parse_atlas(NEW_STYLE).unwrap();
    let r = &mut atlas.pages[0].regions[0];
    (r.width, r.height, r.original_width, r.original_height) = (0, 0, 0, 0);
    let _ = region_images(&atlas, pages());
    let r = &mut atlas.pages[0].regions[0];
    (r.degrees, r.width, r.height) = (45, 1, 1);
    assert!(region_images(&atlas, pages()).is_err());
}

/// Truncated, mangled and shuffled atlases give Ok or Err, never a panic (also when their
/// regions are then cut out of the real pages).
#[test]
fn garbage_never_panics() {
    let mut load = pages();
    let (p1, p2) = (load("atlas_page.png").unwrap(), load("pma_page.png").unwrap());
    let try_text = |text: &str| {
        if let Ok(atlas) = parse_atlas(text) {
            let _ = region_images(&atlas, |name| Ok(if name == "pma_page.png" { p2.clone() } else { p1.clone() }));
        }
    };
    for (i, _) in NEW_STYLE.char_indices() {
        try_text(&NEW_STYLE[..i]);
    }
    let lines: Vec<&str> = NEW_STYLE.lines().collect();
    for skip in 0..lines.len() {
        let mut l = lines.clone();
        l.remove(skip);
        try_text(&l.join("\n"));
        let mut l = lines.clone();
        l.insert(skip, lines[skip]);
        try_text(&l.join("\n"));
    }
    let junk = [
        "",
        ":",
        ",",
        ",,",
        "-1",
        "\n",
        "\r",
        "\r\n",
        "999999999999",
        "4294967295",
        "x",
        " ",
        "true",
        "90",
        "270",
        "0",
        "é",
        "\t",
        "rotate: 270\n",
        "offsets: 0,0,9999,9999\n",
    ];
    let mut seed = 0x2545_f491_u64;
    let mut next = |n: usize| {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed % n as u64) as usize
    };
    for _ in 0..1500 {
        let mut text = NEW_STYLE.to_string();
        for _ in 0..1 + next(4) {
            let mut at = next(text.len() + 1);
            while !text.is_char_boundary(at) {
                at -= 1;
            }
            let cut = (at + next(4)).min(text.len());
            let cut = (at..=cut).rev().find(|&c| text.is_char_boundary(c)).unwrap_or(at);
            text.replace_range(at..cut, junk[next(junk.len())]);
        }
        try_text(&text);
    }
}
