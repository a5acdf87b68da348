//! The integrated model against physics: balances, limits, free decay, the paper's
//! expectations, and the trajectories for the independent reference model (one test
//! binary).

mod balances;
mod dormand_prince;
mod electrical;
mod independent;
mod mechanics;
mod reference_compare;
mod trajectories;
