//! Sample preparation: the ℓ = 0 branch and residual stress of the untrained glass
//! (docs/model.md §5).
//!
//! "fresh": stress free, ℓ = 0 thresholds straight from the Weibull law.
//! "aged" (the paper's poorly aged glass, default 1.2 sweeps): renewal extremal aging at zero
//! strain *before* the stack is frozen. Repeatedly the weakest cell slips in its weak direction,
//! draws fresh thresholds, and the avalanche it causes is relaxed (with renewal, sequential
//! most-unstable-first). The final thresholds become branch ℓ = 0 and the final stresses the
//! frozen residual stress s⁰, optionally shifted to zero mean so Σ = 0 at ε = 0. If that shift
//! leaves a few cells beyond threshold, the glass is relaxed once in its quenched landscape;
//! the report says how many slips that took.
//!
//! Aging steps without slip (a model CHOICE, the third preparation knob): in a fraction `relax`
//! of the aging steps the weakest cell only draws fresh thresholds. It does not slip, makes no
//! plastic strain and sends no stress: a local structural relaxation of the weakest region with
//! no shear strain. The other steps are the extremal slips above. The two kinds of step age the
//! glass differently. A slip leaves the cell with stress correlated to its thresholds, and the
//! stress it sends weakens neighbours; a relaxation only removes the weakest threshold. So the
//! fraction moves the elastic range of the trained glass (ε_hys) at nearly fixed mean threshold
//! (σ_ini), which the number of sweeps alone cannot (docs/calibration.md). Which step is which is
//! decided by a keyed ChaCha coin on its own stream, so for a given seed the coins do not depend
//! on the threshold draws and a larger fraction turns exactly the same steps plus some more into
//! relaxations. A fresh threshold can lie below the cell's current stress. The cell is then
//! unstable and relaxes like any other, with slips.

use std::fmt;
use std::str::FromStr;
use std::sync::Arc;

use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::aligned::Aligned;
use super::dynamics::NoObserver;
use super::error::ModelError;
use super::fixed::{KERNEL_BITS, MAX_EXCURSION};
use super::landscape::Landscape;
use super::lattice::{Lattice, Physics};
use super::pass::scan;
use super::rng::{Domain, Draw, keyed_rng, scaled_threshold_units, threshold_units};
use super::words::{Choice, WordError, Words};

/// How the untrained glass is made.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase", deny_unknown_fields)]
pub enum Preparation {
    /// Stress free, raw Weibull thresholds at ℓ = 0.
    Fresh,
    /// Renewal extremal aging: `sweeps` aging steps per cell (the age knob; 1.2 gives the
    /// poorly aged glass of spec §5), whether the residual stress is shifted to zero mean, and the
    /// fraction of steps that renew the weakest cell's thresholds without a slip.
    Aged {
        /// Aging steps per cell (extremal slips and relaxations together).
        sweeps: f64,
        /// Shift s⁰ to zero mean (default true).
        zero_mean: bool,
        /// Fraction of the aging steps in which the weakest cell draws fresh thresholds without
        /// slipping (0 to 1; absent in files written before it existed, which means 0).
        #[serde(default, skip_serializing_if = "is_zero")]
        relax: f64,
        /// The age A of the threshold law of the glass before it is frozen (docs/model.md §5.7):
        /// its first thresholds and every renewal during the aging are Weibull with scale A·λ
        /// (shape κ), while the landscape's branches ℓ ≠ 0 keep scale λ. 1 (the default, left
        /// out of files) is the landscape's own law.
        #[serde(default = "one", skip_serializing_if = "is_one")]
        law: f64,
        /// The lower cut C of the threshold law before freezing (docs/model.md §5.7), in units of
        /// λ: the first thresholds and the renewals during the aging are drawn from the law
        /// conditioned on σ ≥ C·λ, a law with no weak tail. 0 (the default, left out of files) is
        /// no cut.
        #[serde(default, skip_serializing_if = "is_zero")]
        cut: f64,
        /// Thermal (randomizing) sweeps before the aging (docs/model.md §5.8): round(T·N²)
        /// slips of uniformly random cells in random directions, with renewal, each followed
        /// by its avalanche. 0 (the default, left out of files) is none.
        #[serde(default, skip_serializing_if = "is_zero")]
        thermal: f64,
    },
}

/// Serde helper: a fraction of zero is left out of files, so files of the older two-knob
/// preparation are written as before.
fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// Serde helper: an age of one (the landscape's own law) is left out of files.
fn is_one(v: &f64) -> bool {
    *v == 1.0
}

