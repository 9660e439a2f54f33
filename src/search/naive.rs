//! SICS, naive: Algorithm 1 as the paper states it. Every node resets the
//! problem to its initial state and re-executes all of P+C, so a node of
//! depth k at point i costs |P| + k actions. It is the reference the
//! incremental engine is checked against.

use super::sics::{self, Context, Seq, Walk};
use super::{Found, Point, Problem, Strategy};
use crate::error::Result;

/// Re-executes P+C from the start for every node (the paper, literally).
#[derive(Debug, Clone, Copy, Default)]
pub struct Naive;

impl Strategy for Naive {
    const NAME: &'static str = "naive";
    const SUMMARY: &'static str =
        "Re-execute P+C from the start for every node (the paper, literally)";

    type Memory<P: Problem> = ();

    fn point<P: Problem>(&self, point: &Point<'_, P>, (): &mut ()) -> Result<Found> {
        sics::point(point, walk)
    }
}

/// All sequences of length `depth` in lex order, each re-executed from
/// the problem's initial state through P.
fn walk<P: Problem>(ctx: &Context<'_, '_, P>, depth: usize) -> Walk {
    let point = ctx.point;
    let problem = point.problem;
    let n = problem.actions();
    let mut scratch = problem.scratch();
    let mut walk = Walk::default();
    let mut c = vec![0; depth];
    'nodes: loop {
        if (walk.nodes + walk.infeasible.len() as u64).is_multiple_of(1024) && point.expired() {
            walk.timed_out = true;
            return walk;
        }
        let mut state = problem.initial();
        for &a in point.prefix {
            state = problem
                .apply(&state, a, &mut scratch)
                .expect("the chosen prefix is feasible");
            walk.applied += 1;
        }
        state = problem.begin(&state, point.target);
        let mut failed_at = None;
        for (i, &a) in c.iter().enumerate() {
            walk.applied += 1;
            if let Some(s) = problem.apply(&state, a, &mut scratch) {
                state = s;
            } else {
                failed_at = Some(i);
                break;
            }
        }
        let skip_from = if let Some(i) = failed_at {
            // An infeasible prefix of C shorter than C was already a
            // node at a shallower depth: not a node here.
            if i + 1 == depth {
                walk.nodes += 1;
                walk.infeasible_nodes += 1;
            }
            walk.infeasible.push(Seq::of(&c[..=i]));
            i
        } else {
            if ctx.visit(&state, &c, &mut scratch, &mut walk) {
                return walk;
            }
            depth - 1
        };
        // Advance the odometer at `skip_from`, skipping the extensions.
        let mut pos = skip_from;
        c[pos + 1..].fill(0);
        loop {
            c[pos] += 1;
            if c[pos] < n {
                continue 'nodes;
            }
            c[pos] = 0;
            if pos == 0 {
                return walk;
            }
            pos -= 1;
        }
    }
}
