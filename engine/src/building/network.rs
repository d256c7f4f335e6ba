//! The wall network of one storey: wall centre lines joined at nodes, with every wall split at
//! the nodes on its interior (T-junctions), the mitred corners of every junction, and each
//! opening placed on the piece of wall it cuts.
//!
//! # Joining
//! Wall ends closer than 1 mm are one node (at the first end's coordinates). A wall end that
//! lies within 1 mm of another wall's centre line — or, for a wall meeting it at more than 30°,
//! within that wall's half thickness (an end drawn to the wall's face) — is moved onto the
//! centre line, making an exact T-junction; moves of more than 1 mm are reported as warnings.
//! Walls whose centre lines then cross in their interiors, or overlap along their length, are
//! errors naming both statements.
//!
//! # Corners
//! At every node the wall pieces leaving it (arms) are sorted by angle. Between two neighbouring
//! arms the left face line of one meets the right face line of the next in a mitre point;
//! every arm's footprint near the node is the fan of triangles from the node to its two mitre
//! points, so the footprints of all arms tile the junction without gaps or overlaps (an L gets
//! a diagonal mitre, a T a square notch filled by the stem, an X four quarter squares). Where
//! a reflex mitre would reach farther than four half-thicknesses from the node it is bevelled
//! (the [`Gap`] triangle between the two face points closes it). An acute mitre (the inner
//! corner of two walls meeting at a sharp angle) is kept as long as it lies within half of both
//! wall pieces; beyond that — very sharp angles on short walls — it is pulled back towards the
//! node and the two walls overlap a little there. Collinear arms of different thickness meet
//! in a step face (also a [`Gap`]).
//!
//! Along each wall piece, the straight part `[ta, tb]` (full thickness on both faces) lies
//! between the two end fans; openings are cut in the straight part only, so an opening drawn
//! into a junction is shortened (with a warning).

use glam::DVec2;

use super::error::{describe, PlanError, PlanWarning};
use super::plan::{OpeningKind, Storey};
use super::planar::{
    candidate_pairs, collinear_overlap, cross, d2, perp, project, proper_crossing, SortedPoints,
    EPS_PLAN, EPS_POINT,
};

/// Mitres reaching farther than this many half-thicknesses from the node are bevelled.
const MITRE_LIMIT: f64 = 4.0;

/// One wall statement in the network.
#[derive(Clone, Debug)]
struct NetWall {
    /// Start node.
    pub n0: usize,
    /// End node.
    pub n1: usize,
    /// Its pieces, in order from `n0` to `n1`.
    pub subs: Vec<usize>,
}

/// A piece of a wall between two consecutive nodes on it.
#[derive(Clone, Debug)]
pub(crate) struct SubSeg {
    /// The wall statement (index in the storey).
    pub wall: usize,
    /// Start node.
    pub n0: usize,
    /// End node.
    pub n1: usize,
    /// Start point.
    pub p0: DVec2,
    /// Unit direction from start to end.
    pub d: DVec2,
    /// Unit left normal.
    pub nrm: DVec2,
    /// Length.
    pub len: f64,
    /// Half the thickness.
    pub half: f64,
    /// The arm leaving `n0`.
    pub start_arm: usize,
    /// The arm leaving `n1`.
    pub end_arm: usize,
    /// Start of the straight (full-thickness) part, distance from `p0`.
    pub ta: f64,
    /// End of the straight part.
    pub tb: f64,
    /// Openings on this piece (indices in the storey's openings).
    pub openings: Vec<usize>,
}

impl SubSeg {
    /// The plan point at distance `t` along and `s` to the left of the centre line.
    #[must_use]
    pub fn at(&self, t: f64, s: f64) -> DVec2 {
        self.p0 + self.d * t + self.nrm * s
    }

    /// Distance along the piece of the projection of `p`.
    #[must_use]
    pub fn t_of(&self, p: DVec2) -> f64 {
        (p - self.p0).dot(self.d)
    }
}

