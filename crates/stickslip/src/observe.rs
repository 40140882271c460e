//! The one time loop and its observers.
//!
//! Every run, whatever it records, is [`Simulator::run`]: at each controller sample
//! k = 0, 1, …, n (time k T_s) it shows the state to an [`Observer`], then advances
//! one sample ([`Simulator::advance_sample`]); sample n is observed and not advanced
//! past. What a run records (the trend, profile snapshots, the energy ledger, a
//! progress bar, the fit's comparison with a record) is an observer, and several are
//! combined as a tuple, `(trend, (snapshots, progress))`, each seeing every sample in
//! that order. An observer ends the run early by answering [`Flow::Stop`] (the fit
//! stops a trial whose error already exceeds the best), and fails it by returning an
//! error (the trend checks that every cell is finite when it samples).
//!
//! ```text
//! observer.start(sim, n)
//! for k in 0..=n:
//!     match observer.observe(sim, k)?  { Stop => return Stopped { sample: k } }
//!     if k == n: break
//!     sim.advance_sample()?            // substeps × Simulator::step, then a finiteness check
//! observer.finish(sim, end)?
//! ```
//!
//! The coupled axial-torsional model ([`CoupledSimulator`]) runs in the same loop
//! ([`CoupledSimulator::run`]): an observer sees it through the `*_coupled` methods,
//! which by default show it the torsional part ([`CoupledSimulator::torsion`]), so
//! that every observer works on both; the trend and the snapshots override them to
//! record the axial quantities too.
//!
//! The loop allocates nothing itself (`tests/no_alloc.rs`); an observer that does not
//! allocate per sample keeps the whole run allocation-free.

use crate::coupled::CoupledSimulator;
use crate::error::ModelError;
use crate::solver::{Energy, EnergyLedger, Simulator};

/// What an observer asks of the loop after seeing a sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flow {
    /// Go on to the next sample.
    Continue,
    /// End the run here, after this sample (no further sample is advanced).
    Stop,
}

impl Flow {
    /// [`Flow::Stop`] if either asks to stop.
    pub fn and(self, other: Flow) -> Flow {
        if self == Flow::Stop || other == Flow::Stop {
            Flow::Stop
        } else {
            Flow::Continue
        }
    }
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum End {
    /// Every sample up to the last was observed.
    Completed,
    /// An observer answered [`Flow::Stop`] at this sample.
    Stopped {
        /// The sample (controller periods from the start) observed last.
        sample: u64,
    },
}

/// Something that watches a run at each controller sample (module docs).
pub trait Observer {
    /// Called once before the first sample, with the simulator as it starts and the
    /// number of samples the run will advance; an observer that needs the solver to
    /// keep more (the energy ledger) switches it on here.
    fn start(&mut self, sim: &mut Simulator, samples: u64) {
        let _ = (sim, samples);
    }

    /// See the state at sample `sample` (time `sample` × the controller period, the
    /// motor torque commanded at that time): record it, and say whether to go on.
    fn observe(&mut self, sim: &Simulator, sample: u64) -> Result<Flow, ModelError>;

    /// Called once after the last sample observed, also when the run was stopped
    /// (not when it failed).
    fn finish(&mut self, sim: &Simulator, end: End) -> Result<(), ModelError> {
        let _ = (sim, end);
        Ok(())
    }

    /// [`Observer::start`] of a coupled run; by default `start` with its torsional
    /// part.
    fn start_coupled(&mut self, sim: &mut CoupledSimulator, samples: u64) {
        self.start(sim.torsion_mut(), samples);
    }

    /// [`Observer::observe`] of a coupled run; by default `observe` of its torsional
    /// part.
    fn observe_coupled(&mut self, sim: &CoupledSimulator, sample: u64) -> Result<Flow, ModelError> {
        self.observe(sim.torsion(), sample)
    }

