//! "Did you mean …?": the known word nearest to a misspelt one.

/// The word of `known` closest to `word`, if it is close enough to be a likely typo: within
/// `max(len, 3) / 3` edits (a swap of two neighbouring letters is one edit, case is ignored), or
/// a word that `word` (3 letters or more) begins.
pub(crate) fn closest(word: &str, known: &[&'static str]) -> Option<&'static str> {
    let word = word.to_lowercase();
    let limit = word.chars().count().max(3) / 3;
    let nearest = known
        .iter()
        .map(|candidate| (edit_distance(&word, candidate), *candidate))
        .filter(|(distance, _)| *distance <= limit)
        .min_by_key(|(distance, _)| *distance)
        .map(|(_, candidate)| candidate);
    nearest.or_else(|| {
        (word.chars().count() >= 3)
            .then(|| known.iter().copied().find(|candidate| candidate.starts_with(&word)))
            .flatten()
    })
}

/// The optimal-string-alignment distance: insertions, deletions, substitutions and swaps of
/// two neighbouring characters each cost one.
fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    // rows[i][j]: distance between a[..i] and b[..j].
    let mut rows = vec![vec![0; b.len() + 1]; a.len() + 1];
    for (i, row) in rows.iter_mut().enumerate() {
        row[0] = i;
    }
    for (j, cell) in rows[0].iter_mut().enumerate() {
        *cell = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let substitution = usize::from(a[i - 1] != b[j - 1]);
            let mut best = (rows[i - 1][j] + 1).min(rows[i][j - 1] + 1).min(rows[i - 1][j - 1] + substitution);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                best = best.min(rows[i - 2][j - 2] + 1);
            }
            rows[i][j] = best;
        }
    }
    rows[a.len()][b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    const FIELDS: &[&str] = &["type", "a", "alpha", "d", "theta", "limits", "friction", "armature", "link"];

    #[test]
    fn distances() {
        assert_eq!(edit_distance("aplha", "alpha"), 1);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("same", "same"), 0);
    }

    #[test]
    fn suggestions() {
        assert_eq!(closest("aplha", FIELDS), Some("alpha"));
        assert_eq!(closest("Theta", FIELDS), Some("theta"));
        assert_eq!(closest("limit", FIELDS), Some("limits"));
        assert_eq!(closest("frict", FIELDS), Some("friction"));
        assert_eq!(closest("deg", &["radians", "degrees"]), Some("degrees"));
        assert_eq!(closest("b", FIELDS), Some("a"));
        assert_eq!(closest("colour", FIELDS), None);
    }
}
