//! Bad input is a typed error naming the problem, never a panic.

use cpg_core::feedback::{PhaseResetConfig, PhaseResetter, ResetTriggerConfig, SupportDetector};
use cpg_core::network::{Node, Weight};
use cpg_core::{
    ControllerConfig, CpgController, CpgError, CpgParams, Gene, JointAngles, Network, Oscillator,
    OscillatorParams, PaperNetwork, TimeStep, Topology,
};

#[test]
fn every_gene_out_of_bounds_or_nan_is_named() {
    for gene in Gene::ALL {
        let (lo, hi) = gene.bounds();
        for bad in [lo - 0.01, hi + 0.01, f32::NAN, f32::INFINITY] {
            let mut genes = CpgParams::TABLE_4.genes();
            genes[gene.index()] = bad;
            let err = CpgParams::new(genes).unwrap_err();
            let named = match err {
                CpgError::GeneOutOfBounds { gene: g, .. }
                | CpgError::GeneNotFinite { gene: g, .. } => g,
                other => panic!("{other:?}"),
            };
            assert_eq!(named, gene);
            assert!(err.to_string().contains(gene.name()), "{err}");
        }
    }
}

#[test]
fn non_positive_time_steps_are_refused() {
    for dt in [0.0, -0.01, f32::NAN, f32::INFINITY] {
        assert!(
            matches!(TimeStep::new(dt), Err(CpgError::NonPositiveTimeStep { .. })),
            "{dt}"
        );
    }
}

#[test]
fn a_topology_referencing_a_missing_oscillator_is_refused() {
    let mut nodes: [Node; 13] = *Topology::paper().nodes();
    nodes[12].master = Some((40, Weight::Excitatory));
    let err = Topology::new(nodes, 0).unwrap_err();
    assert_eq!(
        err,
        CpgError::MissingMaster {
            node: 12,
            master: 40,
            count: 13
        }
    );
    assert!(err.to_string().contains("40"));
}

#[test]
fn invalid_oscillator_parameters_are_named() {
    let mut p = OscillatorParams::TABLE_1;
    p.tau0 = -1.0;
    assert!(matches!(
        Oscillator::new(p, 0.2),
        Err(CpgError::InvalidOscillatorParameter { name: "tau0", .. })
    ));
    let mut p = OscillatorParams::TABLE_1;
    p.w0 = f32::NAN;
    let err = Network::new(
        Topology::paper(),
        p,
        CpgParams::TABLE_4,
        JointAngles::table_2(),
    )
    .unwrap_err();
    assert!(matches!(
        err,
        CpgError::InvalidOscillatorParameter { name: "w0", .. }
    ));
    assert!(matches!(
        Oscillator::new(OscillatorParams::TABLE_1, f32::NAN),
        Err(CpgError::InvalidOscillatorParameter { name: "kf", .. })
    ));
    // Parameters that do not oscillate (no mutual inhibition) cannot be
    // phase-reset.
    let mut p = OscillatorParams::TABLE_1;
    p.w0 = 0.0;
    assert_eq!(
        PhaseResetter::new(&p, PhaseResetConfig::default()),
        Err(CpgError::NoOscillation)
    );
}

#[test]
fn invalid_controller_settings_are_named() {
    let net = || PaperNetwork::paper(CpgParams::TABLE_4);
    let bad_reset = ControllerConfig {
        reset: PhaseResetConfig {
            track_gain: 1.5,
            ..Default::default()
        },
        ..Default::default()
    };
    assert!(matches!(
        CpgController::new(net(), bad_reset),
        Err(CpgError::InvalidControllerParameter {
            name: "track_gain",
            ..
        })
    ));
    let bad_trigger = ControllerConfig {
        trigger: ResetTriggerConfig {
            tolerance: f32::NAN,
            ..Default::default()
        },
        ..Default::default()
    };
    assert!(matches!(
        CpgController::new(net(), bad_trigger),
        Err(CpgError::InvalidControllerParameter {
            name: "tolerance",
            ..
        })
    ));
    assert!(SupportDetector::new(-1.0, 5.0).is_err());
    let mut fixed = JointAngles::table_2();
    fixed.0[0] = f32::NAN;
    assert!(
        Network::new(
            Topology::paper(),
            OscillatorParams::TABLE_1,
            CpgParams::TABLE_4,
            fixed
        )
        .is_err()
    );
}

#[test]
fn parameters_from_json_are_validated() {
    let good = serde_json::to_string(&CpgParams::TABLE_4).unwrap();
    assert_eq!(
        serde_json::from_str::<CpgParams>(&good).unwrap(),
        CpgParams::TABLE_4
    );
    let bad = good.replace("\"GAIN2\":0.18665", "\"GAIN2\":7.0");
    let err = serde_json::from_str::<CpgParams>(&bad)
        .unwrap_err()
        .to_string();
    assert!(err.contains("GAIN2"), "{err}");
    let missing = good.replace("\"BIAS4\":1.4797", "\"BIAS5\":1.4797");
    assert!(serde_json::from_str::<CpgParams>(&missing).is_err());
}
