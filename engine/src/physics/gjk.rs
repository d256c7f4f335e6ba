//! Distances between convex pieces (GJK).
