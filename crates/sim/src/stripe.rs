//! Rendered laser-stripe images with exact ground truth.
//!
//! The laser plane is cut with every triangle of the scene (exact
//! segments); for each image column the segment points that project onto
//! the column are found by bisection on the exact camera model, kept when
//! both the camera and the laser emitter see them (first ray hits), and the
//! nearest to the camera wins. The stripe is a pixel-integrated Gaussian
//! across the rows, centred on the exact sub-pixel row, whose width follows
//! the beam thickness projected through the surface, with Lambertian
//! intensity, optional specular glints, ambient light, sensor noise,
//! saturation and 8- or 16-bit quantisation.

use nalgebra::{Isometry3, Point3, Vector3};
use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};

use crate::{Rig, Scene, SimError};

/// Settings of [`render_stripe`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StripeParams {
    /// Laser beam thickness, 1σ across the plane (mm).
    pub beam_sigma_mm: f64,
    /// Peak intensity of a Lambertian surface lit head-on (DN).
    pub peak: f64,
    /// Surface reflectance (0, 1].
    pub reflectance: f64,
    /// Ambient light level (DN).
    pub ambient: f64,
    /// Sensor noise, 1σ (DN).
    pub noise: f64,
    /// Extra peak (DN) of a specular glint where the mirror direction of the
    /// laser meets the camera within `glint_width` (rad); 0 disables.
    pub glint: f64,
    /// Angular width of glints (rad).
    pub glint_width: f64,
    /// Bits per sample: 8 or 16 (values are clipped at 2^bits − 1).
    pub bits: u32,
    /// Seed of the noise.
    pub seed: u64,
}

impl Default for StripeParams {
    /// 0.15 mm beam, 200 DN peak, reflectance 1, 8 DN ambient, 2 DN noise,
    /// no glints, 8 bit, seed 0.
    fn default() -> Self {
        Self {
            beam_sigma_mm: 0.15,
            peak: 200.0,
            reflectance: 1.0,
            ambient: 8.0,
            noise: 2.0,
            glint: 0.0,
            glint_width: 0.05,
            bits: 8,
            seed: 0,
        }
    }
}

/// Ground truth of one column.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ColumnTruth {
    /// Exact sub-pixel row of the stripe centre (0-based).
    pub row: f64,
    /// Stripe width, 1σ in rows.
    pub sigma_px: f64,
    /// The surface point in the camera frame (mm).
    pub point_camera: Point3<f64>,
    /// The same point in the world frame (mm).
    pub point_world: Point3<f64>,
}

/// A rendered stripe image: samples row-major (`width × height`, stride =
/// width), values up to `2^bits − 1`, and the truth per column.
#[derive(Debug, Clone, PartialEq)]
pub struct StripeImage {
    /// Width.
    pub width: usize,
    /// Height.
    pub height: usize,
    /// Bits per sample.
    pub bits: u32,
    /// Samples.
    pub data: Vec<u16>,
    /// Per column, the stripe's truth, `None` where no stripe is visible.
    pub truth: Vec<Option<ColumnTruth>>,
}

impl StripeImage {
    /// The samples as 8-bit (for 8-bit images; 16-bit ones are scaled).
    pub fn to_u8(&self) -> Vec<u8> {
        let shift = self.bits.saturating_sub(8);
        self.data.iter().map(|&v| (v >> shift) as u8).collect()
    }
}

/// A segment of the laser curve on the scene, with its triangle's normal.
#[derive(Debug, Clone, Copy)]
struct Segment {
    a: Point3<f64>,
    b: Point3<f64>,
    normal: Vector3<f64>,
}

/// Cuts every triangle of the scene with the laser plane (camera frame).
fn laser_segments(scene: &Scene, world_from_camera: &Isometry3<f64>, rig: &Rig) -> Vec<Segment> {
    let camera_from_world = world_from_camera.inverse();
    let mesh = scene.mesh();
    let verts: Vec<Point3<f64>> = mesh.vertices.iter().map(|v| camera_from_world * v).collect();
    let plane = &rig.laser_plane;
    let mut out = Vec::new();
    for t in &mesh.triangles {
        let p = [verts[t[0] as usize], verts[t[1] as usize], verts[t[2] as usize]];
        let d = [
            plane.signed_distance(&p[0]),
            plane.signed_distance(&p[1]),
            plane.signed_distance(&p[2]),
        ];
        let mut cut = Vec::with_capacity(2);
        for k in 0..3 {
            let (i, j) = (k, (k + 1) % 3);
            if (d[i] > 0.0) != (d[j] > 0.0) {
                let s = d[i] / (d[i] - d[j]);
                cut.push(p[i] + (p[j] - p[i]) * s);
            }
        }
        if cut.len() == 2 {
            let n = (p[1] - p[0]).cross(&(p[2] - p[0]));
            if n.norm() > 0.0 {
                out.push(Segment {
                    a: cut[0],
                    b: cut[1],
                    normal: n.normalize(),
                });
            }
        }
    }
    out
}

