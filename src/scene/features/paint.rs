//! `kind = "paint"`: a wall of square cells, painted once the tool point
//! comes closer than `radius` to a cell's centre (at any sample; cells stay
//! painted). The value is the percentage of cells painted; the state is the
//! painted set, one bit per cell ([`Cells`]).
//!
//! ## Contact
//! `contact = 0.03` (metres; the default) paints by contact: a cell is
//! painted when the tool point is within `radius` of its centre *and*
//! within `contact` of the wall's front face (the plane through `center`
//! with the normal towards the robot), on either side: pressing in counts,
//! a hand further behind the face paints nothing. The wall is then a
//! solid too ([`Paint::solid`]): a box over the cells' area, `thickness`
//! (default 0.05 m) deep behind the face, that the arm may not enter (see
//! [`crate::scene::obstacles`]). `contact = "none"` is the paper's and the
//! lab's rule: the 3D distance to the centre alone, from any side, and no
//! solid wall. The embedded `teo-paint` scene paints by contact, 0.03 m.

use serde::Deserialize;

use super::{Feature, Marker, Sample, Target};

/// The `[[features]]` fields of a paint wall.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PaintSpec {
    /// Wall centre, metres, world frame.
    pub center: [f64; 3],
    /// The wall's normal (towards the robot).
    pub normal: [f64; 3],
    /// The wall's vertical direction (made orthogonal to the normal).
    pub up: [f64; 3],
    /// Rows of cells.
    pub rows: usize,
    /// Cells per row.
    pub columns: usize,
    /// Cell size, metres.
    pub cell: f64,
    /// Paint radius, metres.
    pub radius: f64,
    /// Contact distance to the front face, metres, or `"none"` for the
    /// distance-only rule [default 0.03].
    pub contact: Option<Contact>,
    /// How deep the solid wall is behind its face, metres [default 0.05];
    /// only with contact.
    pub thickness: Option<f64>,
}

/// `contact = 0.03` or `contact = "none"`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum Contact {
    /// Within this many metres of the front face.
    Within(f64),
    /// The word `none`: the distance-only rule.
    Rule(ContactRule),
}

/// The one word `contact` accepts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ContactRule {
    /// The distance-only rule.
    None,
}

/// Default contact distance, metres.
pub const DEFAULT_CONTACT: f64 = 0.03;
/// Default wall thickness behind the face, metres.
pub const DEFAULT_THICKNESS: f64 = 0.05;

/// A set of painted cells, one bit each.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Cells(pub [u64; 4]);

impl Cells {
    /// Most cells a wall may have.
    pub const CAPACITY: usize = 256;

    /// Whether cell `i` is painted.
    #[must_use]
    #[inline]
    pub fn contains(&self, i: usize) -> bool {
        self.0[i / 64] >> (i % 64) & 1 == 1
    }

    /// Paints cell `i`.
    #[inline]
    pub fn insert(&mut self, i: usize) {
        self.0[i / 64] |= 1 << (i % 64);
    }

    /// Number of cells painted.
    #[must_use]
    pub fn len(&self) -> usize {
        self.0.iter().map(|w| w.count_ones() as usize).sum()
    }

    /// Whether none is painted.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.0 == [0; 4]
    }

    /// Whether every cell painted here is painted in `other` too.
    #[must_use]
    pub fn is_subset(&self, other: &Self) -> bool {
        self.0.iter().zip(&other.0).all(|(a, b)| a & b == *a)
    }
}

/// A wall of square cells, painted once the tool point comes closer than
/// `radius` to a cell's centre (at any sample; cells stay painted). The
/// value is the percentage of cells painted.
#[derive(Debug, Clone, PartialEq)]
pub struct Paint {
    /// Cell centres, metres, world frame; row-major from the bottom row.
    pub centres: Vec<[f64; 3]>,
    /// Columns per row.
    pub columns: usize,
    /// Paint radius, metres.
    pub radius: f64,
    /// Cell size, metres.
    pub cell: f64,
    /// Half a cell along the wall's horizontal and vertical, metres.
    pub half: [[f64; 3]; 2],
    /// The wall's grid, to test only the cells near a point; `None` tests
    /// every cell.
    pub grid: Option<Grid>,
    /// Contact painting: the front face's unit normal (towards the robot),
    /// its offset (normal · centre) and the contact distance, metres;
    /// `None` for the distance-only rule.
    pub contact: Option<([f64; 3], f64, f64)>,
    /// The solid wall's depth behind the face, metres (with contact).
    pub thickness: f64,
}

