//! What `cgda scene check` says of the start pose: how close each part of
//! the arm is to each obstacle, and whether the start already changes a
//! feature (a hand that starts within a cell's radius has painted it
//! before any motion).

use super::{Scene, State};

/// The start pose against the obstacles and the features.
#[derive(Debug, Clone, PartialEq)]
pub struct Start {
    /// Per (part, obstacle) pair: the names and the clearance, metres
    /// (negative: how deep the part is in), every pair but the spared ones
    /// ([`super::obstacles::self_collision`]), closest first.
    pub clearances: Vec<(String, String, f64)>,
    /// Penetration allowed, metres.
    pub margin: f64,
    /// Per feature column: its name, its value before the start is seen,
    /// and after, where they differ.
    pub changed: Vec<(String, f64, f64)>,
}

impl Start {
    /// The pairs deeper than the margin: a start no search can leave.
    pub fn penetrating(&self) -> impl Iterator<Item = &(String, String, f64)> {
        self.clearances.iter().filter(|c| c.2 < -self.margin)
    }
}

impl Scene {
    /// Checks the start pose (see the module docs).
    #[must_use]
    pub fn start(&self) -> Start {
        let body = &self.body;
        let mut clearances: Vec<(String, String, f64)> = body
            .clearances(&self.chain, &self.initial)
            .iter()
            .zip(&body.parts)
            .flat_map(|(row, part)| {
                row.iter()
                    .zip(&body.obstacles)
                    .map(|(c, o)| (part.name.clone(), o.name.clone(), *c))
            })
            // Spared pairs (the arm's first link against the fixed body).
            .filter(|c| c.2.is_finite())
            .collect();
        clearances.sort_by(|a, b| a.2.total_cmp(&b.2));
        let seen = self.initial_state();
        let unseen = State {
            features: std::array::from_fn(|i| {
                self.features.get(i).map_or(
                    super::FeatureState::Unused,
                    super::AnyFeature::initial_state,
                )
            }),
            ..seen
        };
        let (mut before, mut after) = (vec![0.0; self.width()], vec![0.0; self.width()]);
        self.measure(&unseen, &mut before);
        self.measure(&seen, &mut after);
        let changed = self
            .columns()
            .iter()
            .zip(before.iter().zip(&after))
            .filter(|(_, (b, a))| b.to_bits() != a.to_bits())
            .map(|(n, (b, a))| (n.clone(), *b, *a))
            .collect();
        Start {
            clearances,
            margin: body.margin,
            changed,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::{Scene, TEO_PAINT_PAPER};

    #[test]
    fn the_paper_start_pre_paints_and_the_embedded_one_does_not() {
        let paper = Scene::parse(TEO_PAINT_PAPER, "paper.toml", None).unwrap();
        let s = paper.start();
        assert_eq!(s.changed, [("painted_pct".to_owned(), 0.0, 6.25)]);
        assert!(s.clearances.is_empty());
        // The old start with the contact wall: the hand is inside it.
        let walled = Scene::parse(
            &TEO_PAINT_PAPER.replace("contact = \"none\"", "contact = 0.03"),
            "walled.toml",
            None,
        )
        .unwrap();
        let s = walled.start();
        // The hand crosses the 5 cm slab (the held object, from the wrist
        // to the tool point, and the hand's capsules); the tool point, 4.9
        // cm past the face, is 1 mm from its back.
        let deep: Vec<(&str, &str)> = s
            .penetrating()
            .map(|(p, o, _)| (p.as_str(), o.as_str()))
            .collect();
        assert!(
            deep.contains(&(
                "held object AxialRightWrist → tool point",
                "paint wall features[0]"
            )),
            "{deep:?}"
        );
        assert!(
            deep.iter()
                .any(|(p, _)| p.starts_with("link right_wrist_frontal_link capsule")),
            "{deep:?}"
        );
        let tool = s.clearances.iter().find(|p| p.0 == "tool point").unwrap();
        assert!((tool.2 + 0.001).abs() < 0.001, "{tool:?}");
        let s = Scene::load("teo-paint").unwrap().start();
        assert!(s.changed.is_empty() && s.penetrating().next().is_none());
        assert!(s.clearances[0].2 > 0.09, "{:?}", s.clearances[0]);
    }
}