/// Serde default of `law`.
fn one() -> f64 {
    1.0
}

impl Preparation {
    /// 1.2 aging sweeps, all of them slips: the preparation of the `physical` preset
    /// (docs/model.md §13), σ_ini ≈ 0.111.
    pub const POORLY_AGED: Preparation = Preparation::Aged {
        sweeps: 1.2,
        zero_mean: true,
        relax: 0.0,
        law: 1.0,
        cut: 0.0,
        thermal: 0.0,
    };

    /// 1.5 aging sweeps, half of them without slip: the preparation of the `paper` preset
    /// (docs/model.md §13), the default.
    pub const PAPER: Preparation = Preparation::Aged {
        sweeps: 1.5,
        zero_mean: true,
        relax: 0.5,
        law: 1.0,
        cut: 0.0,
        thermal: 0.0,
    };

    /// Renewal extremal aging with `sweeps` steps per cell, a fraction `relax` of them without
    /// slip, and the zero-mean shift.
    pub fn aged(sweeps: f64, relax: f64) -> Preparation {
        Preparation::Aged {
            sweeps,
            zero_mean: true,
            relax,
            law: 1.0,
            cut: 0.0,
            thermal: 0.0,
        }
    }

    /// An aged threshold law of age `law` (docs/model.md §5.7) relaxed by `sweeps` aging sweeps
    /// with renewal from the same law, and the zero-mean shift.
    pub fn aged_law(law: f64, sweeps: f64) -> Preparation {
        Preparation::Aged {
            sweeps,
            zero_mean: true,
            relax: 0.0,
            law,
            cut: 0.0,
            thermal: 0.0,
        }
    }

    /// The landscape's threshold law cut below `cut`·λ (docs/model.md §5.7), relaxed by
    /// `sweeps` aging sweeps with renewal from the same law, and the zero-mean shift.
    pub fn cut_law(cut: f64, sweeps: f64) -> Preparation {
        Preparation::Aged {
            sweeps,
            zero_mean: true,
            relax: 0.0,
            law: 1.0,
            cut,
            thermal: 0.0,
        }
    }

    /// The same preparation after `thermal` randomizing sweeps (docs/model.md §5.8).
    pub fn with_thermal(self, thermal: f64) -> Preparation {
        match self {
            Preparation::Aged {
                sweeps,
                zero_mean,
                relax,
                law,
                cut,
                ..
            } => Preparation::Aged {
                sweeps,
                zero_mean,
                relax,
                law,
                cut,
                thermal,
            },
            // A fresh glass has no aging to precede: thermal sweeps then zero aging.
            Preparation::Fresh => Preparation::Aged {
                sweeps: 0.0,
                zero_mean: true,
                relax: 0.0,
                law: 1.0,
                cut: 0.0,
                thermal,
            },
        }
    }

    /// Its [`FromStr`] as an option: "fresh", "aged:SWEEPS", "aged:SWEEPS:RELAX", "law:AGE",
    /// "law:AGE:SWEEPS", "law:AGE:SWEEPS:RELAX", or "cut:CUT" with the same optional fields,
    /// each optionally after "thermal:T:". (`pa`
    /// is not a preparation but the preset's: [`super::preset::PrepChoice`].) Range checks are
    /// [`Preparation::validate`]'s.
    pub fn parse(s: &str) -> Option<Preparation> {
        s.parse().ok()
    }

    /// The forms of a preparation, for messages: what `FromStr` reads, with `pa` first when
    /// the preset's glass may be named.
    pub fn forms(with_pa: bool) -> String {
        format!(
            "fresh, {}aged:SWEEPS[:RELAX], law:AGE[:SWEEPS[:RELAX]] or cut:CUT[:SWEEPS[:RELAX]], \
             optionally after thermal:T: (SWEEPS a number ≥ 0, RELAX the fraction of aging steps \
             without slip, AGE the scale of the aged threshold law and CUT its lower cut, in \
             units of λ, T thermal sweeps before the aging)",
            if with_pa { "pa, " } else { "" }
        )
    }

