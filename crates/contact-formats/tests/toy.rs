//! The formats on a sample that is not planar (`contact_core::toy`: a
//! two-column record, a gap and a force, with a one-column command, states
//! numbered 10, 20, 30): sample files and trajectory files written and read
//! back, errors that name the line and the column, and the atomic writer.
//! The columns, units and the `cmd_` prefix come from the record.

use contact_core::toy::{Approach, Chain, Gap};
use contact_core::{Labelled, StateIndex};
use contact_formats::files::{FileError, write_atomic, write_atomic_with};
use contact_formats::sample_csv::{
    FormatError, SampleLine, SampleReader, SampleWriter, command_columns, read_labelled,
    read_labelled_skipping, read_samples,
};
use contact_formats::trajectory_csv::{self, TrajectoryStep, TrajectoryWriter};
use contact_formats::{Columns, Field};

fn read(text: &str) -> Result<Vec<SampleLine<Gap>>, FormatError> {
    SampleReader::<_, Gap>::with_states(text.as_bytes(), &Chain)?.collect()
}

/// A toy truth: the actual gap (mm) and the surface touched, by name.
struct Surface {
    true_gap: f64,
    surface: &'static str,
}

impl Columns for Surface {
    const NAMES: &'static [&'static str] = &["true_gap", "surface"];

    fn fields(&self, field: &mut dyn FnMut(Field<'_>)) {
        field(Field::Number(self.true_gap));
        field(Field::Text(self.surface));
    }
}

fn samples() -> Vec<(StateIndex, Gap, Surface)> {
    vec![
        (
            StateIndex(0),
            Gap {
                gap: 3.25,
                force: 0.0,
            },
            Surface {
                true_gap: 3.2,
                surface: "none",
            },
        ),
        (
            StateIndex(2),
            Gap {
                gap: -0.1,
                force: 0.1 + 0.2,
            },
            Surface {
                true_gap: -1e-7,
                surface: "floor, west",
            },
        ),
    ]
}

#[test]
fn a_sample_file_of_two_columns_is_written_and_read_back_exactly() {
    for truth in [false, true] {
        let mut w = SampleWriter::<_, Gap, Surface>::new(Vec::new(), &Chain, truth).unwrap();
        for (state, sensed, t) in &samples() {
            w.write(*state, sensed, Some(t)).unwrap();
        }
        let bytes = w.finish().unwrap();
        let text = String::from_utf8(bytes.clone()).unwrap();
        let expected = if truth {
            "state,gap,force,true_gap,surface\n10,3.25,0,3.2,none\n\
             30,-0.1,0.30000000000000004,-0.0000001,\"floor, west\"\n"
        } else {
            "state,gap,force\n10,3.25,0\n30,-0.1,0.30000000000000004\n"
        };
        assert_eq!(text, expected);
        let back = read_samples::<Gap, _>(&bytes[..], &Chain).unwrap();
        assert_eq!(back.len(), 2);
        for (k, (r, (state, sensed, _))) in back.iter().zip(samples()).enumerate() {
            assert_eq!(r.line, k + 1);
            assert_eq!(r.state, Some(state));
            assert_eq!(r.sensed, sensed, "bit-exact round trip");
            assert_eq!((r.episode, r.command), (None, None));
        }
        let labelled = read_labelled::<Gap, _>(&bytes[..], &Chain).unwrap();
        assert_eq!(
            labelled[1],
            Labelled {
                state: StateIndex(2),
                sensed: samples()[1].1
            }
        );
    }
}

#[test]
fn a_writer_with_truth_leaves_the_truth_fields_empty_without_one() {
    let mut w = SampleWriter::<_, Gap, Surface>::new(Vec::new(), &Chain, true).unwrap();
    w.write(
        StateIndex(1),
        &Gap {
            gap: 1.0,
            force: 2.0,
        },
        None,
    )
    .unwrap();
    let bytes = w.finish().unwrap();
    assert_eq!(bytes, b"state,gap,force,true_gap,surface\n20,1,2,,\n");
    assert_eq!(read_samples::<Gap, _>(&bytes[..], &Chain).unwrap().len(), 1);
}

