//! Seeded random sphere packings at a target porosity (being written).
