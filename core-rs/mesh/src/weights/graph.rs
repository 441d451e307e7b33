//! The mesh as a graph: vertices joined by triangle edges. Smoothing averages over it and
//! auto weights measure distances along it.

use super::WeightError;

/// The first triangle corner that names a vertex the mesh does not have, as an error.
pub(crate) fn check_triangles(triangles: &[[u32; 3]], count: usize) -> Result<(), WeightError> {
    for (triangle, corners) in triangles.iter().enumerate() {
        if let Some(&index) = corners.iter().find(|&&index| index as usize >= count) {
            return Err(WeightError::TriangleOutOfRange { triangle, index, count });
        }
    }
    Ok(())
}

/// Each vertex's neighbours, ascending and each once; a degenerate triangle adds no
/// self-loops. Triangles must have passed [`check_triangles`].
pub(crate) fn neighbours(count: usize, triangles: &[[u32; 3]]) -> Vec<Vec<usize>> {
    let mut neighbours = vec![Vec::new(); count];
    for corners in triangles {
        for k in 0..3 {
            let (a, b) = (corners[k] as usize, corners[(k + 1) % 3] as usize);
            if a != b {
                neighbours[a].push(b);
                neighbours[b].push(a);
            }
        }
    }
    for list in &mut neighbours {
        list.sort_unstable();
        list.dedup();
    }
    neighbours
}

/// A connected-component label per vertex, numbered from 0 in order of each component's
/// lowest vertex, and the number of components.
pub(crate) fn components(neighbours: &[Vec<usize>]) -> (Vec<usize>, usize) {
    let mut label = vec![usize::MAX; neighbours.len()];
    let mut next = 0;
    let mut stack = Vec::new();
    for start in 0..neighbours.len() {
        if label[start] != usize::MAX {
            continue;
        }
        label[start] = next;
        stack.push(start);
        while let Some(vertex) = stack.pop() {
            for &n in &neighbours[vertex] {
                if label[n] == usize::MAX {
                    label[n] = next;
                    stack.push(n);
                }
            }
        }
        next += 1;
    }
    (label, next)
}