    /// [`Observer::finish`] of a coupled run; by default `finish` with its torsional
    /// part.
    fn finish_coupled(&mut self, sim: &CoupledSimulator, end: End) -> Result<(), ModelError> {
        self.finish(sim.torsion(), end)
    }
}

impl<O: Observer + ?Sized> Observer for &mut O {
    fn start(&mut self, sim: &mut Simulator, samples: u64) {
        (**self).start(sim, samples);
    }
    fn observe(&mut self, sim: &Simulator, sample: u64) -> Result<Flow, ModelError> {
        (**self).observe(sim, sample)
    }
    fn finish(&mut self, sim: &Simulator, end: End) -> Result<(), ModelError> {
        (**self).finish(sim, end)
    }
    fn start_coupled(&mut self, sim: &mut CoupledSimulator, samples: u64) {
        (**self).start_coupled(sim, samples);
    }
    fn observe_coupled(&mut self, sim: &CoupledSimulator, sample: u64) -> Result<Flow, ModelError> {
        (**self).observe_coupled(sim, sample)
    }
    fn finish_coupled(&mut self, sim: &CoupledSimulator, end: End) -> Result<(), ModelError> {
        (**self).finish_coupled(sim, end)
    }
}

/// No observer: the run only advances.
impl Observer for () {
    fn observe(&mut self, _: &Simulator, _: u64) -> Result<Flow, ModelError> {
        Ok(Flow::Continue)
    }
}

macro_rules! tuple_observer {
    ($($name:ident . $index:tt),+) => {
        /// Observers in a tuple each see every sample, in order; the run stops when
        /// any of them asks to (the others still see that sample).
        impl<$($name: Observer),+> Observer for ($($name,)+) {
            fn start(&mut self, sim: &mut Simulator, samples: u64) {
                $(self.$index.start(sim, samples);)+
            }
            fn observe(&mut self, sim: &Simulator, sample: u64) -> Result<Flow, ModelError> {
                let flow = Flow::Continue;
                $(let flow = flow.and(self.$index.observe(sim, sample)?);)+
                Ok(flow)
            }
            fn finish(&mut self, sim: &Simulator, end: End) -> Result<(), ModelError> {
                $(self.$index.finish(sim, end)?;)+
                Ok(())
            }
            fn start_coupled(&mut self, sim: &mut CoupledSimulator, samples: u64) {
                $(self.$index.start_coupled(sim, samples);)+
            }
            fn observe_coupled(
                &mut self,
                sim: &CoupledSimulator,
                sample: u64,
            ) -> Result<Flow, ModelError> {
                let flow = Flow::Continue;
                $(let flow = flow.and(self.$index.observe_coupled(sim, sample)?);)+
                Ok(flow)
            }
            fn finish_coupled(&mut self, sim: &CoupledSimulator, end: End) -> Result<(), ModelError> {
                $(self.$index.finish_coupled(sim, end)?;)+
                Ok(())
            }
        }
    };
}

tuple_observer!(A.0);
tuple_observer!(A.0, B.1);
tuple_observer!(A.0, B.1, C.2);
tuple_observer!(A.0, B.1, C.2, D.3);
tuple_observer!(A.0, B.1, C.2, D.3, E.4);

/// What the one time loop advances: the torsional [`Simulator`] or the coupled
/// [`CoupledSimulator`], each showing itself to an observer through the methods
/// meant for it.
pub(crate) trait Stepper {
    fn start_observer<O: Observer + ?Sized>(&mut self, observer: &mut O, samples: u64);
    fn show<O: Observer + ?Sized>(&self, observer: &mut O, sample: u64)
    -> Result<Flow, ModelError>;
    fn finish_observer<O: Observer + ?Sized>(
        &self,
        observer: &mut O,
        end: End,
    ) -> Result<(), ModelError>;
    fn advance_sample(&mut self) -> Result<(), ModelError>;
}

impl Stepper for Simulator<'_> {
    fn start_observer<O: Observer + ?Sized>(&mut self, observer: &mut O, samples: u64) {
        observer.start(self, samples);
    }
    fn show<O: Observer + ?Sized>(
        &self,
        observer: &mut O,
        sample: u64,
    ) -> Result<Flow, ModelError> {
        observer.observe(self, sample)
    }
    fn finish_observer<O: Observer + ?Sized>(
        &self,
        observer: &mut O,
        end: End,
    ) -> Result<(), ModelError> {
        observer.finish(self, end)
    }
    fn advance_sample(&mut self) -> Result<(), ModelError> {
        Simulator::advance_sample(self)
    }
}

