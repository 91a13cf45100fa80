//! The OSP Interface Specification (OSP-IS 1.0) description of an FMU's ports,
//! `<name>_OspModelDescription.xml`, which OSP tools (libcosim) read beside the `.fmu` to
//! connect systems group to group (`VariableGroupConnection` in an `OspSystemStructure.xml`).
//!
//! Per point P (names are the point's name and a suffix, unique in the file, as libcosim finds
//! nested groups by name):
//! - `P.linear_port`: `LinearMechanicalPort` of `Force` `P.linear_port.force` (P.force[1..3],
//!   inputs) and `LinearVelocity` `P.linear_port.velocity` (P.velocity[1..3], outputs);
//! - `P.linear_quasi_port`: `LinearMechanicalQuasiPort` of `Force` and `LinearDisplacement`
//!   (P.displacement[1..3]);
//! - where P has rotations, `P.angular_port` (`AngularMechanicalPort`: `Torque` P.moment[1..3],
//!   `AngularVelocity` P.angular_velocity[1..3]) and `P.angular_quasi_port`
//!   (`AngularMechanicalQuasiPort`: `Torque`, `AngularDisplacement` P.rotation[1..3]);
//! - `P.acceleration`: a `LinearAcceleration` group of P.acceleration[1..3].
//!
//! and the `Generic` groups `generalized_forces` (f[1..M]) and `principal_coordinates`
//! (p[1..M]). Every variable carries its unit, declared in `UnitDefinitions`.

use std::path::{Path, PathBuf};

use quick_xml::Writer;
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};

use super::PackagingError;
use crate::fmi::variables::{Layout, POINT_UNIT_RADIANS, POINT_UNITS, Quantity, UNITS, Variable};
use crate::model::Model;

/// The OSP-IS 1.0 namespace of `OspModelDescription`.
pub const NAMESPACE: &str = "https://open-simulation-platform.com/OspModelDescription/1.0.0";

/// The file name OSP tools look for beside `<name>.fmu`: `<name>_OspModelDescription.xml`.
pub fn file_name(name: &str) -> String {
    format!("{name}_OspModelDescription.xml")
}

/// One group of the description: its element, name and variables, or its nested groups.
enum Group {
    Variables {
        element: &'static str,
        name: String,
        variables: Vec<Variable>,
    },
    Nested {
        element: &'static str,
        name: String,
        groups: Vec<Group>,
    },
}

