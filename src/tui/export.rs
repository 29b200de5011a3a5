//! "Export what you see": the visible panels' data as CSV and a plain-text capture of the screen,
//! in a new numbered folder.

use std::fmt::Write as _;
use std::path::PathBuf;

use super::app::{App, Field, View};
use super::data::{field_data, histogram};
use crate::io::write_atomic;

/// Writes `export-NNN/` under the output folder and returns its path.
pub fn export(app: &App) -> Result<PathBuf, String> {
    let dir = (1..10_000)
        .map(|k| app.out_dir.join(format!("export-{k:03}")))
        .find(|p| !p.exists())
        .ok_or("no free export-NNN folder name")?;
    std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let put = |name: &str, text: &str| {
        write_atomic(&dir.join(name), text.as_bytes()).map_err(|e| e.to_string())
    };

    // The lattice: every field, so the map can be redrawn in any tool.
    let n = app.session.lattice().size();
    let fields: Vec<_> = Field::ALL.iter().map(|f| field_data(app, *f)).collect();
    let mut s = String::from("x,y,branch,delta,stress,x_plus,x_minus,footprint,slips,what_if\n");
    for y in 0..n {
        for x in 0..n {
            let _ = write!(s, "{x},{y}");
            for f in &fields {
                let _ = write!(s, ",{}", f.at(x, y));
            }
            s.push('\n');
        }
    }
    put("lattice.csv", &s)?;

    let mut s = String::from("strain,stress,cycle\n");
    for p in app.session.curve() {
        let _ = writeln!(s, "{},{},{}", p.strain, p.stress, p.cycle);
    }
    put("loop.csv", &s)?;

    match app.view {
        View::Histograms => {
            let lat = app.session.lattice();
            let n2 = lat.cells();
            let top = lat.params().lambda * 3.0;
            let cols: [(&str, Vec<f64>); 4] = [
                ("sigma_plus", (0..n2).map(|i| lat.sigma_plus(i)).collect()),
                ("sigma_minus", (0..n2).map(|i| lat.sigma_minus(i)).collect()),
                ("x_plus", (0..n2).map(|i| lat.x_plus(i)).collect()),
                ("x_minus", (0..n2).map(|i| lat.x_minus(i)).collect()),
            ];
            let mut s = String::from("quantity,bin_lo,bin_hi,density\n");
            for (name, v) in &cols {
                let h = histogram(v, 0.0, top, 24);
                for pair in h.chunks(2) {
                    let _ = writeln!(s, "{name},{},{},{}", pair[0].0, pair[1].0, pair[0].1);
                }
            }
            put("histograms.csv", &s)?;
        }
        View::Distances => {
            let mut s =
                String::from("readout,from_cycle,start,phase,eps_r,d_st,d_m,d_st_preisach\n");
            for (k, r) in app.session.readouts().iter().enumerate() {
                for (p, q) in r.points.iter().zip(&r.preisach) {
                    let _ = writeln!(
                        s,
                        "{},{},{},{},{},{},{},{}",
                        k + 1,
                        r.from_cycle,
                        if r.antipode { "T'" } else { "T" },
                        r.phase,
                        p.0,
                        p.1,
                        p.2,
                        q.1
                    );
                }
            }
            put("distances.csv", &s)?;
        }
        View::Log => {
            let mut s =
                String::from("index,cycle,strain,size,trigger,stress_before,stress_after\n");
            for (k, a) in app.session.avalanches().iter().enumerate() {
                let _ = writeln!(
                    s,
                    "{},{},{},{},{},{},{}",
                    k + 1,
                    a.cycle,
                    a.strain,
                    a.size,
                    a.trigger,
                    a.stress_before,
                    a.stress_after
                );
            }
            put("avalanches.csv", &s)?;
        }
        View::Graph => {
            // The what-if preview: the slips triggering the cursor cell would set off.
            let mut s = String::from("order,x,y,dir,ell_before,ell_after,strain\n");
            if let Ok(p) = super::graph_panel::what_if(app) {
                for (k, e) in p.slips.iter().enumerate() {
                    let _ = writeln!(
                        s,
                        "{},{},{},{},{},{},{}",
                        k + 1,
                        e.cell % n,
                        e.cell / n,
                        e.dir,
                        e.ell_before,
                        e.ell_after,
                        e.strain
                    );
                }
            }
            put("what_if.csv", &s)?;
        }
    }
    put("screen.txt", &app.last_screen)?;
    Ok(dir)
}