impl Stepper for CoupledSimulator<'_> {
    fn start_observer<O: Observer + ?Sized>(&mut self, observer: &mut O, samples: u64) {
        observer.start_coupled(self, samples);
    }
    fn show<O: Observer + ?Sized>(
        &self,
        observer: &mut O,
        sample: u64,
    ) -> Result<Flow, ModelError> {
        observer.observe_coupled(self, sample)
    }
    fn finish_observer<O: Observer + ?Sized>(
        &self,
        observer: &mut O,
        end: End,
    ) -> Result<(), ModelError> {
        observer.finish_coupled(self, end)
    }
    fn advance_sample(&mut self) -> Result<(), ModelError> {
        CoupledSimulator::advance_sample(self)
    }
}

/// The time loop (module docs), of either simulator.
fn run_loop<S: Stepper>(
    sim: &mut S,
    samples: u64,
    observer: &mut impl Observer,
) -> Result<End, ModelError> {
    sim.start_observer(observer, samples);
    let mut end = End::Completed;
    for k in 0..=samples {
        if sim.show(observer, k)? == Flow::Stop {
            end = End::Stopped { sample: k };
            break;
        }
        if k == samples {
            break;
        }
        sim.advance_sample()?;
    }
    sim.finish_observer(observer, end)?;
    Ok(end)
}

impl Simulator<'_> {
    /// The time loop (module docs): observe sample 0, then advance and observe
    /// `samples` controller samples, or fewer if an observer stops the run.
    pub fn run(&mut self, samples: u64, observer: &mut impl Observer) -> Result<End, ModelError> {
        run_loop(self, samples, observer)
    }
}

impl CoupledSimulator<'_> {
    /// The same time loop as [`Simulator::run`], for the coupled model: observers
    /// see each sample through [`Observer::observe_coupled`].
    pub fn run(&mut self, samples: u64, observer: &mut impl Observer) -> Result<End, ModelError> {
        run_loop(self, samples, observer)
    }
}

/// Reports the fraction of the run done to `report` about 200 times a run, and 1 at
/// its end.
#[derive(Debug)]
pub struct Progress<F: FnMut(f64)> {
    report: F,
    samples: u64,
    every: u64,
}

impl<F: FnMut(f64)> Progress<F> {
    /// Report to `report`.
    pub fn new(report: F) -> Self {
        Self {
            report,
            samples: 0,
            every: 1,
        }
    }
}

impl<F: FnMut(f64)> Observer for Progress<F> {
    fn start(&mut self, _: &mut Simulator, samples: u64) {
        self.samples = samples;
        self.every = (samples / 200).max(1);
    }
    fn observe(&mut self, _: &Simulator, sample: u64) -> Result<Flow, ModelError> {
        if sample > 0 && sample < self.samples && sample.is_multiple_of(self.every) {
            (self.report)(sample as f64 / self.samples as f64);
        }
        Ok(Flow::Continue)
    }
    fn finish(&mut self, _: &Simulator, _: End) -> Result<(), ModelError> {
        (self.report)(1.0);
        Ok(())
    }
}

/// Keeps the [`EnergyLedger`] over a run: switches it on at the start (a diagnostic
/// that makes the time loop about three times slower) and holds the stored energy at
/// the start and the end, so that [`EnergyWatch::residual_j`] is the balance.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EnergyWatch {
    /// Stored energy when the run started.
    pub start: Option<Energy>,
    /// Stored energy at the last sample observed.
    pub end: Option<Energy>,
    /// The ledger at the last sample observed.
    pub ledger: Option<EnergyLedger>,
}

