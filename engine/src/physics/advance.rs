//! Times of impact between moving convex pieces.
