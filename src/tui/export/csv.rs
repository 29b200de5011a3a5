//! The CSV tables of an export. Cells are (x, y); grid values (ε_R, bin edges) are printed as the
//! numbers they stand for (0.0125, not 0.012499999999999999), measured values in the shortest
//! form that reads back to the same bits.

use std::fmt::Write as _;

use super::Snapshot;
use crate::ensemble::stats::ReadoutMinimum;
use crate::tui::data::{HIST_BINS, hist_tops, histogram};

/// A grid value: the float rounded to 12 significant decimals, trailing zeros dropped. Grid
/// points are computed (ε_R = max·k/n), so their last bits are noise, not data.
pub(super) fn grid(v: f64) -> String {
    if !v.is_finite() {
        return v.to_string();
    }
    let s = format!("{:.12}", v + 0.0);
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" { "0".into() } else { s }
}

/// A measured value: integers without a fraction, others exact (shortest round trip).
fn value(v: f64) -> String {
    let v = v + 0.0;
    if v.fract() == 0.0 && v.abs() < 1e15 {
        format!("{v:.0}")
    } else {
        format!("{v}")
    }
}

/// Every map field, one row per cell.
pub(super) fn lattice(s: &Snapshot) -> String {
    let mut out = String::from("x,y");
    for (f, _) in &s.fields {
        out.push(',');
        out.push_str(f.column());
    }
    out.push('\n');
    for y in 0..s.n {
        for x in 0..s.n {
            let _ = write!(out, "{x},{y}");
            for (_, d) in &s.fields {
                let _ = write!(out, ",{}", value(d.at(x, y)));
            }
            out.push('\n');
        }
    }
    out
}

/// The stress–strain curve.
pub(super) fn curve(s: &Snapshot) -> String {
    let mut out = String::from("strain,stress,cycle\n");
    for p in &s.curve {
        let _ = writeln!(out, "{},{},{}", value(p.strain), value(p.stress), p.cycle);
    }
    out
}

/// The four histograms of the histogram panel.
pub(super) fn histograms(s: &Snapshot) -> String {
    let (top, xtop) = hist_tops(s.weibull.1, &s.thresholds[2], &s.thresholds[3]);
    let mut out = String::from("quantity,bin_lo,bin_hi,density\n");
    let names = ["sigma_plus", "sigma_minus", "x_plus", "x_minus"];
    for (k, (name, v)) in names.iter().zip(&s.thresholds).enumerate() {
        let hi = if k < 2 { top } else { xtop };
        let h = histogram(v, 0.0, hi, HIST_BINS);
        for pair in h.chunks(2) {
            let _ = writeln!(
                out,
                "{name},{},{},{}",
                grid(pair[0].0),
                grid(pair[1].0),
                value(pair[0].1)
            );
        }
    }
    out
}

/// Every read-out, with the Preisach prediction beside each point.
pub(super) fn distances(s: &Snapshot) -> String {
    let mut out = String::from("readout,from_cycle,start,phase,eps_r,d_st,d_m,d_st_preisach\n");
    for (k, r) in s.readouts.iter().enumerate() {
        for (j, p) in r.points.iter().enumerate() {
            let pred = r.preisach.get(j).map(|q| value(q.1)).unwrap_or_default();
            let _ = writeln!(
                out,
                "{},{},{},{},{},{},{},{}",
                k + 1,
                r.from_cycle,
                if r.antipode { "T'" } else { "T" },
                if r.phase > 0 { "in" } else { "out" },
                grid(p.0),
                value(p.1),
                value(p.2),
                pred
            );
        }
    }
    out
}

/// The ε_T sweep (`E`), one row per training amplitude done: the limit-cycle fractions
/// (Fig. 2B) and the memory minimum d_st^min of the mean parallel and sequential read-outs from
/// T with its ε_R (Fig. 2C; empty where the mean curve has no minimum).
pub(super) fn sweep(s: &Snapshot) -> String {
    let mut out = String::from(
        "eps_t,glasses,elastic,period1,multiperiodic,none,\
         d_st_min_parallel,eps_r_min_parallel,d_st_min_sequential,eps_r_min_sequential\n",
    );
    let Some(r) = &s.sweep else { return out };
    let at = |v: &[f64], i: usize| v.get(i).map(|x| value(*x)).unwrap_or_default();
    let min = |v: &[Option<ReadoutMinimum>], i: usize| match v.get(i).copied().flatten() {
        Some(m) => format!("{},{}", value(m.d), grid(m.eps)),
        None => ",".into(),
    };
    for (i, a) in r.amps.iter().enumerate() {
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{}",
            grid(*a),
            r.glasses,
            at(&r.elastic, i),
            at(&r.period1, i),
            at(&r.multi, i),
            at(&r.none, i),
            min(&r.min_parallel, i),
            min(&r.min_sequential, i)
        );
    }
    out
}

/// ε_hys and ε_irr of the sweep, where the elastic and the limit-cycle fractions fall through
/// one half, with their 95 % bootstrap interval (empty: not found yet).
pub(super) fn sweep_transitions(s: &Snapshot) -> String {
    let mut out = String::from("name,value,lo,hi,resamples,no_crossing\n");
    let Some(r) = &s.sweep else { return out };
    let opt = |v: Option<f64>| v.map(value).unwrap_or_default();
    for (name, c) in [("eps_hys", &r.eps_hys), ("eps_irr", &r.eps_irr)] {
        let _ = writeln!(
            out,
            "{name},{},{},{},{},{}",
            opt(c.value),
            opt(c.lo),
            opt(c.hi),
            c.resamples,
            c.no_crossing
        );
    }
    out
}

/// The avalanche log, trigger cells as (x, y).
pub(super) fn avalanches(s: &Snapshot) -> String {
    let mut out =
        String::from("index,cycle,strain,size,trigger_x,trigger_y,stress_before,stress_after\n");
    for (k, a) in s.avalanches.iter().enumerate() {
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{}",
            k + 1,
            a.cycle,
            value(a.strain),
            a.size,
            a.trigger % s.n,
            a.trigger / s.n,
            value(a.stress_before),
            value(a.stress_after)
        );
    }
    out
}

/// The what-if preview of the cursor cell: the slips its trigger would set off.
pub(super) fn what_if(s: &Snapshot) -> String {
    let mut out = String::from("order,x,y,dir,ell_before,ell_after\n");
    if let Some(p) = &s.what_if {
        for (k, e) in p.slips.iter().enumerate() {
            let _ = writeln!(
                out,
                "{},{},{},{},{},{}",
                k + 1,
                e.cell % s.n,
                e.cell / s.n,
                e.dir,
                e.ell_before,
                e.ell_after
            );
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_values_print_as_the_numbers_they_are() {
        assert_eq!(grid(0.08 * 5.0 / 32.0), "0.0125");
        assert_eq!(grid(0.012499999999999999), "0.0125");
        assert_eq!(grid(0.04), "0.04");
        assert_eq!(grid(0.0), "0");
        assert_eq!(grid(-0.0), "0");
        assert_eq!(grid(2.0), "2");
        assert_eq!(grid(-0.035), "-0.035");
        assert_eq!(value(3.0), "3");
        assert_eq!(value(0.1 + 0.2), "0.30000000000000004");
    }
}
