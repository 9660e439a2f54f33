//! The batched forward kinematics' workload, shared by the FK bench and
//! the search bench's comparison of the full trees with it.

use cgda::robot;

/// Deterministic configurations spread over the joint limits, `n` of them.
pub fn configurations(chain: &robot::Chain, n: usize) -> Vec<Vec<f64>> {
    let mut state = 0x9E37_79B9_7F4A_7C15_u64;
    (0..n)
        .map(|_| {
            chain
                .joints()
                .iter()
                .map(|j| {
                    state ^= state << 13;
                    state ^= state >> 7;
                    state ^= state << 17;
                    let u = (state >> 11) as f64 / (1u64 << 53) as f64;
                    j.lower() + u * (j.upper() - j.lower())
                })
                .collect()
        })
        .collect()
}

/// The configurations joint-major, as the batched kinematics takes them:
/// joint `j` of configuration `i` at `j * n + i`.
pub fn joint_major(qs: &[Vec<f64>]) -> Vec<f64> {
    let n = qs.len();
    let dof = qs.first().map_or(0, Vec::len);
    let mut soa = vec![0.0; dof * n];
    for (i, q) in qs.iter().enumerate() {
        for (j, v) in q.iter().enumerate() {
            soa[j * n + i] = *v;
        }
    }
    soa
}
