//! Error between an image and a reference, in 8-bit levels.
//!
//! Shading error (pixels both images cover) and geometric error (pixels only
//! one covers: a coarse mesh's silhouette, or rasterization tie-breaks) are
//! counted apart, so that neither hides the other.

use glam::DVec3;

/// Statistics of per-pixel error over a set of pixels. The error of a pixel
/// is its largest channel difference, in 8-bit levels (0..=255).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ErrorStats {
    /// Pixels measured.
    pub count: usize,
    /// Mean error.
    pub mean: f64,
    /// 99th percentile (nearest rank).
    pub p99: f64,
    /// Largest error.
    pub max: f64,
}

impl ErrorStats {
    /// Statistics of `errors` (consumed and sorted).
    pub fn from_errors(mut errors: Vec<f64>) -> Self {
        if errors.is_empty() {
            return ErrorStats::default();
        }
        errors.sort_by(f64::total_cmp);
        let n = errors.len();
        let rank = ((0.99 * n as f64).ceil() as usize).clamp(1, n) - 1;
        ErrorStats {
            count: n,
            mean: errors.iter().sum::<f64>() / n as f64,
            p99: errors[rank],
            max: errors[n - 1],
        }
    }
}

/// How two images differ.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Comparison {
    /// Error over the pixels both images cover.
    pub shading: ErrorStats,
    /// Pixels covered by the image but not the reference.
    pub only_in_image: usize,
    /// Pixels covered by the reference but not the image.
    pub only_in_reference: usize,
}

impl Comparison {
    /// Pixels whose coverage differs: the geometric error.
    pub fn geometric_pixels(&self) -> usize {
        self.only_in_image + self.only_in_reference
    }
}

/// Colours in [0, 1] per pixel, `None` where the pixel is not covered.
pub type CoverageImage = Vec<Option<DVec3>>;

/// Compares `image` with `reference`, both colours in [0, 1] per pixel.
///
/// Errors are in levels of an 8-bit display: |a − b|·255.
pub fn compare(image: &[Option<DVec3>], reference: &[Option<DVec3>]) -> Comparison {
    assert_eq!(image.len(), reference.len(), "images of different sizes");
    let mut errors = Vec::new();
    let mut c = Comparison::default();
    for (a, b) in image.iter().zip(reference) {
        match (a, b) {
            (Some(a), Some(b)) => errors.push((*a - *b).abs().max_element() * 255.0),
            (Some(_), None) => c.only_in_image += 1,
            (None, Some(_)) => c.only_in_reference += 1,
            (None, None) => {}
        }
    }
    c.shading = ErrorStats::from_errors(errors);
    c
}

/// An RGBA8 readback as coverage and colour: alpha 0 marks uncovered pixels.
pub fn from_rgba8(image: &image::RgbaImage) -> CoverageImage {
    image
        .pixels()
        .map(|p| (p[3] > 127).then(|| DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64) / 255.0))
        .collect()
}

/// An `Rgba32Float` readback as coverage and colour.
pub fn from_rgba32f(pixels: &[[f32; 4]]) -> CoverageImage {
    pixels
        .iter()
        .map(|p| (p[3] > 0.5).then(|| DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flat(n: usize, v: f64) -> CoverageImage {
        vec![Some(DVec3::splat(v)); n]
    }

    #[test]
    fn identical_images_have_zero_error() {
        let a = flat(100, 0.5);
        let c = compare(&a, &a);
        assert_eq!(c.shading.count, 100);
        assert_eq!(
            (c.shading.mean, c.shading.p99, c.shading.max),
            (0.0, 0.0, 0.0)
        );
        assert_eq!(c.geometric_pixels(), 0);
    }

    #[test]
    fn one_pixel_off_by_ten_levels_gives_max_ten() {
        let a = flat(1000, 0.5);
        let mut b = a.clone();
        b[17] = Some(DVec3::new(0.5, 0.5 + 10.0 / 255.0, 0.5));
        let c = compare(&b, &a);
        assert!((c.shading.max - 10.0).abs() < 1e-9);
        assert!((c.shading.mean - 10.0 / 1000.0).abs() < 1e-9);
        // One pixel in a thousand is below the 99th percentile.
        assert_eq!(c.shading.p99, 0.0);
    }

    #[test]
    fn coverage_differences_are_geometric_not_shading_error() {
        let a = flat(10, 0.5);
        let mut b = a.clone();
        b[0] = None;
        b[1] = None;
        let mut a2 = a.clone();
        a2[9] = None;
        let c = compare(&b, &a2);
        assert_eq!(c.only_in_reference, 2);
        assert_eq!(c.only_in_image, 1);
        assert_eq!(c.shading.count, 7);
        assert_eq!(c.shading.max, 0.0);
    }

    #[test]
    fn p99_is_the_value_at_the_99th_percentile_rank() {
        // Errors 1, 2, ..., 100 levels: the 99th of 100 is 99, the mean 50.5.
        let reference = flat(100, 0.0);
        let image: CoverageImage = (1..=100)
            .map(|e| Some(DVec3::splat(e as f64 / 255.0)))
            .collect();
        let c = compare(&image, &reference);
        assert!((c.shading.p99 - 99.0).abs() < 1e-9, "{:?}", c.shading);
        assert!((c.shading.mean - 50.5).abs() < 1e-9, "{:?}", c.shading);
        assert!((c.shading.max - 100.0).abs() < 1e-9, "{:?}", c.shading);
    }

    #[test]
    fn geometric_pixels_count_both_sides() {
        let c = Comparison {
            only_in_image: 3,
            only_in_reference: 2,
            ..Default::default()
        };
        assert_eq!(c.geometric_pixels(), 5);
    }

    #[test]
    fn coverage_is_alpha_past_the_midpoint() {
        // RGBA8: alpha 127 and below is uncovered, 128 and above covered.
        let img =
            image::RgbaImage::from_raw(3, 1, vec![9, 9, 9, 127, 9, 9, 9, 128, 9, 9, 9, 0]).unwrap();
        let c = from_rgba8(&img);
        assert_eq!(
            c.iter().map(Option::is_some).collect::<Vec<_>>(),
            [false, true, false]
        );
        // Float: alpha 0.5 and below is uncovered.
        let f = from_rgba32f(&[[0.2, 0.2, 0.2, 0.5], [0.2, 0.2, 0.2, 0.51]]);
        assert_eq!(
            f.iter().map(Option::is_some).collect::<Vec<_>>(),
            [false, true]
        );
    }
}
