//! The car's roads as whole inputs: two tracks in memory, an OpenCRG grid.
//! (A CSV `x,z_left,z_right` streams through [`super::CarRun::push_tracks`]
//! row by row: the command line reads it so.)

use envsim_envelope::ModelKind;
use envsim_formats::CrgRoad;
use envsim_ringmodel::Output;

use super::run::Columns;
use super::{CarResolved, CarRun, Error, WHEELS};

impl CarResolved {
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
        if self.v != 0.0 {
            return super::field(
                "v",
                "places the car on a grid road; two tracks are under its wheels already",
            );
        }
        if left.len() != right.len() {
            return super::field(
                "road",
                format!("z_left has {} samples, z_right {}", left.len(), right.len()),
            );
        }
        let mut run = self.run(dx, x0)?;
        self.enough(&run, left.len(), dx)?;
        let mut out = Columns::default();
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
        let u = road.u();
        let du = if u.len() > 1 { u[1] - u[0] } else { 0.0 };
        let vs = road.v();
        let (lo, hi) = (vs[0], vs[vs.len() - 1]);
        let mut out = Columns::default();
        if self.envelope.model == ModelKind::Dec3d {
            let filled = road.filled()?;
            let mut run = self.grid_run(du, u[0], vs)?;
            self.enough(&run, u.len(), du)?;
            let mut row = Vec::with_capacity(vs.len());
            for (i, &ui) in u.iter().enumerate() {
                crate::pipeline3d::crg_row(road, filled, i, &mut row);
                if let Some(r) = run.push_row(ui, &row)? {
                    out.put(&r);
                }
            }
            for r in run.finish()? {
                out.put(&r);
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
                    });
                }
                paths.push(road.profile(v)?.1);
            }
            let mut run = self.run(du, u[0])?;
            self.enough(&run, u.len(), du)?;
            for (i, &ui) in u.iter().enumerate() {
                let z = [paths[0][i], paths[1][i], paths[2][i], paths[3][i]];
                if let Some(r) = run.push_paths(ui, z)? {
                    out.put(&r);
                }
            }
            for r in run.finish()? {
                out.put(&r);
            }
        }
        Ok(out.output())
    }
}
