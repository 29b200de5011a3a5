//! The glossary: what every panel shows, in the paper's terms. The help popup lists first the
//! terms of what is on the screen now (the map's field, the loop, the lower panel), then the
//! others, so a teacher can answer "what is d_m?" without leaving the explorer.

use crate::tui::app::{Field, View};

/// Where a term is shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Shown {
    /// On the lattice map with this field.
    Map(Field),
    /// On this lower panel.
    Panel(View),
    /// On the stress–strain loop.
    Loop,
    /// In the status bar and messages.
    Status,
}

/// One term and its definition.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Term {
    /// The term as the screen writes it.
    pub name: &'static str,
    /// Its definition, in the paper's terms (and where the paper has it).
    pub text: &'static str,
    /// Where it is shown.
    pub shown: &'static [Shown],
}

use Shown::{Loop, Map, Panel, Status};

/// Every term, in reading order.
pub(super) const TERMS: &[Term] = &[
    Term {
        name: "ℓ, branch",
        text: "The branch index of a cell: its net number of slips, forward (+) minus backward \
               (−), since the glass was prepared. Each branch has its own thresholds, drawn once \
               and kept: the quenched landscape of the QMEP model.",
        shown: &[Map(Field::Branch)],
    },
    Term {
        name: "Δℓ",
        text: "ℓ minus ℓ of the reference state (T after training, or the state pinned with b). \
               Zero everywhere: the state has come back exactly.",
        shown: &[Map(Field::Delta)],
    },
    Term {
        name: "σ, local stress",
        text: "The shear stress of a cell: the applied strain's elastic stress plus what every \
               cell's plastic strain sends through the Eshelby kernel (four lobes: positive along \
               the shear axes, negative on the diagonals).",
        shown: &[Map(Field::Stress), Map(Field::DeltaStress)],
    },
    Term {
        name: "Δσ",
        text: "σ now minus σ before the last step: the stress the step's slips moved.",
        shown: &[Map(Field::DeltaStress)],
    },
    Term {
        name: "σ⁺, σ⁻, thresholds",
        text: "A cell holds while −σ⁻ ≤ σ ≤ σ⁺: σ⁺ and σ⁻ are the forward and backward \
               thresholds of its branch, Weibull-distributed (shape κ, scale λ). The paper finds \
               σ⁺ below σ⁻ at T after training, a glass softer in the direction of the last \
               shear (its Fig. 4D).",
        shown: &[
            Panel(View::Histograms),
            Map(Field::XPlus),
            Map(Field::XMinus),
        ],
    },
    Term {
        name: "x⁺, x⁻, plastic strengths",
        text: "x⁺ = σ⁺ − σ and x⁻ = σ⁻ + σ: how much more stress a cell takes before it slips \
               forward or backward. After training the x⁻ distribution at T has a gap below \
               x_T = 2ε_T, the dashed marker (paper Fig. 4E).",
        shown: &[
            Map(Field::XPlus),
            Map(Field::XMinus),
            Panel(View::Histograms),
        ],
    },
    Term {
        name: "slip, avalanche",
        text: "A slip: one cell jumps to its next branch (ℓ ± 1), releasing its stress. An \
               avalanche: the slips one unstable cell sets off at a fixed strain; its size is \
               their number.",
        shown: &[
            Map(Field::Footprint),
            Map(Field::Slips),
            Panel(View::Log),
            Status,
        ],
    },
    Term {
        name: "what if",
        text: "The slips per cell if the cursor cell slipped now: a preview on a copy, the state \
               is untouched.",
        shown: &[Map(Field::WhatIf), Panel(View::Graph)],
    },
    Term {
        name: "ε, Σ, the loop",
        text: "ε: the applied shear strain. Σ: the mean of σ over the cells, the macroscopic \
               stress. The loop plots Σ against ε; a loop that encloses an area dissipates \
               (plastic cycle), a straight line is an elastic cycle.",
        shown: &[Loop, Status],
    },
    Term {
        name: "ε_T, a cycle, training",
        text: "Training cycles the strain 0 → ε_T → 0 → −ε_T → 0 until the state at the end of \
               a cycle repeats exactly (a limit cycle) or the budget 𝒩_T runs out.",
        shown: &[Loop, Status],
    },
    Term {
        name: "limit cycle: transient, period",
        text: "Transient: the cycles before the state first repeats. Period: the cycles between \
               repeats; 1 is monoperiodic (elastic if nothing slips on it), more is a \
               subharmonic, multiperiodic response (paper Fig. 2A).",
        shown: &[Status, Panel(View::Sweep)],
    },
    Term {
        name: "T, Y, T′, X",
        text: "The states of a trained cycle: T at ε = 0 after a cycle (the stroboscopic, trained \
               state), Y at +ε_T, T′ at ε = 0 on the way down (T's antipode), X at −ε_T \
               (paper Fig. 5A).",
        shown: &[Loop, Panel(View::Distances), Status],
    },
    Term {
        name: "ε_R, read-out",
        text: "A read-out applies one cycle 0 → ε_R → 0 → −ε_R → 0 (in phase; out of phase \
               starts with −ε_R) and compares the state with its start. r reads out in parallel: \
               every ε_R on a fresh copy of the start state.",
        shown: &[Panel(View::Distances)],
    },
    Term {
        name: "d_st",
        text: "d_st(R, T): the fraction of cells whose branch ℓ differs between the start state \
               (T, T′ …) and the state R after the read-out cycle (paper Eq. 1). Its dip at \
               ε_R = ε_T is the memory of the training amplitude (paper Fig. 2); the sweep \
               plots its depth d_st^min against ε_T (Fig. 2C).",
        shown: &[Panel(View::Distances), Panel(View::Sweep)],
    },
    Term {
        name: "d_m",
        text: "The same distance for the mid-cycle state M, after the first half 0 → ε_R → 0: \
               ≈ 0 up to ε_T when the glass has return-point memory (hollow markers; paper \
               Fig. 5E).",
        shown: &[Panel(View::Distances)],
    },
    Term {
        name: "Preisach overlay",
        text: "The paper's Preisach-like prediction of d_st from the plastic strengths of the \
               start state alone (paper Eqs. 2–4, Fig. 6; o shows or hides it); rms is its \
               distance to the simulated curve.",
        shown: &[Panel(View::Distances)],
    },
    Term {
        name: "U and D edges",
        text: "The transition graph: a node is a stable state with its interval of strains; its \
               U edge is the avalanche at the top of the interval (strain rising), its D edge the \
               one at the bottom (strain falling). Training and read-outs are walks on it.",
        shown: &[Panel(View::Graph)],
    },
    Term {
        name: "ε_hys, ε_irr",
        text: "Over an ensemble: ε_hys, the amplitude where half the glasses no longer reach an \
               elastic limit cycle; ε_irr, where half reach none within 𝒩_T (the paper: 0.025 \
               and 0.069 at 16×16).",
        shown: &[Status, Panel(View::Sweep)],
    },
    Term {
        name: "A, B, lockstep (compare)",
        text: "Compare mode (C) shows two glasses: A, the session, and B, a copy of it made when \
               compare opened, each driven on its own (d swaps which one the keys drive) or both \
               by every step (lockstep, D). They start identical: train them at two ε_T, below \
               and above ε_irr, and their loops and distances part. A save records both.",
        // Listed with the others: the screen of compare mode names A and B itself.
        shown: &[],
    },
];

