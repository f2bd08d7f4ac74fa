//! World shapes as rapier colliders (the glam boundary: nalgebra f64 in, glam f32 out).
//!
//! Rectangles become cuboids, circles balls, convex polygons convex polygons, and a concave
//! polygon a compound of the convex pieces the world computes for it
//! ([`Shape::convex_pieces`]): exact and solid.

use antnav_world::Shape;
use nalgebra::{Point2, Vector2};
use rapier2d::prelude::{ColliderBuilder, Pose, SharedShape, Vector};

use crate::SimError;

/// nalgebra point → glam vector (f32).
pub(crate) fn to_glam(p: &Point2<f64>) -> Vector {
    Vector::new(p.x as f32, p.y as f32)
}

/// glam vector (f32) → nalgebra vector (f64).
pub(crate) fn from_glam(v: Vector) -> Vector2<f64> {
    Vector2::new(f64::from(v.x), f64::from(v.y))
}

/// The collider for obstacle `index`.
pub(crate) fn collider_for(index: usize, shape: &Shape) -> Result<ColliderBuilder, SimError> {
    let bad = |message: String| SimError::BadObstacle { index, message };
    let builder = match shape {
        Shape::Rectangle {
            centre_m,
            half_extents_m,
            yaw_rad,
        } => {
            let finite = centre_m
                .iter()
                .chain(half_extents_m.iter())
                .all(|v| v.is_finite())
                && yaw_rad.is_finite();
            if !finite || half_extents_m.x <= 0.0 || half_extents_m.y <= 0.0 {
                return Err(bad(format!(
                    "rectangle at ({}, {}) with half extents ({}, {}) and yaw {} is not a positive finite box",
                    centre_m.x, centre_m.y, half_extents_m.x, half_extents_m.y, yaw_rad
                )));
            }
            ColliderBuilder::cuboid(half_extents_m.x as f32, half_extents_m.y as f32)
                .position(Pose::new(to_glam(centre_m), *yaw_rad as f32))
        }
        Shape::Circle { centre_m, radius_m } => {
            if !centre_m.iter().all(|v| v.is_finite()) || !radius_m.is_finite() || *radius_m <= 0.0
            {
                return Err(bad(format!(
                    "circle at ({}, {}) with radius {radius_m} is not a positive finite disc",
                    centre_m.x, centre_m.y
                )));
            }
            ColliderBuilder::ball(*radius_m as f32).translation(to_glam(centre_m))
        }
        Shape::Polygon { vertices_m } => polygon(shape, vertices_m).map_err(bad)?,
    };
    Ok(builder.user_data(index as u128))
}

fn polygon(shape: &Shape, vertices_m: &[Point2<f64>]) -> Result<ColliderBuilder, String> {
    if vertices_m.len() < 3 {
        return Err(format!(
            "polygon with {} vertices (needs 3)",
            vertices_m.len()
        ));
    }
    if !vertices_m
        .iter()
        .all(|p| p.x.is_finite() && p.y.is_finite())
    {
        return Err("polygon with a non-finite vertex".to_owned());
    }
    let n = vertices_m.len();
    let twice_area: f64 = (0..n)
        .map(|i| {
            let (a, b) = (vertices_m[i], vertices_m[(i + 1) % n]);
            a.x * b.y - b.x * a.y
        })
        .sum();
    if twice_area.abs() < 1e-12 {
        return Err("polygon with zero area".to_owned());
    }
    let mut ccw: Vec<Point2<f64>> = vertices_m.to_vec();
    if twice_area < 0.0 {
        ccw.reverse();
    }
    let convex = (0..n).all(|i| {
        let (a, b, c) = (ccw[i], ccw[(i + 1) % n], ccw[(i + 2) % n]);
        (b - a).perp(&(c - b)) >= -1e-12
    });
    let points: Vec<Vector> = ccw.iter().map(to_glam).collect();
    if convex {
        return ColliderBuilder::convex_polyline(points)
            .ok_or_else(|| "degenerate convex polygon".to_owned());
    }
    let pieces = shape
        .convex_pieces()
        .unwrap_or_else(|| Err("no convex pieces".to_owned()))?;
    let parts = pieces
        .iter()
        .map(|piece| {
            SharedShape::convex_polyline(piece.iter().map(to_glam).collect())
                .map(|part| (Pose::IDENTITY, part))
                .ok_or_else(|| "degenerate convex piece".to_owned())
        })
        .collect::<Result<Vec<_>, String>>()?;
    Ok(ColliderBuilder::compound(parts))
}
