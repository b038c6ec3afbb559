//! Long computations without the GIL, stopped by Ctrl-C.
//!
//! The computation runs on a scoped worker thread while the calling thread, the GIL released,
//! waits for it and every `TICK` takes the GIL back to run Python's signal handlers. When one
//! raises (`KeyboardInterrupt` for Ctrl-C), a stop flag is set; the model the computation uses
//! is wrapped in `Interruptible`, whose right-hand side is then NaN, so the integrator fails at
//! its next stage and the computation ends within a step. The analysis needs no hook of its own.

use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use sleigh_generated::{Model, ModelInfo, Parts};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Condvar, Mutex};
use std::time::Duration;

/// How often the waiting thread checks for signals.
const TICK: Duration = Duration::from_millis(20);

/// `inner`, whose derivatives become NaN once `stop` is set. Every other method delegates, so
/// the numbers are those of `inner` bit for bit.
pub struct Interruptible<'a, M: Model + ?Sized> {
    pub inner: Box<M>,
    pub stop: &'a AtomicBool,
}

impl<M: Model + ?Sized> Interruptible<'_, M> {
    fn stopped(&self, out: &mut [f64]) -> bool {
        let stop = self.stop.load(Ordering::Relaxed);
        if stop {
            out.fill(f64::NAN);
        }
        stop
    }
}

impl<M: Model + ?Sized> Model for Interruptible<'_, M> {
    fn info(&self) -> &ModelInfo {
        self.inner.info()
    }
    fn dim(&self) -> usize {
        self.inner.dim()
    }
    fn params(&self) -> &[f64] {
        self.inner.params()
    }
    fn set_params(&mut self, values: &[f64]) {
        self.inner.set_params(values)
    }
    fn set_param(&mut self, index: usize, value: f64) {
        self.inner.set_param(index, value)
    }
    fn parts(&self) -> Parts {
        self.inner.parts()
    }
    fn set_parts(&mut self, parts: Parts) {
        self.inner.set_parts(parts)
    }
    fn mass_matrix(&self, state: &[f64], out: &mut [f64]) {
        self.inner.mass_matrix(state, out)
    }
    fn autonomous_force(&self, state: &[f64], out: &mut [f64]) {
        self.inner.autonomous_force(state, out)
    }
    fn forcing(&self, t: f64, state: &[f64], out: &mut [f64]) {
        self.inner.forcing(t, state, out)
    }
    fn rhs(&self, t: f64, state: &[f64], out: &mut [f64]) {
        if !self.stopped(out) {
            self.inner.rhs(t, state, out)
        }
    }
    fn jacobian(&self, t: f64, state: &[f64], out: &mut [f64]) {
        if !self.stopped(out) {
            self.inner.jacobian(t, state, out)
        }
    }
    fn rhs_and_jacobian(&self, t: f64, state: &[f64], rhs: &mut [f64], jac: &mut [f64]) {
        if !self.stopped(rhs) {
            self.inner.rhs_and_jacobian(t, state, rhs, jac)
        }
    }
    fn param_jacobian(&self, t: f64, state: &[f64], out: &mut [f64]) {
        self.inner.param_jacobian(t, state, out)
    }
    fn param_derivative(&self, t: f64, state: &[f64], rhs: &[f64], index: usize, out: &mut [f64]) {
        self.inner.param_derivative(t, state, rhs, index, out)
    }
    fn rhs_jacobian_param(
        &self,
        t: f64,
        state: &[f64],
        index: usize,
        rhs: &mut [f64],
        jac: &mut [f64],
        dfdp: &mut [f64],
    ) {
        if !self.stopped(rhs) {
            self.inner.rhs_jacobian_param(t, state, index, rhs, jac, dfdp)
        }
    }
    fn energy(&self, state: &[f64]) -> f64 {
        self.inner.energy(state)
    }
    fn energy_at(&self, t: f64, state: &[f64]) -> f64 {
        self.inner.energy_at(t, state)
    }
    fn energy_gradient(&self, state: &[f64], out: &mut [f64]) {
        self.inner.energy_gradient(state, out)
    }
    fn energy_hessian(&self, state: &[f64], out: &mut [f64]) {
        self.inner.energy_hessian(state, out)
    }
    fn power(&self, t: f64, state: &[f64]) -> f64 {
        self.inner.power(t, state)
    }
    fn group_rates(&self, state: &[f64], group: &[f64], out: &mut [f64]) {
        self.inner.group_rates(state, group, out)
    }
    fn group_rates_at(&self, t: f64, state: &[f64], group: &[f64], out: &mut [f64]) {
        self.inner.group_rates_at(t, state, group, out)
    }
    fn outputs(&self, state: &[f64], group: &[f64], out: &mut [f64]) {
        self.inner.outputs(state, group, out)
    }
    fn constraint_forces(&self, t: f64, state: &[f64], group: &[f64], out: &mut [f64]) {
        self.inner.constraint_forces(t, state, group, out)
    }
}

/// Runs `job` without the GIL on a worker thread, handing it the stop flag its
/// `Interruptible` model watches; returns its result, or the exception a signal handler
/// raised (after the job has stopped).
pub fn run<T, F>(py: Python<'_>, job: F) -> PyResult<T>
where
    T: Send,
    F: FnOnce(&AtomicBool) -> T + Send,
{
    let stop = AtomicBool::new(false);
    let done: (Mutex<Option<T>>, Condvar) = (Mutex::new(None), Condvar::new());
    std::thread::scope(|scope| {
        let worker = scope.spawn(|| {
            let result = job(&stop);
            *done.0.lock().unwrap_or_else(|e| e.into_inner()) = Some(result);
            done.1.notify_all();
        });
        let mut interrupted = None;
        loop {
            let finished = py.detach(|| {
                let slot = done.0.lock().unwrap_or_else(|e| e.into_inner());
                let (slot, _) = done
                    .1
                    .wait_timeout_while(slot, TICK, |s| s.is_none())
                    .unwrap_or_else(|e| e.into_inner());
                slot.is_some()
            });
            if finished || worker.is_finished() {
                break;
            }
            if interrupted.is_none()
                && let Err(e) = py.check_signals()
            {
                stop.store(true, Ordering::Relaxed);
                interrupted = Some(e);
            }
        }
        let joined = py.detach(|| worker.join());
        if let Some(e) = interrupted {
            return Err(e);
        }
        if joined.is_err() {
            return Err(PyRuntimeError::new_err(
                "sleigh: the computation panicked (a bug: please report it with the inputs)",
            ));
        }
        let result = done.0.lock().unwrap_or_else(|e| e.into_inner()).take();
        result.ok_or_else(|| PyRuntimeError::new_err("sleigh: the computation ended without a result"))
    })
}
