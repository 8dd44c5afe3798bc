//! The paper's CPG network: `CpgParams` (the 11 genes), `Network` and the
//! arrays of a batch run, `NetworkRun`.

use std::hint::black_box;
use std::time::Instant;

use cpg_core::{
    CpgParams, GENE_COUNT, Gene, JOINT_COUNT, Joint, JointAngles, Network, NetworkInputs,
    OscillatorState, PAPER_OSCILLATORS, PaperNetwork, Topology,
};
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays;
use crate::errors::{self, Kind};
use crate::oscillator::{self, PyOscillatorParams, params_or_default, state_from, state_values};

/// The NAOqi joint names, in the order of the targets' columns.
pub fn joint_names() -> Vec<&'static str> {
    Joint::ALL.iter().map(|j| j.name()).collect()
}

/// The gene names in chromosome order.
pub fn gene_names() -> Vec<&'static str> {
    Gene::ALL.iter().map(|g| g.name()).collect()
}

/// An `f64` narrowed to `f32`, keeping finite values finite (a huge value
/// is then reported out of bounds, not "not finite").
pub(crate) fn narrow(v: f64) -> f32 {
    let x = v as f32;
    if v.is_finite() && !x.is_finite() {
        f32::MAX.copysign(x)
    } else {
        x
    }
}

/// 11 genes in chromosome order as CPG parameters, checked: an
/// `InvalidParameterError` for a wrong count, a `GeneError` naming the gene
/// for a NaN, infinite or out-of-bounds one.
pub fn params_from_genes(genes: &[f64]) -> PyResult<CpgParams> {
    let genes: [f64; GENE_COUNT] = genes.try_into().map_err(|_| {
        errors::invalid(format!(
            "a chromosome has {GENE_COUNT} genes ({}), got {}",
            gene_names().join(", "),
            genes.len()
        ))
    })?;
    CpgParams::new(genes.map(narrow)).map_err(errors::cpg)
}

/// The 11 genes of the CPG network (`kf`, GAIN1..GAIN6, BIAS1..BIAS4), each
/// checked against Table 3's bounds on construction; immutable.
#[pyclass(name = "CpgParams", module = "nao_cpg", frozen, eq)]
#[derive(Debug, Clone, PartialEq)]
pub struct PyCpgParams {
    pub inner: CpgParams,
}

/// The genes an optional argument stands for: Table 4 when `None`.
pub fn cpg_params_or_default(p: Option<PyRef<'_, PyCpgParams>>) -> CpgParams {
    p.map_or(CpgParams::TABLE_4, |p| p.inner)
}

impl PyCpgParams {
    fn gene(key: &Bound<'_, PyAny>) -> PyResult<Gene> {
        if let Ok(name) = key.extract::<String>() {
            return Gene::from_name(&name).map_err(|_| {
                Python::attach(|py| {
                    errors::raise(
                        py,
                        Kind::Gene,
                        format!("unknown gene {name:?}; the genes are {:?}", gene_names()),
                        Some(&name),
                    )
                })
            });
        }
        let i: isize = key.extract().map_err(|_| {
            pyo3::exceptions::PyTypeError::new_err("a gene is named by a str or an int index")
        })?;
        let i = if i < 0 { i + GENE_COUNT as isize } else { i };
        usize::try_from(i)
            .ok()
            .and_then(|i| Gene::ALL.get(i).copied())
            .ok_or_else(|| pyo3::exceptions::PyIndexError::new_err("gene index out of range"))
    }
}

#[pymethods]
impl PyCpgParams {
    /// Genes from a sequence of 11 numbers in chromosome order; Table 4
    /// without one.
    #[new]
    #[pyo3(signature = (genes=None))]
    fn new(genes: Option<Vec<f64>>) -> PyResult<Self> {
        let Some(genes) = genes else {
            return Ok(Self::table_4());
        };
        Ok(Self {
            inner: params_from_genes(&genes)?,
        })
    }

    /// The values the paper's GA found (Table 4).
    #[staticmethod]
    fn table_4() -> Self {
        Self {
            inner: CpgParams::TABLE_4,
        }
    }

