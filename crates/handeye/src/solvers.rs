//! Closed-form AX = XB solvers on motion pairs.
//!
//! With `A_i = base_from_flange_i` and `B_i = camera_from_board_i`, the board
//! is fixed in the base, `A_i X B_i = A_j X B_j`, so for each pair of views
//! `A X = X B` with `A = A_j⁻¹ A_i` (flange motion) and `B = B_j B_i⁻¹`
//! (camera motion), `X = flange_from_camera`.

use nalgebra::{DMatrix, Isometry3, Matrix3, Quaternion, Rotation3, Translation3, UnitQuaternion, Vector3};
use weldscan_kinematics::{hat, log_so3, nearest_rotation, quaternion_from_rotation, rotation_angle};

use crate::HandEyeError;

/// One motion pair `A X = X B`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motion {
    /// Flange motion `A_j⁻¹ A_i`.
    pub a: Isometry3<f64>,
    /// Camera motion `B_j B_i⁻¹`.
    pub b: Isometry3<f64>,
    /// The two views (0-based).
    pub views: (usize, usize),
}

/// The closed-form solver.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// Park & Martin 1994: Procrustes on the logarithms of the relative
    /// rotations (with the determinant correction), then least-squares
    /// translation.
    ParkMartin,
    /// Tsai & Lenz 1989: modified Rodrigues parameters.
    TsaiLenz,
    /// Daniilidis 1999: dual quaternions, rotation and translation at once.
    Daniilidis,
    /// Andreff, Horaud & Espiau 2001: linear (Kronecker) formulation.
    Andreff,
}

/// Least-squares translation `(R_A − I) t_X = R_X t_B − t_A` for a known `R_X`.
pub fn solve_translation(motions: &[Motion], rx: &Rotation3<f64>) -> Result<Vector3<f64>, HandEyeError> {
    let mut ata = Matrix3::zeros();
    let mut atb = Vector3::zeros();
    for m in motions {
        let ra = m.a.rotation.to_rotation_matrix().into_inner();
        let c = ra - Matrix3::identity();
        let d = rx * m.b.translation.vector - m.a.translation.vector;
        ata += c.transpose() * c;
        atb += c.transpose() * d;
    }
    ata.try_inverse()
        .map(|inv| inv * atb)
        .ok_or(HandEyeError::DegenerateMotion {
            reason: "rotation axes do not determine the translation",
            condition: 0.0,
        })
}

fn park_martin(motions: &[Motion]) -> Result<Rotation3<f64>, HandEyeError> {
    // Minimise Σ |α − R β|² with α = log R_A, β = log R_B.
    let mut h = Matrix3::zeros();
    for m in motions {
        let alpha = log_so3(&m.a.rotation.to_rotation_matrix());
        let beta = log_so3(&m.b.rotation.to_rotation_matrix());
        h += alpha * beta.transpose();
    }
    Ok(nearest_rotation(&h))
}

fn tsai_lenz(motions: &[Motion]) -> Result<Rotation3<f64>, HandEyeError> {
    let prm = |r: &Rotation3<f64>| {
        let w = log_so3(r);
        let theta = w.norm();
        if theta < 1e-12 {
            Vector3::zeros()
        } else {
            w / theta * 2.0 * (0.5 * theta).sin()
        }
    };
    let mut ata = Matrix3::zeros();
    let mut atb = Vector3::zeros();
    for m in motions {
        let pa = prm(&m.a.rotation.to_rotation_matrix());
        let pb = prm(&m.b.rotation.to_rotation_matrix());
        // Tsai & Lenz: [P_A + P_B]× P'_X = P_B − P_A.
        let s = hat(&(pa + pb));
        let d = pb - pa;
        ata += s.transpose() * s;
        atb += s.transpose() * d;
    }
    let p_prime = ata.try_inverse().ok_or(HandEyeError::Numerical {
        what: "Tsai-Lenz rotation system",
    })? * atb;
    let p = p_prime * (2.0 / (1.0 + p_prime.norm_squared()).sqrt());
    let pn2 = p.norm_squared();
    let r = (1.0 - 0.5 * pn2) * Matrix3::identity() + 0.5 * (p * p.transpose() + (4.0 - pn2).max(0.0).sqrt() * hat(&p));
    Ok(nearest_rotation(&r))
}