fn erf(x: f64) -> f64 {
    // Abramowitz & Stegun 7.1.26 (|error| < 1.5e-7), odd-symmetric.
    let s = x.signum();
    let x = x.abs();
    let t = 1.0 / (1.0 + 0.327_591_1 * x);
    let y = 1.0
        - (((((1.061_405_429 * t - 1.453_152_027) * t) + 1.421_413_741) * t - 0.284_496_736) * t + 0.254_829_592)
            * t
            * (-x * x).exp();
    s * y
}

/// Noise standard deviations above the ambient level at which
/// [`StripeParams::detection_threshold`] sets a frame's stripe threshold.
/// The frames' noise is bounded (a sum of four uniforms: at most
/// 2√3 σ ≈ 3.46 σ from the ambient level), so no background pixel reaches
/// 6 σ, whatever the ambient level and noise.
pub const DETECTION_SIGMAS: f64 = 6.0;

impl StripeParams {
    /// The lowest sample value (DN, in the frame's `bits`) no background
    /// pixel reaches: the ambient level plus [`DETECTION_SIGMAS`] times the
    /// noise, rounded up, at least 1. A stripe on a surface the laser grazes
    /// still exceeds it over its width: a 72° flank lit from above peaks at
    /// 60–70 DN (of 200 head-on) over about 3 rows whose outer two are
    /// 25–39 DN, so a threshold of 40 kept one row of every other column
    /// (narrower than 2 px: left out) and lost half the flank.
    ///
    /// ```
    /// let p = weldscan_sim::StripeParams::default(); // 8 DN ambient, 2 DN noise
    /// assert_eq!(p.detection_threshold(), 20);
    /// ```
    pub fn detection_threshold(&self) -> u32 {
        (self.ambient + DETECTION_SIGMAS * self.noise).ceil().max(1.0) as u32
    }
}

/// The stripe extraction matched to frames rendered with `params`, read
/// as 8-bit samples ([`StripeImage::to_u8`]): centre of gravity above the
/// threshold [`StripeParams::detection_threshold`] (scaled to 8 bits),
/// stripes at least 2 px wide. What the sessions `weldscan::session`
/// writes declare in their manifests.
///
/// ```
/// let params = weldscan_sim::stripe_extraction_for(&weldscan_sim::StripeParams::default());
/// assert_eq!(params.threshold, 20);
/// assert!(weldscan_profile::ProfileExtractor::new(params).is_ok());
/// ```
pub fn stripe_extraction_for(params: &StripeParams) -> weldscan_profile::ProfileParams {
    use weldscan_profile::{Background, Method, ProfileParams};
    ProfileParams {
        method: Method::Cog {
            background: Background::Threshold,
        },
        threshold: (params.detection_threshold() >> params.bits.saturating_sub(8)).max(1),
        min_width: 2,
        ..Default::default()
    }
}

/// [`stripe_extraction_for`] the default frames with the fixed threshold
/// of 40 grey levels the simulator's tests, benches and the groove sweep
/// extract with (their figures were measured with it; it loses columns of
/// steep flanks, see [`StripeParams::detection_threshold`]).
///
/// ```
/// let params = weldscan_sim::stripe_extraction();
/// assert_eq!(params.threshold, 40);
/// assert!(weldscan_profile::ProfileExtractor::new(params).is_ok());
/// ```
pub fn stripe_extraction() -> weldscan_profile::ProfileParams {
    weldscan_profile::ProfileParams {
        threshold: 40,
        ..stripe_extraction_for(&StripeParams::default())
    }
}

