//! Property-style checks with seeded random plans: orthogonal plans (a rectangle cut by
//! random interior walls, each with a door) build, and every room is reachable; random junk
//! never panics.

mod building_support;

use building_support::Plan;
use glam::Vec3;
use walkedit_engine::building::plan::{Direction, Storey};
use walkedit_engine::building::{build, CellId};

/// xorshift64*: small, seeded, reproducible.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    #[allow(clippy::cast_precision_loss)]
    fn unit(&mut self) -> f32 {
        (self.next() >> 40) as f32 / (1u64 << 24) as f32
    }
    fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.unit()
    }
}

const MIN_ROOM: f32 = 2.5;

/// A split wall: fixed coordinate, extent, horizontal or not.
struct Split {
    horizontal: bool,
    at: f32,
    lo: f32,
    hi: f32,
}

fn subdivide(
    rng: &mut Rng,
    r: [f32; 4],
    depth: u32,
    splits: &mut Vec<Split>,
    leaves: &mut Vec<[f32; 4]>,
) {
    let [x0, y0, x1, y1] = r;
    let (w, d) = (x1 - x0, y1 - y0);
    let can_x = w >= 2.0 * MIN_ROOM;
    let can_y = d >= 2.0 * MIN_ROOM;
    if depth == 0 || (!can_x && !can_y) || rng.unit() < 0.15 {
        leaves.push(r);
        return;
    }
    let vertical = if can_x && can_y {
        rng.unit() < w / (w + d)
    } else {
        can_x
    };
    if vertical {
        // Quantised to centimetres like a hand-written plan.
        let x = (rng.range(x0 + MIN_ROOM, x1 - MIN_ROOM) * 100.0).round() / 100.0;
        splits.push(Split {
            horizontal: false,
            at: x,
            lo: y0,
            hi: y1,
        });
        subdivide(rng, [x0, y0, x, y1], depth - 1, splits, leaves);
        subdivide(rng, [x, y0, x1, y1], depth - 1, splits, leaves);
    } else {
        let y = (rng.range(y0 + MIN_ROOM, y1 - MIN_ROOM) * 100.0).round() / 100.0;
        splits.push(Split {
            horizontal: true,
            at: y,
            lo: x0,
            hi: x1,
        });
        subdivide(rng, [x0, y0, x1, y], depth - 1, splits, leaves);
        subdivide(rng, [x0, y, x1, y1], depth - 1, splits, leaves);
    }
}

/// A random orthogonal plan and its rooms.
fn random_plan(seed: u64) -> (Storey, Vec<[f32; 4]>) {
    let mut rng = Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1);
    let (w, d) = (rng.range(6.0, 30.0), rng.range(6.0, 20.0));
    let (w, d) = ((w * 10.0).round() / 10.0, (d * 10.0).round() / 10.0);
    let mut splits = Vec::new();
    let mut leaves = Vec::new();
    subdivide(&mut rng, [0.0, 0.0, w, d], 6, &mut splits, &mut leaves);
    let mut p = Plan::new("s", 0.0, 3.0, 1);
    p.room(0.0, 0.0, w, d);
    for s in &splits {
        if s.horizontal {
            p.wall(s.lo, s.at, s.hi, s.at);
        } else {
            p.wall(s.at, s.lo, s.at, s.hi);
        }
    }
    // One door per split wall, between the junctions on it.
    for s in &splits {
        let mut stops = vec![s.lo, s.hi];
        for o in &splits {
            let ends_on_s = (o.lo - s.at).abs() < 1e-4 || (o.hi - s.at).abs() < 1e-4;
            if o.horizontal != s.horizontal && ends_on_s && o.at > s.lo && o.at < s.hi {
                stops.push(o.at);
            }
        }
        stops.sort_by(f32::total_cmp);
        let gap = stops
            .windows(2)
            .filter(|g| g[1] - g[0] >= 1.1)
            .max_by(|a, b| (a[1] - a[0]).total_cmp(&(b[1] - b[0])))
            .expect("a piece long enough for a door");
        let start = rng.range(gap[0] + 0.15, gap[1] - 0.95);
        let (a, b) = (start, start + 0.8);
        if s.horizontal {
            p.door(a, s.at, b, s.at, 2.0);
        } else {
            p.door(s.at, a, s.at, b, 2.0);
        }
    }
    p.slab(0.0, 0.0, w, d);
    (p.done(), leaves)
}