/// A wall's frame: where its cells are, to find the few near a point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    /// Wall centre, metres.
    pub center: [f64; 3],
    /// Unit normal, horizontal and vertical directions.
    pub axes: [[f64; 3]; 3],
    /// Rows and columns.
    pub shape: (usize, usize),
}

impl Paint {
    /// The wall centred at `center` with normal `normal` and `up` as its
    /// vertical direction (made orthogonal to the normal).
    ///
    /// # Errors
    /// A message for degenerate directions, no cells, too many cells, or a
    /// non-positive size or radius.
    pub fn new(
        center: [f64; 3],
        normal: [f64; 3],
        up: [f64; 3],
        (rows, columns): (usize, usize),
        cell: f64,
        radius: f64,
    ) -> Result<Self, String> {
        if rows == 0 || columns == 0 {
            return Err(format!(
                "a wall needs at least one cell; got {rows} rows × {columns} columns"
            ));
        }
        // Checked: a huge `rows` must not wrap round to a small count.
        let cells = rows.checked_mul(columns);
        if cells.is_none_or(|n| n > Cells::CAPACITY) {
            return Err(format!(
                "at most {} cells in all; got {rows} rows × {columns} columns",
                Cells::CAPACITY,
            ));
        }
        if !(cell > 0.0 && radius > 0.0 && cell.is_finite() && radius.is_finite()) {
            return Err(format!(
                "cell ({cell}) and radius ({radius}) must be positive metres"
            ));
        }
        for (field, v) in [("center", center), ("normal", normal), ("up", up)] {
            if v.iter().any(|x| !x.is_finite()) {
                return Err(format!("{field} {v:?} must be three finite numbers"));
            }
        }
        let n = unit(normal).ok_or("normal must be a non-zero vector")?;
        let along = dot(up, n);
        let up = unit([
            up[0] - along * n[0],
            up[1] - along * n[1],
            up[2] - along * n[2],
        ])
        .ok_or("up must not be parallel to the normal")?;
        // right = up × normal: with the normal towards the robot, this runs
        // left to right as the robot sees the wall.
        let right = [
            up[1] * n[2] - up[2] * n[1],
            up[2] * n[0] - up[0] * n[2],
            up[0] * n[1] - up[1] * n[0],
        ];
        let mut centres = Vec::with_capacity(rows * columns);
        for r in 0..rows {
            let v = (r as f64 - (rows - 1) as f64 / 2.0) * cell;
            for c in 0..columns {
                let h = (c as f64 - (columns - 1) as f64 / 2.0) * cell;
                centres.push([0, 1, 2].map(|k| center[k] + h * right[k] + v * up[k]));
            }
        }
        let half = [right.map(|v| v * cell / 2.0), up.map(|v| v * cell / 2.0)];
        // Every cell's corners, as a figure draws them, must be finite.
        let corner = |c: &[f64; 3], k: usize| c[k].abs() + half[0][k].abs() + half[1][k].abs();
        if centres
            .iter()
            .any(|c| (0..3).any(|k| !corner(c, k).is_finite()))
        {
            return Err(format!(
                "{rows} rows × {columns} columns of {cell} m cells around {center:?} reach beyond finite coordinates"
            ));
        }
        Ok(Self {
            centres,
            columns,
            radius,
            cell,
            half,
            grid: Some(Grid {
                center,
                axes: [n, right, up],
                shape: (rows, columns),
            }),
            contact: None,
            thickness: DEFAULT_THICKNESS,
        })
    }

    /// This wall painted by contact within `contact` metres of its front
    /// face, a solid `thickness` deep.
    ///
    /// # Errors
    /// A message for a non-positive or non-finite distance.
    pub fn with_contact(mut self, contact: f64, thickness: f64) -> Result<Self, String> {
        if !(contact.is_finite() && contact > 0.0) {
            return Err(format!(
                "contact = {contact}: give a positive distance in metres, or \"none\""
            ));
        }
        if !(thickness.is_finite() && thickness > 0.0) {
            return Err(format!("thickness = {thickness}: must be positive metres"));
        }
        let g = self.grid.ok_or("a wall without a grid has no face")?;
        let n = g.axes[0];
        self.contact = Some((n, dot(n, g.center), contact));
        self.thickness = thickness;
        Ok(self)
    }