impl EnergyWatch {
    /// A watch that has seen nothing yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// The work not accounted for over the run \[J\] ([`EnergyLedger::residual_j`]),
    /// once it has finished.
    pub fn residual_j(&self) -> Option<f64> {
        let (start, end, ledger) = (self.start?, self.end?, self.ledger?);
        Some(ledger.residual_j(end.total_j() - start.total_j()))
    }
}

impl Observer for EnergyWatch {
    fn start(&mut self, sim: &mut Simulator, _: u64) {
        sim.track_energy();
        self.start = Some(sim.energy());
    }
    fn observe(&mut self, _: &Simulator, _: u64) -> Result<Flow, ModelError> {
        Ok(Flow::Continue)
    }
    fn finish(&mut self, sim: &Simulator, _: End) -> Result<(), ModelError> {
        self.end = Some(sim.energy());
        self.ledger = sim.ledger();
        Ok(())
    }
    /// The torsional ledger does not balance a coupled run (the axial fields store
    /// and dissipate energy too; its own ledger is [`CoupledSimulator::ledger`]):
    /// the watch stays empty and [`EnergyWatch::residual_j`] is `None`.
    fn start_coupled(&mut self, _: &mut CoupledSimulator, _: u64) {}
    fn finish_coupled(&mut self, _: &CoupledSimulator, _: End) -> Result<(), ModelError> {
        Ok(())
    }
}

/// Stops the run at the first sample for which `stop` is true (an event: the bit
/// sticks, a torque is reached).
#[derive(Debug)]
pub struct StopWhen<F: FnMut(&Simulator, u64) -> bool>(pub F);

impl<F: FnMut(&Simulator, u64) -> bool> Observer for StopWhen<F> {
    fn observe(&mut self, sim: &Simulator, sample: u64) -> Result<Flow, ModelError> {
        Ok(if (self.0)(sim, sample) {
            Flow::Stop
        } else {
            Flow::Continue
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Case, samples};

    fn case() -> Case {
        let mut spec = samples::uniform(1000.0, 60.0, 0.3);
        spec.simulation.cells = 50;
        Case::new(&spec).unwrap()
    }

    /// The loop observes samples 0..=n in order, advancing one sample between them.
    #[test]
    fn observes_every_sample_once_in_order() {
        let case = case();
        let mut sim = Simulator::new(&case.model, &case.numerics);
        let mut seen = Vec::new();
        let mut steps = Vec::new();
        let mut record = StopWhen(|s: &Simulator, k| {
            seen.push(k);
            steps.push(s.state().steps);
            false
        });
        assert_eq!(sim.run(20, &mut record).unwrap(), End::Completed);
        let substeps = sim.grid().substeps as u64;
        assert_eq!(seen, (0..=20).collect::<Vec<_>>());
        assert_eq!(steps, (0..=20).map(|k| k * substeps).collect::<Vec<_>>());
    }

    /// A stop ends the run after the sample it was asked at, the other observers of a
    /// tuple still see that sample, and `finish` is called.
    #[test]
    fn a_stop_ends_the_run_after_that_sample() {
        let case = case();
        let mut sim = Simulator::new(&case.model, &case.numerics);
        let mut last = 0;
        let mut reports = Vec::new();
        let mut observers = (
            StopWhen(|_: &Simulator, k| k == 7),
            StopWhen(|_: &Simulator, k| {
                last = k;
                false
            }),
            Progress::new(|f| reports.push(f)),
        );
        let end = sim.run(100, &mut observers).unwrap();
        assert_eq!(end, End::Stopped { sample: 7 });
        assert_eq!(last, 7);
        assert_eq!(sim.state().steps, 7 * sim.grid().substeps as u64);
        assert_eq!(reports.last(), Some(&1.0));
    }
}
