//! BSP trees: hand-made cases, and seeded random scenes checked against an
//! independent computation (occlusion along rays from the eye).

mod common;

use proptest::prelude::*;
use treestep::bsp::{BspStep, BspTree, Class, EyeSide, FragId, NodeId, Order, SplitRule};
use treestep::geom::{DVec2, Segment};
use treestep::trace::{Recorder, Replay};

fn seg(name: &str, a: [f64; 2], b: [f64; 2]) -> (String, Segment) {
    (name.to_string(), Segment::new(DVec2::from(a), DVec2::from(b)))
}

fn names(tree: &BspTree, order: &[FragId]) -> Vec<String> {
    order.iter().map(|&f| tree.frag(f).name.clone()).collect()
}

fn order_of(tree: &BspTree, eye: [f64; 2], order: Order) -> Vec<String> {
    names(tree, &tree.paint_order(DVec2::from(eye), order))
}

#[test]
fn the_back_subtree_is_painted_first_when_the_eye_is_in_front() {
    let tree = BspTree::build(
        [seg("A", [0., 0.], [2., 0.]), seg("B", [0., -1.], [2., -1.])],
        SplitRule::First,
    );
    tree.validate().unwrap();
    assert_eq!(order_of(&tree, [1., 1.], Order::BackToFront), ["B", "A"]);
    assert_eq!(order_of(&tree, [1., 1.], Order::FrontToBack), ["A", "B"]);
    // Behind A, and behind B as well: A is now the far one.
    assert_eq!(order_of(&tree, [1., -2.], Order::BackToFront), ["A", "B"]);
}

#[test]
fn an_eye_on_the_splitting_line_counts_as_in_front() {
    let tree = BspTree::build(
        [seg("A", [0., 0.], [2., 0.]), seg("B", [0., -1.], [2., -1.])],
        SplitRule::First,
    );
    assert_eq!(order_of(&tree, [5., 0.], Order::BackToFront), ["B", "A"]);
}

#[test]
fn collinear_segments_stay_at_the_node_after_the_splitter() {
    let tree = BspTree::build(
        [
            seg("A", [0., 0.], [1., 0.]),
            seg("B", [0., 1.], [1., 1.]),
            seg("C", [3., 0.], [2., 0.]), // collinear, opposite direction
            seg("D", [5., 0.], [6., 0.]),
        ],
        SplitRule::First,
    );
    tree.validate().unwrap();
    let root = tree.root.unwrap();
    let held: Vec<_> = tree
        .node_frags(root)
        .iter()
        .map(|&f| tree.frag(f).name.as_str())
        .collect();
    assert_eq!(held, ["A", "C", "D"]);
    assert_eq!(order_of(&tree, [0., -3.], Order::BackToFront), ["B", "A", "C", "D"]);
    assert_eq!(order_of(&tree, [0., -3.], Order::FrontToBack), ["D", "C", "A", "B"]);
}

#[test]
fn a_spanning_segment_is_cut_into_named_front_and_back_pieces() {
    let tree = BspTree::build(
        [seg("A", [0., 0.], [2., 0.]), seg("C", [1., -1.], [1., 1.])],
        SplitRule::First,
    );
    tree.validate().unwrap();
    let frags: Vec<_> = tree.final_fragments().map(|f| tree.frag(f).clone()).collect();
    let plus = frags.iter().find(|f| f.name == "C+").unwrap();
    let minus = frags.iter().find(|f| f.name == "C-").unwrap();
    assert_eq!((plus.seg.a, plus.seg.b), (DVec2::new(1., 0.), DVec2::new(1., 1.)));
    assert_eq!((minus.seg.a, minus.seg.b), (DVec2::new(1., -1.), DVec2::new(1., 0.)));
    assert_eq!(order_of(&tree, [3., 3.], Order::BackToFront), ["C-", "A", "C+"]);
}

#[test]
fn names_compose_when_a_piece_is_cut_again() {
    let tree = BspTree::build(
        [
            seg("A", [0., 0.], [4., 0.]),
            seg("B", [0., 2.], [4., 2.]),
            seg("C", [1., -1.], [3., 5.]),
        ],
        SplitRule::First,
    );
    tree.validate().unwrap();
    let mut all: Vec<_> = tree.final_fragments().map(|f| tree.frag(f).name.clone()).collect();
    all.sort();
    assert_eq!(all, ["A", "B", "C++", "C+-", "C-"]);
}