    /// With contact painting, the wall as a solid: a box over the cells'
    /// area, [`Paint::thickness`] deep behind the front face.
    #[must_use]
    pub fn solid(&self, name: String) -> Option<crate::scene::Obstacle> {
        let g = self.grid?;
        self.contact?;
        let (rows, columns) = g.shape;
        Some(crate::scene::obstacles::slab(
            name,
            g.center,
            g.axes,
            (columns as f64 * self.cell, rows as f64 * self.cell),
            self.thickness,
        ))
    }

    /// Number of cells.
    #[must_use]
    pub fn cells(&self) -> usize {
        self.centres.len()
    }
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn unit(v: [f64; 3]) -> Option<[f64; 3]> {
    let n = dot(v, v).sqrt();
    (n > 0.0 && n.is_finite()).then(|| v.map(|x| x / n))
}

impl Feature for Paint {
    type Spec = PaintSpec;
    type State = Cells;

    fn from_spec(s: PaintSpec) -> Result<Self, String> {
        let wall = Self::new(
            s.center,
            s.normal,
            s.up,
            (s.rows, s.columns),
            s.cell,
            s.radius,
        )?;
        match s.contact {
            Some(Contact::Rule(ContactRule::None)) => {
                if s.thickness.is_some() {
                    return Err(
                        "thickness is the solid wall's, and contact = \"none\" has none: drop it"
                            .into(),
                    );
                }
                Ok(wall)
            }
            Some(Contact::Within(d)) => {
                wall.with_contact(d, s.thickness.unwrap_or(DEFAULT_THICKNESS))
            }
            None => wall.with_contact(DEFAULT_CONTACT, s.thickness.unwrap_or(DEFAULT_THICKNESS)),
        }
    }

    fn columns(&self) -> Vec<String> {
        vec!["painted_pct".into()]
    }

    fn quantum(&self) -> Option<f64> {
        Some(100.0 / self.cells() as f64)
    }

    // No sample within `reach` of `p` paints a cell when the contact zone
    // or every unpainted cell is farther than `reach` (less the radius):
    // a sample at most `reach` away is then out of contact or beyond the
    // radius of each, since both are distances to `p` less `reach`.
    fn unaffected(&self, p: [f64; 3], reach: f64, cells: &Cells) -> bool {
        const SLACK: f64 = 1e-9;
        if let Some((n, offset, contact)) = self.contact
            && (dot(n, p) - offset).abs() > contact + reach + SLACK
        {
            return true;
        }
        let far = self.radius + reach + SLACK;
        self.centres.iter().enumerate().all(|(i, c)| {
            let d = [p[0] - c[0], p[1] - c[1], p[2] - c[2]];
            cells.contains(i) || dot(d, d) >= far * far
        })
    }

    // Contact painting: a branch-free pass finds the samples near the
    // face (most are not), with the very test `observe` starts with; only
    // those are observed.
    fn observe_samples(&self, [x, y, z]: [&[f64]; 3], cells: &mut Cells) {
        const CHUNK: usize = 32;
        let Some((n, offset, contact)) = self.contact else {
            for ((x, y), z) in x.iter().zip(y).zip(z) {
                self.observe([*x, *y, *z], cells);
            }
            return;
        };
        let mut near = [false; CHUNK];
        let mut begin = 0;
        while begin < x.len() {
            let end = x.len().min(begin + CHUNK);
            for (k, flag) in (begin..end).zip(near.iter_mut()) {
                let p = [x[k], y[k], z[k]];
                *flag = (dot(n, p) - offset).abs() <= contact;
            }
            for (k, flag) in (begin..end).zip(near.iter()) {
                if *flag {
                    self.observe([x[k], y[k], z[k]], cells);
                }
            }
            begin = end;
        }
    }

