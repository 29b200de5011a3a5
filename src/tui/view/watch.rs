//! The quantities a caption points to ([`Watch`]), as the status bar and the caption box show
//! them: the live value, short, with its name.

use crate::scenario::Watch;
use crate::text::plural;
use crate::tui::app::{App, cycle_state_short};

/// `v` with `digits` decimals and a sign, never "-0.0000".
pub(super) fn signed(v: f64, digits: usize) -> String {
    let s = format!("{v:+.digits$}");
    if s.trim_start_matches(['+', '-'])
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        format!("{:+.digits$}", 0.0)
    } else {
        s
    }
}

/// One quantity, e.g. "slips 12", "last avalanche 3 slips".
pub(super) fn value(app: &App, w: Watch) -> String {
    let s = app.session();
    let lat = s.lattice();
    let sign = |v: i8| if v > 0 { "+" } else { "−" };
    match w {
        Watch::Strain => format!("ε {}", signed(lat.strain(), 4)),
        Watch::Stress => format!("Σ {}", signed(lat.macro_stress(), 4)),
        Watch::Cycle => format!("cycle {}", s.cycle()),
        Watch::Slips => format!("slips {}", lat.slips()),
        Watch::Avalanche => match s.avalanches().last() {
            Some(a) => format!("last avalanche {}", plural(a.size, "slip")),
            None => "no avalanche yet".into(),
        },
        Watch::Avalanches => plural(s.avalanche_count(), "avalanche"),
        Watch::LimitCycle => cycle_state_short(s.cycle_state()),
        Watch::Amplitude => {
            let p = s.protocol();
            format!("ε_T {:.4}{}", p.amplitude, sign(p.phase))
        }
        Watch::Distance => match s.readouts().last().and_then(|r| r.best()) {
            Some((e, d)) => format!("d_st min {d:.4} at ε_R {e:.4}"),
            None => "no read-out yet".into(),
        },
        Watch::Cell => {
            let n = lat.size();
            let (x, y) = app.look().cursor();
            let i = y * n + x;
            let ell = lat.configuration()[i];
            format!(
                "cell ({x}, {y}): ℓ {ell:+}, Δℓ {:+}, σ {}, {}",
                ell - s.reference()[i],
                signed(lat.stress(i), 4),
                plural(s.slips_per_cell()[i] as u64, "slip")
            )
        }
    }
}

/// The quantities the caption on screen points to.
pub(super) fn watched(app: &App) -> &[Watch] {
    app.caption().map_or(&[], |c| c.watch.as_slice())
}

/// "watch: slips 12 · limit cycle: elastic, period 1, after 3", or None.
pub(super) fn line(app: &App) -> Option<String> {
    let w = watched(app);
    (!w.is_empty()).then(|| {
        let v: Vec<String> = w.iter().map(|&q| value(app, q)).collect();
        format!("watch: {}", v.join(" · "))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_negative_zero() {
        assert_eq!(signed(-0.00001, 4), "+0.0000");
        assert_eq!(signed(-0.0, 4), "+0.0000");
        assert_eq!(signed(-0.0123, 4), "-0.0123");
        assert_eq!(signed(0.5, 2), "+0.50");
    }
}
