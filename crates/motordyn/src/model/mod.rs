//! The physical models, each a pure function of the state and the configuration: the operating
//! point (docs/model.md §1), the thermal state (§2), Hertz contact and the ball bearing (§3), the
//! magnetic pull (§4), and the rotor's equations of motion (§5).

pub mod bearing;
pub mod flexible;
pub mod hertz;
pub mod magnetic;
pub mod operating;
pub mod profile;
pub mod rotor;
pub mod shaft;
pub mod thermal;
pub mod transient;