/// A wall piece leaving a node.
#[derive(Clone, Debug)]
pub(crate) struct Arm {
    /// The wall piece.
    pub sub: usize,
    /// Unit direction away from the node.
    pub dir: DVec2,
    /// Half the thickness.
    pub half: f64,
    /// Length of the wall piece.
    pub len: f64,
    /// Angle of `dir`.
    pub angle: f64,
    /// Corner point on the arm's left face (seen looking along `dir`).
    pub left: DVec2,
    /// Corner point on the arm's right face.
    pub right: DVec2,
    /// Whether this is the only arm at its node (a free wall end).
    pub free: bool,
}

/// A bevel or step between two neighbouring arms whose corner points differ: the triangle
/// `(node, from, to)` and the face `from → to` belong to the wall of `arm`.
#[derive(Clone, Debug)]
pub(crate) struct Gap {
    /// The node's position.
    pub center: DVec2,
    /// The arm (whose left corner is `from`).
    pub arm: usize,
    /// The left corner of `arm`.
    pub from: DVec2,
    /// The right corner of the next arm counter-clockwise.
    pub to: DVec2,
    /// The next arm counter-clockwise.
    pub next: usize,
}

/// An opening placed on its wall piece.
#[derive(Clone, Copy, Debug)]
pub(crate) struct NetOpening {
    /// The wall piece.
    pub sub: usize,
    /// Start, distance along the piece as drawn.
    pub t0: f64,
    /// End as drawn (`t0 < t1`).
    pub t1: f64,
    /// Start of the cut (within the straight part; `c0 >= c1` means no cut).
    pub c0: f64,
    /// End of the cut.
    pub c1: f64,
    /// Bottom of the cut above the floor.
    pub z0: f64,
    /// Top of the cut above the floor.
    pub z1: f64,
}

/// The wall network of a storey.
#[derive(Clone, Debug, Default)]
pub(crate) struct Network {
    /// Wall pieces.
    pub subs: Vec<SubSeg>,
    /// Arms.
    pub arms: Vec<Arm>,
    /// Bevels and steps at nodes.
    pub gaps: Vec<Gap>,
    /// One per opening statement.
    pub openings: Vec<NetOpening>,
}

fn kind_word(k: OpeningKind) -> &'static str {
    match k {
        OpeningKind::Door { .. } => "door",
        OpeningKind::Window { .. } => "window",
    }
}

/// Greedy clustering of points closer than `eps`: each point joins the cluster of the first
/// point (in index order) near it. Returns the cluster of each point and the cluster positions.
fn cluster(points: &[DVec2], eps: f64) -> (Vec<usize>, Vec<DVec2>) {
    let index = SortedPoints::new(points);
    let mut of = vec![usize::MAX; points.len()];
    let mut centres = Vec::new();
    for k in 0..points.len() {
        if of[k] != usize::MAX {
            continue;
        }
        let c = centres.len();
        centres.push(points[k]);
        of[k] = c;
        let p = points[k];
        for j in index.in_x_range(p.x - eps, p.x + eps) {
            if of[j] == usize::MAX && (points[j] - p).length() <= eps {
                of[j] = c;
            }
        }
    }
    (of, centres)
}