#[test]
fn touching_the_line_at_one_end_is_not_spanning() {
    let line = Segment::new(DVec2::ZERO, DVec2::X);
    let (class, ..) = treestep::bsp::classify(&line, &Segment::new(DVec2::new(0.5, 0.), DVec2::new(0.5, 1.)));
    assert_eq!(class, Class::Front);
    let (class, ..) = treestep::bsp::classify(&line, &Segment::new(DVec2::new(0.5, -1.), DVec2::new(3., 0.)));
    assert_eq!(class, Class::Back);
    let (class, ..) = treestep::bsp::classify(&line, &Segment::new(DVec2::new(0.5, 1.), DVec2::new(3., 0.)));
    assert_eq!(class, Class::Front);
    let (class, ..) = treestep::bsp::classify(&line, &Segment::new(DVec2::new(0.5, 1.), DVec2::new(3., -1.)));
    assert_eq!(class, Class::Spanning);
    let tree = BspTree::build(
        [seg("A", [0., 0.], [1., 0.]), seg("T", [0.5, 0.], [0.5, 1.])],
        SplitRule::First,
    );
    assert_eq!(tree.frags.len(), 2, "nothing was cut");
}

#[test]
fn least_splits_picks_the_fewest_cuts_and_the_earliest_on_a_tie() {
    // The vertical V crosses both horizontals; H1 and H2 cut only V... and the
    // horizontals cut nothing but V. V cuts 2, H1 cuts 1, H2 cuts 1: H1 wins.
    let segs = [
        seg("V", [1., -1.], [1., 3.]),
        seg("H1", [0., 0.], [2., 0.]),
        seg("H2", [0., 2.], [2., 2.]),
    ];
    let mut rec = Recorder::new();
    let tree = BspTree::build_traced(segs, SplitRule::LeastSplits, &mut rec);
    tree.validate().unwrap();
    assert_eq!(tree.node_name(tree.root.unwrap()), "H1");
    let cands: Vec<(u32, u32)> = rec
        .steps
        .iter()
        .take(3)
        .map(|s| match s {
            BspStep::Candidate { frag, splits } => (frag.0, *splits),
            other => panic!("expected a candidate, got {other:?}"),
        })
        .collect();
    assert_eq!(cands, [(0, 2), (1, 1), (2, 1)]);
}

#[test]
fn random_splitters_depend_only_on_the_seed() {
    let segs: Vec<_> = (0..30)
        .map(|i| {
            let f = i as f64;
            seg(&format!("S{i}"), [f, (f * 7.) % 11.], [(f * 3.) % 13., f + 1.])
        })
        .collect();
    let a = BspTree::build(segs.clone(), SplitRule::Random { seed: 9 });
    let b = BspTree::build(segs.clone(), SplitRule::Random { seed: 9 });
    let c = BspTree::build(segs, SplitRule::Random { seed: 10 });
    a.validate().unwrap();
    assert_eq!(a, b);
    assert_ne!(a.nodes.len() + a.frags.len() * 1000, 0);
    assert_ne!(a, c, "another seed picks other splitters");
}

#[test]
fn an_empty_scene_has_an_empty_order_and_no_steps() {
    let mut rec = Recorder::new();
    let tree = BspTree::build_traced(Vec::<(String, Segment)>::new(), SplitRule::First, &mut rec);
    tree.validate().unwrap();
    let mut out = Vec::new();
    tree.paint_order_into(
        DVec2::ZERO,
        Order::BackToFront,
        &mut out,
        &mut Default::default(),
        &mut rec,
    );
    assert!(out.is_empty() && rec.steps.is_empty());
}

// ----- Random scenes ---------------------------------------------------------

/// The parameter along the ray from `o` in direction `d` where it crosses `s`,
/// written out independently of the library.
fn crossing(o: DVec2, d: DVec2, s: &Segment) -> Option<f64> {
    let e = s.b - s.a;
    let den = d.x * e.y - d.y * e.x;
    if den.abs() < 1e-12 {
        return None;
    }
    let w = s.a - o;
    let t = (w.x * e.y - w.y * e.x) / den;
    let u = (w.x * d.y - w.y * d.x) / den;
    (t > 1e-9 && (1e-9..=1.0 - 1e-9).contains(&u)).then_some(t)
}