    fn observe(&self, p: [f64; 3], cells: &mut Cells) {
        if let Some((n, offset, contact)) = self.contact {
            // Off the front face by more than the contact distance, on
            // either side: no cell is touched.
            if (dot(n, p) - offset).abs() > contact {
                return;
            }
        }
        let r2 = self.radius * self.radius;
        let mut test = |i: usize| {
            let c = self.centres[i];
            let d = [p[0] - c[0], p[1] - c[1], p[2] - c[2]];
            if dot(d, d) < r2 {
                cells.insert(i);
            }
        };
        let Some(g) = self.grid else {
            (0..self.cells()).for_each(test);
            return;
        };
        // Only the cells whose centres lie within the radius along the
        // normal and both wall directions can pass the exact test above; the
        // margins make the choice conservative, so the result is the same
        // as testing every cell.
        let d = [p[0] - g.center[0], p[1] - g.center[1], p[2] - g.center[2]];
        let reach = self.radius * (1.0 + 1e-9) + 1e-12;
        if dot(d, g.axes[0]).abs() > reach {
            return;
        }
        let inv = 1.0 / self.cell;
        // Indices i with |along − (i − mid)·cell| ≤ reach, clamped; plain
        // casts instead of floor/ceil, which are library calls on baseline
        // x86-64.
        let span = |along: f64, count: usize| {
            let mid = (count - 1) as f64 / 2.0;
            let lo = (along - reach) * inv + mid;
            let hi = (along + reach) * inv + mid;
            if hi < 0.0 {
                return (1, 0);
            }
            let first = if lo <= 0.0 {
                0
            } else {
                lo as usize + usize::from((lo as usize as f64) < lo)
            };
            (first, (hi as usize).min(count - 1))
        };
        let (rows, columns) = g.shape;
        let (c0, c1) = span(dot(d, g.axes[1]), columns);
        let (r0, r1) = span(dot(d, g.axes[2]), rows);
        for r in r0..=r1 {
            for c in c0..=c1 {
                test(r * columns + c);
            }
        }
    }

    fn measure(&self, _at: &Sample<'_>, cells: &Cells, out: &mut [f64]) {
        // Only bits below `cells()` are ever set.
        out[0] = 100.0 * cells.len() as f64 / self.cells() as f64;
    }

    fn targets(&self) -> Vec<Target> {
        self.centres
            .iter()
            .enumerate()
            .map(|(i, c)| Target {
                name: format!("cell row {} column {}", i / self.columns, i % self.columns),
                point: *c,
                tolerance: self.radius,
            })
            .collect()
    }