    /// Table 3's search bounds: an (11, 2) float64 array of `[lower, upper]`.
    #[staticmethod]
    fn bounds(py: Python<'_>) -> PyResult<Bound<'_, PyArray2<f64>>> {
        let flat: Vec<f64> = Gene::ALL
            .iter()
            .flat_map(|g| {
                let (lo, hi) = g.bounds();
                [f64::from(lo), f64::from(hi)]
            })
            .collect();
        arrays::matrix(py, flat, 2)
    }

    /// The gene names in chromosome order.
    #[classattr]
    #[allow(non_snake_case)]
    fn GENE_NAMES() -> Vec<&'static str> {
        gene_names()
    }

    /// Genes from a dict with every gene's name as key (case-insensitive).
    #[staticmethod]
    fn from_dict(py: Python<'_>, d: &Bound<'_, PyDict>) -> PyResult<Self> {
        let mut genes: [Option<f64>; GENE_COUNT] = [None; GENE_COUNT];
        for (key, value) in d.iter() {
            let gene = Self::gene(&key)?;
            genes[gene.index()] = Some(value.extract()?);
        }
        let mut full = [0.0; GENE_COUNT];
        for (gene, (slot, value)) in Gene::ALL.iter().zip(full.iter_mut().zip(genes)) {
            *slot = value.ok_or_else(|| {
                errors::raise(
                    py,
                    Kind::Gene,
                    format!("gene {gene} is missing"),
                    Some(gene.name()),
                )
            })?;
        }
        Self::new(Some(full.to_vec()))
    }

    /// Every gene by its paper name.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for g in Gene::ALL {
            d.set_item(g.name(), self.inner.get(g))?;
        }
        Ok(d)
    }

    /// The chromosome as an (11,) float32 array.
    #[getter]
    fn genes<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f32>> {
        PyArray1::from_slice(py, &self.inner.genes())
    }

    /// `k_f`.
    #[getter]
    fn kf(&self) -> f32 {
        self.inner.kf()
    }

    /// A copy with one gene (by name or index) changed, checked.
    fn with_gene(&self, gene: &Bound<'_, PyAny>, value: f64) -> PyResult<Self> {
        let gene = Self::gene(gene)?;
        let inner = self.inner.with(gene, narrow(value)).map_err(errors::cpg)?;
        Ok(Self { inner })
    }

    fn __getitem__(&self, gene: &Bound<'_, PyAny>) -> PyResult<f32> {
        Ok(self.inner.get(Self::gene(gene)?))
    }

    fn __len__(&self) -> usize {
        GENE_COUNT
    }

    fn __repr__(&self) -> String {
        let genes: Vec<String> = Gene::ALL
            .iter()
            .map(|g| format!("{}={}", g.name(), self.inner.get(*g)))
            .collect();
        format!("CpgParams({})", genes.join(", "))
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (Vec<f64>,))> {
        let genes = slf.get().inner.genes().map(f64::from).to_vec();
        Ok((slf.get_type().into_any(), (genes,)))
    }
}

/// The arrays of a network's batch run, one row after each step.
#[pyclass(name = "NetworkRun", module = "nao_cpg", frozen, get_all)]
#[derive(Debug)]
pub struct PyNetworkRun {
    /// Time after each step, s: (n,) float64.
    pub(crate) t: Py<PyArray1<f64>>,
    /// The pacemaker's output: (n,) float32.
    pub(crate) pacemaker: Py<PyArray1<f32>>,
    /// Every oscillator's output in topology order: (n, 13) float32.
    pub(crate) outputs: Py<PyArray2<f32>>,
    /// The 24 joint targets, rad, columns in `joint_names` order: (n, 24) float32.
    pub(crate) targets: Py<PyArray2<f32>>,
}

#[pymethods]
impl PyNetworkRun {
    /// The targets' column names (NAOqi joint names).
    #[getter]
    fn joint_names(&self) -> Vec<&'static str> {
        joint_names()
    }

    /// One joint's target column, by NAOqi name.
    fn target<'py>(&self, py: Python<'py>, joint: &str) -> PyResult<Bound<'py, PyAny>> {
        let j = Joint::from_name(joint).map_err(|_| {
            errors::invalid(format!(
                "unknown joint {joint:?}; the joints are {:?}",
                joint_names()
            ))
        })?;
        let targets = self.targets.bind(py).as_any();
        targets.get_item((pyo3::types::PySlice::full(py), j.index()))
    }

    fn __len__(&self, py: Python<'_>) -> usize {
        self.t.bind(py).len()
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        format!("NetworkRun(steps={})", self.t.bind(py).len())
    }
}