fn scene() -> impl Strategy<Value = (Vec<(String, Segment)>, DVec2)> {
    let coord = || -50.0..50.0f64;
    let s = (coord(), coord(), coord(), coord())
        .prop_filter("non-degenerate", |(a, b, c, d)| (a - c).abs() + (b - d).abs() > 0.5);
    (prop::collection::vec(s, 1..40), coord(), coord()).prop_map(|(v, ex, ey)| {
        let segs = v
            .into_iter()
            .enumerate()
            .map(|(i, (a, b, c, d))| (format!("S{i}"), Segment::new(DVec2::new(a, b), DVec2::new(c, d))))
            .collect();
        (segs, DVec2::new(ex, ey))
    })
}

/// The slides' traversal written as plain recursion, independently of the
/// library's stack loop: the side test and push at each node, the far side,
/// then the pop and the node's fragments, then the near side.
fn recursive_steps(tree: &BspTree, eye: DVec2, order: Order, node: Option<NodeId>, steps: &mut Vec<BspStep>) {
    let Some(id) = node else { return };
    let frags = tree.node_frags(id);
    let splitter = frags[0];
    let l = tree.line(id);
    let value = (l.b - l.a).perp_dot(eye - l.a);
    let front = value >= 0.0;
    let side = if front { EyeSide::Front } else { EyeSide::Back };
    steps.push(BspStep::Side {
        node: splitter,
        side,
        value,
    });
    steps.push(BspStep::Push { node: splitter });
    let n = tree.node(id);
    let (far, near) = if front == (order == Order::BackToFront) {
        (n.back, n.front)
    } else {
        (n.front, n.back)
    };
    recursive_steps(tree, eye, order, far, steps);
    steps.push(BspStep::Pop { node: splitter });
    let mut saved: Vec<FragId> = frags.to_vec();
    if order == Order::FrontToBack {
        saved.reverse();
    }
    steps.extend(saved.into_iter().map(|frag| BspStep::Emit { node: splitter, frag }));
    recursive_steps(tree, eye, order, near, steps);
}

fn rules() -> impl Strategy<Value = SplitRule> {
    prop_oneof![
        Just(SplitRule::First),
        Just(SplitRule::LeastSplits),
        any::<u64>().prop_map(|seed| SplitRule::Random { seed }),
    ]
}

