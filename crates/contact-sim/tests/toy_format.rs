//! The sample reader on a sample that is not planar (`contact_core::toy`:
//! a two-column record, a gap and a force, with a one-column command,
//! states numbered 10, 20, 30). The columns, units and the `cmd_` prefix
//! come from the record.

use contact_core::toy::{Approach, Chain, Gap};
use contact_model::StateIndex;
use contact_sim::format::{FormatError, SampleReader, command_columns};

fn read(text: &str) -> Result<Vec<contact_sim::format::Record<Gap>>, FormatError> {
    SampleReader::<_, Gap>::with_states(text.as_bytes(), &Chain)?.collect()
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