    /// The short form `FromStr` reads back, when there is one (a glass aged without the
    /// zero-mean shift has none, nor one whose law is both rescaled and cut).
    pub fn label(&self) -> Option<String> {
        match *self {
            Preparation::Fresh => Some("fresh".into()),
            Preparation::Aged {
                zero_mean: false, ..
            } => None,
            Preparation::Aged { law, cut, .. } if law != 1.0 && cut != 0.0 => None,
            Preparation::Aged {
                sweeps,
                relax,
                law,
                cut,
                thermal,
                ..
            } => {
                let hot = if thermal > 0.0 {
                    format!("thermal:{thermal}:")
                } else {
                    String::new()
                };
                let core = match (law == 1.0, cut == 0.0, relax == 0.0) {
                    (true, true, true) => format!("aged:{sweeps}"),
                    (true, true, false) => format!("aged:{sweeps}:{relax}"),
                    (false, _, true) => format!("law:{law}:{sweeps}"),
                    (false, _, false) => format!("law:{law}:{sweeps}:{relax}"),
                    (true, false, true) => format!("cut:{cut}:{sweeps}"),
                    (true, false, false) => format!("cut:{cut}:{sweeps}:{relax}"),
                };
                Some(hot + &core)
            }
        }
    }

    /// Checks the knobs.
    pub fn validate(&self) -> Result<(), ModelError> {
        if let Preparation::Aged {
            sweeps,
            relax,
            law,
            cut,
            thermal,
            ..
        } = *self
        {
            if !(cut.is_finite() && (0.0..=5.0).contains(&cut)) {
                return Err(ModelError::InvalidParameter {
                    field: "preparation.cut",
                    value: cut.to_string(),
                    expected: "a lower cut of the threshold law from 0 to 5 (in units of λ)",
                });
            }
            if !(law.is_finite() && (0.1..=10.0).contains(&law)) {
                return Err(ModelError::InvalidParameter {
                    field: "preparation.law",
                    value: law.to_string(),
                    expected: "an age of the threshold law from 0.1 to 10 (1: the landscape's law)",
                });
            }
            if !(thermal.is_finite() && (0.0..=1000.0).contains(&thermal)) {
                return Err(ModelError::InvalidParameter {
                    field: "preparation.thermal",
                    value: thermal.to_string(),
                    expected: "a number of thermal sweeps from 0 to 1000",
                });
            }
            if !(sweeps.is_finite() && (0.0..=1000.0).contains(&sweeps)) {
                return Err(ModelError::InvalidParameter {
                    field: "preparation.sweeps",
                    value: sweeps.to_string(),
                    expected: "a number of sweeps from 0 to 1000",
                });
            }
            if !(relax.is_finite() && (0.0..=1.0).contains(&relax)) {
                return Err(ModelError::InvalidParameter {
                    field: "preparation.relax",
                    value: relax.to_string(),
                    expected: "a fraction of aging steps without slip, from 0 to 1",
                });
            }
        }
        Ok(())
    }
}

/// The default preset's preparation (docs/model.md §13).
impl Default for Preparation {
    fn default() -> Self {
        Preparation::PAPER
    }
}

/// Its short form; a glass that has none (aged without the zero-mean shift, or with a law both
/// rescaled and cut) is written with every knob.
impl fmt::Display for Preparation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.label(), *self) {
            (Some(l), _) => f.write_str(&l),
            (
                None,
                Preparation::Aged {
                    sweeps,
                    zero_mean,
                    relax,
                    law,
                    cut,
                    thermal,
                },
            ) => write!(
                f,
                "aged (sweeps {sweeps}, relax {relax}, law {law}, cut {cut}, thermal {thermal}, \
                 zero-mean shift {})",
                if zero_mean { "on" } else { "off" }
            ),
            (None, Preparation::Fresh) => f.write_str("fresh"),
        }
    }
}

/// A field of a preparation's form that is not a number.
fn not_a_number(given: &str, what: &str, field: &str, range: &str) -> WordError {
    WordError {
        given: given.to_string(),
        problem: format!("{what} `{field}` must be a number {range}"),
        words: &[],
    }
}

/// The words a preparation starts with, to suggest the nearest one.
const WORDS: &[&str] = &["fresh", "aged", "law", "cut", "thermal"];

