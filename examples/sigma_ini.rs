//! Mean ℓ = 0 threshold σ_ini of prepared glasses under each preset:
//! `cargo run --release --example sigma_ini [N] [glasses]`.

use qmep::model::{Physics, Preparation, Preset, prepare};

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(16);
    let glasses: u64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(100);
    for preset in Preset::ALL {
        let phys = Physics::new(preset.params(n)).expect("valid parameters");
        for (name, prep) in [("fresh", Preparation::Fresh), ("pa", preset.preparation())] {
            let v: Vec<f64> = (0..glasses)
                .map(|s| prepare(&phys, s, prep).expect("prepared").1.sigma_ini)
                .collect();
            let m = v.iter().sum::<f64>() / v.len() as f64;
            let sd =
                (v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (v.len() - 1) as f64).sqrt();
            println!(
                "{} {name}: σ_ini = {m:.4} ± {:.4} (standard error, {glasses} glasses of {n}×{n})",
                preset.name(),
                sd / (v.len() as f64).sqrt()
            );
        }
    }
}