fn andreff(motions: &[Motion]) -> Result<Rotation3<f64>, HandEyeError> {
    // (I ⊗ R_A − R_Bᵀ ⊗ I) vec(R_X) = 0, vec column-major.
    let mut ntn = DMatrix::<f64>::zeros(9, 9);
    for m in motions {
        let ra = m.a.rotation.to_rotation_matrix().into_inner();
        let rb = m.b.rotation.to_rotation_matrix().into_inner();
        let i3 = Matrix3::<f64>::identity();
        let k = i3.kronecker(&ra) - rb.transpose().kronecker(&i3);
        let k = DMatrix::from_column_slice(9, 9, k.as_slice());
        ntn += k.transpose() * &k;
    }
    // The eigen-decomposition of a matrix with a NaN or infinite entry
    // does not converge.
    if !ntn.iter().all(|v| v.is_finite()) {
        return Err(HandEyeError::Numerical {
            what: "the motions overflow the solver's system",
        });
    }
    let eig = nalgebra::SymmetricEigen::new(ntn);
    let i = (0..9)
        .min_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]))
        .unwrap_or(0);
    let v = eig.eigenvectors.column(i);
    let mut r = Matrix3::from_column_slice(v.as_slice());
    let det = r.determinant();
    if det.abs() < 1e-12 {
        return Err(HandEyeError::Numerical {
            what: "Andreff null vector",
        });
    }
    r /= det.signum() * det.abs().cbrt();
    Ok(nearest_rotation(&r))
}

fn to_quat(r: &UnitQuaternion<f64>) -> Quaternion<f64> {
    r.into_inner()
}

/// Dual quaternion `(q, q')` of a pose with `q' = ½ t q`.
fn dual(p: &Isometry3<f64>) -> (Quaternion<f64>, Quaternion<f64>) {
    let q = to_quat(&p.rotation);
    let t = p.translation.vector;
    let tq = Quaternion::new(0.0, t.x, t.y, t.z);
    (q, tq * q * 0.5)
}

fn daniilidis(motions: &[Motion]) -> Result<Isometry3<f64>, HandEyeError> {
    // For each motion: [a − b, [a + b]×, 0, 0; a' − b', [a' + b']×, a − b, [a + b]×] (6 × 8).
    let mut tt = DMatrix::<f64>::zeros(8, 8);
    for m in motions {
        let (mut qa, mut qa_d) = dual(&m.a);
        let (mut qb, mut qb_d) = dual(&m.b);
        // Same hemisphere for the scalar parts (q and −q are the same rotation).
        if qa.w < 0.0 {
            qa = -qa;
            qa_d = -qa_d;
        }
        if qb.w < 0.0 {
            qb = -qb;
            qb_d = -qb_d;
        }
        let (a, b) = (qa.imag(), qb.imag());
        let (ad, bd) = (qa_d.imag(), qb_d.imag());
        let mut s = DMatrix::<f64>::zeros(6, 8);
        let top_v = a - b;
        let top_m = hat(&(a + b));
        let bot_v = ad - bd;
        let bot_m = hat(&(ad + bd));
        for r in 0..3 {
            s[(r, 0)] = top_v[r];
            s[(r + 3, 0)] = bot_v[r];
            s[(r + 3, 4)] = top_v[r];
            for c in 0..3 {
                s[(r, 1 + c)] = top_m[(r, c)];
                s[(r + 3, 1 + c)] = bot_m[(r, c)];
                s[(r + 3, 5 + c)] = top_m[(r, c)];
            }
        }
        tt += s.transpose() * &s;
    }
    // The eigen-decomposition of a matrix with a NaN or infinite entry
    // does not converge.
    if !tt.iter().all(|v| v.is_finite()) {
        return Err(HandEyeError::Numerical {
            what: "the motions overflow the solver's system",
        });
    }
    let eig = nalgebra::SymmetricEigen::new(tt);
    let mut order: Vec<usize> = (0..8).collect();
    order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    let v1 = eig.eigenvectors.column(order[0]).into_owned();
    let v2 = eig.eigenvectors.column(order[1]).into_owned();
    let (u1, w1) = (v1.rows(0, 4).into_owned(), v1.rows(4, 4).into_owned());
    let (u2, w2) = (v2.rows(0, 4).into_owned(), v2.rows(4, 4).into_owned());
    // λ1 v1 + λ2 v2 with u·w = 0 and |u| = 1.
    let a = u1.dot(&w1);
    let b = u1.dot(&w2) + u2.dot(&w1);
    let c = u2.dot(&w2);
    let mut best: Option<(f64, f64, f64)> = None;
    let disc = b * b - 4.0 * a * c;
    if a.abs() < 1e-15 || disc < 0.0 {
        return Err(HandEyeError::Numerical {
            what: "Daniilidis quadratic",
        });
    }
    for s in [(-b + disc.sqrt()) / (2.0 * a), (-b - disc.sqrt()) / (2.0 * a)] {
        let val = s * s * u1.dot(&u1) + 2.0 * s * u1.dot(&u2) + u2.dot(&u2);
        if val > 0.0 && best.is_none_or(|bst| val > bst.0) {
            best = Some((val, s, 0.0));
        }
    }
    let (val, s, _) = best.ok_or(HandEyeError::Numerical {
        what: "Daniilidis scale",
    })?;
    let l2 = 1.0 / val.sqrt();
    let l1 = s * l2;
    let q = u1 * l1 + u2 * l2;
    let qd = w1 * l1 + w2 * l2;
    let q = Quaternion::new(q[0], q[1], q[2], q[3]);
    let qd = Quaternion::new(qd[0], qd[1], qd[2], qd[3]);
    let t = qd * q.conjugate() * 2.0;
    let rot = UnitQuaternion::new_normalize(q);
    Ok(Isometry3::from_parts(Translation3::new(t.i, t.j, t.k), rot))
}

