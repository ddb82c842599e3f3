//! The car's roads as whole inputs: two tracks in memory, an OpenCRG grid.
//! (A CSV `x,z_left,z_right` streams through [`super::CarRun::push_tracks`]
//! row by row: the command line reads it so.)

use envsim_envelope::ModelKind;
use envsim_formats::CrgRoad;
use envsim_ringmodel::Output;

use super::run::{CarRow, Columns};
use super::{CarResolved, CarRun, Error, WHEELS};

impl CarResolved {
    /// A run on two tracks ([`CarRun::push_tracks`]) of spacing `dx` from
    /// `x0`: [`CarResolved::run`] once the lateral position `v` is 0.
    pub fn tracks_run(&self, dx: f64, x0: f64) -> Result<CarRun, Error> {
        if self.v != 0.0 {
            return super::field(
                "v",
                "places the car on a grid road; two tracks are under its wheels already",
            );
        }
        self.run(dx, x0)
    }

    /// Runs the car on two tracks of spacing `dx` from `x0` (the left one
    /// under `fl`, `rl`; the right one under `fr`, `rr`); the lateral
    /// position `v` must be 0. Columns as [`super::run::CarRow::names`].
    pub fn run_tracks(
        &self,
        x0: f64,
        dx: f64,
        left: &[f64],
        right: &[f64],
    ) -> Result<Output, Error> {
        if left.len() != right.len() {
            return super::field(
                "road",
                format!("z_left has {} samples, z_right {}", left.len(), right.len()),
            );
        }
        let mut run = self.tracks_run(dx, x0)?;
        self.enough(&run, left.len(), dx)?;
        let mut out = Columns::new(self.column_names(), left.len());
        for (i, (l, r)) in left.iter().zip(right).enumerate() {
            if let Some(row) = run.push_tracks(x0 + i as f64 * dx, *l, *r)? {
                out.put(&row);
            }
        }
        for row in run.finish()? {
            out.put(&row);
        }
        Ok(out.output())
    }

    /// [`CarResolved::run_tracks`] on the positions `x` of the samples
    /// (uniform: `dx = x[1] − x[0]`; a sample off it is [`Error::Spacing`]).
    pub fn run_xz(&self, x: &[f64], left: &[f64], right: &[f64]) -> Result<Output, Error> {
        if x.len() != left.len() || x.len() != right.len() {
            return super::field(
                "road",
                format!(
                    "x, z_left and z_right have {}, {} and {} samples",
                    x.len(),
                    left.len(),
                    right.len()
                ),
            );
        }
        if x.len() < 2 {
            return Err(Error::TooShort {
                samples: x.len(),
                needed: 2,
                wheelbase: self.wheelbase(),
                dx: 0.0,
            });
        }
        let dx = x[1] - x[0];
        let mut run = self.tracks_run(dx, x[0])?;
        self.enough(&run, x.len(), dx)?;
        let mut out = Columns::new(self.column_names(), x.len());
        for i in 0..x.len() {
            if let Some(row) = run.push_tracks(x[i], left[i], right[i])? {
                out.put(&row);
            }
        }
        for row in run.finish()? {
            out.put(&row);
        }
        Ok(out.output())
    }

    /// Checks that `samples` cover the wheelbase and [`crate::pipeline::MIN_SAMPLES`] more.
    pub fn enough(&self, run: &CarRun, samples: usize, dx: f64) -> Result<(), Error> {
        let needed = run.first_row() as usize + crate::pipeline::MIN_SAMPLES;
        if samples < needed {
            return Err(Error::TooShort {
                samples,
                needed,
                wheelbase: self.wheelbase(),
                dx,
            });
        }
        Ok(())
    }

    /// Runs the car on an OpenCRG road: each wheel path at its lateral
    /// position ([`CarResolved::wheel_v`]) through the 2-D envelope along
    /// it, or `dec3d` across each tyre's width on the grid rows. A path off
    /// the grid is [`Error::OffGrid`].
    pub fn run_crg(&self, road: &CrgRoad) -> Result<Output, Error> {
        let mut out = Columns::new(self.column_names(), road.u().len());
        self.run_crg_each(road, |row| {
            out.put(row);
            Ok::<(), Error>(())
        })?;
        Ok(out.output())
    }

    /// [`CarResolved::run_crg`], handing each row to `f` as it is computed
    /// (memory: the grid, the envelopes' windows and the delay buffer).
    pub fn run_crg_each<E: From<Error>>(
        &self,
        road: &CrgRoad,
        mut f: impl FnMut(&CarRow) -> Result<(), E>,
    ) -> Result<(), E> {
        let u = road.u();
        let du = if u.len() > 1 { u[1] - u[0] } else { 0.0 };
        let vs = road.v();
        let (lo, hi) = (vs[0], vs[vs.len() - 1]);
        if self.envelope.model == ModelKind::Dec3d {
            let filled = road.filled().map_err(Error::from)?;
            let mut run = self.grid_run(du, u[0], vs)?;
            self.enough(&run, u.len(), du)?;
            let mut row = Vec::with_capacity(vs.len());
            for (i, &ui) in u.iter().enumerate() {
                crate::pipeline3d::crg_row(road, filled, i, &mut row);
                if let Some(r) = run.push_row(ui, &row)? {
                    f(&r)?;
                }
            }
            for r in run.finish()? {
                f(&r)?;
            }
        } else {
            let mut paths = Vec::with_capacity(4);
            for (i, v) in self.wheel_v().into_iter().enumerate() {
                if !(v >= lo && v <= hi) {
                    return Err(Error::OffGrid {
                        wheel: WHEELS[i],
                        v,
                        u: u[0],
                        min: lo,
                        max: hi,
                    }
                    .into());
                }
                paths.push(road.profile(v).map_err(Error::from)?.1);
            }
            let mut run = self.run(du, u[0])?;
            self.enough(&run, u.len(), du)?;
            for (i, &ui) in u.iter().enumerate() {
                let z = [paths[0][i], paths[1][i], paths[2][i], paths[3][i]];
                if let Some(r) = run.push_paths(ui, z)? {
                    f(&r)?;
                }
            }
            for r in run.finish()? {
                f(&r)?;
            }
        }
        Ok(())
    }
}