impl FromStr for Preparation {
    type Err = WordError;
    fn from_str(s: &str) -> Result<Preparation, WordError> {
        let t = s.trim();
        let number = |field: &str, what: &str, range: &str| -> Result<f64, WordError> {
            field
                .parse()
                .map_err(|_| not_a_number(t, what, field, range))
        };
        if let Some(rest) = t.strip_prefix("thermal:") {
            let (sweeps, inner) = rest.split_once(':').unwrap_or((rest, ""));
            let sweeps = number(sweeps, "the number of thermal sweeps", "from 0 to 1000")?;
            return inner.parse::<Preparation>().map(|p| p.with_thermal(sweeps));
        }
        if t == "fresh" {
            return Ok(Preparation::Fresh);
        }
        if let Some(rest) = t.strip_prefix("aged:") {
            let f: Vec<&str> = rest.split(':').collect();
            if f.len() > 2 {
                return Err(WordError {
                    given: t.to_string(),
                    problem: "expected aged:SWEEPS or aged:SWEEPS:RELAX (e.g. aged:1.5:0.5)".into(),
                    words: &[],
                });
            }
            let sweeps = number(f[0], "the number of sweeps", "from 0 to 1000")?;
            let relax = match f.get(1) {
                Some(r) => number(r, "the fraction of aging steps without slip", "from 0 to 1")?,
                None => 0.0,
            };
            return Ok(Preparation::aged(sweeps, relax));
        }
        // law:AGE and cut:CUT share their optional fields.
        for (word, is_cut) in [("law", false), ("cut", true)] {
            let Some(rest) = t.strip_prefix(word).and_then(|r| r.strip_prefix(':')) else {
                continue;
            };
            let f: Vec<&str> = rest.split(':').collect();
            let (knob, what, range) = if is_cut {
                ("CUT", "the lower cut of the threshold law", "from 0 to 5")
            } else {
                ("AGE", "the age of the threshold law", "from 0.1 to 10")
            };
            if f.len() > 3 {
                return Err(WordError {
                    given: t.to_string(),
                    problem: format!(
                        "expected {word}:{knob}, {word}:{knob}:SWEEPS or {word}:{knob}:SWEEPS:RELAX \
                         (e.g. {word}:{}:1.5)",
                        if is_cut { "0.6" } else { "1.2" }
                    ),
                    words: &[],
                });
            }
            let value = number(f[0], what, range)?;
            let sweeps = match f.get(1) {
                Some(v) => number(v, "the number of sweeps", "from 0 to 1000")?,
                None => 0.0,
            };
            let relax = match f.get(2) {
                Some(r) => number(r, "the fraction of aging steps without slip", "from 0 to 1")?,
                None => 0.0,
            };
            let (law, cut) = if is_cut { (1.0, value) } else { (value, 0.0) };
            return Ok(Preparation::Aged {
                sweeps,
                zero_mean: true,
                relax,
                law,
                cut,
                thermal: 0.0,
            });
        }
        Err(WordError::unknown(t, &Preparation::forms(false), WORDS))
    }
}

impl Words for Preparation {
    const CHOICES: &'static [Choice] = &[
        Choice {
            word: "fresh",
            means: "stress free, the raw Weibull thresholds",
        },
        Choice {
            word: "aged:SWEEPS[:RELAX]",
            means: "SWEEPS aging sweeps, a fraction RELAX of the steps without slip",
        },
        Choice {
            word: "law:AGE[:SWEEPS[:RELAX]]",
            means: "thresholds of an aged law (Weibull scale AGE·λ), then aging",
        },
        Choice {
            word: "cut:CUT[:SWEEPS[:RELAX]]",
            means: "thresholds of the law cut below CUT·λ (no weak tail), then aging",
        },
        Choice {
            word: "thermal:T:PREP",
            means: "T randomizing sweeps before the preparation PREP",
        },
    ];
}

/// What preparation produced, for reports.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PrepReport {
    /// Mean ℓ = 0 threshold (σ⁺ + σ⁻)/2 over cells: the paper's σ_ini.
    pub sigma_ini: f64,
    /// Standard deviation of the residual stress s⁰.
    pub residual_std: f64,
    /// Slips during aging (forced and avalanches).
    pub aging_slips: u64,
    /// Slips needed to settle the frozen glass after the zero-mean shift.
    pub settle_slips: u64,
}