#[test]
fn random_orthogonal_plans_build_and_every_room_is_reachable() {
    for seed in 0..40 {
        let (storey, leaves) = random_plan(seed);
        let walls = storey.walls.len();
        let b =
            build(std::slice::from_ref(&storey)).unwrap_or_else(|e| panic!("seed {seed}: {e:?}"));
        assert!(b.warnings.is_empty(), "seed {seed}: {:?}", b.warnings);
        let g = &b.cells;
        let rooms: Vec<CellId> = (0..g.cells.len())
            .filter(|&i| !g.cells[i].outdoors)
            .map(|i| CellId(u32::try_from(i).unwrap()))
            .collect();
        assert_eq!(rooms.len(), leaves.len(), "seed {seed}");
        let reach = g.reachable_from(rooms[0]);
        for r in &rooms {
            assert!(
                reach[r.index()],
                "seed {seed}: {} unreachable",
                g.cells[r.index()].name
            );
        }
        // Every leaf rectangle's centre is in a distinct room whose area is the leaf's.
        let mut seen = Vec::new();
        for l in &leaves {
            let c = Vec3::new((l[0] + l[2]) * 0.5, (l[1] + l[3]) * 0.5, 1.0);
            let cell = g.cell_at(c).unwrap();
            assert!(!g.cells[cell.index()].outdoors, "seed {seed}");
            let area = (l[2] - l[0]) * (l[3] - l[1]);
            assert!(
                (g.cells[cell.index()].area() - area).abs() < 1e-2 * area,
                "seed {seed}"
            );
            assert!(!seen.contains(&cell), "seed {seed}: two leaves in one cell");
            seen.push(cell);
        }
        assert_eq!(
            b.structure
                .pieces
                .iter()
                .filter(|p| p.name.contains(".wall"))
                .count(),
            walls
        );
        assert_eq!(g.portals.len(), storey.openings.len(), "seed {seed}");
    }
}

#[test]
fn random_junk_never_panics() {
    let mut rng = Rng(0x5EED);
    let mut built = 0;
    for round in 0..600 {
        let scale = match round % 4 {
            0 => 10.0,
            1 => 1e-3,
            2 => 1e7,
            _ => 3.0,
        };
        let mut p = Plan::new("s", 0.0, 3.0, 1);
        let n = 1 + (rng.next() % 6) as usize;
        let snap = |v: f32| if round % 3 == 0 { v.round() } else { v };
        for _ in 0..n {
            let c = [0; 4].map(|_| snap(rng.range(-1.0, 1.0) * scale));
            p.wall_t(c[0], c[1], c[2], c[3], rng.range(0.01, 0.5));
        }
        for _ in 0..(rng.next() % 4) {
            // Openings on random walls, at random places (often off them).
            let w = p.storey.walls[(rng.next() as usize) % p.storey.walls.len()];
            let (t0, t1) = (rng.range(-0.2, 1.2), rng.range(-0.2, 1.2));
            let a = w.a + (w.b - w.a) * t0;
            let b = w.a + (w.b - w.a) * t1;
            p.door(a.x, a.y, b.x, b.y, rng.range(0.5, 3.5));
        }
        for _ in 0..(rng.next() % 3) {
            let c = [0; 4].map(|_| snap(rng.range(-1.0, 1.0) * scale));
            p.slab(c[0], c[1], c[2], c[3]);
        }
        if rng.unit() < 0.3 {
            let c = [0; 4].map(|_| snap(rng.range(-1.0, 1.0) * scale));
            p.hole(c[0], c[1], c[2], c[3]);
            p.stairs(
                c[0],
                c[1],
                c[2],
                c[3],
                Direction::NegY,
                1 + (rng.next() % 30) as u32,
            );
        }
        if rng.unit() < 0.2 {
            let c = [0; 4].map(|_| snap(rng.range(-1.0, 1.0) * scale));
            p.elevator("lift", c[0], c[1], c[2], c[3], &[0.0]);
        }
        let storeys = [p.done()];
        if let Ok(b) = build(&storeys) {
            built += 1;
            for piece in &b.structure.pieces {
                assert!(piece.mesh.positions.iter().all(|v| v.is_finite()));
                assert!(piece.mesh.normals.iter().all(|v| v.is_finite()));
            }
            for portal in &b.cells.portals {
                assert!(portal.polygon.iter().all(|v| v.is_finite()));
            }
            let _ = b.cells.cell_at(Vec3::new(0.1, 0.2, 1.0));
        }
    }
    assert!(
        built >= 40,
        "only {built} junk plans built: the generator is too harsh to test much"
    );
}
