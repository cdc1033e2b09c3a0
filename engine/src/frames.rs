//! Frames in the type: a vector knows whether it is in the launch frame L or in body axes B,
//! and a rotation knows which frame it turns vectors from and to, so mixing frames does not
//! compile (the pattern of helsing-ai/sguaba, written anew here).
//!
//! - L, the launch frame: origin at the launch site on the ellipsoid, x east, y north, z up
//!   along the ellipsoid normal (a local east-north-up frame, Frames page in `docs/frames.md`).
//! - B, body axes: origin at the nose tip O, z_B along the rocket's axis pointing forward (out of
//!   the nose, the direction of thrust), x_B and y_B across it. A station `s` metres aft of the
//!   nose tip is the body point (0, 0, −s).

use core::marker::PhantomData;
use core::ops::{Add, AddAssign, Div, Mul, Neg, Sub, SubAssign};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// The launch frame: east, north, up at the launch site.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Launch;
/// Body axes: origin at the nose tip, z forward along the axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Body;

/// A 3-vector in frame `F`.
#[derive(Debug, PartialEq)]
pub struct Vec3<F> {
    /// The components in frame `F`.
    pub v: Vector3<f64>,
    frame: PhantomData<F>,
}

impl<F> Clone for Vec3<F> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<F> Copy for Vec3<F> {}
impl<F> Default for Vec3<F> {
    fn default() -> Self {
        Self::zeros()
    }
}

impl<F> Vec3<F> {
    /// A vector from its three components.
    #[inline]
    pub const fn new(x: f64, y: f64, z: f64) -> Self {
        Self { v: Vector3::new(x, y, z), frame: PhantomData }
    }
    /// A vector from a nalgebra vector whose components are in frame `F`.
    #[inline]
    pub const fn from_raw(v: Vector3<f64>) -> Self {
        Self { v, frame: PhantomData }
    }
    /// The zero vector.
    #[inline]
    pub const fn zeros() -> Self {
        Self::new(0.0, 0.0, 0.0)
    }
    /// First component.
    #[inline]
    pub fn x(&self) -> f64 {
        self.v.x
    }
    /// Second component.
    #[inline]
    pub fn y(&self) -> f64 {
        self.v.y
    }
    /// Third component.
    #[inline]
    pub fn z(&self) -> f64 {
        self.v.z
    }
    /// Scalar product.
    #[inline]
    pub fn dot(&self, o: &Self) -> f64 {
        self.v.dot(&o.v)
    }
    /// Vector product.
    #[inline]
    pub fn cross(&self, o: &Self) -> Self {
        Self::from_raw(self.v.cross(&o.v))
    }
    /// Euclidean length.
    #[inline]
    pub fn norm(&self) -> f64 {
        self.v.norm()
    }
    /// Whether every component is finite.
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.v.iter().all(|c| c.is_finite())
    }
}

impl<F> Add for Vec3<F> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Self::from_raw(self.v + o.v)
    }
}
impl<F> AddAssign for Vec3<F> {
    #[inline]
    fn add_assign(&mut self, o: Self) {
        self.v += o.v;
    }
}
impl<F> Sub for Vec3<F> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Self::from_raw(self.v - o.v)
    }
}
impl<F> SubAssign for Vec3<F> {
    #[inline]
    fn sub_assign(&mut self, o: Self) {
        self.v -= o.v;
    }
}
impl<F> Neg for Vec3<F> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Self::from_raw(-self.v)
    }
}
impl<F> Mul<f64> for Vec3<F> {
    type Output = Self;
    #[inline]
    fn mul(self, k: f64) -> Self {
        Self::from_raw(self.v * k)
    }
}
impl<F> Mul<Vec3<F>> for f64 {
    type Output = Vec3<F>;
    #[inline]
    fn mul(self, v: Vec3<F>) -> Vec3<F> {
        Vec3::from_raw(v.v * self)
    }
}
impl<F> Div<f64> for Vec3<F> {
    type Output = Self;
    #[inline]
    fn div(self, k: f64) -> Self {
        Self::from_raw(self.v / k)
    }
}