/// Builds a prepared lattice: landscape, residual stress, ℓ = 0, ε = 0, stable.
pub fn prepare(
    phys: &Arc<Physics>,
    seed: u64,
    prep: Preparation,
) -> Result<(Lattice, PrepReport), ModelError> {
    prep.validate()?;
    let p = *phys.params();
    let n2 = p.cells();
    let mut land = Landscape::new(
        seed,
        n2,
        p.kappa,
        p.eta,
        p.effective_branch_cap(),
        phys.isa(),
    );
    let mut report = PrepReport::default();
    let s0 = match prep {
        Preparation::Fresh => vec![0i64; n2],
        Preparation::Aged {
            sweeps,
            zero_mean,
            relax,
            law,
            cut,
            thermal,
        } => {
            let Aged {
                thresholds: thr,
                stress: mut s,
                slips,
            } = age(phys, seed, sweeps, relax, (law, cut), thermal)?;
            report.aging_slips = slips;
            if zero_mean {
                let mean = (s.iter().map(|&v| v as i128).sum::<i128>() / n2 as i128) as i64;
                for v in &mut s {
                    *v -= mean;
                }
            }
            land.set_aged_ground(thr);
            s
        }
    };
    let mut lat = Lattice::from_parts(phys.clone(), land, Arc::new(s0))?;
    let before = lat.slips();
    lat.relax(&mut NoObserver)?;
    report.settle_slips = lat.slips() - before;
    lat.slips = 0;
    lat.forward_slips = 0;
    let sc = p.scale();
    let mut sum = 0.0;
    for i in 0..n2 {
        let b = lat.landscape_mut().get(i, 0)?;
        sum += 0.5 * (sc.stress_of(b.sp) + sc.stress_of(b.sm));
    }
    report.sigma_ini = sum / n2 as f64;
    let r = lat.residual_stress();
    let m = r.iter().sum::<f64>() / n2 as f64;
    report.residual_std = (r.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / n2 as f64).sqrt();
    Ok((lat, report))
}

/// What aging leaves behind: the final (σ⁺, σ⁻) per cell, the stress field, the slip count.
struct Aged {
    thresholds: Vec<(i64, i64)>,
    stress: Vec<i64>,
    slips: u64,
}

/// The cell with the smallest plastic strength at ε = 0 and its weak direction (forward when
/// x⁺ ≤ x⁻; lowest index among ties).
fn weakest(min: &super::pass::Minima) -> (usize, i8) {
    if min.a < min.b || (min.a == min.b && min.a_idx <= min.b_idx) {
        (min.a_idx, 1)
    } else {
        (min.b_idx, -1)
    }
}