proptest! {
    #![proptest_config(common::seeded(0xB5B, 200))]

    #[test]
    fn the_painters_order_respects_occlusion_from_the_eye((segs, eye) in scene(), rule in rules()) {
        let tree = BspTree::build(segs.clone(), rule);
        prop_assert_eq!(tree.validate(), Ok(()));
        let order = tree.paint_order(eye, Order::BackToFront);
        // Every final fragment exactly once.
        let mut sorted = order.clone();
        sorted.sort();
        let finals: Vec<FragId> = tree.final_fragments().collect();
        prop_assert_eq!(&sorted, &finals);
        let rank: std::collections::HashMap<FragId, usize> = order.iter().enumerate().map(|(i, &f)| (f, i)).collect();
        // Along each sampled ray from the eye, a nearer fragment is painted
        // after every farther one it hides.
        for k in 0..90 {
            let a = k as f64 * std::f64::consts::TAU / 90.0 + 0.0123;
            let d = DVec2::new(a.cos(), a.sin());
            let mut hits: Vec<(f64, FragId)> = finals
                .iter()
                .filter_map(|&f| crossing(eye, d, &tree.frag(f).seg).map(|t| (t, f)))
                .collect();
            hits.sort_by(|x, y| x.0.total_cmp(&y.0));
            for w in hits.windows(2) {
                let ((t_near, near), (t_far, far)) = (w[0], w[1]);
                if t_far - t_near > 1e-6 {
                    prop_assert!(rank[&far] < rank[&near],
                        "{} (t={t_far}) must be painted before {} (t={t_near})",
                        tree.frag(far).name, tree.frag(near).name);
                }
            }
        }
        // Front to back is the exact reverse.
        let mut rev = tree.paint_order(eye, Order::FrontToBack);
        rev.reverse();
        prop_assert_eq!(rev, order);
    }

    #[test]
    fn the_fragments_add_up_to_their_originals((segs, _eye) in scene(), rule in rules()) {
        let tree = BspTree::build(segs.clone(), rule);
        for (i, (_, s)) in segs.iter().enumerate() {
            let mut pieces: Vec<Segment> = tree
                .final_fragments()
                .map(|f| tree.frag(f))
                .filter(|f| f.source as usize == i)
                .map(|f| f.seg)
                .collect();
            let d = s.b - s.a;
            let param = |p: DVec2| (p - s.a).dot(d) / d.length_squared();
            pieces.sort_by(|x, y| param(x.a).total_cmp(&param(y.a)));
            // Same direction as the parent, end to end from a to b.
            prop_assert_eq!(pieces[0].a, s.a);
            prop_assert_eq!(pieces.last().unwrap().b, s.b);
            for w in pieces.windows(2) {
                prop_assert_eq!(w[0].b, w[1].a);
            }
            for p in &pieces {
                prop_assert!((p.b - p.a).dot(d) > 0.0, "a piece kept its parent's direction");
                let off = (p.a - s.a).perp_dot(d).abs().max((p.b - s.a).perp_dot(d).abs());
                prop_assert!(off <= 1e-9 * d.length_squared().max(1.0) * 100.0, "a piece lies on its parent's line");
            }
            let total: f64 = pieces.iter().map(|p| p.length()).sum();
            prop_assert!((total - s.length()).abs() <= 1e-9 * s.length());
        }
    }

    #[test]
    fn the_traversal_makes_the_recursions_steps_and_order(
        (segs, eye) in scene(),
        rule in rules(),
        ftb in any::<bool>(),
        collinear in 0..4usize,
        on_a_line in any::<bool>(),
    ) {
        // Some segments repeated along their own lines (collinear fragments
        // at a node), and sometimes the eye on a splitting line.
        let mut segs = segs;
        for k in 0..collinear.min(segs.len()) {
            let (name, s) = segs[k].clone();
            let d = s.b - s.a;
            segs.push((format!("{name}c"), Segment::new(s.b + d * 0.5, s.b + d * 1.5)));
        }
        let eye = if on_a_line { segs[0].1.a + (segs[0].1.b - segs[0].1.a) * 0.25 } else { eye };
        let tree = BspTree::build(segs, rule);
        let order = if ftb { Order::FrontToBack } else { Order::BackToFront };
        let mut want = Vec::new();
        recursive_steps(&tree, eye, order, tree.root, &mut want);
        let mut rec = Recorder::new();
        let mut out = Vec::new();
        tree.paint_order_into(eye, order, &mut out, &mut Default::default(), &mut rec);
        prop_assert_eq!(&rec.steps, &want);
        let emits: Vec<FragId> = want.iter().filter_map(|s| match s {
            BspStep::Emit { frag, .. } => Some(*frag),
            _ => None,
        }).collect();
        prop_assert_eq!(&out, &emits);
        // Untraced, the same order.
        prop_assert_eq!(tree.paint_order(eye, order), emits);
    }

    #[test]
    fn a_limited_recorder_keeps_the_first_steps_and_refuses_the_rest(
        (segs, eye) in scene(),
        rule in rules(),
        cut in 0.0..1.2f64,
    ) {
        let tree = BspTree::build(segs, rule);
        let mut want = Vec::new();
        recursive_steps(&tree, eye, Order::BackToFront, tree.root, &mut want);
        // A limit below, at and above the walk's step count.
        for limit in [(want.len() as f64 * cut) as usize, want.len().saturating_sub(1), want.len()] {
            let mut rec = Recorder::limited(limit, 0);
            let mut out = Vec::new();
            tree.paint_order_into(eye, Order::BackToFront, &mut out, &mut Default::default(), &mut rec);
            prop_assert_eq!(&rec.steps[..], &want[..limit.min(want.len())]);
            prop_assert_eq!(rec.finish().is_ok(), limit >= want.len(), "limit {} of {}", limit, want.len());
        }
    }

    #[test]
    fn the_traversal_pushes_and_pops_in_stack_order((segs, eye) in scene(), rule in rules(), ftb in any::<bool>()) {
        let mut rec = Recorder::new();
        let tree = BspTree::build_traced(segs, rule, &mut rec);
        let order = if ftb { Order::FrontToBack } else { Order::BackToFront };
        let mut out = Vec::new();
        tree.paint_order_into(eye, order, &mut out, &mut Default::default(), &mut rec);
        let end = Replay::<_>::check(&rec.steps).map_err(|e| TestCaseError::fail(e.message))?;
        let emits: Vec<FragId> = rec.steps.iter().filter_map(|s| match s {
            BspStep::Emit { frag, .. } => Some(*frag),
            _ => None,
        }).collect();
        prop_assert_eq!(&emits, &out);
        prop_assert_eq!(end.stack.len(), 0);
        let pushes = rec.steps.iter().filter(|s| matches!(s, BspStep::Push { .. })).count();
        prop_assert_eq!(pushes, tree.nodes.len(), "every node is pushed exactly once");
    }
}
