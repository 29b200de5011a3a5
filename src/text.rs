//! English for counts, shared by every layer that writes sentences (the session's step labels,
//! replay reports, the explorer's messages): "1 cycle", "2 cycles".

/// `n` and `what` with the plural `s` unless `n` is 1: "1 slip", "0 slips", "2 slips".
pub fn plural(n: u64, what: &str) -> String {
    if n == 1 {
        format!("1 {what}")
    } else {
        format!("{n} {what}s")
    }
}

#[cfg(test)]
mod tests {
    use super::plural;

    #[test]
    fn one_is_singular_and_every_other_count_plural() {
        assert_eq!(plural(1, "cycle"), "1 cycle");
        assert_eq!(plural(0, "slip"), "0 slips");
        assert_eq!(plural(2, "point"), "2 points");
        assert_eq!(plural(4, "avalanche"), "4 avalanches");
    }
}
