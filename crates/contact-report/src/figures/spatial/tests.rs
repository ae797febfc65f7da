//! The spatial figures of the cube in the corner, read back as XML.

use super::{PER_PAGE, formation_atlas, formation_contiguity};
use contact_spatial::{Formation, Formations, Search, SpatialTask};
use nalgebra::Isometry3;
use roxmltree::{Document, Node};
use std::collections::BTreeSet;
use std::sync::OnceLock;

fn cube() -> &'static (SpatialTask, Formations) {
    static CUBE: OnceLock<(SpatialTask, Formations)> = OnceLock::new();
    CUBE.get_or_init(|| {
        // compiled in: this crate opens no file, not even in its tests
        let text = include_str!("../../../../../data/tasks/cube-corner.toml");
        let task = SpatialTask::from_toml_str(text, "cube-corner.toml").expect("a valid task");
        let formations = Formations::derive(&task, Search::default());
        (task, formations)
    })
}

/// The values of attribute `name` on `node` and every element under it.
fn values<'a>(node: Node<'a, '_>, name: &str) -> BTreeSet<&'a str> {
    node.descendants()
        .filter_map(|n| n.attribute(name))
        .collect()
}

/// Every formation has a panel, once, on the page its number says, its
/// hover title its full name; every contact of it is marked on the part
/// and every environment feature it touches is marked too; the part shows
/// the three faces a cube turns to the eye.
#[test]
fn every_formation_of_the_cube_is_drawn_with_its_touching_features_marked() {
    let (task, formations) = cube();
    let n = formations.list.len();
    assert_eq!(
        n, 252,
        "the cube's formations changed: update the figures' docs"
    );
    let pages = formation_atlas(task, formations).expect("the atlas");
    assert_eq!(pages.len(), n.div_ceil(PER_PAGE));
    let mut seen = 0;
    for (p, svg) in pages.iter().enumerate() {
        let doc =
            Document::parse(svg).unwrap_or_else(|e| panic!("page {}: invalid SVG: {e}", p + 1));
        assert_eq!(doc.root_element().tag_name().name(), "svg");
        let panels: Vec<Node> = doc
            .descendants()
            .filter(|n| n.attribute("class") == Some("formation"))
            .collect();
        assert_eq!(
            panels.len(),
            PER_PAGE.min(n - p * PER_PAGE),
            "page {}",
            p + 1
        );
        for panel in panels {
            let id = panel.attribute("id").expect("an id");
            let k: usize = id
                .strip_prefix("formation-")
                .and_then(|x| x.parse().ok())
                .expect("formation-N");
            assert_eq!((k - 1) / PER_PAGE, p, "formation {k} on page {}", p + 1);
            let name = formations.name(task, k - 1);
            let title = panel
                .children()
                .find(|c| c.has_tag_name("title"))
                .and_then(|t| t.text())
                .expect("a title");
            assert_eq!(title, format!("{k}: {name}"));
            let marked = values(panel, "data-contact");
            let features = values(panel, "data-feature");
            for &c in &formations.list[k - 1].contacts {
                let contact = task.contacts().name(c);
                assert!(marked.contains(contact), "{k}: {contact} not marked");
                let env = contact.split_once('-').map(|(_, e)| e).expect("part-env");
                assert!(features.contains(env), "{k}: {env} not tinted");
            }
            assert_eq!(
                marked.len(),
                formations.list[k - 1].contacts.len(),
                "{k}: only its contacts are marked"
            );
            let faces = panel
                .descendants()
                .filter(|n| n.attribute("class") == Some("part-face"))
                .count();
            assert_eq!(faces, 3, "{k}: a cube turns three faces to the eye");
            let caption: Vec<&str> = panel.descendants().filter_map(|n| n.text()).collect();
            assert!(
                caption.iter().any(|t| t.starts_with(&format!("{k}  ("))),
                "{k}: no caption"
            );
            seen += 1;
        }
    }
    assert_eq!(seen, n);
    // vertex A sits in the world's corner, behind the cube: drawn dashed
    let first = Document::parse(&pages[0]).expect("valid");
    let a_floor = first
        .descendants()
        .find(|n| n.attribute("data-contact") == Some("A-floor"))
        .expect("A-floor marked");
    assert!(
        a_floor.attribute("stroke-dasharray").is_some(),
        "A is hidden"
    );
}