impl Network {
    /// Builds the network of `storey`, whose statements have passed
    /// [`super::validate::check_statements`].
    ///
    /// # Errors
    /// Crossing or overlapping walls, walls that shrink to nothing when joined, openings off
    /// their wall or across a junction.
    pub fn build(storey: &Storey) -> Result<(Self, Vec<PlanWarning>), PlanError> {
        let mut warnings = Vec::new();
        let walls_in = &storey.walls;
        let ends: Vec<DVec2> = walls_in.iter().flat_map(|w| [d2(w.a), d2(w.b)]).collect();
        let (end_node, mut nodes) = cluster(&ends, EPS_PLAN);
        let mut wall_nodes: Vec<(usize, usize)> = (0..walls_in.len())
            .map(|i| (end_node[2 * i], end_node[2 * i + 1]))
            .collect();

        // Snap wall ends onto other walls' centre lines (exact T-junctions).
        let mut incident: Vec<Vec<usize>> = vec![Vec::new(); nodes.len()];
        for (i, &(a, b)) in wall_nodes.iter().enumerate() {
            incident[a].push(i);
            if b != a {
                incident[b].push(i);
            }
        }
        for n in 0..nodes.len() {
            let p = nodes[n];
            let mut best: Option<(f64, usize, DVec2)> = None;
            for (j, w) in walls_in.iter().enumerate() {
                let (ja, jb) = wall_nodes[j];
                if ja == n || jb == n {
                    continue;
                }
                let (a, b) = (nodes[ja], nodes[jb]);
                let half = f64::from(w.thickness) * 0.5;
                let reach = half.max(EPS_PLAN);
                if p.x < a.x.min(b.x) - reach
                    || p.x > a.x.max(b.x) + reach
                    || p.y < a.y.min(b.y) - reach
                    || p.y > a.y.max(b.y) + reach
                {
                    continue;
                }
                let len = (b - a).length();
                let (t, dist) = project(p, a, b);
                if t <= EPS_PLAN || t >= len - EPS_PLAN {
                    continue;
                }
                let dj = (b - a) / len;
                let crosswise = incident[n].iter().any(|&i| {
                    let (ia, ib) = wall_nodes[i];
                    let di = nodes[ib] - nodes[ia];
                    let l = di.length();
                    l > 0.0 && (cross(di / l, dj)).abs() >= 0.5
                });
                let tol = if crosswise { reach } else { EPS_PLAN };
                if dist <= tol && best.is_none_or(|(bd, _, _)| dist < bd) {
                    best = Some((dist, j, a + dj * t));
                }
            }
            if let Some((dist, j, q)) = best {
                if dist > EPS_PLAN {
                    if let Some(&i) = incident[n].first() {
                        warnings.push(PlanWarning::new(
                            walls_in[i].at,
                            format!(
                                "wall end moved {dist:.3} m onto the centre line of the wall at {}",
                                describe(walls_in[j].at, walls_in[i].at)
                            ),
                        ));
                    }
                }
                nodes[n] = q;
            }
        }
        // Snapping may have brought nodes together.
        let (merged, positions) = cluster(&nodes, EPS_PLAN);
        let nodes = positions;
        for wn in &mut wall_nodes {
            *wn = (merged[wn.0], merged[wn.1]);
        }
        for (i, &(a, b)) in wall_nodes.iter().enumerate() {
            if a == b {
                return Err(PlanError::new(
                    walls_in[i].at,
                    "wall has zero length once its ends are joined to the walls they touch",
                ));
            }
        }

        // Crossing and overlapping walls.
        let segs: Vec<(DVec2, DVec2)> = wall_nodes
            .iter()
            .map(|&(a, b)| (nodes[a], nodes[b]))
            .collect();
        for (i, j) in candidate_pairs(&segs, EPS_PLAN) {
            let (a, b) = segs[i];
            let (c, d) = segs[j];
            let (wi, wj) = (&walls_in[i], &walls_in[j]);
            if collinear_overlap(a, b, c, d, EPS_PLAN) {
                return Err(PlanError::with_related(
                    wj.at,
                    wi.at,
                    format!(
                        "wall overlaps the wall at {} along its length",
                        describe(wi.at, wj.at)
                    ),
                ));
            }
            if let Some(x) = proper_crossing(a, b, c, d, EPS_PLAN) {
                return Err(PlanError::with_related(
                    wj.at,
                    wi.at,
                    format!(
                        "wall crosses the wall at {} at ({:.3}, {:.3}); split them where they meet",
                        describe(wi.at, wj.at),
                        x.x,
                        x.y
                    ),
                ));
            }
        }

        // Split every wall at the nodes on its interior.
        let node_index = SortedPoints::new(&nodes);
        let mut walls = Vec::with_capacity(walls_in.len());
        let mut subs: Vec<SubSeg> = Vec::new();
        let mut wall_ts: Vec<Vec<f64>> = Vec::with_capacity(walls_in.len());
        for (i, w) in walls_in.iter().enumerate() {
            let (n0, n1) = wall_nodes[i];
            let (a, b) = (nodes[n0], nodes[n1]);
            let len = (b - a).length();
            let mut inner: Vec<(f64, usize)> = node_index
                .in_x_range(a.x.min(b.x) - EPS_PLAN, a.x.max(b.x) + EPS_PLAN)
                .filter(|&n| n != n0 && n != n1)
                .filter_map(|n| {
                    let (t, dist) = project(nodes[n], a, b);
                    (dist <= EPS_PLAN && t > EPS_PLAN && t < len - EPS_PLAN).then_some((t, n))
                })
                .collect();
            inner.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
            let mut chain = vec![(0.0, n0)];
            chain.extend(inner);
            chain.push((len, n1));
            let half = f64::from(w.thickness) * 0.5;
            let mut own = Vec::new();
            for pair in chain.windows(2) {
                let (p0, p1) = (nodes[pair[0].1], nodes[pair[1].1]);
                let l = (p1 - p0).length();
                let d = if l > 0.0 { (p1 - p0) / l } else { DVec2::X };
                own.push(subs.len());
                subs.push(SubSeg {
                    wall: i,
                    n0: pair[0].1,
                    n1: pair[1].1,
                    p0,
                    d,
                    nrm: perp(d),
                    len: l,
                    half,
                    start_arm: usize::MAX,
                    end_arm: usize::MAX,
                    ta: 0.0,
                    tb: l,
                    openings: Vec::new(),
                });
            }
            wall_ts.push(chain.iter().map(|c| c.0).collect());
            walls.push(NetWall { n0, n1, subs: own });
        }

        // Arms and their corners.
        let mut arms: Vec<Arm> = Vec::with_capacity(subs.len() * 2);
        let mut node_arms: Vec<Vec<usize>> = vec![Vec::new(); nodes.len()];
        for (k, s) in subs.iter_mut().enumerate() {
            for (node, dir) in [(s.n0, s.d), (s.n1, -s.d)] {
                let id = arms.len();
                arms.push(Arm {
                    sub: k,
                    dir,
                    half: s.half,
                    len: s.len,
                    angle: dir.y.atan2(dir.x),
                    left: DVec2::ZERO,
                    right: DVec2::ZERO,
                    free: false,
                });
                node_arms[node].push(id);
            }
            s.start_arm = arms.len() - 2;
            s.end_arm = arms.len() - 1;
        }
        let mut gaps = Vec::new();
        for (n, list) in node_arms.iter_mut().enumerate() {
            list.sort_by(|&x, &y| arms[x].angle.total_cmp(&arms[y].angle).then(x.cmp(&y)));
            let p = nodes[n];
            if list.len() == 1 {
                let a = &mut arms[list[0]];
                a.left = p + perp(a.dir) * a.half;
                a.right = p - perp(a.dir) * a.half;
                a.free = true;
                continue;
            }
            for k in 0..list.len() {
                let (i, j) = (list[k], list[(k + 1) % list.len()]);
                let (ai, aj) = (&arms[i], &arms[j]);
                let mut gap = aj.angle - ai.angle;
                if gap <= 0.0 {
                    gap += std::f64::consts::TAU;
                }
                let li = p + perp(ai.dir) * ai.half;
                let rj = p - perp(aj.dir) * aj.half;
                let denom = cross(ai.dir, aj.dir);
                let (cl, cr) = if denom.abs() < 1e-9 {
                    (li, rj)
                } else {
                    let t = cross(rj - li, aj.dir) / denom;
                    let x = li + ai.dir * t;
                    if gap > std::f64::consts::PI {
                        let limit = MITRE_LIMIT * ai.half.max(aj.half);
                        if (x - p).length() <= limit {
                            (x, x)
                        } else {
                            (li, rj)
                        }
                    } else {
                        // Keep the inner corner within half of each piece.
                        let along_i = (x - p).dot(ai.dir);
                        let along_j = (x - p).dot(aj.dir);
                        let mut k: f64 = 1.0;
                        if along_i > 0.5 * ai.len {
                            k = k.min(0.5 * ai.len / along_i);
                        }
                        if along_j > 0.5 * aj.len {
                            k = k.min(0.5 * aj.len / along_j);
                        }
                        let c = p + (x - p) * k;
                        (c, c)
                    }
                };
                arms[i].left = cl;
                arms[j].right = cr;
                if (cl - cr).length() > EPS_POINT {
                    gaps.push(Gap {
                        center: p,
                        arm: i,
                        from: cl,
                        to: cr,
                        next: j,
                    });
                }
            }
        }

        // Straight parts.
        for s in &mut subs {
            let (st, en) = (&arms[s.start_arm], &arms[s.end_arm]);
            let ta = 0.0f64.max(s.t_of(st.left)).max(s.t_of(st.right));
            let tb = s.len.min(s.t_of(en.left)).min(s.t_of(en.right));
            if ta <= tb {
                s.ta = ta;
                s.tb = tb;
            } else {
                let m = ((ta + tb) * 0.5).clamp(0.0, s.len);
                s.ta = m;
                s.tb = m;
            }
        }

        // Openings onto their wall pieces.
        let mut openings = Vec::with_capacity(storey.openings.len());
        for (k, o) in storey.openings.iter().enumerate() {
            let word = kind_word(o.kind);
            let (oa, ob) = (d2(o.a), d2(o.b));
            let mut on_line = None;
            let mut chosen = None;
            for (i, w) in walls.iter().enumerate() {
                let (a, b) = (nodes[w.n0], nodes[w.n1]);
                let len = (b - a).length();
                let (ta, da) = project(oa, a, b);
                let (tb, db) = project(ob, a, b);
                if da > EPS_PLAN || db > EPS_PLAN {
                    continue;
                }
                on_line.get_or_insert(i);
                if ta.min(tb) >= -EPS_PLAN && ta.max(tb) <= len + EPS_PLAN {
                    chosen = Some((i, ta.min(tb).clamp(0.0, len), ta.max(tb).clamp(0.0, len)));
                    break;
                }
            }
            let Some((w, t0, t1)) = chosen else {
                return Err(match on_line {
                    Some(i) => PlanError::with_related(
                        o.at,
                        walls_in[i].at,
                        format!(
                            "{word} sticks out past the end of the wall at {}",
                            describe(walls_in[i].at, o.at)
                        ),
                    ),
                    None => PlanError::new(
                        o.at,
                        format!("{word} does not lie on the centre line of any wall (within 1 mm)"),
                    ),
                });
            };
            let ts = &wall_ts[w];
            if let Some(&tj) = ts[1..ts.len() - 1]
                .iter()
                .find(|&&tj| tj > t0 + EPS_PLAN && tj < t1 - EPS_PLAN)
            {
                let wall = &walls_in[w];
                let q = nodes[walls[w].n0]
                    + (nodes[walls[w].n1] - nodes[walls[w].n0]).normalize_or_zero() * tj;
                return Err(PlanError::with_related(
                    o.at,
                    wall.at,
                    format!(
                        "{word} crosses the junction at ({:.3}, {:.3}) of the wall at {}",
                        q.x,
                        q.y,
                        describe(wall.at, o.at)
                    ),
                ));
            }
            let piece = ts
                .windows(2)
                .position(|p| t0 >= p[0] - EPS_PLAN && t1 <= p[1] + EPS_PLAN)
                .unwrap_or(0);
            let sub_id = walls[w].subs[piece];
            let s = &mut subs[sub_id];
            let base = ts[piece];
            let (u0, u1) = ((t0 - base).clamp(0.0, s.len), (t1 - base).clamp(0.0, s.len));
            let (c0, c1) = (u0.max(s.ta), u1.min(s.tb));
            if c0 >= c1 {
                warnings.push(PlanWarning::new(
                    o.at,
                    format!("{word} lies entirely inside a wall junction and cuts nothing"),
                ));
            } else if c0 > u0 + EPS_PLAN || c1 < u1 - EPS_PLAN {
                warnings.push(PlanWarning::new(
                    o.at,
                    format!(
                        "{word} reaches into a wall junction; its cut is {:.3} m shorter than drawn",
                        (c0 - u0) + (u1 - c1)
                    ),
                ));
            }
            let (z0, z1) = match o.kind {
                OpeningKind::Door { head } => (0.0, f64::from(head)),
                OpeningKind::Window { sill, head } => (f64::from(sill), f64::from(head)),
            };
            s.openings.push(k);
            openings.push(NetOpening {
                sub: sub_id,
                t0: u0,
                t1: u1,
                c0,
                c1,
                z0,
                z1,
            });
        }

        Ok((
            Self {
                subs,
                arms,
                gaps,
                openings,
            },
            warnings,
        ))
    }
}