/// The groups of `layout`, in the order written.
fn groups(layout: &Layout) -> Vec<Group> {
    let mut out = Vec::new();
    for (point, ports) in layout.points().iter().enumerate() {
        let vars = |quantity| -> Vec<Variable> {
            (0..3)
                .map(|axis| Variable::Point {
                    point,
                    quantity,
                    axis,
                })
                .collect()
        };
        let leaf = |element, name: String, quantity| Group::Variables {
            element,
            name,
            variables: vars(quantity),
        };
        let p = &ports.name;
        let mut port = |element, suffix: &str, parts: [(&'static str, &str, Quantity); 2]| {
            let name = format!("{p}.{suffix}");
            let groups = parts
                .into_iter()
                .map(|(element, part, quantity)| leaf(element, format!("{name}.{part}"), quantity))
                .collect();
            out.push(Group::Nested {
                element,
                name,
                groups,
            });
        };
        port(
            "LinearMechanicalPort",
            "linear_port",
            [
                ("Force", "force", Quantity::Force),
                ("LinearVelocity", "velocity", Quantity::Velocity),
            ],
        );
        port(
            "LinearMechanicalQuasiPort",
            "linear_quasi_port",
            [
                ("Force", "force", Quantity::Force),
                ("LinearDisplacement", "displacement", Quantity::Displacement),
            ],
        );
        if ports.rotations {
            port(
                "AngularMechanicalPort",
                "angular_port",
                [
                    ("Torque", "moment", Quantity::Moment),
                    (
                        "AngularVelocity",
                        "angular_velocity",
                        Quantity::AngularVelocity,
                    ),
                ],
            );
            port(
                "AngularMechanicalQuasiPort",
                "angular_quasi_port",
                [
                    ("Torque", "moment", Quantity::Moment),
                    ("AngularDisplacement", "rotation", Quantity::Rotation),
                ],
            );
        }
        out.push(leaf(
            "LinearAcceleration",
            format!("{p}.acceleration"),
            Quantity::Acceleration,
        ));
    }
    let m = layout.mode_count();
    out.push(Group::Variables {
        element: "Generic",
        name: "generalized_forces".to_string(),
        variables: (0..m).map(Variable::Force).collect(),
    });
    out.push(Group::Variables {
        element: "Generic",
        name: "principal_coordinates".to_string(),
        variables: (0..m).map(Variable::P).collect(),
    });
    out
}

/// The OSP-IS description of the FMU of `model`.
pub fn model_description(model: &Model) -> String {
    let layout = Layout::with_points(model.mode_count(), &model.points);
    let groups = groups(&layout);
    let io = "writing XML into memory cannot fail";
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))
        .expect(io);
    w.write_event(Event::Start(
        BytesStart::new("OspModelDescription")
            .with_attributes([("xmlns", NAMESPACE), ("version", "1.0")]),
    ))
    .expect(io);

    // The units of the variables in the groups, in the FMU's order of units.
    let mut used = Vec::new();
    fn collect(group: &Group, out: &mut Vec<Variable>) {
        match group {
            Group::Variables { variables, .. } => out.extend(variables),
            Group::Nested { groups, .. } => groups.iter().for_each(|g| collect(g, out)),
        }
    }
    groups.iter().for_each(|g| collect(g, &mut used));
    let used: std::collections::HashSet<&str> = used.iter().map(|v| v.unit()).collect();
    let units = UNITS
        .iter()
        .map(|&(name, e)| (name, e, 0))
        .chain(
            POINT_UNITS
                .iter()
                .zip(POINT_UNIT_RADIANS)
                .map(|(&(name, e), rad)| (name, e, rad)),
        )
        .filter(|(name, ..)| used.contains(name));
    super::write_unit_definitions(&mut w, units);

    w.write_event(Event::Start(BytesStart::new("VariableGroups")))
        .expect(io);
    fn write(w: &mut Writer<Vec<u8>>, layout: &Layout, group: &Group) {
        let io = "writing XML into memory cannot fail";
        match group {
            Group::Variables {
                element,
                name,
                variables,
            } => {
                w.write_event(Event::Start(
                    BytesStart::new(*element).with_attributes([("name", name.as_str())]),
                ))
                .expect(io);
                for &v in variables {
                    let reference = layout.name(v);
                    w.write_event(Event::Empty(
                        BytesStart::new("Variable")
                            .with_attributes([("ref", reference.as_str()), ("unit", v.unit())]),
                    ))
                    .expect(io);
                }
                w.write_event(Event::End(BytesEnd::new(*element)))
                    .expect(io);
            }
            Group::Nested {
                element,
                name,
                groups,
            } => {
                w.write_event(Event::Start(
                    BytesStart::new(*element).with_attributes([("name", name.as_str())]),
                ))
                .expect(io);
                for g in groups {
                    write(w, layout, g);
                }
                w.write_event(Event::End(BytesEnd::new(*element)))
                    .expect(io);
            }
        }
    }
    for g in &groups {
        write(&mut w, &layout, g);
    }
    w.write_event(Event::End(BytesEnd::new("VariableGroups")))
        .expect(io);
    w.write_event(Event::End(BytesEnd::new("OspModelDescription")))
        .expect(io);
    let mut xml = String::from_utf8(w.into_inner()).expect("quick-xml writes UTF-8");
    xml.push('\n');
    xml
}

/// Writes the OSP-IS description of the model file `model_path` beside the FMU `fmu`:
/// `<model_identifier>_OspModelDescription.xml`, and, if the model's name differs from the
/// identifier and can be a file name, the same under `<modelName>_…` too, the name libcosim
/// looks for (it takes the modelDescription's modelName). Returns the files written.
pub fn write_beside(
    model_path: &Path,
    fmu: &Path,
    model_identifier: &str,
) -> Result<Vec<PathBuf>, PackagingError> {
    let text = std::fs::read_to_string(model_path).map_err(|error| PackagingError::ReadModel {
        path: model_path.to_path_buf(),
        error,
    })?;
    let model = Model::from_json(&text, &model_path.display().to_string())?;
    let xml = model_description(&model);
    let folder = fmu.parent().unwrap_or(Path::new(""));
    let mut names = vec![model_identifier.to_string()];
    let usable = !model.name.is_empty()
        && !model.name.contains(['/', '\\', '\0'])
        && model.name != "."
        && model.name != "..";
    if usable && model.name != model_identifier {
        names.push(model.name.clone());
    }
    let mut written = Vec::new();
    for name in names {
        let path = folder.join(file_name(&name));
        std::fs::write(&path, &xml).map_err(|error| PackagingError::Write {
            path: path.clone(),
            error,
        })?;
        written.push(path);
    }
    Ok(written)
}
