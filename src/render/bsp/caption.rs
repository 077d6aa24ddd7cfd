//! The caption of each BSP step, in the lecture's words.

use super::super::layout::fmt_num;
use super::super::source::StepCtx;
use super::super::text;
use super::*;
use crate::bsp::{Branch, BspStep, Class, EyeSide, FragId, Order};
use crate::run::BspRun;

pub fn caption(run: &BspRun, cx: &StepCtx<BspRun>) -> String {
    let (b, tree) = (&run.scene, &run.tree);
    let n = |f: FragId| tree.frag(f).name.clone();
    let Some(step) = cx.step else {
        return String::new();
    };
    let (far, near) = order_words(b.order);
    let mut s = match *step {
        BspStep::Candidate { frag, splits } => format!(
            "Least splits: {} as the splitter would cut {} other segment{}.",
            n(frag),
            splits,
            if splits == 1 { "" } else { "s" }
        ),
        BspStep::Split {
            node,
            parent,
            branch,
            count,
        } => match (parent, branch) {
            (Some(p), Branch::Front | Branch::Back) if count == 1 => format!(
                "{} is all that lies {} {}'s line: it becomes {}'s {} child, with empty children.",
                n(node),
                if branch == Branch::Front {
                    "in front of"
                } else {
                    "behind"
                },
                n(p),
                n(p),
                if branch == Branch::Front { "front" } else { "back" },
            ),
            (Some(p), Branch::Front | Branch::Back) => format!(
                "{} becomes the splitter of the {} segment{} {} {}'s line.",
                n(node),
                count,
                if count == 1 { "" } else { "s" },
                if branch == Branch::Front {
                    "in front of"
                } else {
                    "behind"
                },
                n(p)
            ),
            _ => {
                // Segments on the root's own line stay with it.
                let on = node_of(tree, node).map_or(1, |id| tree.node_frags(id).len()).max(1) - 1;
                let sides = (count as usize).saturating_sub(on + 1);
                let stay = match on {
                    0 => String::new(),
                    1 => ", and the 1 on its line stays with it".to_string(),
                    k => format!(", and the {k} on its line stay with it"),
                };
                let go = if sides == 1 { "goes" } else { "go" };
                let joint = if on == 0 { ", and the" } else { ". The" };
                format!(
                    "{} becomes the root: its line splits the plane{joint} other {} {go} to its sides{stay}.",
                    n(node),
                    text::count(sides, "segment"),
                )
            }
        },
        BspStep::Classify { node, frag, class, .. } => match class {
            Class::Front => format!(
                "{} lies in front of {}'s line: it goes to the front child.",
                n(frag),
                n(node)
            ),
            Class::Back => format!("{} lies behind {}'s line: it goes to the back child.", n(frag), n(node)),
            Class::On => format!("{} lies on {}'s line: it stays at node {}.", n(frag), n(node), n(node)),
            Class::Spanning => format!("{} crosses {}'s line, so it must be cut in two.", n(frag), n(node)),
        },
        BspStep::Cut {
            node,
            frag,
            front,
            back,
            at,
        } => format!(
            "Cut {} at ({}, {}) on {}'s line: {} goes in front, {} behind.",
            n(frag),
            fmt_num(at.x),
            fmt_num(at.y),
            n(node),
            n(front),
            n(back)
        ),
        BspStep::Empty { node, branch } => format!(
            "Nothing lies {} {}'s line: its {} child is empty.",
            if branch == Branch::Front {
                "in front of"
            } else {
                "behind"
            },
            n(node),
            if branch == Branch::Front { "front" } else { "back" }
        ),
        BspStep::Side { node, side, .. } => {
            let first = match (side, b.order) {
                (EyeSide::Front, Order::BackToFront) | (EyeSide::Back, Order::FrontToBack) => "back",
                _ => "front",
            };
            format!(
                "The eye is on {}'s {} side, so {}'s {} subtree is drawn first.",
                n(node),
                side_word(side),
                n(node),
                first
            )
        }
        BspStep::Push { node } => {
            let id = node_of(tree, node).expect("a splitter has a node");
            let side = cx.query_facts.side(node).unwrap_or(EyeSide::Front);
            let go_back = (side == EyeSide::Front) == (b.order == Order::BackToFront);
            let child = if go_back {
                tree.node(id).back
            } else {
                tree.node(id).front
            };
            let which = if go_back { "back" } else { "front" };
            match child {
                Some(c) => format!(
                    "Push {}, then go to its {} child {}, {} the eye.",
                    n(node),
                    which,
                    tree.node_name(c),
                    far
                ),
                None => format!("Push {}. Its {} child, {} the eye, is empty.", n(node), which, far),
            }
        }
        BspStep::Pop { node } => {
            let side = cx.query_facts.side(node).unwrap_or(EyeSide::Front);
            let (done, next) = match (side, b.order) {
                (EyeSide::Front, Order::BackToFront) | (EyeSide::Back, Order::FrontToBack) => ("back", "front"),
                _ => ("front", "back"),
            };
            format!(
                "Pop {}. Its {done} subtree, {far} the eye, is done: save {}, then go to its {next} subtree, {near} the eye.",
                n(node),
                n(node),
            )
        }
        BspStep::Emit { frag, .. } => {
            let k = cx.query.output.len();
            match b.order {
                Order::BackToFront => {
                    format!(
                        "Save {} as number {k}: paint it over everything painted before.",
                        n(frag)
                    )
                }
                Order::FrontToBack => format!(
                    "Save {} as number {k}: only what is not already covered on the screen shows.",
                    n(frag)
                ),
            }
        }
    };
    if cx.is_last() {
        s.push_str(match b.order {
            Order::BackToFront => " Done: the screen shows what the eye sees.",
            Order::FrontToBack => " Done: the screen is filled front to back.",
        });
    }
    s
}
