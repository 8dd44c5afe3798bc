//! Malformed robot descriptions and terrain files are typed errors that name the element at
//! fault, never panics.

mod common;

use nao_sim::{Error, ObstacleCourse, Physics, RobotModel, SimOptions, Simulation, nao};

/// The built-in URDF with one substring replaced (which must occur).
fn nao_with(from: &str, to: &str) -> String {
    let urdf = nao::urdf_string();
    assert!(urdf.contains(from), "`{from}` not in the URDF");
    urdf.replacen(from, to, 1)
}

const KNEE: &str = r#"<joint name="LKneePitch" type="revolute"><parent link="LThigh"/>"#;

#[test]
fn text_that_is_not_xml_is_a_syntax_error() {
    let err = RobotModel::from_str("this is { not xml").unwrap_err();
    assert!(matches!(err, Error::UrdfSyntax { .. }), "{err:?}");
}

#[test]
fn a_joint_whose_parent_link_does_not_exist_names_the_joint_and_the_link() {
    let urdf = nao_with(
        KNEE,
        r#"<joint name="LKneePitch" type="revolute"><parent link="LFemur"/>"#,
    );
    match RobotModel::from_str(&urdf).unwrap_err() {
        Error::UnknownLink { joint, role, link } => {
            assert_eq!(
                (joint.as_str(), role, link.as_str()),
                ("LKneePitch", "parent", "LFemur")
            );
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_cycle_is_reported_with_its_links() {
    let urdf = r#"<robot name="loop">
      <link name="a"/><link name="b"/><link name="c"/>
      <joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>
      <joint name="bc" type="fixed"><parent link="b"/><child link="c"/></joint>
      <joint name="ca" type="fixed"><parent link="c"/><child link="a"/></joint>
    </robot>"#;
    match RobotModel::from_str(urdf).unwrap_err() {
        Error::NotATree { detail } => assert!(detail.contains("cycle"), "{detail}"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_link_with_two_parents_names_both_joints() {
    let urdf = r#"<robot name="two">
      <link name="a"/><link name="b"/><link name="c"/>
      <joint name="ac" type="fixed"><parent link="a"/><child link="c"/></joint>
      <joint name="bc" type="fixed"><parent link="b"/><child link="c"/></joint>
    </robot>"#;
    match RobotModel::from_str(urdf).unwrap_err() {
        Error::MultipleParents {
            link,
            first,
            second,
        } => {
            assert_eq!(
                (link.as_str(), first.as_str(), second.as_str()),
                ("c", "ac", "bc")
            );
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_negative_mass_names_the_link() {
    let urdf = nao_with(r#"<mass value="0.38968"/>"#, r#"<mass value="-0.38968"/>"#);
    match RobotModel::from_str(&urdf).unwrap_err() {
        Error::NegativeMass { link, mass } => {
            assert_eq!((link.as_str(), mass), ("LThigh", -0.38968))
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_singular_inertia_names_the_link() {
    let urdf = nao_with(r#"<inertia ixx="0.000509844""#, r#"<inertia ixx="0""#);
    match RobotModel::from_str(&urdf).unwrap_err() {
        Error::BadInertia { link, .. } => assert_eq!(link, "LThigh"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn inverted_limits_name_the_joint() {
    let urdf = nao_with(
        r#"<limit lower="-0.0923279" upper="2.11255""#,
        r#"<limit lower="2.11255" upper="-0.0923279""#,
    );
    match RobotModel::from_str(&urdf).unwrap_err() {
        Error::BadLimits { joint, .. } => assert_eq!(joint, "LKneePitch"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_nan_names_the_element_and_the_field() {
    let urdf = nao_with(
        r#"<child link="LTibia"/><origin xyz="0 0 -0.1""#,
        r#"<child link="LTibia"/><origin xyz="0 NaN -0.1""#,
    );
    match RobotModel::from_str(&urdf).unwrap_err() {
        Error::NotFinite { element, field } => {
            assert!(element.contains("LKneePitch"), "{element}");
            assert_eq!(field, "origin xyz");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_missing_walking_joint_is_named_when_the_simulation_is_built() {
    let urdf = nao_with(r#"<joint name="LKneePitch""#, r#"<joint name="LKnee""#);
    let model = RobotModel::from_str(&urdf).expect("still a valid URDF");
    match Simulation::new(&model, common::walk_options()).unwrap_err() {
        Error::MissingJoint { joint } => assert_eq!(joint, "LKneePitch"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_mesh_collision_is_refused_with_the_link_name() {
    let urdf = nao_with(
        r#"<geometry><sphere radius="0.06"/></geometry>"#,
        r#"<geometry><mesh filename="head.stl"/></geometry>"#,
    );
    match RobotModel::from_str(&urdf).unwrap_err() {
        Error::BadGeometry { link, detail } => {
            assert_eq!(link, "Head");
            assert!(detail.contains("head.stl"));
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn an_unknown_obstacle_shape_is_named() {
    let err = ObstacleCourse::from_json(
        r#"{"obstacles": [{"shape": "hexagonal", "x": 0.3, "height": 0.01}]}"#,
    )
    .unwrap_err();
    match err {
        Error::TerrainSyntax { message } => assert!(message.contains("hexagonal"), "{message}"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_negative_obstacle_size_names_the_obstacle_and_the_field() {
    let err = ObstacleCourse::from_json(
        r#"{"obstacles": [{"shape": "round", "x": 0.3, "height": 0.01},
                          {"shape": "rectangular", "x": 0.5, "height": 0.01, "width": -0.02}]}"#,
    )
    .unwrap_err();
    match err {
        Error::BadObstacle {
            index,
            field,
            value,
        } => assert_eq!((index, field, value), (1, "width", -0.02)),
        other => panic!("{other:?}"),
    }
}

#[test]
fn bad_simulation_options_are_named() {
    let model = nao::model().unwrap();
    let err = Simulation::new(
        &model,
        SimOptions {
            physics: Physics {
                dt: -0.01,
                ..Physics::default()
            },
            ..SimOptions::default()
        },
    )
    .unwrap_err();
    assert!(
        matches!(err, Error::BadOption { option: "dt", .. }),
        "{err:?}"
    );
    let nan_pose = SimOptions {
        initial_pose: vec![("LKneePitch".into(), f32::NAN)],
        ..SimOptions::default()
    };
    let err = Simulation::new(&model, nan_pose).unwrap_err();
    assert!(matches!(err, Error::NotFinite { .. }), "{err:?}");
    // The control period must be a whole number of physics steps.
    for (dt, period) in [(0.015, 0.01), (0.003, 0.01), (0.002, f32::NAN)] {
        let err = Simulation::new(
            &model,
            SimOptions {
                physics: Physics {
                    dt,
                    control_period_s: period,
                    ..Physics::default()
                },
                ..SimOptions::default()
            },
        )
        .unwrap_err();
        assert!(
            matches!(
                err,
                Error::BadOption {
                    option: "control_period_s",
                    ..
                }
            ),
            "{dt} {period}: {err:?}"
        );
    }
    for (option, bad) in [
        (
            "stall_torques",
            SimOptions {
                stall_torques: vec![("LKneePitch".into(), -1.0)],
                ..SimOptions::default()
            },
        ),
        (
            "armature",
            SimOptions {
                physics: Physics {
                    armature: f32::NAN,
                    ..Physics::default()
                },
                ..SimOptions::default()
            },
        ),
    ] {
        let err = Simulation::new(&model, bad).unwrap_err();
        assert!(
            matches!(err, Error::BadOption { option: o, .. } if o == option),
            "{option}: {err:?}"
        );
    }
}