/// The arrays a batch run of the network fills, `steps` rows each.
#[derive(Debug)]
pub struct Columns<'py> {
    pub outputs: Bound<'py, PyArray2<f32>>,
    pub targets: Bound<'py, PyArray2<f32>>,
    pub pacemaker: Bound<'py, PyArray1<f32>>,
}

/// The mutable rows of [`Columns`], to fill without the GIL.
pub struct Rows<'a> {
    outputs: std::slice::ChunksExactMut<'a, f32>,
    targets: std::slice::ChunksExactMut<'a, f32>,
    pacemaker: std::slice::IterMut<'a, f32>,
}

impl<'a> Rows<'a> {
    /// Writes one step's output into the next row; false once full.
    #[inline]
    pub fn push(
        &mut self,
        out: &cpg_core::NetworkOutput<PAPER_OSCILLATORS>,
        pacemaker: usize,
    ) -> bool {
        match (
            self.outputs.next(),
            self.targets.next(),
            self.pacemaker.next(),
        ) {
            (Some(o), Some(t), Some(p)) => {
                o.copy_from_slice(&out.outputs);
                t.copy_from_slice(&out.targets.0);
                *p = out.outputs[pacemaker];
                true
            }
            _ => false,
        }
    }
}

/// Borrow guards of [`Columns`] for writing.
pub struct Writers<'py> {
    outputs: numpy::PyReadwriteArray2<'py, f32>,
    targets: numpy::PyReadwriteArray2<'py, f32>,
    pacemaker: numpy::PyReadwriteArray1<'py, f32>,
}

impl<'py> Columns<'py> {
    pub fn zeros(py: Python<'py>, steps: usize) -> PyResult<Self> {
        Ok(Self {
            outputs: arrays::zeros(py, &[steps, PAPER_OSCILLATORS])?,
            targets: arrays::zeros(py, &[steps, JOINT_COUNT])?,
            pacemaker: arrays::zeros(py, &[steps])?,
        })
    }

    pub fn writers(&self) -> Writers<'py> {
        Writers {
            outputs: self.outputs.readwrite(),
            targets: self.targets.readwrite(),
            pacemaker: self.pacemaker.readwrite(),
        }
    }

    /// The run's result with its times.
    pub fn finish(self, py: Python<'py>, steps: usize, dt: f32) -> PyResult<PyNetworkRun> {
        Ok(PyNetworkRun {
            t: arrays::times(py, steps, dt)?.unbind(),
            pacemaker: self.pacemaker.unbind(),
            outputs: self.outputs.unbind(),
            targets: self.targets.unbind(),
        })
    }
}

impl Writers<'_> {
    pub fn rows(&mut self) -> PyResult<Rows<'_>> {
        Ok(Rows {
            outputs: self
                .outputs
                .as_slice_mut()?
                .chunks_exact_mut(PAPER_OSCILLATORS),
            targets: self.targets.as_slice_mut()?.chunks_exact_mut(JOINT_COUNT),
            pacemaker: self.pacemaker.as_slice_mut()?.iter_mut(),
        })
    }
}

/// One step's `(outputs, targets)`.
type StepArrays<'py> = (Bound<'py, PyArray1<f32>>, Bound<'py, PyArray1<f32>>);

/// The paper's network of 13 oscillators (Fig. 3) with the given genes
/// (Table 4 by default) and oscillator parameters (Table 1 by default).
#[pyclass(name = "Network", module = "nao_cpg")]
#[derive(Debug)]
pub struct PyNetwork {
    pub inner: PaperNetwork,
}

/// A paper network from optional genes and oscillator parameters.
pub fn paper_network(
    params: Option<PyRef<'_, PyCpgParams>>,
    oscillator_params: Option<PyRef<'_, PyOscillatorParams>>,
    integrator: &str,
) -> PyResult<PaperNetwork> {
    Ok(Network::new(
        Topology::paper(),
        params_or_default(oscillator_params),
        cpg_params_or_default(params),
        JointAngles::table_2(),
    )
    .map_err(errors::cpg)?
    .with_integrator(oscillator::integrator(integrator)?))
}

