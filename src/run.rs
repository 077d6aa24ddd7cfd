//! Running a lesson: build its structure, run its query, record every step,
//! and write the result as the `treestep trace` JSON.

use crate::aabb::{AabbStep, AabbTree, RayHit, RayStats, SceneNode, ShapeDesc};
use crate::bsp::{BspStep, BspTree, FragId};
use crate::geom::{Aabb, Ray, Segment};
use crate::grid::{GridStep, UniformGrid};
use crate::lesson::{Lesson, NodeBody, NodeIn, QuadtreeScene, QueryIn, Scene, Search, Tree};
use crate::quadtree::{Located, PointQuadtree, QuadStep, RegionQuadtree, RegionStep};
use crate::trace::Recorder;
use serde_json::{json, Map, Value};
use std::io::{self, Write};

/// What running a lesson produced: the structure, its build and query steps,
/// and the answer.
#[derive(Clone, Debug)]
pub enum Outcome {
    Bsp {
        tree: BspTree,
        build: Vec<BspStep>,
        query: Vec<BspStep>,
        order: Vec<FragId>,
    },
    Aabb {
        tree: Box<AabbTree>,
        ray: Ray,
        build: Vec<AabbStep>,
        query: Vec<AabbStep>,
        hit: Option<RayHit>,
        stats: RayStats,
    },
    Points {
        tree: PointQuadtree,
        names: Vec<String>,
        build: Vec<QuadStep>,
        query: Vec<QuadStep>,
        answer: PointAnswer,
    },
    Image {
        tree: RegionQuadtree,
        steps: Vec<RegionStep>,
    },
    Grid {
        grid: UniformGrid,
        ray: Ray,
        steps: Vec<GridStep>,
        cells: Vec<[u32; 2]>,
    },
}

/// The answer to a point quadtree query.
#[derive(Clone, Debug, PartialEq)]
pub enum PointAnswer {
    Range(Vec<u32>),
    Nearest(Option<(u32, f64)>),
    Locate(Option<Located>),
}

/// A scene that is valid JSON but cannot be run (for now, only a BSP cut
/// that would give a piece the name of another segment).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RunError {
    pub field: String,
    pub message: String,
}

/// Builds, queries and records a lesson.
pub fn run(lesson: &Lesson) -> Result<Outcome, RunError> {
    Ok(match &lesson.scene {
        Scene::Bsp(b) => {
            let segs = b
                .segments
                .0
                .iter()
                .map(|s| (s.name.0.clone(), Segment::new(s.a.0, s.b.0)));
            let mut build = Recorder::new();
            let tree = BspTree::build_traced(segs, b.splitter.rule(), &mut build);
            let mut seen = std::collections::HashMap::new();
            for f in &tree.frags {
                if let Some(other) = seen.insert(f.name.as_str(), f) {
                    let cut = if f.parent.is_some() { f } else { other };
                    return Err(RunError {
                        field: "segments".into(),
                        message: format!(
                            "cutting a segment makes a piece named \"{}\", which is already the name of a segment; rename it",
                            cut.name
                        ),
                    });
                }
            }
            let mut query = Recorder::new();
            let mut order = Vec::new();
            tree.paint_order_into(b.eye.0, b.order, &mut order, &mut Default::default(), &mut query);
            Outcome::Bsp {
                tree,
                build: build.steps,
                query: query.steps,
                order,
            }
        }
        Scene::Aabb(a) => {
            let mut build = Recorder::new();
            let tree = match &a.tree {
                Tree::Shapes { shapes, build: how } => {
                    let descs: Vec<ShapeDesc> = shapes
                        .0
                        .iter()
                        .map(|s| ShapeDesc {
                            name: s.name.0.clone(),
                            polygon: s.polygon.points(),
                            xf: s.transform.affine(),
                        })
                        .collect();
                    AabbTree::build_median_traced(&descs, how.split, a.boxes, &mut build)
                }
                Tree::Hierarchy(root) => AabbTree::from_hierarchy_traced(&scene_node(root), a.boxes, &mut build),
            };
            let ray = a.ray.ray();
            let mut query = Recorder::new();
            let (hit, stats) = match a.search {
                Search::Tree => tree.cast_ray_with(&ray, &mut Default::default(), &mut query),
                Search::TreeNearFirst => tree.cast_ray_ordered(
                    &ray,
                    crate::aabb::ChildOrder::NearFirst,
                    &mut Default::default(),
                    &mut query,
                ),
                Search::BruteForce => tree.cast_ray_brute(&ray, &mut query),
            };
            Outcome::Aabb {
                tree: Box::new(tree),
                ray,
                build: build.steps,
                query: query.steps,
                hit,
                stats,
            }
        }
        Scene::Quadtree(QuadtreeScene::Points(p)) => {
            let pts = p.points.0.iter().map(|q| q.at.0).collect();
            let names = p.points.0.iter().map(|q| q.name.0.clone()).collect();
            let mut build = Recorder::new();
            let tree = PointQuadtree::build_traced(p.bounds.0, pts, p.capacity as usize, p.max_depth, &mut build);
            let mut query = Recorder::new();
            let answer = match p.query {
                QueryIn::Range(r) => PointAnswer::Range(tree.locate_in_rect_with(&r.0, &mut Vec::new(), &mut query)),
                QueryIn::Nearest(q) => {
                    PointAnswer::Nearest(tree.nearest_with(q.0, &mut Default::default(), &mut query))
                }
                QueryIn::Locate(q) => PointAnswer::Locate(tree.locate_with(q.0, &mut query)),
            };
            Outcome::Points {
                tree,
                names,
                build: build.steps,
                query: query.steps,
                answer,
            }
        }
        Scene::Quadtree(QuadtreeScene::Image(im)) => {
            let mut rec = Recorder::new();
            let tree = RegionQuadtree::build_traced(im.side, im.pixels.clone(), &mut rec);
            Outcome::Image { tree, steps: rec.steps }
        }
        Scene::Grid(g) => {
            let grid = UniformGrid::new(g.bounds.0, g.cells.0, g.cells.1);
            let ray = g.ray.ray();
            let mut rec = Recorder::new();
            let mut cells = Vec::new();
            grid.cast_ray_into(&ray, &mut cells, &mut rec);
            Outcome::Grid {
                grid,
                ray,
                steps: rec.steps,
                cells,
            }
        }
    })
}

