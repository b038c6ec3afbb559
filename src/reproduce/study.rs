//! The table "the study and this reproduction": every number the study prints beside ours, the
//! difference, and a verdict computed from the two.
//!
//! A printed number `p` with `d` decimals agrees with ours `x` when `x` rounded to `d` decimals
//! is `p` (for a range of ours, both ends must round to `p`). Otherwise the difference is
//! "rounding" when `x` truncated to `d` decimals is `p` (the study cut the digits instead of
//! rounding them), and otherwise the row's own reason applies: the erratum in the model, a
//! different definition, or the study's claim not holding. A printed claim is judged by the
//! outcome of the computation that tests it.

use super::context::{Context, ReproduceError};
use serde_json::json;
use std::fmt::Write;

/// Why a number of ours can differ from the printed one beyond rounding.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reason {
    /// The printed equations contain typos (docs/model.md), which may have reached the study's
    /// numbers.
    Erratum,
    /// The study's quantity is not defined the way ours is (or the source does not say how).
    Definition,
    /// The study's claim does not hold for the consistent model.
    ClaimFails,
}

impl Reason {
    fn text(self) -> &'static str {
        match self {
            Reason::Erratum => "the erratum in the model",
            Reason::Definition => "a different definition",
            Reason::ClaimFails => "the claim does not hold",
        }
    }
}

/// What this reproduction has for a printed item.
#[derive(Clone, Debug, PartialEq)]
pub enum Ours {
    Number(f64),
    /// The values a quantity takes over a cycle, `(min, max)`.
    Range(f64, f64),
    /// No counterpart exists in the consistent model; why.
    Absent(String),
    /// A printed claim tested by a computation: whether it held, and what was found.
    Claim {
        holds: bool,
        finding: String,
    },
}

/// One printed item of the study and ours beside it.
#[derive(Clone, Debug, PartialEq)]
pub struct Printed {
    /// What the number is, and where in this report ours comes from.
    pub quantity: String,
    /// As printed (a decimal number, or the claim's words).
    pub printed: String,
    pub ours: Ours,
    /// The reason that applies should ours differ beyond rounding; with it, what we know of the
    /// cause (the source may not say).
    pub reason: Reason,
    pub note: String,
}

/// Decimals of a printed decimal number.
fn decimals(printed: &str) -> usize {
    printed.split_once('.').map_or(0, |(_, f)| f.len())
}

fn rounds_to(x: f64, printed: &str) -> bool {
    format!("{x:.*}", decimals(printed)) == printed
}

fn truncates_to(x: f64, printed: &str) -> bool {
    let scale = 10f64.powi(decimals(printed) as i32);
    rounds_to((x * scale).trunc() / scale, printed)
}

impl Printed {
    /// The verdict, computed from the printed text and ours.
    pub fn verdict(&self) -> String {
        let differs = |why: &str| format!("differs: {why}");
        match &self.ours {
            Ours::Claim { holds: true, .. } => "holds".into(),
            Ours::Claim { holds: false, .. } => differs(Reason::ClaimFails.text()),
            Ours::Absent(_) => differs(self.reason.text()),
            Ours::Number(x) if rounds_to(*x, &self.printed) => "agrees to the printed digits".into(),
            Ours::Range(lo, hi) if rounds_to(*lo, &self.printed) && rounds_to(*hi, &self.printed) => {
                "agrees to the printed digits".into()
            }
            Ours::Number(x) if truncates_to(*x, &self.printed) => {
                differs("rounding (the printed value is ours truncated, not rounded)")
            }
            _ => differs(self.reason.text()),
        }
    }

    /// Ours minus printed (the range's ends), when both are numbers.
    fn difference(&self) -> Option<Vec<f64>> {
        let p: f64 = self.printed.parse().ok()?;
        match self.ours {
            Ours::Number(x) => Some(vec![x - p]),
            Ours::Range(lo, hi) => Some(vec![lo - p, hi - p]),
            _ => None,
        }
    }

    fn ours_text(&self) -> String {
        match &self.ours {
            Ours::Number(x) => format!("{x:.6}"),
            Ours::Range(lo, hi) => format!("[{lo:.3}, {hi:.3}]"),
            Ours::Absent(why) => format!("none: {why}"),
            Ours::Claim { finding, .. } => finding.clone(),
        }
    }

    fn json(&self) -> serde_json::Value {
        let ours = match &self.ours {
            Ours::Number(x) => json!(x),
            Ours::Range(lo, hi) => json!([lo, hi]),
            Ours::Absent(why) => json!(why),
            Ours::Claim { holds, finding } => json!({"holds": holds, "finding": finding}),
        };
        json!({
            "quantity": self.quantity,
            "printed": self.printed,
            "ours": ours,
            "difference": self.difference(),
            "verdict": self.verdict(),
            "note": self.note,
        })
    }
}