/// The terms of what is on the screen (map field `field`, lower panel `view`, the loop and the
/// status), then all the others, each once.
pub(super) fn for_screen(field: Field, view: View) -> (Vec<&'static Term>, Vec<&'static Term>) {
    let here = |t: &Term| {
        t.shown.iter().any(|s| match s {
            Map(f) => *f == field,
            Panel(v) => *v == view,
            Loop | Status => true,
        })
    };
    TERMS.iter().partition(|t| here(t))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_field_and_panel_has_its_terms() {
        for f in Field::ALL {
            assert!(
                TERMS.iter().any(|t| t.shown.contains(&Map(f))),
                "{f:?} has no glossary term"
            );
        }
        for v in View::ALL {
            assert!(
                TERMS.iter().any(|t| t.shown.contains(&Panel(v))),
                "{v:?} has no glossary term"
            );
        }
    }

    #[test]
    fn the_papers_terms_are_defined() {
        let all: String = TERMS.iter().map(|t| t.name).collect::<Vec<_>>().join(" | ");
        for name in [
            "d_st",
            "d_m",
            "T, Y, T′, X",
            "x⁺, x⁻",
            "Preisach",
            "U and D",
        ] {
            assert!(all.contains(name), "{name} missing from {all}");
        }
    }

    #[test]
    fn the_screens_terms_come_first_and_nothing_is_lost() {
        let (here, rest) = for_screen(Field::XMinus, View::Distances);
        let names: Vec<&str> = here.iter().map(|t| t.name).collect();
        assert!(names.contains(&"x⁺, x⁻, plastic strengths"), "{names:?}");
        assert!(names.contains(&"d_m"), "{names:?}");
        assert!(!names.contains(&"U and D edges"), "{names:?}");
        assert_eq!(here.len() + rest.len(), TERMS.len());
    }
}