/// A second-rank tensor (inertia) in frame `F`.
#[derive(Debug, PartialEq)]
pub struct Mat3<F> {
    /// The components in frame `F`.
    pub m: Matrix3<f64>,
    frame: PhantomData<F>,
}
impl<F> Clone for Mat3<F> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<F> Copy for Mat3<F> {}
impl<F> Mat3<F> {
    /// From raw components in frame `F`.
    #[inline]
    pub const fn from_raw(m: Matrix3<f64>) -> Self {
        Self { m, frame: PhantomData }
    }
    /// A diagonal tensor.
    #[inline]
    pub fn diag(a: f64, b: f64, c: f64) -> Self {
        Self::from_raw(Matrix3::from_diagonal(&Vector3::new(a, b, c)))
    }
    /// The zero tensor.
    #[inline]
    pub fn zeros() -> Self {
        Self::from_raw(Matrix3::zeros())
    }
    /// Tensor times vector.
    #[inline]
    pub fn apply(&self, v: &Vec3<F>) -> Vec3<F> {
        Vec3::from_raw(self.m * v.v)
    }
    /// The parallel-axis (Steiner) term m(|d|² 1 − d dᵀ) of a mass `m_kg` displaced by `d`.
    #[inline]
    pub fn steiner(m_kg: f64, d: &Vec3<F>) -> Self {
        Self::from_raw((Matrix3::identity() * d.v.norm_squared() - d.v * d.v.transpose()) * m_kg)
    }
}
impl<F> Add for Mat3<F> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Self::from_raw(self.m + o.m)
    }
}
impl<F> Sub for Mat3<F> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Self::from_raw(self.m - o.m)
    }
}
impl<F> Mul<f64> for Mat3<F> {
    type Output = Self;
    #[inline]
    fn mul(self, k: f64) -> Self {
        Self::from_raw(self.m * k)
    }
}

/// A rotation that turns vectors of frame `From` into frame `To`.
#[derive(Debug, PartialEq)]
pub struct Rot<From, To> {
    /// The unit quaternion q with v_To = q v_From q*.
    pub q: UnitQuaternion<f64>,
    frames: PhantomData<(From, To)>,
}
impl<A, B> Clone for Rot<A, B> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<A, B> Copy for Rot<A, B> {}

impl<A, B> Rot<A, B> {
    /// From a unit quaternion.
    #[inline]
    pub const fn from_unit(q: UnitQuaternion<f64>) -> Self {
        Self { q, frames: PhantomData }
    }
    /// From the four quaternion components (w, x, y, z), normalized here: every use of the
    /// state's attitude normalizes it (spec: State).
    #[inline]
    pub fn from_wxyz(w: f64, x: f64, y: f64, z: f64) -> Self {
        Self::from_unit(UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z)))
    }
    /// Turns a vector of frame A into frame B.
    #[inline]
    pub fn apply(&self, v: &Vec3<A>) -> Vec3<B> {
        Vec3::from_raw(self.q.transform_vector(&v.v))
    }
    /// The inverse rotation.
    #[inline]
    pub fn inverse(&self) -> Rot<B, A> {
        Rot::from_unit(self.q.inverse())
    }
    /// The quaternion components (w, x, y, z).
    #[inline]
    pub fn wxyz(&self) -> [f64; 4] {
        let c = self.q.quaternion().coords; // nalgebra stores (x, y, z, w)
        [c.w, c.x, c.y, c.z]
    }
}

/// A rotation's orthonormal matrix: turns vectors of frame `From` into frame `To`, and back by
/// its transpose.
#[derive(Debug)]
pub struct RotMatrix<From, To> {
    m: Matrix3<f64>,
    frames: PhantomData<(From, To)>,
}
impl<A, B> Clone for RotMatrix<A, B> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<A, B> Copy for RotMatrix<A, B> {}

