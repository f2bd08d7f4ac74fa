//! Polygon validation (simple, non-degenerate) and its decomposition into triangles.

use nalgebra::Point2;
use parry2d::math::Vector as PVec2;
use parry2d::shape::{Compound, ConvexPolygon, TriMesh};

/// Twice the signed area (positive when counter-clockwise).
pub(crate) fn twice_signed_area(vertices: &[Point2<f64>]) -> f64 {
    let n = vertices.len();
    (0..n)
        .map(|i| {
            let a = vertices[i];
            let b = vertices[(i + 1) % n];
            a.x * b.y - b.x * a.y
        })
        .sum()
}

/// `(b - a) x (c - a)`: positive when `a, b, c` turn left.
fn orient(a: Point2<f64>, b: Point2<f64>, c: Point2<f64>) -> f64 {
    (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)
}

/// True when `p`, known to be collinear with segment `a b`, lies on it (closed).
fn on_segment(a: Point2<f64>, b: Point2<f64>, p: Point2<f64>) -> bool {
    p.x >= a.x.min(b.x) && p.x <= a.x.max(b.x) && p.y >= a.y.min(b.y) && p.y <= a.y.max(b.y)
}

/// True when the closed segments `p1 p2` and `q1 q2` share a point.
fn segments_meet(p1: Point2<f64>, p2: Point2<f64>, q1: Point2<f64>, q2: Point2<f64>) -> bool {
    let d1 = orient(q1, q2, p1);
    let d2 = orient(q1, q2, p2);
    let d3 = orient(p1, p2, q1);
    let d4 = orient(p1, p2, q2);
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    (d1 == 0.0 && on_segment(q1, q2, p1))
        || (d2 == 0.0 && on_segment(q1, q2, p2))
        || (d3 == 0.0 && on_segment(p1, p2, q1))
        || (d4 == 0.0 && on_segment(p1, p2, q2))
}

/// Checks that `vertices` describe a simple polygon: at least 3 finite vertices, no zero-length
/// edge, non-zero area, no edge folding back onto its neighbour, and no two non-adjacent edges
/// touching or crossing. Edge `i` runs from vertex `i` to vertex `i + 1` (0-based).
pub(crate) fn check_simple(vertices: &[Point2<f64>]) -> Result<(), String> {
    let n = vertices.len();
    if n < 3 {
        return Err(format!("a polygon needs at least 3 vertices, found {n}"));
    }
    if let Some(i) = vertices
        .iter()
        .position(|v| !(v.x.is_finite() && v.y.is_finite()))
    {
        return Err(format!("vertex {i} is not finite"));
    }
    for i in 0..n {
        if vertices[i] == vertices[(i + 1) % n] {
            return Err(format!(
                "vertices {i} and {} coincide (zero-length edge)",
                (i + 1) % n
            ));
        }
    }
    // Scale for the degeneracy threshold: the bounding box diagonal.
    let (mut lo, mut hi) = (vertices[0], vertices[0]);
    for v in vertices {
        lo = Point2::new(lo.x.min(v.x), lo.y.min(v.y));
        hi = Point2::new(hi.x.max(v.x), hi.y.max(v.y));
    }
    for i in 0..n {
        // Adjacent edges i and i+1 share vertex i+1; they must not run back over each other.
        let a = vertices[i];
        let b = vertices[(i + 1) % n];
        let c = vertices[(i + 2) % n];
        if orient(a, b, c) == 0.0 && (b - a).dot(&(c - b)) < 0.0 {
            return Err(format!(
                "edges {i} and {} fold back onto each other",
                (i + 1) % n
            ));
        }
    }
    for i in 0..n {
        for j in (i + 2)..n {
            if i == 0 && j == n - 1 {
                continue; // adjacent through vertex 0
            }
            if segments_meet(
                vertices[i],
                vertices[(i + 1) % n],
                vertices[j],
                vertices[(j + 1) % n],
            ) {
                return Err(format!(
                    "edges {i} and {j} touch or cross (the polygon is not simple)"
                ));
            }
        }
    }
    let diag = (hi - lo).norm();
    if twice_signed_area(vertices).abs() <= 1e-12 * diag * diag {
        return Err("the polygon is degenerate (zero area)".to_owned());
    }
    Ok(())
}

/// The vertices counter-clockwise with collinear vertices removed. `vertices` must pass
/// [`check_simple`].
pub(crate) fn normalised_ccw(vertices: &[Point2<f64>]) -> Vec<Point2<f64>> {
    let mut v: Vec<Point2<f64>> = vertices.to_vec();
    if twice_signed_area(&v) < 0.0 {
        v.reverse();
    }
    loop {
        let n = v.len();
        if n <= 3 {
            return v;
        }
        let collinear = (0..n).find(|&i| {
            let prev = v[(i + n - 1) % n];
            let next = v[(i + 1) % n];
            orient(prev, v[i], next) == 0.0
        });
        match collinear {
            Some(i) => {
                v.remove(i);
            }
            None => return v,
        }
    }
}

/// A polygon prepared for parry2d: a reference point (the centre of its bounding box, so that
/// local coordinates are small and `f32` keeps them precise) and counter-clockwise triangles
/// in local coordinates whose union is the polygon.
pub(crate) struct Triangulated {
    /// World position of the local origin.
    pub(crate) reference_m: Point2<f64>,
    /// The local (f32) triangle mesh.
    pub(crate) mesh: TriMesh,
}

