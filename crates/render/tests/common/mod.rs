//! What the renderer's test binaries share.
#![allow(dead_code)]

pub mod image;
