//! Where a triangle lands on screen: the part in front of the near plane,
//! projected and clipped to the viewport, as a pixel rectangle and a bound on
//! the pixel centres it covers. Both the raster-cost check
//! (`render::cost`) and the ray-cast reference ([`super::raycast`]) use it,
//! so a triangle behind the eye costs neither anything.
//!
//! Deterministic and linear: one pass over the triangles, a few dozen
//! floating-point operations each, no allocation.

use glam::{DVec2, DVec4};

/// A triangle's footprint on a `width`×`height` screen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Footprint {
    /// The pixel rectangle (inclusive, rows from the top) whose centres the
    /// clipped triangle can cover, with one pixel of slack on each side for
    /// rounding: the ray-cast tests each of its pixels.
    pub x0: usize,
    /// Top row.
    pub y0: usize,
    /// Right column (inclusive).
    pub x1: usize,
    /// Bottom row (inclusive).
    pub y1: usize,
    /// An upper bound on the pixel centres the rasterizer fills: the smaller
    /// of the rectangle's pixel count and A + P/2 + 1 for the clipped
    /// polygon's area A and perimeter P (a convex region holds at most that
    /// many lattice points), so a zero-area sliver still costs its length.
    pub pixels: f64,
}

impl Footprint {
    /// Pixels in the rectangle: the ray tests the ray-cast makes.
    pub fn rect_pixels(&self) -> u64 {
        ((self.x1 - self.x0 + 1) * (self.y1 - self.y0 + 1)) as u64
    }
}

/// At most 3 corners, +1 from the near plane, +1 from each viewport side.
const MAX_CORNERS: usize = 8;

/// A convex polygon of at most [`MAX_CORNERS`] corners, on the stack.
#[derive(Clone, Copy)]
struct Poly<T: Copy> {
    corners: [T; MAX_CORNERS],
    len: usize,
}

impl<T: Copy + Default> Poly<T> {
    fn new() -> Self {
        Poly {
            corners: [T::default(); MAX_CORNERS],
            len: 0,
        }
    }

    fn push(&mut self, p: T) {
        if self.len < MAX_CORNERS {
            self.corners[self.len] = p;
            self.len += 1;
        }
    }

    fn as_slice(&self) -> &[T] {
        &self.corners[..self.len]
    }
}

/// The footprint of the clip-space triangle `clip` on a `width`×`height`
/// screen, or `None` where no part of it is both in front of the near plane
/// (wgpu's clip z ≥ 0, which implies w > 0) and on screen.
pub fn footprint(clip: &[DVec4; 3], width: u32, height: u32) -> Option<Footprint> {
    let (w, h) = (f64::from(width), f64::from(height));
    if clip.iter().any(|c| !c.is_finite()) || width == 0 || height == 0 {
        return None;
    }
    let front = clip_near(clip);
    if front.len < 3 {
        return None;
    }
    if front.as_slice().iter().any(|c| c.w <= 0.0) {
        // Not a perspective projection's clip space (z ≥ 0 there means
        // w ≥ near > 0): assume the worst, the whole screen.
        return Some(whole_screen(width, height));
    }
    let mut screen: Poly<DVec2> = Poly::new();
    for c in front.as_slice() {
        screen.push(DVec2::new(
            (c.x / c.w + 1.0) * 0.5 * w,
            (1.0 - c.y / c.w) * 0.5 * h,
        ));
    }
    let inside = clip_to_rect(screen, w, h)?;
    let (lo, hi) = bounds(inside.as_slice());
    // Pixel centres at i + 0.5 inside [lo, hi], one pixel of slack each side.
    let x0 = (lo.x - 1.0).floor().max(0.0) as usize;
    let y0 = (lo.y - 1.0).floor().max(0.0) as usize;
    let x1 = ((hi.x + 1.0).ceil() as usize).min(width as usize - 1);
    let y1 = ((hi.y + 1.0).ceil() as usize).min(height as usize - 1);
    if x0 > x1 || y0 > y1 {
        return None;
    }
    let (area, perimeter) = area_perimeter(inside.as_slice());
    let mut f = Footprint {
        x0,
        y0,
        x1,
        y1,
        pixels: 0.0,
    };
    f.pixels = (area + perimeter * 0.5 + 1.0).min(f.rect_pixels() as f64);
    Some(f)
}

fn whole_screen(width: u32, height: u32) -> Footprint {
    let (x1, y1) = (width as usize - 1, height as usize - 1);
    Footprint {
        x0: 0,
        y0: 0,
        x1,
        y1,
        pixels: (width as f64) * (height as f64),
    }
}

/// The triangle's part with z ≥ 0 (in front of the near plane), in clip space.
fn clip_near(clip: &[DVec4; 3]) -> Poly<DVec4> {
    let mut out = Poly::new();
    for k in 0..3 {
        let (a, b) = (clip[k], clip[(k + 1) % 3]);
        if a.z >= 0.0 {
            out.push(a);
        }
        if (a.z >= 0.0) != (b.z >= 0.0) {
            let t = a.z / (a.z - b.z);
            out.push(a + (b - a) * t);
        }
    }
    out
}

