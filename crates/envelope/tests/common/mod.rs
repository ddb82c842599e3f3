//! Strategies shared by the envelope's stream proptests.

use envsim_envelope::{CamParams, Model};
use proptest::prelude::*;

/// Every model: SCP, RWF of any radius, DEC with the TNO cam at any load and
/// with any cam.
pub fn model() -> impl Strategy<Value = Model> {
    prop_oneof![
        Just(Model::Scp),
        (0.001f64..0.4).prop_map(|radius| Model::Rwf { radius }),
        (500.0f64..8000.0).prop_map(|fz| Model::Dec(CamParams::tno(fz))),
        (0.01f64..0.3, 0.01f64..0.3, 1.0f64..4.0, 0.0f64..0.2)
            .prop_map(|(a_e, b_e, c_e, l_s)| Model::Dec(CamParams { a_e, b_e, c_e, l_s })),
    ]
}