/// Oscillator states from a (13, 4) array-like.
pub fn states_from(values: Vec<[f32; 4]>) -> PyResult<[OscillatorState; PAPER_OSCILLATORS]> {
    let states: [[f32; 4]; PAPER_OSCILLATORS] = values.as_slice().try_into().map_err(|_| {
        errors::invalid(format!(
            "the network has {PAPER_OSCILLATORS} oscillators, got {} states",
            values.len()
        ))
    })?;
    Ok(states.map(state_from))
}

/// Oscillator states as a (13, 4) float32 array of `[u1, v1, u2, v2]` rows.
pub fn states_array<'py>(
    py: Python<'py>,
    states: &[OscillatorState; PAPER_OSCILLATORS],
) -> PyResult<Bound<'py, PyArray2<f32>>> {
    let flat: Vec<f32> = states.iter().flat_map(state_values).collect();
    arrays::matrix(py, flat, 4)
}

#[pymethods]
impl PyNetwork {
    #[new]
    #[pyo3(signature = (params=None, oscillator_params=None, *, integrator="rk4"))]
    fn new(
        params: Option<PyRef<'_, PyCpgParams>>,
        oscillator_params: Option<PyRef<'_, PyOscillatorParams>>,
        integrator: &str,
    ) -> PyResult<Self> {
        Ok(Self {
            inner: paper_network(params, oscillator_params, integrator)?,
        })
    }

    /// The NAOqi joint names, in the order of the targets' columns.
    #[classattr]
    fn joint_names() -> Vec<&'static str> {
        joint_names()
    }

    /// The joint each oscillator drives (`None` for the pacemaker), in
    /// topology order.
    #[classattr]
    fn oscillator_joints() -> Vec<Option<&'static str>> {
        Topology::paper()
            .nodes()
            .iter()
            .map(|n| n.joint.map(Joint::name))
            .collect()
    }

    /// The pacemaker's index in topology order.
    #[classattr]
    fn pacemaker() -> usize {
        Topology::paper().pacemaker()
    }

    /// The genes; setting them keeps the state (retunes the gait online).
    #[getter]
    fn get_params(&self) -> PyCpgParams {
        PyCpgParams {
            inner: *self.inner.params(),
        }
    }

    #[setter]
    fn set_params(&mut self, params: PyRef<'_, PyCpgParams>) {
        self.inner.set_params(params.inner);
    }

    /// The oscillators' shared internal parameters.
    #[getter]
    fn oscillator_params(&self) -> PyOscillatorParams {
        PyOscillatorParams {
            inner: *self.inner.oscillator_params(),
        }
    }

    /// Every oscillator's state: a (13, 4) float32 array of
    /// `[u1, v1, u2, v2]` rows; settable from finite numbers of that shape.
    #[getter]
    fn get_states<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        states_array(py, &self.inner.states())
    }

    #[setter]
    fn set_states(&mut self, states: Vec<[f32; 4]>) -> PyResult<()> {
        self.inner
            .set_states(states_from(states)?)
            .map_err(errors::cpg)
    }

    /// One step of `dt` seconds; returns `(outputs (13,), targets (24,))`.
    #[pyo3(signature = (dt=0.01, *, bias1=None))]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        dt: f32,
        bias1: Option<f32>,
    ) -> PyResult<StepArrays<'py>> {
        let h = oscillator::time_step(dt)?;
        let inputs = open_loop(bias1)?;
        let out = self.inner.step(h, &inputs);
        Ok((
            PyArray1::from_slice(py, &out.outputs),
            PyArray1::from_slice(py, &out.targets.0),
        ))
    }

    /// Runs `steps` steps of `dt` seconds open loop (without the GIL);
    /// `bias1` replaces the BIAS1 gene as the pose controller would.
    #[pyo3(signature = (steps, dt=0.01, *, bias1=None))]
    fn run(
        &mut self,
        py: Python<'_>,
        steps: i64,
        dt: f32,
        bias1: Option<f32>,
    ) -> PyResult<PyNetworkRun> {
        let n = arrays::steps(steps)?;
        let h = oscillator::time_step(dt)?;
        let inputs = open_loop(bias1)?;
        let columns = Columns::zeros(py, n)?;
        {
            let mut writers = columns.writers();
            let mut rows = writers.rows()?;
            let net = &mut self.inner;
            let pacemaker = net.topology().pacemaker();
            arrays::without_gil(py, n, |_| {
                let out = net.step(h, &inputs);
                rows.push(&out, pacemaker);
            })?;
        }
        columns.finish(py, n, dt)
    }

    /// Puts every oscillator back to its initial state `(0.1, 0, 0, 0)`.
    fn reset(&mut self) {
        // START is finite, so this cannot fail.
        let _ = self
            .inner
            .set_states([OscillatorState::START; PAPER_OSCILLATORS]);
    }

    fn __repr__(&self) -> String {
        format!("Network(kf={})", self.inner.params().kf())
    }
}

