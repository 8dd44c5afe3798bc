//! Bad settings and bad checkpoints are clear errors, never panics.

use ga::{Bounds, Checkpoint, Convergence, Ga, GaConfig, GaError};

fn fitness(g: &[f64], _seed: u64) -> Result<f64, String> {
    Ok(g[0])
}

#[test]
fn invalid_settings_are_named() {
    let bounds = Bounds::new(vec![(0.0, 1.0)]).unwrap();
    let err = |config: GaConfig| {
        Ga::new(config, bounds.clone(), "p")
            .unwrap_err()
            .to_string()
    };
    assert!(
        err(GaConfig {
            population: 1,
            ..GaConfig::default()
        })
        .contains("at least 2")
    );
    assert!(
        err(GaConfig {
            crossover_probability: 1.2,
            ..GaConfig::default()
        })
        .contains("crossover probability")
    );
    assert!(
        err(GaConfig {
            mutation_probability: -0.1,
            ..GaConfig::default()
        })
        .contains("mutation probability")
    );
    assert!(
        err(GaConfig {
            mutation_probability: f64::NAN,
            ..GaConfig::default()
        })
        .contains("mutation probability")
    );
    assert!(
        err(GaConfig {
            generations: 0,
            ..GaConfig::default()
        })
        .contains("generations")
    );
    let conv = Convergence {
        epsilon: f64::NAN,
        window: 10,
    };
    assert!(
        err(GaConfig {
            convergence: conv,
            ..GaConfig::default()
        })
        .contains("epsilon")
    );
    assert!(matches!(
        Bounds::new(vec![(1.0, 0.0)]),
        Err(GaError::InvalidBounds { gene: 0, .. })
    ));
    assert!(matches!(
        Bounds::new(vec![(0.0, 1.0), (0.0, f64::NAN)]),
        Err(GaError::InvalidBounds { gene: 1, .. })
    ));
}

fn checkpointed_run() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let config = GaConfig {
        population: 10,
        generations: 2,
        ..GaConfig::default()
    };
    let ga = Ga::new(config, Bounds::new(vec![(0.0, 1.0)]).unwrap(), "p").unwrap();
    ga.run(&fitness, Some(dir.path()), &mut |_| {}).unwrap();
    dir
}

fn checkpoint_path(dir: &tempfile::TempDir) -> std::path::PathBuf {
    dir.path().join(ga::checkpoint::FILE_NAME)
}

#[test]
fn a_truncated_checkpoint_is_corrupt() {
    let dir = checkpointed_run();
    let text = std::fs::read(checkpoint_path(&dir)).unwrap();
    std::fs::write(checkpoint_path(&dir), &text[..text.len() / 2]).unwrap();
    let err = Ga::resume("p", &fitness, dir.path(), &mut |_| {}).unwrap_err();
    assert!(matches!(err, GaError::CorruptCheckpoint { .. }), "{err}");
}

#[test]
fn an_edited_checkpoint_is_corrupt() {
    let dir = checkpointed_run();
    let mut cp = Checkpoint::read(dir.path()).unwrap();
    cp.population.pop();
    cp.write(dir.path()).unwrap();
    let err = Ga::resume("p", &fitness, dir.path(), &mut |_| {}).unwrap_err();
    assert!(err.to_string().contains("individuals"), "{err}");
    let dir = checkpointed_run();
    let mut cp = Checkpoint::read(dir.path()).unwrap();
    cp.population[0].genes[0] = 7.0;
    cp.write(dir.path()).unwrap();
    assert!(matches!(
        Ga::resume("p", &fitness, dir.path(), &mut |_| {}),
        Err(GaError::CorruptCheckpoint { .. })
    ));
}

#[test]
fn a_foreign_checkpoint_is_refused() {
    let dir = checkpointed_run();
    let err = Ga::resume("another problem", &fitness, dir.path(), &mut |_| {}).unwrap_err();
    assert!(matches!(err, GaError::ForeignCheckpoint { .. }), "{err}");
    std::fs::write(
        checkpoint_path(&dir),
        r#"{"format": "something else", "version": 1}"#,
    )
    .unwrap();
    let err = Ga::resume("p", &fitness, dir.path(), &mut |_| {}).unwrap_err();
    assert!(matches!(err, GaError::ForeignCheckpoint { .. }), "{err}");
}

#[test]
fn a_missing_or_unwritable_folder_is_an_io_error() {
    let err = Ga::resume(
        "p",
        &fitness,
        std::path::Path::new("/nonexistent/run"),
        &mut |_| {},
    )
    .unwrap_err();
    assert!(matches!(err, GaError::Io { .. }), "{err}");
    let config = GaConfig {
        population: 4,
        generations: 1,
        ..GaConfig::default()
    };
    let ga = Ga::new(config, Bounds::new(vec![(0.0, 1.0)]).unwrap(), "p").unwrap();
    let err = ga
        .run(
            &fitness,
            Some(std::path::Path::new("/nonexistent/run")),
            &mut |_| {},
        )
        .unwrap_err();
    assert!(err.to_string().contains("/nonexistent/run"), "{err}");
}
