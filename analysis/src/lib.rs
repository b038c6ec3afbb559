//! Dynamics of reduced mechanical models (in progress).
