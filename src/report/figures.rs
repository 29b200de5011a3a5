//! Figure definitions (placeholder until the next commit).
