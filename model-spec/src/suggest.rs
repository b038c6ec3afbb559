//! "Did you mean" suggestions: the closest candidate by edit distance, and readable lists of
//! what is allowed when nothing is close.

/// Levenshtein distance over characters.
pub(crate) fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut previous: Vec<usize> = (0..=b.len()).collect();
    let mut current = vec![0; b.len() + 1];
    // Both rows have b.len() + 1 entries and j < b.len(), so every index below is in range.
    for (i, ca) in a.chars().enumerate() {
        current[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let substitution = previous[j] + usize::from(ca != *cb);
            current[j + 1] = substitution.min(previous[j + 1] + 1).min(current[j] + 1);
        }
        std::mem::swap(&mut previous, &mut current);
    }
    previous[b.len()]
}

/// The candidate closest to `word`, if one is close enough to be a likely typo. Ties go to the
/// earlier candidate, so callers get deterministic answers by passing ordered candidates.
pub(crate) fn closest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let len = word.chars().count();
    // A third of the word, at least one edit: catches transpositions and a doubled letter
    // without proposing unrelated short names.
    let limit = (len / 3).max(1);
    let mut best: Option<(usize, &str)> = None;
    for candidate in candidates {
        if candidate == word {
            continue;
        }
        let d = if candidate.eq_ignore_ascii_case(word) {
            0
        } else {
            edit_distance(word, candidate)
        };
        // Some of the word must survive: `w` is no typo of `u`.
        if d <= limit && d < len && best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, candidate));
        }
    }
    best.map(|(_, c)| c)
}

/// `a`, `b` and `c`, each in backticks.
pub(crate) fn quoted_list(items: &[&str]) -> String {
    let quoted: Vec<String> = items.iter().map(|s| format!("`{s}`")).collect();
    match quoted.split_last() {
        None => String::new(),
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} and {last}", rest.join(", ")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances() {
        assert_eq!(edit_distance("theta", "thetaa"), 1);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
    }

    #[test]
    fn suggestions() {
        assert_eq!(closest("thetaa", ["x", "theta", "delta"]), Some("theta"));
        assert_eq!(closest("potentail", ["kinetic", "potential"]), Some("potential"));
        assert_eq!(closest("zzz", ["theta", "delta"]), None);
        assert_eq!(closest("Theta", ["theta"]), Some("theta"));
        assert_eq!(closest("w", ["u", "v"]), None);
        assert_eq!(closest("xx", ["x", "y"]), Some("x"));
        assert_eq!(quoted_list(&["a", "b", "c"]), "`a`, `b` and `c`");
        assert_eq!(quoted_list(&["a"]), "`a`");
    }
}
