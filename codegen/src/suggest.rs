//! "Did you mean …?": the known word nearest to a misspelt one.

/// The word of `known` closest to `word`, if it is close enough to be a likely typo: within
/// `max(len, 3) / 3` edits (optimal string alignment: a swap of two neighbouring letters is one
/// edit; case is ignored), or a word that `word` (3 letters or more) begins.
pub(crate) fn closest<'k>(word: &str, known: &[&'k str]) -> Option<&'k str> {
    let word = word.to_lowercase();
    let length = word.chars().count();
    let limit = length.max(3) / 3;
    // The distance is at least the difference in length: a key much longer than every known
    // word (a pasted megabyte, say) is dismissed without computing any distance.
    let nearest = known
        .iter()
        .filter(|candidate| candidate.chars().count().abs_diff(length) <= limit)
        .map(|candidate| (strsim::osa_distance(&word, candidate), *candidate))
        .filter(|(distance, _)| *distance <= limit)
        .min_by_key(|(distance, _)| *distance)
        .map(|(_, candidate)| candidate);
    nearest.or_else(|| {
        (length >= 3).then(|| known.iter().copied().find(|candidate| candidate.starts_with(&word))).flatten()
    })
}

#[cfg(test)]
mod tests {
    use std::time::{Duration, Instant};

    use super::*;

    const FIELDS: &[&str] = &["type", "a", "alpha", "d", "theta", "limits", "friction", "armature", "link"];

    #[test]
    fn suggestions() {
        assert_eq!(closest("aplha", FIELDS), Some("alpha"));
        assert_eq!(closest("Theta", FIELDS), Some("theta"));
        assert_eq!(closest("limit", FIELDS), Some("limits"));
        assert_eq!(closest("frict", FIELDS), Some("friction"));
        assert_eq!(closest("deg", &["radians", "degrees"]), Some("degrees"));
        assert_eq!(closest("b", FIELDS), Some("a"));
        assert_eq!(closest("colour", FIELDS), None);
        assert_eq!(closest("kitten", &["sitting"]), None);
    }

    #[test]
    fn a_huge_key_is_dismissed_at_once() {
        let key = "a".repeat(1 << 20);
        let start = Instant::now();
        assert_eq!(closest(&key, FIELDS), None);
        assert!(start.elapsed() < Duration::from_millis(500), "took {:?}", start.elapsed());
    }
}
