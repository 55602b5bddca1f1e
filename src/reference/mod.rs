//! The f64 reference images every test and the bench trust: the scene's own
//! mesh ray-cast per pixel ([`raycast`]) and the exact analytic surface it
//! approximates ([`analytic`]), both shaded with [`crate::model`].

pub mod analytic;
pub mod footprint;
pub mod highlight;
pub mod raycast;