/// A toy trajectory step's own columns: its mark.
struct Mark(&'static str);

impl Columns for Mark {
    const NAMES: &'static [&'static str] = &["mark"];

    fn fields(&self, field: &mut dyn FnMut(Field<'_>)) {
        field(Field::Text(self.0));
    }
}

#[test]
fn a_trajectory_file_of_two_columns_is_written_and_read_back_with_its_commands() {
    assert_eq!(
        trajectory_csv::header::<Gap, Mark>(),
        ["episode", "t", "state", "gap", "force", "cmd_speed", "mark"]
    );
    let steps = [
        (0, 0.001, None, 2.0, 0.0, 1.5, "free"),
        (0, 0.002, Some(StateIndex(1)), 0.0, 0.5, 1.5, "contact"),
        (1, 0.001, Some(StateIndex(2)), -0.25, 4.0, -1.0, "contact"),
    ];
    let mut w = TrajectoryWriter::<_, Gap, Mark>::new(Vec::new(), &Chain).unwrap();
    for &(episode, t, state, gap, force, speed, mark) in &steps {
        let row = TrajectoryStep {
            t,
            state,
            sensed: &Gap { gap, force },
            command: &Approach { speed },
            columns: &Mark(mark),
        };
        w.write(episode, &row).unwrap();
    }
    let bytes = w.finish();
    assert_eq!(
        String::from_utf8(bytes.clone()).unwrap(),
        "episode,t,state,gap,force,cmd_speed,mark\n\
         0,0.001,,2,0,1.5,free\n\
         0,0.002,20,0,0.5,1.5,contact\n\
         1,0.001,30,-0.25,4,-1,contact\n"
    );
    let r = read_samples::<Gap, _>(&bytes[..], &Chain).unwrap();
    for (r, &(episode, _, state, gap, force, speed, _)) in r.iter().zip(&steps) {
        assert_eq!(r.episode, Some(episode as u64));
        assert_eq!(r.state, state);
        assert_eq!(r.sensed, Gap { gap, force });
        assert_eq!(r.command, Some(Approach { speed }));
    }
    let (labelled, skipped) = read_labelled_skipping::<Gap, _>(&bytes[..], &Chain).unwrap();
    assert_eq!(
        (labelled.len(), skipped),
        (2, 1),
        "the free step has no state"
    );
}

#[test]
fn a_two_column_file_reads_with_its_command_and_states() {
    assert_eq!(command_columns::<Gap>(), ["cmd_speed"]);
    let r =
        read("episode,force,state,gap,cmd_speed,other\n0,2.5,20,-0.1,1.5,x\n0,0,,3,0,y\n").unwrap();
    assert_eq!(r.len(), 2);
    assert_eq!(
        r[0].sensed,
        Gap {
            gap: -0.1,
            force: 2.5
        }
    );
    assert_eq!(r[0].state, Some(StateIndex(1)));
    assert_eq!(r[0].command, Some(Approach { speed: 1.5 }));
    assert_eq!(r[0].episode, Some(0));
    assert_eq!(r[1].state, None);
    assert!(r[1].labelled().is_none());
}

#[test]
fn the_errors_name_the_records_columns_units_and_numbers() {
    let e = read("gap,state\n1,10\n").unwrap_err().to_string();
    assert!(
        e.contains("`force` is missing") && e.contains("gap,force"),
        "{e}"
    );
    let e = read("gap,force\n1,inf\n").unwrap_err().to_string();
    assert!(
        e.contains("column `force`") && e.contains("in N is required"),
        "{e}"
    );
    let e = read("gap,force,cmd_speed\n1,2,fast\n")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("column `cmd_speed`") && e.contains("in mm/s"),
        "{e}"
    );
    let e = read("gap,force,state\n1,2,40\n").unwrap_err().to_string();
    assert!(
        e.contains("10, 20"),
        "the allowed numbers are the graph's: {e}"
    );
}

#[test]
fn bad_lines_name_their_line_and_column_and_reading_goes_on() {
    let text = "state,gap,force\n10,1,2\n20,x,2\n\n30,1\n,0,-3\n20,1,NaN\n";
    let all: Vec<_> = SampleReader::<_, Gap>::with_states(text.as_bytes(), &Chain)
        .unwrap()
        .collect();
    assert_eq!(
        all.len(),
        5,
        "one result per data line, the blank one skipped"
    );
    assert!(all[0].is_ok() && all[3].is_ok());
    let errors: Vec<(Option<usize>, String)> = all
        .iter()
        .filter_map(|r| r.as_ref().err())
        .map(|e| (e.line(), e.to_string()))
        .collect();
    assert_eq!(errors.len(), 3);
    let (line, m) = &errors[0];
    assert_eq!(*line, Some(2));
    assert!(
        m.starts_with("data line 2, column `gap`: \"x\" is not a number") && m.contains("in mm"),
        "{m}"
    );
    let (line, m) = &errors[1];
    assert_eq!(*line, Some(3));
    assert!(m.contains("has 2 fields, the header has 3"), "{m}");
    let (line, m) = &errors[2];
    assert_eq!(*line, Some(5));
    assert!(
        m.starts_with("data line 5, column `force`: NaN is not finite"),
        "{m}"
    );
    let e = read_labelled::<Gap, _>("state,gap,force\n,1,2\n".as_bytes(), &Chain).unwrap_err();
    assert_eq!(e.line(), Some(1));
    assert!(e.to_string().contains("column `state`: is empty"), "{e}");
}

#[test]
fn the_atomic_writer_refuses_an_existing_file_without_naming_a_remedy() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("samples.csv");
    write_atomic(&p, false, b"state,gap,force\n").unwrap();
    let e = write_atomic(&p, false, b"other").unwrap_err();
    assert!(matches!(e, FileError::Exists { .. }), "{e}");
    assert_eq!(e.to_string(), format!("{} already exists", p.display()));
    assert_eq!(std::fs::read(&p).unwrap(), b"state,gap,force\n");
    // a failing writer leaves the old file and no temporary file
    let e = write_atomic_with(&p, true, |w| {
        std::io::Write::write_all(w, b"partial")?;
        Err(std::io::Error::other("the writer failed"))
    })
    .unwrap_err();
    assert!(e.to_string().contains("the writer failed"), "{e}");
    assert_eq!(std::fs::read(&p).unwrap(), b"state,gap,force\n");
    let names: Vec<_> = std::fs::read_dir(d.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, ["samples.csv"]);
    write_atomic(&p, true, b"new").unwrap();
    assert_eq!(std::fs::read(&p).unwrap(), b"new");
}
