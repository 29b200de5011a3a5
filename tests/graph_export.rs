//! DOT and JSON export of a transition graph, and the `qmep graph` command line.

use qmep::graph::{BuildOptions, Dir, Graph, Target, components, export};
use qmep::model::{ModelParams, Preparation, build};

use crate::common::qmep;

fn small_graph() -> Graph {
    let (lat, _) = build(ModelParams::with_size(6), 3, Preparation::POORLY_AGED).unwrap();
    Graph::build(
        &lat,
        BuildOptions {
            window: Some(0.045),
            max_nodes: 300,
        },
    )
    .unwrap()
}

#[test]
fn json_holds_every_node_and_edge() {
    let g = small_graph();
    let comps = components(&g);
    let mut buf = Vec::new();
    let meta = serde_json::json!({"note": "test"});
    export::write_json(&g, &comps, &meta, &serde_json::json!({}), &mut buf).unwrap();
    let v: serde_json::Value = serde_json::from_slice(&buf).unwrap();
    assert_eq!(v["format"], "qmep-graph/1");
    assert_eq!(v["meta"]["note"], "test");
    let nodes = v["nodes"].as_array().unwrap();
    let edges = v["edges"].as_array().unwrap();
    assert_eq!(nodes.len(), g.len());
    assert_eq!(edges.len(), 2 * g.len());
    let base: Vec<i32> = serde_json::from_value(v["base"].clone()).unwrap();
    for (id, n) in nodes.iter().enumerate() {
        // The delta list rebuilds the configuration.
        let mut c = base.clone();
        for d in n["delta"].as_array().unwrap() {
            c[d[0].as_u64().unwrap() as usize] += d[1].as_i64().unwrap() as i32;
        }
        assert_eq!(c, g.configuration(id as u32));
        assert_eq!(n["component"].as_u64().unwrap() as u32, comps.of[id]);
        assert_eq!(n["eps_plus"].as_f64().unwrap(), g.interval(id as u32).1);
    }
    for e in edges {
        let from = e["from"].as_u64().unwrap() as u32;
        let dir = if e["dir"] == "U" { Dir::Up } else { Dir::Down };
        let ge = g.edge(from, dir);
        match ge.to {
            Target::Node(t) => assert_eq!(e["to"].as_u64(), Some(t as u64)),
            _ => assert!(e["to"].is_null()),
        }
        assert_eq!(e["slips"].as_u64(), Some(ge.slips));
    }
    let total: u64 = v["components"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["size"].as_u64().unwrap())
        .sum();
    assert_eq!(total as usize, g.len());
}

#[test]
fn dot_draws_the_graph_edges() {
    let g = small_graph();
    let comps = components(&g);
    let mut buf = Vec::new();
    export::write_dot(&g, &comps, &mut buf).unwrap();
    let s = String::from_utf8(buf).unwrap();
    assert!(s.starts_with("digraph qmep {") && s.trim_end().ends_with('}'));
    let arrows = s.lines().filter(|l| l.contains(" -> ")).count();
    assert_eq!(arrows, g.stats().edges);
    let nodes = s
        .lines()
        .filter(|l| l.trim_start().starts_with('n') && l.contains("[label="))
        .count();
    assert_eq!(nodes, g.len());
}

#[test]
fn command_writes_the_graph_and_a_summary() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("g.json");
    let o = qmep(&[
        "graph",
        "--size",
        "6",
        "--seed",
        "3",
        "--amp",
        "0.03",
        "--cycles",
        "100",
        "--max-nodes",
        "2000",
        "--format",
        "json",
        "--out",
        out.to_str().unwrap(),
    ]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{text}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(
        text.contains("nodes") && text.contains("components"),
        "{text}"
    );
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&out).unwrap()).unwrap();
    let n = v["summary"]["nodes"].as_u64().unwrap();
    assert_eq!(v["nodes"].as_array().unwrap().len() as u64, n);
    assert!(text.contains(&format!("{n} nodes")), "{text}");
    assert_eq!(v["summary"]["cycle"]["found"], true, "{text}");
    // No temporary file is left behind.
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
}

#[test]
fn bad_input_is_a_clear_error() {
    for (args, needle) in [
        (vec!["graph", "--window", "-1"], "--window"),
        (vec!["graph", "--amp", "0"], "--amp"),
        (vec!["graph", "--max-nodes", "0"], "--max-nodes"),
        (vec!["graph", "--size", "2"], "size"),
        (vec!["graph", "--prep", "old"], "--prep"),
        (vec!["graph", "--format", "xml"], "xml"),
        (vec!["graph", "--max-nodes", "1000000000"], "GB"),
        (vec!["graph", "--window", "1e9"], "window"),
    ] {
        let o = qmep(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
    let o = qmep(&[
        "graph",
        "--size",
        "4",
        "--window",
        "0.02",
        "--out",
        "/nonexistent-dir/g.json",
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("/nonexistent-dir/g.json"));
}
