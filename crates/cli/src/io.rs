//! CSV input and output (being written).