fn open_loop(bias1: Option<f32>) -> PyResult<NetworkInputs<PAPER_OSCILLATORS>> {
    if let Some(b) = bias1
        && !b.is_finite()
    {
        return Err(errors::invalid(format!("bias1 = {b} must be finite")));
    }
    Ok(NetworkInputs {
        bias1,
        ..NetworkInputs::OPEN_LOOP
    })
}

/// Steps the paper's network (Table 4, RK4) `steps` times in a plain Rust
/// loop without the GIL and returns the seconds it took, for the benchmark
/// in `bench/`. `mode` says what the loop keeps:
/// - `"rows"`: what `Network.run` keeps, written the way it writes it (each
///   step's outputs, targets and pacemaker output into zeroed buffers
///   allocated for the run, then the times): the same loop as `run`, in
///   Rust, with no Python object;
/// - `"rows-touched"`: the same, into buffers allocated and written once
///   before the clock starts, so that their page faults do not count (the
///   strictest reference: `run` pays for its fresh arrays' pages);
/// - `"bare"`: nothing (each step's result is only `black_box`ed).
#[pyfunction]
#[pyo3(signature = (steps, dt=0.01, mode="rows"))]
pub fn _bench_rust_loop(py: Python<'_>, steps: i64, dt: f32, mode: &str) -> PyResult<f64> {
    if !matches!(mode, "rows" | "rows-touched" | "bare") {
        return Err(errors::invalid(format!(
            "mode {mode:?} is unknown: use \"rows\", \"rows-touched\" or \"bare\""
        )));
    }
    let n = arrays::steps(steps)?;
    let h = oscillator::time_step(dt)?;
    let mut net = PaperNetwork::paper(CpgParams::TABLE_4);
    let (Some(outputs), Some(targets)) =
        (n.checked_mul(PAPER_OSCILLATORS), n.checked_mul(JOINT_COUNT))
    else {
        return Err(pyo3::exceptions::PyMemoryError::new_err("too many steps"));
    };
    let inputs = NetworkInputs::OPEN_LOOP;
    let pm = net.topology().pacemaker();
    let dt = f64::from(dt);
    let mode = mode.to_owned();
    Ok(py.detach(move || {
        // Row buffers: outputs, targets, pacemaker, times.
        let fresh = || {
            (
                vec![0.0f32; outputs],
                vec![0.0f32; targets],
                vec![0.0f32; n],
                vec![0.0f64; n],
            )
        };
        let touched = (mode == "rows-touched").then(|| {
            let mut b = fresh();
            b.0.fill(black_box(1.0));
            b.1.fill(black_box(1.0));
            b.2.fill(black_box(1.0));
            b.3.fill(black_box(1.0));
            b
        });
        let started = Instant::now();
        // What the loop kept, freed after the clock stops.
        let kept: (Vec<f32>, Vec<f32>, Vec<f32>, Vec<f64>) = match mode.as_str() {
            "rows" | "rows-touched" => {
                let (mut o, mut t, mut p, mut times) = touched.unwrap_or_else(fresh);
                let rows = o
                    .chunks_exact_mut(PAPER_OSCILLATORS)
                    .zip(t.chunks_exact_mut(JOINT_COUNT))
                    .zip(p.iter_mut());
                for ((o, t), p) in rows {
                    let out = net.step(h, black_box(&inputs));
                    o.copy_from_slice(&out.outputs);
                    t.copy_from_slice(&out.targets.0);
                    *p = out.outputs[pm];
                }
                for (i, v) in times.iter_mut().enumerate() {
                    *v = (i + 1) as f64 * dt;
                }
                (o, t, p, times)
            }
            _ => {
                for _ in 0..n {
                    black_box(net.step(h, black_box(&inputs)));
                }
                Default::default()
            }
        };
        black_box(&kept);
        let elapsed = started.elapsed().as_secs_f64();
        drop(kept);
        elapsed
    }))
}