/// Sutherland–Hodgman against the four sides of [0, w] × [0, h]; `None`
/// when nothing is left.
fn clip_to_rect(mut poly: Poly<DVec2>, w: f64, h: f64) -> Option<Poly<DVec2>> {
    for (axis, bound, keep_below) in [(0, 0.0, false), (0, w, true), (1, 0.0, false), (1, h, true)]
    {
        let inside = |p: DVec2| {
            if keep_below {
                p[axis] <= bound
            } else {
                p[axis] >= bound
            }
        };
        let mut next = Poly::new();
        let corners = poly.as_slice();
        for k in 0..corners.len() {
            let (a, b) = (corners[k], corners[(k + 1) % corners.len()]);
            if inside(a) {
                next.push(a);
            }
            if inside(a) != inside(b) {
                let t = (bound - a[axis]) / (b[axis] - a[axis]);
                next.push(a + (b - a) * t);
            }
        }
        if next.len == 0 {
            return None;
        }
        poly = next;
    }
    Some(poly)
}

fn bounds(corners: &[DVec2]) -> (DVec2, DVec2) {
    corners.iter().fold(
        (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
        |(lo, hi), &p| (lo.min(p), hi.max(p)),
    )
}

/// The polygon's area (shoelace) and perimeter.
fn area_perimeter(corners: &[DVec2]) -> (f64, f64) {
    let n = corners.len();
    let (mut twice, mut perimeter) = (0.0, 0.0);
    for k in 0..n {
        let (a, b) = (corners[k], corners[(k + 1) % n]);
        twice += a.perp_dot(b);
        perimeter += a.distance(b);
    }
    (twice.abs() * 0.5, perimeter)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Clip coordinates of screen point (x, y) of a `w`×`h` screen at depth
    /// `z` (clip z) and `w_clip`.
    fn at(x: f64, y: f64, sw: f64, sh: f64, wc: f64) -> DVec4 {
        DVec4::new(
            (x / sw * 2.0 - 1.0) * wc,
            (1.0 - y / sh * 2.0) * wc,
            0.5 * wc,
            wc,
        )
    }

    #[test]
    fn a_triangle_on_screen_costs_its_area_and_half_its_perimeter() {
        // Legs 10 and 20 px inside a 100×100 screen: area 100, perimeter
        // 30 + √500.
        let t = [
            at(10.0, 10.0, 100.0, 100.0, 2.0),
            at(30.0, 10.0, 100.0, 100.0, 3.0),
            at(10.0, 20.0, 100.0, 100.0, 1.0),
        ];
        let f = footprint(&t, 100, 100).unwrap();
        let bound = 100.0 + (30.0 + 500f64.sqrt()) * 0.5 + 1.0;
        assert!((f.pixels - bound).abs() < 1e-9, "{f:?}");
        // The corners' pixels with one of slack (a second where the corner's
        // projection rounds a hair below the integer).
        assert!((8..=9).contains(&f.x0) && (8..=9).contains(&f.y0), "{f:?}");
        assert!(
            (31..=32).contains(&f.x1) && (21..=22).contains(&f.y1),
            "{f:?}"
        );
    }

    #[test]
    fn a_triangle_behind_the_eye_has_no_footprint() {
        // All three corners behind the eye (w < 0, z < 0): the old ray-cast
        // gave such a triangle the whole screen.
        let t = [
            DVec4::new(0.0, 0.0, -1.0, -0.5),
            DVec4::new(1.0, 0.0, -1.0, -0.5),
            DVec4::new(0.0, 1.0, -1.0, -0.5),
        ];
        assert_eq!(footprint(&t, 64, 64), None);
    }

    #[test]
    fn a_triangle_crossing_the_near_plane_keeps_only_its_front() {
        // Corners at z = ±1: the front part is the half nearer corner 0.
        let t = [
            DVec4::new(-0.5, -0.5, 1.0, 1.0),
            DVec4::new(0.5, -0.5, -1.0, 1.0),
            DVec4::new(-0.5, 0.5, -1.0, 1.0),
        ];
        let f = footprint(&t, 100, 100).unwrap();
        let whole = footprint(&t.map(|c| DVec4::new(c.x, c.y, 1.0, c.w)), 100, 100).unwrap();
        assert!(f.pixels < whole.pixels * 0.5, "{f:?} against {whole:?}");
        assert!(f.x1 < whole.x1 && f.y1 > whole.y0);
    }

    #[test]
    fn a_screen_filling_triangle_costs_the_screen_once() {
        // Far larger than the screen: clipped to it, so at most w·h pixels.
        let t = [
            DVec4::new(-100.0, -100.0, 0.5, 1.0),
            DVec4::new(300.0, -100.0, 0.5, 1.0),
            DVec4::new(-100.0, 300.0, 0.5, 1.0),
        ];
        let f = footprint(&t, 64, 32).unwrap();
        assert_eq!(f.pixels, (64 * 32) as f64);
        assert_eq!(f.rect_pixels(), 64 * 32);
    }

    #[test]
    fn a_zero_area_sliver_costs_its_length() {
        // Degenerate (all three on one line), 40 px long: the rasterizer may
        // fill up to one pixel per unit of length; the bound says ≥ 40.
        let t = [
            at(10.0, 10.5, 100.0, 100.0, 1.0),
            at(50.0, 10.5, 100.0, 100.0, 1.0),
            at(30.0, 10.5, 100.0, 100.0, 1.0),
        ];
        let f = footprint(&t, 100, 100).unwrap();
        assert!(f.pixels >= 40.0, "{f:?}");
    }

    #[test]
    fn non_finite_corners_have_no_footprint() {
        let mut t = [DVec4::new(0.0, 0.0, 0.5, 1.0); 3];
        t[1].x = f64::NAN;
        assert_eq!(footprint(&t, 8, 8), None);
    }
}
