//! The DEM engine (being written).