/// The matrix has a cell on each side of the diagonal for every
/// contiguous pair, and nothing else filled.
#[test]
fn the_contiguity_matrix_has_two_cells_per_contiguous_pair() {
    let (task, formations) = cube();
    let svg = formation_contiguity(task, formations).expect("the matrix");
    let doc = Document::parse(&svg).expect("valid SVG");
    let cells: BTreeSet<(usize, usize)> = doc
        .descendants()
        .filter(|n| n.attribute("class") == Some("pair"))
        .map(|n| {
            let at = |a: &str| -> usize {
                n.attribute(a)
                    .and_then(|v| v.parse().ok())
                    .expect("a number")
            };
            (at("data-row"), at("data-col"))
        })
        .collect();
    assert_eq!(cells.len(), 2 * formations.contiguous.len());
    for &(a, b) in &formations.contiguous {
        assert!(cells.contains(&(a + 1, b + 1)) && cells.contains(&(b + 1, a + 1)));
    }
    assert!(svg.contains("252 formations, 939 contiguous pairs"));
}

/// A formation without a witness, or with a contact outside the task's
/// table, is an error, not a panic; so is a task with none.
#[test]
fn bad_formations_are_errors() {
    let (task, _) = cube();
    let bad = |contacts: Vec<usize>, witnesses: Vec<Isometry3<f64>>| Formations {
        list: vec![Formation::nominal(contacts, witnesses)],
        contiguous: BTreeSet::new(),
    };
    let e = formation_atlas(task, &bad(vec![0], vec![])).expect_err("no witness");
    assert!(e.to_string().contains("no witness"), "{e}");
    let e = formation_atlas(task, &bad(vec![999], vec![Isometry3::identity()]))
        .expect_err("no such contact");
    assert!(e.to_string().contains("contact 999"), "{e}");
    let none = Formations {
        list: vec![],
        contiguous: BTreeSet::new(),
    };
    assert!(formation_atlas(task, &none).is_err());
    assert!(formation_contiguity(task, &none).is_err());
    let mut pair = bad(vec![0], vec![Isometry3::identity()]);
    pair.contiguous.insert((0, 5));
    assert!(formation_contiguity(task, &pair).is_err());
}

/// The cube over a pyramid's apex (a convex vertex: face-on-vertex
/// contacts) and the square peg (edge-on-edge contacts at the hole's
/// lips): a part edge on a lip is drawn as a thick line, a part face on
/// the apex as a tinted polygon, and the lip and the apex are marked too.
#[test]
fn every_kind_of_contact_is_marked() {
    let corner = include_str!("../../../../../data/tasks/cube-corner.toml");
    let start = corner.find("[[obstacle]]").expect("an obstacle");
    let end = corner.find("[uncertainty]").expect("the bounds");
    let pyramid = "[[obstacle]]\nname = \"pyramid\"\n\
        vertices = [[25.0, 25.0, -2.0], [5.0, 5.0, -22.0], [45.0, 5.0, -22.0], [45.0, 45.0, -22.0], [5.0, 45.0, -22.0]]\n\
        names = [\"apex\", \"p1\", \"p2\", \"p3\", \"p4\"]\n\
        faces = [[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 1]]\n\
        face_names = [\"s1\", \"s2\", \"s3\", \"s4\"]\n\n";
    let over_apex = format!("{}{pyramid}{}", &corner[..start], &corner[end..]);
    let peg = include_str!("../../../../../data/tasks/square-peg.toml");
    for (text, file) in [(over_apex.as_str(), "over-apex"), (peg, "square-peg")] {
        let task = SpatialTask::from_toml_str(text, file).expect("a valid task");
        let table = task.contacts();
        let (vf, ee, fv) = table.counts();
        // a formation of each kind the task has, drawn at the pose with the
        // grasp point at the region's centre (the figure draws what it is given)
        let c = task.sampling().centre() - task.grasp();
        let pose = Isometry3::translation(c.x, c.y, c.z);
        let picks: Vec<usize> = [(0, vf), (vf, ee), (vf + ee, fv)]
            .iter()
            .filter(|(_, n)| *n > 0)
            .map(|(first, _)| *first)
            .collect();
        let formations = Formations {
            list: picks
                .iter()
                .map(|&c| Formation::nominal(vec![c], vec![pose]))
                .collect(),
            contiguous: BTreeSet::from([(0, 1)]),
        };
        let pages = formation_atlas(&task, &formations).expect("the atlas");
        let doc = Document::parse(&pages[0]).expect("valid SVG");
        let features = values(doc.root_element(), "data-feature");
        for &c in &picks {
            let name = table.name(c);
            let marks: Vec<Node> = doc
                .descendants()
                .filter(|n| n.attribute("data-contact") == Some(name))
                .collect();
            assert!(!marks.is_empty(), "{file}: {name} not marked");
            let tag = if c < vf {
                "circle"
            } else if c < vf + ee {
                "line"
            } else {
                "polygon"
            };
            assert!(marks.iter().all(|n| n.has_tag_name(tag)), "{file}: {name}");
            let env = name.split_once('-').map(|(_, e)| e).expect("part-env");
            assert!(features.contains(env), "{file}: {env} not marked");
        }
        let matrix = formation_contiguity(&task, &formations).expect("the matrix");
        assert!(matrix.contains("1 contiguous pair"), "{file}");
    }
}