/// The study's figures, and what the sources at hand (docs/model.md and the issues that asked for
/// this table and for the Python example of Fig. 7) say each shows; `None` where they do not say.
const FIGURES: [(&str, Option<&str>); 8] = [
    ("Fig. 2", None),
    ("Fig. 3", None),
    ("Fig. 4", None),
    (
        "Fig. 5(a)",
        Some("limit cycles in (u, w1, δ) for A = 0.8 ... 1.4 with the dashed locus of the conservative fixed points"),
    ),
    (
        "Fig. 6(a)",
        Some("limit cycles in (u, w1, δ) for A = 0.8 ... 1.4 with the dashed locus of the conservative fixed points"),
    ),
    ("Fig. 6(c)", Some("the joint oscillation about the buckled shape")),
    (
        "Fig. 7(a)",
        Some("the moduli of the Floquet multipliers of the turning gait along the Ω branch at A = 1"),
    ),
    (
        "Fig. 8",
        Some(
            "a trajectory at A = 1, Ω = 25 started near the buckled fixed points, which decays along them and jumps to the straight gait",
        ),
    ),
];

/// The list of the study's figures with their counterparts here.
fn figures() -> String {
    let mut s = String::from(
        "\nThe study's figures. Each counterpart below is named in its caption (\"Fig. N of the study\"); the caption of every other \
         figure of this report begins \"Beyond the study\". The sources at hand do not say which gait family Fig. 5(a) and \
         Fig. 6(a) each show; here Fig. 5(a) is taken for the straight family and Fig. 6(a) for the buckled one, \
         because Fig. 6(c) is about the buckled shape.\n\n| figure | what the sources say it shows |\n|---|---|\n",
    );
    for (name, shows) in FIGURES {
        let _ = writeln!(
            s,
            "| {name} | {} |",
            shows.unwrap_or("the sources do not say, so no counterpart is drawn")
        );
    }
    s
}

/// The table section, and `data/study_comparison.json` with the same rows.
pub fn table(cx: &mut Context) -> Result<String, ReproduceError> {
    let rows = std::mem::take(&mut cx.study);
    let json = serde_json::Value::Array(rows.iter().map(Printed::json).collect());
    cx.write(
        "data/study_comparison.json",
        &(serde_json::to_string_pretty(&json).map_err(|e| cx.fail(e))? + "\n"),
    )?;
    let mut body = String::new();
    let _ = writeln!(
        body,
        "Every number the study prints, ours beside it (computed in this run, in the section named), \
         the difference (ours minus printed) and the verdict. The verdict is computed: \"agrees to the \
         printed digits\" only when ours rounds to the printed value at its printed precision; \
         \"rounding\" when ours truncated (not rounded) gives it; otherwise the row's reason. The same \
         rows are in data/study_comparison.json.\n\n\
         | quantity | the study | this reproduction | difference | verdict | note |\n|---|---|---|---|---|---|"
    );
    for r in &rows {
        let difference = r.difference().map_or(String::new(), |d| {
            d.iter().map(|v| format!("{v:+.4}")).collect::<Vec<_>>().join(", ")
        });
        let _ = writeln!(
            body,
            "| {} | {} | {} | {difference} | {} | {} |",
            r.quantity,
            r.printed,
            r.ours_text(),
            r.verdict(),
            r.note
        );
    }
    body += &figures();
    cx.study = rows;
    Ok(body)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn number(printed: &str, x: f64) -> Printed {
        Printed {
            quantity: String::new(),
            printed: printed.into(),
            ours: Ours::Number(x),
            reason: Reason::Definition,
            note: String::new(),
        }
    }

    #[test]
    fn agreement_is_rounding_to_the_printed_digits() {
        assert_eq!(number("0.134", 0.13373827).verdict(), "agrees to the printed digits");
        assert_eq!(number("20.8", 20.824231).verdict(), "agrees to the printed digits");
        // 0.0535137... rounds to 0.054: the printed 0.053 is the truncation.
        assert!(number("0.053", 0.053513785).verdict().contains("rounding"));
        assert_eq!(number("18.71", 18.6756441).verdict(), "differs: a different definition");
        // Neither rounding nor truncation: 24.60 is not 24.65.
        assert!(!number("24.65", 24.6056).verdict().contains("rounding"));
    }

    #[test]
    fn a_range_agrees_only_when_both_ends_round() {
        let mut p = number("317", 0.0);
        p.ours = Ours::Range(317.27, 317.48);
        assert_eq!(p.verdict(), "agrees to the printed digits");
        p.ours = Ours::Range(316.4, 317.48);
        assert!(p.verdict().starts_with("differs"));
        assert_eq!(p.difference().unwrap().len(), 2);
    }

    #[test]
    fn claims_and_absent_values_are_judged_by_their_outcome() {
        let mut p = number("all converge", 0.0);
        p.ours = Ours::Claim {
            holds: false,
            finding: "one turns".into(),
        };
        assert_eq!(p.verdict(), "differs: the claim does not hold");
        assert_eq!(p.difference(), None);
        p.ours = Ours::Absent("no cycle".into());
        assert_eq!(p.verdict(), "differs: a different definition");
    }
}