    fn markers(&self, cells: &Cells) -> Vec<Marker> {
        self.centres
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let [r, u] = self.half;
                let corner = |a: f64, b: f64| [0, 1, 2].map(|k| c[k] + a * r[k] + b * u[k]);
                Marker {
                    corners: [
                        corner(-1.0, -1.0),
                        corner(1.0, -1.0),
                        corner(1.0, 1.0),
                        corner(-1.0, 1.0),
                    ],
                    active: cells.contains(i),
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn teo_wall() -> Paint {
        Paint::new(
            [0.6, -0.5, 0.62],
            [-1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0],
            (4, 4),
            0.2,
            0.12,
        )
        .unwrap()
    }

    #[test]
    fn reference_wall_cell_centres() {
        let wall = teo_wall();
        for i in 0..4 {
            for j in 0..4 {
                let expected = [0.6, -0.8 + 0.2 * f64::from(i), 0.32 + 0.2 * f64::from(j)];
                let found = wall
                    .centres
                    .iter()
                    .any(|c| (0..3).all(|k| (c[k] - expected[k]).abs() < 1e-12));
                assert!(found, "no cell at {expected:?}");
            }
        }
    }

    #[test]
    fn paints_strictly_inside_the_radius() {
        // Values exact in binary, so the distance is exactly the radius.
        let wall = Paint {
            centres: vec![[0.5, 0.25, 0.75]],
            columns: 1,
            radius: 0.125,
            cell: 0.2,
            half: [[0.0; 3]; 2],
            grid: None,
            contact: None,
            thickness: DEFAULT_THICKNESS,
        };
        let mut cells = Cells::default();
        wall.observe([0.375, 0.25, 0.75], &mut cells);
        wall.observe([0.5, 0.25, 0.875], &mut cells);
        assert_eq!(cells, Cells([0; 4]), "at the radius is not closer than it");
        wall.observe([0.375_001, 0.25, 0.75], &mut cells);
        assert_eq!(cells, Cells([1, 0, 0, 0]), "just inside paints, at its bit");
        // A known distance on the reference wall: 0.1 m in front of a cell.
        let teo = teo_wall();
        let c = teo.centres[9];
        let mut cells = Cells::default();
        teo.observe([c[0] - 0.1, c[1], c[2]], &mut cells);
        assert_eq!(cells, Cells([1 << 9, 0, 0, 0]));
        let mut cells = Cells::default();
        teo.observe([c[0] - 0.13, c[1], c[2]], &mut cells);
        assert_eq!(cells, Cells([0; 4]));
    }

    #[test]
    fn a_hand_through_the_wall_paints_nothing_behind_it() {
        let wall = teo_wall().with_contact(0.03, 0.05).unwrap();
        let c = wall.centres[5];
        let mut cells = Cells::default();
        // Behind the face (x > 0.6), by 4 cm and more: nothing.
        for depth in [0.04, 0.06, 0.1] {
            wall.observe([c[0] + depth, c[1], c[2]], &mut cells);
        }
        assert!(cells.is_empty());
        // In front but further than the contact distance: nothing.
        wall.observe([c[0] - 0.05, c[1], c[2]], &mut cells);
        assert!(cells.is_empty());
        // At the face: painted.
        wall.observe([c[0] - 0.01, c[1], c[2]], &mut cells);
        assert_eq!(cells, Cells([1 << 5, 0, 0, 0]));
        // The paper's rule paints from behind.
        let mut cells = Cells::default();
        teo_wall().observe([c[0] + 0.06, c[1], c[2]], &mut cells);
        assert_eq!(cells, Cells([1 << 5, 0, 0, 0]));
        // The contact wall is a solid; the paper's is not.
        assert!(wall.solid("w".into()).is_some() && teo_wall().solid("w".into()).is_none());
        assert!(teo_wall().with_contact(-1.0, 0.05).is_err());
    }

    proptest::proptest! {
        #[test]
        fn grid_test_equals_testing_every_cell(x in 0.3f64..0.9, y in -1.1f64..0.1, z in 0.0f64..1.3) {
            let wall = teo_wall();
            let brute = Paint { grid: None, ..wall.clone() };
            let (contact, brute_contact) = (wall.clone().with_contact(0.03, 0.05).unwrap(), Paint { grid: None, ..wall.clone().with_contact(0.03, 0.05).unwrap() });
            let (mut c1, mut c2) = (Cells::default(), Cells::default());
            contact.observe([x, y, z], &mut c1);
            brute_contact.observe([x, y, z], &mut c2);
            proptest::prop_assert_eq!(c1, c2);
            let (mut a, mut b) = (Cells::default(), Cells::default());
            wall.observe([x, y, z], &mut a);
            brute.observe([x, y, z], &mut b);
            proptest::prop_assert_eq!(a, b);
        }
    }

    #[test]
    fn percentage_steps_by_a_sixteenth_and_sticks() {
        let wall = teo_wall();
        let mut cells = Cells::default();
        let mut out = [0.0];
        for (i, c) in wall.centres.clone().iter().enumerate() {
            wall.observe(*c, &mut cells);
            wall.measure(&Sample::at_point(*c), &cells, &mut out);
            assert!((out[0] - 6.25 * (i + 1) as f64).abs() < 1e-12, "{}", out[0]);
            // Far away again: what is painted stays painted.
            wall.observe([5.0, 5.0, 5.0], &mut cells);
            wall.measure(&Sample::at_point([5.0, 5.0, 5.0]), &cells, &mut out);
            assert!((out[0] - 6.25 * (i + 1) as f64).abs() < 1e-12);
        }
    }

    #[test]
    fn cells_as_bits() {
        let mut cells = Cells::default();
        assert!(cells.is_empty());
        for i in [0, 63, 64, 255] {
            cells.insert(i);
        }
        assert_eq!(cells, Cells([1 | 1 << 63, 1, 0, 1 << 63]));
        assert_eq!(cells.len(), 4);
        assert!(cells.contains(64) && !cells.contains(65));
        let mut more = cells;
        more.insert(100);
        assert!(cells.is_subset(&more) && !more.is_subset(&cells));
    }

    #[test]
    fn bad_walls() {
        let w = |rows, cols, cell, normal, up| {
            Paint::new([0.0; 3], normal, up, (rows, cols), cell, 0.1)
        };
        assert!(
            w(0, 4, 0.2, [1.0, 0.0, 0.0], [0.0, 0.0, 1.0])
                .unwrap_err()
                .contains("at least one cell")
        );
        assert!(w(4, 4, 0.0, [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]).is_err());
        assert!(w(4, 4, 0.2, [0.0; 3], [0.0, 0.0, 1.0]).is_err());
        assert!(w(4, 4, 0.2, [0.0, 0.0, 1.0], [0.0, 0.0, 2.0]).is_err());
        assert!(w(20, 20, 0.2, [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]).is_err());
        assert!(w(16, 16, 0.2, [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]).is_ok());
        // 2⁶² × 4 wraps round to 0 cells in unchecked arithmetic.
        let e = w(1 << 62, 4, 0.2, [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]).unwrap_err();
        assert!(e.contains("at most 256"), "{e}");
    }
}