impl<A, B> RotMatrix<A, B> {
    /// The rotation of the quaternion (w, x, y, z), of any non-zero length, as q v q*/|q|²
    /// (e.g. Shuster 1993, "A survey of attitude representations", J. Astronaut. Sci. 41(4),
    /// eq. 161, with the unit norm divided out): one division and no square root, so the
    /// matrix is ready sooner than through the normalized quaternion.
    #[inline]
    pub fn from_wxyz(w: f64, x: f64, y: f64, z: f64) -> Self {
        let (ww, xx, yy, zz) = (w * w, x * x, y * y, z * z);
        let k = 1.0 / (ww + xx + yy + zz);
        let k2 = 2.0 * k;
        let (xy, xz, yz, wx, wy, wz) = (x * y, x * z, y * z, w * x, w * y, w * z);
        let m = Matrix3::new(
            (ww + xx - yy - zz) * k,
            (xy - wz) * k2,
            (xz + wy) * k2,
            (xy + wz) * k2,
            (ww - xx + yy - zz) * k,
            (yz - wx) * k2,
            (xz - wy) * k2,
            (yz + wx) * k2,
            (ww - xx - yy + zz) * k,
        );
        Self { m, frames: PhantomData }
    }
    /// Turns a vector of frame A into frame B.
    #[inline]
    pub fn apply(&self, v: &Vec3<A>) -> Vec3<B> {
        Vec3::from_raw(self.m * v.v)
    }
    /// Turns a vector of frame B into frame A (the transpose).
    #[inline]
    pub fn apply_inverse(&self, v: &Vec3<B>) -> Vec3<A> {
        Vec3::from_raw(self.m.tr_mul(&v.v))
    }
}

/// The attitude of the body: turns body axes into launch-frame axes.
pub type Attitude = Rot<Body, Launch>;

impl Attitude {
    /// The attitude of a rocket whose axis points at elevation `elevation_rad` above the
    /// horizon, towards heading `heading_rad` (clockwise from north), with no roll about the
    /// axis beyond the one that keeps x_B horizontal.
    pub fn from_rail(elevation_rad: f64, heading_rad: f64) -> Self {
        // Axis direction in L (east, north, up).
        let (se, ce) = elevation_rad.sin_cos();
        let (sh, ch) = heading_rad.sin_cos();
        let z_b = Vector3::new(ce * sh, ce * ch, se);
        // x_B horizontal, to the right of the heading; y_B = z_B × x_B completes the set.
        let x_b = Vector3::new(ch, -sh, 0.0);
        let y_b = z_b.cross(&x_b);
        let m = Matrix3::from_columns(&[x_b, y_b, z_b]);
        let r = nalgebra::Rotation3::from_matrix_unchecked(m);
        Self::from_unit(UnitQuaternion::from_rotation_matrix(&r))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The matrix from a quaternion of any length turns vectors as the normalized quaternion's
    /// sandwich does, and its transpose turns them back, on 1000 quaternions of lengths 0.5 to
    /// 2: within 1.5e-15 per unit length (8.9e-16 measured: both sides round a dozen products
    /// of unit-sized terms, each to 1.1e-16; an error in one entry's sign or factor 2 would
    /// show as order 1).
    #[test]
    fn analytic_rotation_matrix_from_any_quaternion() {
        let mut worst: f64 = 0.0;
        for i in 0..1000 {
            let f = f64::from(i);
            let (w, x, y, z) =
                ((0.37 * f).sin(), (0.91 * f + 1.0).cos(), (1.7 * f).sin() - 0.2, (0.13 * f).cos() * 0.8);
            let len = (w * w + x * x + y * y + z * z).sqrt();
            let k = (0.5 + 1.5 * (f / 999.0)) / len;
            let (w, x, y, z) = (w * k, x * k, y * k, z * k);
            let v = Vec3::<Body>::new(0.3 * f.sin(), -0.7, 1.1 * f.cos());
            let rot = Attitude::from_wxyz(w, x, y, z);
            let m = RotMatrix::<Body, Launch>::from_wxyz(w, x, y, z);
            worst = worst.max((m.apply(&v) - rot.apply(&v)).norm() / v.norm());
            worst = worst.max((m.apply_inverse(&m.apply(&v)) - v).norm() / v.norm());
        }
        assert!(worst < 1.5e-15, "worst {worst:e}");
    }

    /// A rail at 90° elevation points the body axis straight up; at 0° heading and 85°
    /// elevation the axis leans north by cos 85°.
    #[test]
    fn analytic_rail_attitude_points_the_axis() {
        let up = Attitude::from_rail(core::f64::consts::FRAC_PI_2, 0.3).apply(&Vec3::new(0.0, 0.0, 1.0));
        assert!((up.z() - 1.0).abs() < 1e-15 && up.x().abs() < 1e-15);
        let e = 85f64.to_radians();
        let a = Attitude::from_rail(e, 0.0).apply(&Vec3::new(0.0, 0.0, 1.0));
        assert!((a.y() - e.cos()).abs() < 1e-15 && (a.z() - e.sin()).abs() < 1e-15 && a.x().abs() < 1e-15);
    }
}
