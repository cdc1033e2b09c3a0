//! hpr-service: the flight description on the wire (`Flight` JSON), the NDJSON stream of a
//! flight's events, rows and summary, the embedded examples, and (with the server) the HTTP
//! front door. The `hpr` binary is in `main.rs`.
#![warn(missing_docs)]

pub mod aero;
pub mod examples;
pub mod limits;
pub mod output;
pub mod request;
pub mod server;
pub mod stream;
pub mod sweep;
pub mod web;
pub mod wire;
