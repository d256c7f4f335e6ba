//! A plan of 312 wall statements (a 12 × 12 grid of rooms, a door in every inner wall and a
//! window in every outer one) builds completely; the time of `build` is printed (run with
//! `cargo test --release --test building_scale -- --nocapture` for the figure).

mod building_support;

use std::time::Instant;

use building_support::Plan;
use walkedit_engine::building::plan::Storey;
use walkedit_engine::building::{build, CellGraph, CellId, PortalKind};

const N: usize = 12;
const SIDE: f32 = 3.0;

fn grid_plan() -> Storey {
    let mut p = Plan::new("ground", 0.0, 3.0, 1);
    #[allow(clippy::cast_precision_loss)]
    let c = |i: usize| i as f32 * SIDE;
    for j in 0..=N {
        for i in 0..N {
            p.wall(c(i), c(j), c(i + 1), c(j));
        }
    }
    for i in 0..=N {
        for j in 0..N {
            p.wall(c(i), c(j), c(i), c(j + 1));
        }
    }
    for j in 0..=N {
        for i in 0..N {
            let (a, b) = (c(i) + 1.0, c(i) + 1.9);
            if j == 0 || j == N {
                p.window(a, c(j), b, c(j), 0.9, 2.0);
            } else {
                p.door(a, c(j), b, c(j), 2.1);
            }
        }
    }
    for i in 0..=N {
        for j in 0..N {
            let (a, b) = (c(j) + 1.0, c(j) + 1.9);
            if i == 0 || i == N {
                p.window(c(i), a, c(i), b, 0.9, 2.0);
            } else {
                p.door(c(i), a, c(i), b, 2.1);
            }
        }
    }
    p.slab(0.0, 0.0, c(N), c(N));
    p.done()
}

#[test]
fn a_plan_of_three_hundred_walls_builds() {
    let storeys = [grid_plan()];
    assert_eq!(storeys[0].walls.len(), 2 * N * (N + 1));
    let mut times = Vec::new();
    let mut last = None;
    for _ in 0..5 {
        let t = Instant::now();
        let b = build(&storeys).expect("builds");
        times.push(t.elapsed().as_secs_f64() * 1e3);
        last = Some(b);
    }
    let b = last.unwrap();
    times.sort_by(f64::total_cmp);
    let mut cell_times = Vec::new();
    for _ in 0..5 {
        let t = Instant::now();
        let (g, _) = CellGraph::from_storeys(&storeys).expect("builds");
        cell_times.push(t.elapsed().as_secs_f64() * 1e3);
        assert_eq!(g.cells.len(), N * N + 1);
    }
    cell_times.sort_by(f64::total_cmp);
    println!("cells and portals alone: median {:.2} ms", cell_times[2]);
    println!(
        "build of {} walls, {} openings: median {:.2} ms (min {:.2} ms); {} pieces, {} triangles, {} cells, {} portals",
        storeys[0].walls.len(),
        storeys[0].openings.len(),
        times[2],
        times[0],
        b.structure.pieces.len(),
        b.structure.triangle_count(),
        b.cells.cells.len(),
        b.cells.portals.len()
    );
    assert!(
        b.warnings.is_empty(),
        "{:?}",
        &b.warnings[..b.warnings.len().min(5)]
    );
    let g = &b.cells;
    assert_eq!(g.cells.len(), N * N + 1);
    assert_eq!(g.portals.len(), storeys[0].openings.len());
    assert_eq!(
        g.portals
            .iter()
            .filter(|p| p.kind == PortalKind::Window)
            .count(),
        4 * N
    );
    let reach = g.reachable_from(CellId(0));
    assert!(reach.iter().all(|&r| r));
    assert_eq!(
        b.structure.pieces.len(),
        storeys[0].walls.len() + 2,
        "walls, the slab and the ceiling"
    );
}