/// Triangulates a simple polygon (ear clipping, parry2d's `TriMesh::from_polygon`).
pub(crate) fn triangulate(vertices: &[Point2<f64>]) -> Result<Triangulated, String> {
    check_simple(vertices)?;
    let ccw = normalised_ccw(vertices);
    let (mut lo, mut hi) = (ccw[0], ccw[0]);
    for v in &ccw {
        lo = Point2::new(lo.x.min(v.x), lo.y.min(v.y));
        hi = Point2::new(hi.x.max(v.x), hi.y.max(v.y));
    }
    let reference_m = nalgebra::center(&lo, &hi);
    let local: Vec<PVec2> = ccw
        .iter()
        .map(|v| PVec2::new((v.x - reference_m.x) as f32, (v.y - reference_m.y) as f32))
        .collect();
    let mesh = TriMesh::from_polygon(local)
        .ok_or_else(|| "the polygon could not be triangulated".to_owned())?;
    Ok(Triangulated { reference_m, mesh })
}

/// Convex pieces (counter-clockwise vertex lists, world frame) whose union is the polygon:
/// its triangulation merged by the Hertel–Mehlhorn rule (parry2d's
/// `Compound::decompose_trimesh`). Colliders for a simulator can be made from these.
pub(crate) fn convex_pieces(vertices: &[Point2<f64>]) -> Result<Vec<Vec<Point2<f64>>>, String> {
    let t = triangulate(vertices)?;
    let compound = Compound::decompose_trimesh(&t.mesh)
        .ok_or_else(|| "the polygon could not be split into convex pieces".to_owned())?;
    let mut pieces = Vec::with_capacity(compound.shapes().len());
    for (pose, part) in compound.shapes() {
        let points: Vec<PVec2> = if let Some(p) = part.as_shape::<ConvexPolygon>() {
            p.points().to_vec()
        } else if let Some(tri) = part.as_triangle() {
            tri.vertices().to_vec()
        } else {
            return Err(format!(
                "unexpected convex piece of type {:?}",
                part.shape_type()
            ));
        };
        pieces.push(
            points
                .into_iter()
                .map(|p| {
                    let w = pose.transform_point(p);
                    Point2::new(
                        t.reference_m.x + f64::from(w.x),
                        t.reference_m.y + f64::from(w.y),
                    )
                })
                .collect(),
        );
    }
    Ok(pieces)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pts(v: &[[f64; 2]]) -> Vec<Point2<f64>> {
        v.iter().map(|p| Point2::new(p[0], p[1])).collect()
    }

    #[test]
    fn simple_polygons_pass_and_bad_ones_say_why() {
        let l_shape = pts(&[[0., 0.], [2., 0.], [2., 1.], [1., 1.], [1., 2.], [0., 2.]]);
        assert!(check_simple(&l_shape).is_ok());
        let two = pts(&[[0., 0.], [1., 0.]]);
        assert!(check_simple(&two).unwrap_err().contains("at least 3"));
        let bowtie = pts(&[[0., 0.], [1., 1.], [1., 0.], [0., 1.]]);
        assert!(check_simple(&bowtie).unwrap_err().contains("edges 0 and 2"));
        let line = pts(&[[0., 0.], [1., 0.], [2., 0.]]);
        assert!(check_simple(&line).unwrap_err().contains("fold back"));
        let sliver = pts(&[[0., 0.], [1., 0.], [2., 1e-300]]);
        assert!(check_simple(&sliver).unwrap_err().contains("zero area"));
        let dup = pts(&[[0., 0.], [1., 0.], [1., 0.], [0., 1.]]);
        assert!(check_simple(&dup).unwrap_err().contains("coincide"));
        let spike = pts(&[[0., 0.], [2., 0.], [1., 0.], [1., 1.]]);
        assert!(check_simple(&spike).is_err());
        // A vertex touching a non-adjacent edge.
        let touch = pts(&[[0., 0.], [2., 0.], [2., 2.], [1., 0.], [0., 2.]]);
        assert!(check_simple(&touch).is_err());
    }

    #[test]
    fn normalising_orients_ccw_and_drops_collinear_vertices() {
        let cw_square_with_midpoint = pts(&[[0., 0.], [0., 1.], [1., 1.], [1., 0.5], [1., 0.]]);
        let n = normalised_ccw(&cw_square_with_midpoint);
        assert_eq!(n.len(), 4);
        assert!(twice_signed_area(&n) > 0.0);
    }

    #[test]
    fn convex_pieces_of_an_l_cover_its_area() {
        let l_shape = pts(&[[0., 0.], [2., 0.], [2., 1.], [1., 1.], [1., 2.], [0., 2.]]);
        let pieces = convex_pieces(&l_shape).unwrap();
        assert!(pieces.len() >= 2);
        let area: f64 = pieces.iter().map(|p| twice_signed_area(p) / 2.0).sum();
        assert!((area - 3.0).abs() < 1e-6, "area {area}");
        assert!(pieces.iter().all(|p| twice_signed_area(p) > 0.0));
    }
}