fn scene_node(n: &NodeIn) -> SceneNode {
    match &n.body {
        NodeBody::Children(kids) => SceneNode::Group {
            name: n.name.0.clone(),
            xf: n.transform.affine(),
            children: kids.iter().map(scene_node).collect(),
        },
        NodeBody::Polygon(p) => SceneNode::Shape {
            name: n.name.0.clone(),
            xf: n.transform.affine(),
            polygon: p.points(),
        },
    }
}

fn pt(p: crate::geom::DVec2) -> Value {
    json!([p.x, p.y])
}

fn bx(b: &Aabb) -> Value {
    if b.is_empty() {
        Value::Null
    } else {
        json!({"min": pt(b.min), "max": pt(b.max)})
    }
}

/// The `treestep trace` output: the answer, then every step (build steps
/// first), with names for ids.
pub fn trace_json(lesson: &Lesson, outcome: &Outcome) -> Value {
    let mut m = Map::new();
    m.insert("title".into(), json!(lesson.title));
    m.insert("kind".into(), json!(lesson.scene.kind()));
    let steps: Vec<Value> = match outcome {
        Outcome::Bsp {
            tree,
            build,
            query,
            order,
        } => {
            let frags: Vec<Value> = tree
                .final_fragments()
                .map(|f| {
                    let fr = tree.frag(f);
                    json!({"name": fr.name, "a": pt(fr.seg.a), "b": pt(fr.seg.b)})
                })
                .collect();
            m.insert("fragments".into(), Value::Array(frags));
            let names: Vec<&str> = order.iter().map(|&f| tree.frag(f).name.as_str()).collect();
            m.insert("order".into(), json!(names));
            let nodes: Vec<Value> = (0..tree.nodes.len() as u32)
                .map(|i| {
                    let id = crate::bsp::NodeId(i);
                    let n = tree.node(id);
                    let name = |c: Option<crate::bsp::NodeId>| c.map(|c| tree.node_name(c).to_string());
                    let held: Vec<&str> = tree
                        .node_frags(id)
                        .iter()
                        .map(|&f| tree.frag(f).name.as_str())
                        .collect();
                    json!({"node": tree.node_name(id), "segments": held, "front": name(n.front), "back": name(n.back)})
                })
                .collect();
            m.insert("nodes".into(), Value::Array(nodes));
            build.iter().chain(query).map(|s| s.to_json(tree)).collect()
        }
        Outcome::Aabb {
            tree,
            ray,
            build,
            query,
            hit,
            stats,
        } => {
            let hit = hit.map(|h| json!({"name": tree.name(h.node), "t": h.t, "point": pt(ray.at(h.t))}));
            m.insert("hit".into(), hit.unwrap_or(Value::Null));
            m.insert("box_tests".into(), json!(stats.box_tests));
            m.insert("shape_tests".into(), json!(stats.shape_tests));
            m.insert("brute_force_shape_tests".into(), json!(tree.shapes.len()));
            let nodes: Vec<Value> = (0..tree.nodes.len() as u32)
                .map(|i| {
                    let id = crate::aabb::NodeId(i);
                    let refit = tree.boxes_by(id, crate::aabb::BoxMethod::Refit);
                    let transformed = tree.boxes_by(id, crate::aabb::BoxMethod::TransformBox);
                    let kids: Vec<&str> = tree.children(id).iter().map(|&c| tree.name(c)).collect();
                    json!({
                        "node": tree.name(id),
                        "children": kids,
                        "bb": bx(&refit.bb),
                        "xf_bb": bx(&refit.xf_bb),
                        "method2_bb": bx(&transformed.bb),
                        "method2_xf_bb": bx(&transformed.xf_bb),
                        "slop": tree.slop(id),
                    })
                })
                .collect();
            m.insert("nodes".into(), Value::Array(nodes));
            build.iter().chain(query).map(|s| s.to_json(tree)).collect()
        }
        Outcome::Points {
            tree,
            names,
            build,
            query,
            answer,
        } => {
            match answer {
                PointAnswer::Range(found) => {
                    let f: Vec<&str> = found.iter().map(|&p| names[p as usize].as_str()).collect();
                    m.insert("found".into(), json!(f));
                }
                PointAnswer::Nearest(n) => {
                    let v = n.map(|(p, d)| json!({"name": names[p as usize], "distance": d}));
                    m.insert("nearest".into(), v.unwrap_or(Value::Null));
                }
                PointAnswer::Locate(l) => {
                    let v = l.as_ref().map(|l| {
                        let node = tree.node(l.node);
                        let pts: Vec<&str> = l.points.iter().map(|&p| names[p as usize].as_str()).collect();
                        json!({"node": node.name(), "bounds": bx(&node.bounds), "points": pts})
                    });
                    m.insert("located".into(), v.unwrap_or(Value::Null));
                }
            }
            let leaves = tree.nodes.iter().filter(|n| n.is_leaf()).count();
            m.insert("node_count".into(), json!(tree.nodes.len()));
            m.insert("leaf_count".into(), json!(leaves));
            build.iter().chain(query).map(|s| s.to_json(tree, names)).collect()
        }
        Outcome::Image { tree, steps } => {
            let leaves: Vec<Value> = tree
                .leaves()
                .into_iter()
                .map(|id| {
                    let b = tree.world_box(id);
                    let n = tree.node(id);
                    json!({"node": n.name(), "min": pt(b.min), "max": pt(b.max), "value": if n.value() { "#" } else { "." }})
                })
                .collect();
            m.insert("leaves".into(), Value::Array(leaves));
            steps.iter().map(|s| s.to_json(tree)).collect()
        }
        Outcome::Grid { steps, cells, .. } => {
            m.insert("cells".into(), json!(cells));
            steps.iter().map(|s| s.to_json()).collect()
        }
    };
    m.insert("steps".into(), Value::Array(steps));
    Value::Object(m)
}