/// Renders the stripe image the camera at `world_from_camera` sees of the
/// scene. Columns where the laser curve is hidden from the camera or the
/// emitter have no stripe.
pub fn render_stripe(
    scene: &Scene,
    rig: &Rig,
    world_from_camera: &Isometry3<f64>,
    params: &StripeParams,
) -> Result<StripeImage, SimError> {
    rig.validate()?;
    if !(params.bits == 8 || params.bits == 16) {
        return Err(SimError::InvalidParameter {
            name: "bits",
            value: params.bits as f64,
            reason: "must be 8 or 16",
        });
    }
    if !(params.beam_sigma_mm > 0.0 && params.beam_sigma_mm.is_finite()) {
        return Err(SimError::InvalidParameter {
            name: "beam_sigma_mm",
            value: params.beam_sigma_mm,
            reason: "must be finite and > 0",
        });
    }
    let cam = &rig.camera;
    let (w, h) = cam.image_size;
    let segments = laser_segments(scene, world_from_camera, rig);
    let mut truth: Vec<Option<ColumnTruth>> = vec![None; w];
    let mut normals: Vec<Vector3<f64>> = vec![Vector3::zeros(); w];
    // Candidate points per column: bisection on each segment's projection.
    for seg in &segments {
        let (Ok(pa), Ok(pb)) = (cam.project(&seg.a), cam.project(&seg.b)) else {
            continue;
        };
        let (u0, u1) = if pa.x <= pb.x { (pa.x, pb.x) } else { (pb.x, pa.x) };
        let first = u0.ceil().max(0.0) as usize;
        let last = (u1.floor().min((w - 1) as f64)).max(-1.0);
        if last < first as f64 {
            continue;
        }
        for u in first..=(last as usize) {
            let target = u as f64;
            let (mut lo, mut hi) = (0.0f64, 1.0f64);
            let at = |s: f64| seg.a + (seg.b - seg.a) * s;
            let increasing = pb.x > pa.x;
            for _ in 0..52 {
                let mid = 0.5 * (lo + hi);
                let pu = cam.project(&at(mid)).map(|p| p.x).unwrap_or(f64::NAN);
                if (pu < target) == increasing {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let p = at(0.5 * (lo + hi));
            let Ok(pix) = cam.project(&p) else { continue };
            if !(pix.y >= -0.5 && pix.y <= h as f64 - 0.5) {
                continue;
            }
            let better = truth[u].is_none_or(|t| p.coords.norm() < t.point_camera.coords.norm());
            if better {
                truth[u] = Some(ColumnTruth {
                    row: pix.y,
                    sigma_px: 0.0,
                    point_camera: p,
                    point_world: world_from_camera * p,
                });
                normals[u] = seg.normal;
            }
        }
    }
    // Visibility from the camera and the emitter (camera frame rays, cast
    // in the world frame).
    let eye_w = world_from_camera * Point3::origin();
    let emitter_w = world_from_camera * rig.laser_origin;
    let tol = 1e-6;
    for (u, slot) in truth.iter_mut().enumerate() {
        let Some(t) = *slot else { continue };
        let pw = t.point_world;
        let visible_from = |o: Point3<f64>| {
            let d = pw - o;
            let dist = d.norm();
            scene
                .cast(&o, &(d / dist), dist + 1.0)
                .is_some_and(|hit| hit.t >= dist - 1e-3 - tol)
        };
        if !visible_from(eye_w) || !visible_from(emitter_w) {
            *slot = None;
            continue;
        }
        // Stripe width: move across the stripe on the surface until the
        // plane distance equals the beam sigma.
        let n_s = normals[u];
        let n_l = rig.laser_plane.normal.into_inner();
        let mut across = n_l - n_s * n_l.dot(&n_s);
        let len = across.norm();
        let sigma_px = if len > 1e-9 {
            across /= len;
            let delta = params.beam_sigma_mm / n_l.dot(&across).abs().max(1e-6);
            match cam.project(&(t.point_camera + across * delta)) {
                Ok(q) => (q.y - t.row).abs().max(0.3),
                Err(_) => 1.0,
            }
        } else {
            1.0
        };
        *slot = Some(ColumnTruth { sigma_px, ..t });
    }
    let max = ((1u32 << params.bits) - 1) as f32;
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(params.seed);
    // Background: ambient + noise (sum of four uniforms, scaled to σ: an
    // approximately Gaussian noise, cheap enough for 2 Mpixel frames).
    let k = params.noise * 3f64.sqrt(); // four uniforms: σ = √(4/12) = 1/√3
    // One 64-bit draw gives four 16-bit uniforms.
    let (ambient, k16) = (params.ambient as f32, (k / 65536.0) as f32);
    let mut img: Vec<f32> = (0..w * h)
        .map(|_| {
            let r: u64 = rng.random();
            let s = (r & 0xffff) + ((r >> 16) & 0xffff) + ((r >> 32) & 0xffff) + (r >> 48);
            ambient + k16 * (s as f32 - 131_070.0)
        })
        .collect();
    let eye = Point3::origin();
    for (u, t) in truth.iter().enumerate() {
        let Some(t) = t else { continue };
        let to_laser = (rig.laser_origin - t.point_camera).normalize();
        let to_eye = (eye - t.point_camera).normalize();
        // The segment normals are in the camera frame already.
        let mut n_s = normals[u];
        if n_s.dot(&to_eye) < 0.0 {
            n_s = -n_s;
        }
        let cos_in = n_s.dot(&to_laser).max(0.0);
        let mut amp = params.peak * params.reflectance * cos_in;
        if params.glint > 0.0 {
            let mirror = n_s * (2.0 * n_s.dot(&to_laser)) - to_laser;
            let off = mirror.dot(&to_eye).clamp(-1.0, 1.0).acos();
            amp += params.glint * (-0.5 * (off / params.glint_width).powi(2)).exp();
        }
        // Pixel-integrated Gaussian of peak `amp` centred on the exact row.
        let s = t.sigma_px;
        let reach = (5.0 * s).ceil() as i64 + 1;
        let centre = t.row.round() as i64;
        for v in (centre - reach).max(0)..=(centre + reach).min(h as i64 - 1) {
            let vv = v as f64;
            let frac = 0.5
                * (erf((vv + 0.5 - t.row) / (s * std::f64::consts::SQRT_2))
                    - erf((vv - 0.5 - t.row) / (s * std::f64::consts::SQRT_2)));
            img[v as usize * w + u] += (amp * s * (2.0 * std::f64::consts::PI).sqrt() * frac) as f32;
        }
    }
    let data = img.iter().map(|&v| v.round().clamp(0.0, max) as u16).collect();
    Ok(StripeImage {
        width: w,
        height: h,
        bits: params.bits,
        data,
        truth,
    })
}