/// Whether every entry of a pose (translation and quaternion) is finite.
pub(crate) fn finite_pose(p: &Isometry3<f64>) -> bool {
    p.translation
        .vector
        .iter()
        .chain(p.rotation.coords.iter())
        .all(|v| v.is_finite())
}

/// `flange_from_camera` from motion pairs by the chosen closed-form method.
pub fn solve(motions: &[Motion], method: Method) -> Result<Isometry3<f64>, HandEyeError> {
    if let Some(m) = motions.iter().find(|m| !(finite_pose(&m.a) && finite_pose(&m.b))) {
        return Err(HandEyeError::NonFinite { view: m.views.0 });
    }
    if motions.len() < 2 {
        return Err(HandEyeError::DegenerateMotion {
            reason: "fewer than two usable motion pairs",
            condition: 0.0,
        });
    }
    let cond = conditioning(motions);
    if cond < MIN_CONDITIONING {
        return Err(HandEyeError::DegenerateMotion {
            reason: "rotation axes are (nearly) parallel: X is not determined",
            condition: cond,
        });
    }
    let rx = match method {
        Method::ParkMartin => park_martin(motions)?,
        Method::TsaiLenz => tsai_lenz(motions)?,
        Method::Andreff => andreff(motions)?,
        Method::Daniilidis => return daniilidis(motions),
    };
    let t = solve_translation(motions, &rx)?;
    Ok(Isometry3::from_parts(
        Translation3::from(t),
        quaternion_from_rotation(&rx),
    ))
}

/// Smallest accepted [`conditioning`].
pub const MIN_CONDITIONING: f64 = 1e-3;

/// Conditioning of a motion set: ratio of the second-largest to the largest
/// singular value of the scatter of the flange rotation axes (weighted by
/// angle). Near 0 when all rotations are about parallel axes, which leaves
/// X undetermined; 0 for motions with a NaN or infinite entry.
pub fn conditioning(motions: &[Motion]) -> f64 {
    let mut s = Matrix3::zeros();
    for m in motions {
        let w = log_so3(&m.a.rotation.to_rotation_matrix());
        s += w * w.transpose();
    }
    if !s.iter().all(|v| v.is_finite()) {
        return 0.0;
    }
    let mut ev: Vec<f64> = nalgebra::SymmetricEigen::new(s)
        .eigenvalues
        .iter()
        .map(|v| v.max(0.0))
        .collect();
    ev.sort_by(|a, b| b.total_cmp(a));
    if ev[0] <= 0.0 { 0.0 } else { (ev[1] / ev[0]).sqrt() }
}

/// Pairs of views whose flange rotation is between `min_angle` and
/// `max_angle` (rad): all `n(n−1)/2` pairs by default; returns the pairs and
/// the number left out (pairs with an index beyond either pose list are
/// left out too).
pub fn motion_pairs(
    base_from_flange: &[Isometry3<f64>],
    camera_from_board: &[Isometry3<f64>],
    views: &[usize],
    min_angle: f64,
    max_angle: f64,
) -> (Vec<Motion>, usize) {
    let mut out = Vec::new();
    let mut left_out = 0;
    for (k, &i) in views.iter().enumerate() {
        for &j in &views[k + 1..] {
            let (Some(ai), Some(aj), Some(bi), Some(bj)) = (
                base_from_flange.get(i),
                base_from_flange.get(j),
                camera_from_board.get(i),
                camera_from_board.get(j),
            ) else {
                left_out += 1;
                continue;
            };
            let a = aj.inverse() * ai;
            let b = bj * bi.inverse();
            let angle = rotation_angle(&a.rotation.to_rotation_matrix());
            if angle < min_angle || angle > max_angle {
                left_out += 1;
                continue;
            }
            out.push(Motion { a, b, views: (i, j) });
        }
    }
    (out, left_out)
}