/// Writes a trace object with one top-level field per line, and long arrays
/// one element per line, so that traces diff well and stay readable.
pub fn write_trace<W: Write>(v: &Value, mut w: W) -> io::Result<()> {
    let Value::Object(m) = v else {
        return writeln!(w, "{v}");
    };
    writeln!(w, "{{")?;
    for (i, (k, val)) in m.iter().enumerate() {
        let comma = if i + 1 < m.len() { "," } else { "" };
        let key = serde_json::to_string(k)?;
        match val {
            Value::Array(items) if items.iter().any(|x| x.is_object() || x.is_array()) => {
                writeln!(w, "  {key}: [")?;
                for (j, it) in items.iter().enumerate() {
                    let c = if j + 1 < items.len() { "," } else { "" };
                    writeln!(w, "    {it}{c}")?;
                }
                writeln!(w, "  ]{comma}")?;
            }
            _ => writeln!(w, "  {key}: {val}{comma}")?,
        }
    }
    writeln!(w, "}}")
}

/// The trace JSON as text.
pub fn trace_text(lesson: &Lesson, outcome: &Outcome) -> String {
    let mut out = Vec::new();
    write_trace(&trace_json(lesson, outcome), &mut out).expect("writing to memory cannot fail");
    String::from_utf8(out).expect("JSON is UTF-8")
}