/// Renewal extremal aging, a fraction `relax` of the steps without slip, with thresholds of
/// scale `law`·λ cut below `cut`·λ, after `thermal` randomizing sweeps.
fn age(
    phys: &Arc<Physics>,
    seed: u64,
    sweeps: f64,
    relax: f64,
    (law, cut): (f64, f64),
    thermal: f64,
) -> Result<Aged, ModelError> {
    let p = *phys.params();
    let n2 = p.cells();
    let mut rng = keyed_rng(seed, Domain::Preparation);
    // The coins that pick the steps without slip come from stream 1 of the same key, so they
    // neither shift the threshold draws of stream 0 nor depend on them.
    let mut coins = keyed_rng(seed, Domain::Preparation);
    coins.set_stream(1);
    // The thermal sweeps' picks (cell and direction) come from stream 2.
    let mut picks = keyed_rng(seed, Domain::Preparation);
    picks.set_stream(2);
    // At law = 1 and no cut the draw is the landscape's law bit for bit (no arithmetic added).
    let draw = |rng: &mut ChaCha8Rng| {
        if law == 1.0 && cut == 0.0 {
            threshold_units(rng.open01(), p.kappa)
        } else {
            scaled_threshold_units(rng.open01(), p.kappa, law, cut)
        }
    };
    let mut thr: Vec<(i64, i64)> = (0..n2).map(|_| (draw(&mut rng), draw(&mut rng))).collect();
    // At ε = 0 and s = 0: a = σ⁺, and w = σ⁺ + σ⁻ (b = w − a = σ⁻), as the engine's 32-bit
    // lanes with base 0 (thresholds are clamped at 2²⁷, see `fixed`).
    // On cache lines, as the lattice's (see `aligned`).
    let a: Vec<i32> = thr.iter().map(|t| t.0 as i32).collect();
    let w: Vec<i32> = thr.iter().map(|t| (t.0 + t.1) as i32).collect();
    let (mut a, mut w) = (Aligned::from_slice(&a), Aligned::from_slice(&w));
    let mut min = scan(&a, &w);
    let steps = (sweeps * n2 as f64).round() as u64;
    let cap = p.effective_avalanche_cap();
    let mut slips = 0u64;
    let layout = phys.layout();
    let isa = phys.isa();
    let renew_slip = |j: usize,
                      dir: i8,
                      rng: &mut ChaCha8Rng,
                      a: &mut Aligned<i32>,
                      w: &mut Aligned<i32>,
                      thr: &mut Vec<(i64, i64)>| {
        let (sp, sm) = (draw(rng), draw(rng));
        let (old_sp, old_sm) = thr[j];
        // Δε ~ U[0, η(σ^d_old + σ^{−d}_new)/2].
        let pair = if dir > 0 { old_sp + sm } else { old_sm + sp };
        let u = rng.open01();
        let de = (u * 0.5 * p.eta * pair as f64 * (-(KERNEL_BITS as f64)).exp2()).round() as i64;
        let d = if dir > 0 { de } else { -de };
        a[j] += (sp - old_sp) as i32;
        w[j] = (sp + sm) as i32;
        thr[j] = (sp, sm);
        let min = if d.abs() <= layout.limit() {
            layout.apply(isa, a, w, j, d as f32)
        } else {
            // Several pieces: in 64 bits, then back to the lanes if they fit.
            let mut wide: Vec<i64> = a.iter().map(|&v| v as i64).collect();
            layout.apply_i64(&mut wide, j, d);
            if wide.iter().any(|v| v.unsigned_abs() > 1 << 30) {
                return Err(ModelError::StressOutOfRange { cell: j });
            }
            for (x, v) in a.iter_mut().zip(wide) {
                *x = v as i32;
            }
            scan(a, w)
        };
        // The range rules of `fixed`: a runaway excursion stops the aging.
        if min.a < -MAX_EXCURSION || min.b < -MAX_EXCURSION {
            return Err(ModelError::StressOutOfRange { cell: j });
        }
        Ok(min)
    };
    // Thermal (randomizing) sweeps: a random cell slips in a random direction, with renewal,
    // whatever its stress, and the avalanche it causes is relaxed, as in the aging below.
    let hot = (thermal * n2 as f64).round() as u64;
    for _ in 0..hot {
        let word = picks.word();
        let j = ((word >> 1) % n2 as u64) as usize;
        let dir = if word & 1 == 0 { 1 } else { -1 };
        min = renew_slip(j, dir, &mut rng, &mut a, &mut w, &mut thr)?;
        slips += 1;
        let mut aval = 0u64;
        while min.a < 0 || min.b < 0 {
            let (j, dir) = weakest(&min);
            min = renew_slip(j, dir, &mut rng, &mut a, &mut w, &mut thr)?;
            slips += 1;
            aval += 1;
            if aval > cap {
                return Err(ModelError::AvalancheCap {
                    strain: 0.0,
                    slips: aval,
                    cells: vec![j],
                });
            }
        }
    }
    for _ in 0..steps {
        let (j, dir) = weakest(&min);
        // No coin is drawn at relax = 0, which keeps the older preparation's numbers.
        if relax > 0.0 && coins.open01() < relax {
            // The weakest cell relaxes in place: fresh thresholds, no slip, no stress sent. Its
            // stress s_j = σ⁺_old − a_j is kept: a_j = σ⁺_new − s_j and w_j = σ⁺_new + σ⁻_new.
            let (sp, sm) = (draw(&mut rng), draw(&mut rng));
            a[j] += (sp - thr[j].0) as i32;
            w[j] = (sp + sm) as i32;
            thr[j] = (sp, sm);
            min = scan(&a, &w);
        } else {
            // The weakest cell overall slips in its weak direction.
            min = renew_slip(j, dir, &mut rng, &mut a, &mut w, &mut thr)?;
            slips += 1;
        }
        let mut aval = 0u64;
        while min.a < 0 || min.b < 0 {
            let (j, dir) = weakest(&min);
            min = renew_slip(j, dir, &mut rng, &mut a, &mut w, &mut thr)?;
            slips += 1;
            aval += 1;
            if aval > cap {
                return Err(ModelError::AvalancheCap {
                    strain: 0.0,
                    slips: aval,
                    cells: vec![j],
                });
            }
        }
    }
    let stress: Vec<i64> = (0..n2).map(|i| thr[i].0 - a[i] as i64).collect();
    Ok(Aged {
        thresholds: thr,
        stress,
        slips,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{ModelParams, build};

    fn glass(prep: Preparation, seed: u64) -> (Lattice, PrepReport) {
        build(ModelParams::with_size(8), seed, prep).unwrap()
    }

    #[test]
    fn parse_and_label_round_trip() {
        for s in [
            "fresh",
            "aged:1.5",
            "aged:1.5:0.5",
            "aged:2:1",
            "law:1.25:0.5",
            "law:1.25:0.5:0.25",
            "cut:0.65:0.25",
            "cut:0.6:0.5:0.5",
            "thermal:0.5:aged:1.5",
            "thermal:2:law:1.2:0",
        ] {
            let p = Preparation::parse(s).unwrap();
            assert_eq!(p.label().unwrap(), s);
            assert_eq!(Preparation::parse(&p.label().unwrap()), Some(p), "{s}");
        }
        assert_eq!(
            Preparation::parse("aged:1.5:0.5"),
            Some(Preparation::Aged {
                sweeps: 1.5,
                zero_mean: true,
                relax: 0.5,
                law: 1.0,
                cut: 0.0,
                thermal: 0.0,
            })
        );
        assert_eq!(
            Preparation::parse("law:1.3"),
            Some(Preparation::aged_law(1.3, 0.0))
        );
        assert_eq!(
            Preparation::parse("thermal:1:fresh"),
            Some(Preparation::aged(0.0, 0.0).with_thermal(1.0))
        );
        assert_eq!(
            Preparation::parse("aged:1.2"),
            Some(Preparation::POORLY_AGED)
        );
        assert_eq!(
            Preparation::parse("pa"),
            None,
            "pa is the preset's glass: PrepChoice"
        );
        for bad in [
            "aged:",
            "aged:1.5:",
            "aged:x",
            "aged:1.5:y",
            "aged:1:2:3",
            "law:",
            "law:x",
            "law:1:2:3:4",
            "thermal:1",
            "thermal:x:aged:1",
        ] {
            assert_eq!(Preparation::parse(bad), None, "{bad}");
        }
    }

    #[test]
    fn relax_outside_zero_one_is_refused() {
        for f in [-0.1, 1.5, f64::NAN, f64::INFINITY] {
            let e = Preparation::aged(1.5, f).validate().unwrap_err();
            assert!(e.to_string().contains("preparation.relax"), "{e}");
        }
        Preparation::aged(1.5, 0.0).validate().unwrap();
        Preparation::aged(1.5, 1.0).validate().unwrap();
    }

    #[test]
    fn files_without_relax_still_load_and_are_written_as_before() {
        let old = "aged(sweeps: 1.2, zero_mean: true)";
        let p: Preparation = ron::from_str(old).unwrap();
        assert_eq!(p, Preparation::POORLY_AGED);
        assert_eq!(
            ron::to_string(&p).unwrap(),
            "aged(sweeps:1.2,zero_mean:true)"
        );
        let new: Preparation =
            ron::from_str("aged(sweeps: 1.5, zero_mean: true, relax: 0.5)").unwrap();
        assert_eq!(new, Preparation::aged(1.5, 0.5));
        let back: Preparation = ron::from_str(&ron::to_string(&new).unwrap()).unwrap();
        assert_eq!(back, new);
        assert!(
            ron::from_str::<Preparation>("aged(sweeps: 1.5, zero_mean: true, relx: 0.5)").is_err()
        );
    }

    #[test]
    fn zero_fraction_is_the_two_knob_preparation() {
        let (a, ra) = glass(Preparation::aged(1.2, 0.0), 4);
        let (b, rb) = glass(Preparation::POORLY_AGED, 4);
        assert_eq!(ra, rb);
        assert_eq!(a.residual_stress(), b.residual_stress());
    }

    #[test]
    fn steps_without_slip_are_deterministic_and_change_the_glass() {
        let (a, ra) = glass(Preparation::aged(1.5, 0.5), 9);
        let (b, rb) = glass(Preparation::aged(1.5, 0.5), 9);
        assert_eq!(ra, rb);
        assert_eq!(a.residual_stress(), b.residual_stress());
        let (_, r0) = glass(Preparation::aged(1.5, 0.0), 9);
        // Half the steps make no slip, so there are fewer slips (avalanches included).
        assert!(ra.aging_slips < r0.aging_slips, "{ra:?} vs {r0:?}");
        assert_ne!(ra.sigma_ini, r0.sigma_ini);
    }

    #[test]
    fn the_aged_law_scales_the_first_thresholds() {
        // With no aging sweep, the glass holds its first draws: the same uniforms at every age,
        // so the age multiplies every threshold (up to one engine unit of rounding).
        let (_, one) = glass(Preparation::aged_law(1.0, 0.0), 3);
        let (_, two) = glass(Preparation::aged_law(2.0, 0.0), 3);
        assert_eq!((one.aging_slips, two.aging_slips), (0, 0));
        assert!(
            (two.sigma_ini - 2.0 * one.sigma_ini).abs() < 1e-6,
            "{one:?} {two:?}"
        );
        // Relaxation sweeps build a residual stress and keep the glass stable.
        let (lat, r) = glass(Preparation::aged_law(1.264, 0.5), 3);
        assert!(r.aging_slips > 0 && r.residual_std > 0.0, "{r:?}");
        assert!(lat.is_stable());
        // Files: the age is written only when it is not 1, and read back.
        let p = Preparation::aged_law(1.264, 0.5);
        let text = ron::to_string(&p).unwrap();
        assert!(text.contains("law:1.264"), "{text}");
        assert_eq!(ron::from_str::<Preparation>(&text).unwrap(), p);
        for bad in [0.0, 0.05, 11.0, f64::NAN] {
            let e = Preparation::aged_law(bad, 0.5).validate().unwrap_err();
            assert!(e.to_string().contains("preparation.law"), "{e}");
        }
    }

    #[test]
    fn the_cut_law_has_no_weak_tail() {
        // No aging sweep: every ℓ = 0 threshold is a first draw, at or above the cut.
        let (mut lat, r) = glass(Preparation::cut_law(0.65, 0.0), 7);
        assert_eq!(r.aging_slips, 0);
        let sc = lat.params().scale();
        let cells = lat.cells();
        let mut lowest = f64::INFINITY;
        for i in 0..cells {
            let b = lat.landscape_mut().get(i, 0).unwrap();
            lowest = lowest.min(sc.stress_of(b.sp)).min(sc.stress_of(b.sm));
        }
        assert!(lowest >= 0.065 - 1e-9, "lowest threshold {lowest}");
        // The cut raises the mean over the uncut law of the same draws.
        let (_, uncut) = glass(Preparation::aged_law(1.0, 0.0), 7);
        assert!(r.sigma_ini > uncut.sigma_ini, "{r:?} vs {uncut:?}");
        assert_eq!(
            Preparation::parse("cut:0.65:0.25"),
            Some(Preparation::cut_law(0.65, 0.25))
        );
        let text = ron::to_string(&Preparation::cut_law(0.65, 0.25)).unwrap();
        assert!(text.contains("cut:0.65"), "{text}");
        for bad in [-0.1, 6.0, f64::NAN] {
            let e = Preparation::cut_law(bad, 0.5).validate().unwrap_err();
            assert!(e.to_string().contains("preparation.cut"), "{e}");
        }
    }

    #[test]
    fn thermal_sweeps_are_deterministic_and_change_the_glass() {
        let hot = Preparation::aged(1.5, 0.0).with_thermal(0.5);
        let (a, ra) = glass(hot, 6);
        let (b, rb) = glass(hot, 6);
        assert_eq!(ra, rb);
        assert_eq!(a.residual_stress(), b.residual_stress());
        let (_, cold) = glass(Preparation::aged(1.5, 0.0), 6);
        assert!(ra.aging_slips > cold.aging_slips, "{ra:?} vs {cold:?}");
        assert_ne!(ra.sigma_ini, cold.sigma_ini);
        let text = ron::to_string(&hot).unwrap();
        assert!(text.contains("thermal:0.5"), "{text}");
        assert_eq!(ron::from_str::<Preparation>(&text).unwrap(), hot);
        let e = Preparation::aged(1.5, 0.0)
            .with_thermal(-1.0)
            .validate()
            .unwrap_err();
        assert!(e.to_string().contains("preparation.thermal"), "{e}");
    }

    #[test]
    fn all_steps_without_slip_leave_no_stress() {
        // Thresholds are positive, so at zero stress no relaxation can make a cell unstable: no
        // slip at all, a stress-free glass whose thresholds are raised by extremal renewal.
        let (lat, r) = glass(Preparation::aged(3.0, 1.0), 5);
        assert_eq!(r.aging_slips, 0);
        assert_eq!(r.residual_std, 0.0);
        assert!(lat.residual_stress().iter().all(|&s| s == 0.0));
        let (_, fresh) = glass(Preparation::Fresh, 5);
        assert!(r.sigma_ini > fresh.sigma_ini, "{r:?} vs {fresh:?}");
    }
}
