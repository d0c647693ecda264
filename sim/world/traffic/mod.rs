//! Precomputed traffic: every vehicle driven on a fixed step by the IDM along its route,
//! following the nearest body ahead on its lanes and the right-of-way rule of [`junction`]
//! at conflict zones. A pure function of the scenario (no randomness is needed).
//!
//! ```text
//!  per step:  spawn due vehicles whose place is free -> body pieces by lane
//!             -> release passed claims -> grant claims (ordered by priority, distance, id)
//!             -> IDM: min(leader term, stop-before-ungranted-group term) -> integrate
//! ```

mod bodies;
mod idm;
pub mod junction;

use crate::scenario::Scenario;
use crate::world::conflict::ZoneSide;
use crate::world::lane::LaneGeom;
use crate::world::route::Route;
use bodies::Bodies;
use junction::{Claims, Group, Others};

/// Leader look-ahead along the route [m].
const HORIZON_M: f64 = 150.0;

/// Recorded motion of one vehicle: samples `spawn_step .. spawn_step + route_s_m.len()`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Track {
    /// Step of the first sample (None: the vehicle never appeared).
    pub spawn_step: Option<usize>,
    /// Route coordinate of the vehicle centre per step [m].
    pub route_s_m: Vec<f64>,
    pub speed_mps: Vec<f64>,
    pub accel_mps2: Vec<f64>,
    /// Whether the vehicle reached the end of its route (and left) within the duration.
    pub completed: bool,
}

#[derive(Debug, Clone)]
struct Live {
    s: f64,
    v: f64,
    next_group: usize,
    held: Vec<usize>,
}

/// Simulates `n_steps` steps of `dt_s`.
pub fn simulate(
    sc: &Scenario,
    geoms: &[LaneGeom],
    routes: &[Route],
    sides: &[ZoneSide],
    n_steps: usize,
    dt_s: f64,
) -> Vec<Track> {
    let vs = &sc.traffic.vehicles;
    let j = &sc.traffic.junction;
    let margin = j.longitudinal_margin_m;
    let groups: Vec<Vec<Group>> = vs
        .iter()
        .zip(routes)
        .map(|(v, r)| junction::groups(r, sides, geoms, v.length_m + 2.0 * margin))
        .collect();
    let lane_priority: Vec<i32> = geoms.iter().map(|g| g.priority).collect();
    let mut tracks = vec![Track::default(); vs.len()];
    let mut live: Vec<Option<Live>> = vec![None; vs.len()];
    let mut gone = vec![false; vs.len()];
    let mut claims = Claims::new(sides.len());
    for step in 0..n_steps {
        let t_s = step as f64 * dt_s;
        // Bodies of the vehicles already driving.
        let mut bodies = Bodies::new(geoms.len());
        for (i, l) in live.iter().enumerate() {
            if let Some(l) = l {
                let h = 0.5 * vs[i].length_m;
                bodies.add(i, &routes[i], l.s - h, l.s + h, geoms);
            }
        }
        // Spawns, in id order; a spawned vehicle is added to the bodies at once.
        for i in 0..vs.len() {
            if live[i].is_some() || gone[i] || vs[i].start_time_s > t_s + 1e-9 {
                continue;
            }
            let fronts = fronts(&live, vs);
            let others = Others {
                bodies: &bodies,
                claims: &claims,
                fronts: &fronts,
                routes,
                lane_priority: &lane_priority,
            };
            if let Some(l) = try_spawn(i, sc, routes, &groups[i], sides, &others) {
                for &g in &l.held {
                    claims.grant(&groups[i][g], i);
                }
                let h = 0.5 * vs[i].length_m;
                bodies.add(i, &routes[i], l.s - h, l.s + h, geoms);
                tracks[i].spawn_step = Some(step);
                live[i] = Some(l);
            }
        }
        // Release claims of groups whose rear has left them.
        for (i, l) in live.iter_mut().enumerate() {
            let Some(l) = l else { continue };
            let rear = l.s - 0.5 * vs[i].length_m;
            while l.next_group < groups[i].len() && rear > groups[i][l.next_group].end_m + margin {
                if let Some(k) = l.held.iter().position(|&g| g == l.next_group) {
                    claims.release(&groups[i][l.next_group], i);
                    l.held.remove(k);
                }
                l.next_group += 1;
            }
        }
        grant_requests(sc, routes, &groups, sides, &bodies, &mut claims, &mut live, &lane_priority);
        // Accelerations from the state at the start of the step, then integrate all at once.
        let acc: Vec<Option<f64>> = (0..vs.len())
            .map(|i| {
                live[i].as_ref().map(|l| accel(i, l, sc, routes, &groups[i], &bodies, &live, geoms))
            })
            .collect();
        for i in 0..vs.len() {
            let (Some(l), Some(a)) = (live[i].as_mut(), acc[i]) else { continue };
            let tr = &mut tracks[i];
            tr.route_s_m.push(l.s);
            tr.speed_mps.push(l.v);
            tr.accel_mps2.push(a);
            let (ds, v1) = idm::step(l.v, a, dt_s);
            l.s += ds;
            l.v = v1;
            if l.s >= routes[i].length_m {
                for &g in &l.held {
                    claims.release(&groups[i][g], i);
                }
                live[i] = None;
                gone[i] = true;
                tr.completed = true;
            }
        }
    }
    tracks
}

fn fronts(live: &[Option<Live>], vs: &[crate::scenario::VehicleSpec]) -> Vec<Option<(f64, f64)>> {
    live.iter().zip(vs).map(|(l, v)| l.as_ref().map(|l| (l.s + 0.5 * v.length_m, l.v))).collect()
}

/// Places vehicle `i` at its offset if its place is free; it holds the groups it stands in.
fn try_spawn(
    i: usize,
    sc: &Scenario,
    routes: &[Route],
    groups: &[Group],
    sides: &[ZoneSide],
    o: &Others<'_>,
) -> Option<Live> {
    let v = &sc.traffic.vehicles[i];
    let p = &sc.traffic.idm;
    let margin = sc.traffic.junction.longitudinal_margin_m;
    let (s, h) = (v.offset_m, 0.5 * v.length_m);
    let route = &routes[i];
    // Free place on our own lanes, with the jam gap on both sides.
    for (k, &lane) in route.lanes.iter().enumerate() {
        let o_k = route.offsets_m[k];
        let (lo, hi) = (s - h - p.min_gap_m - o_k, s + h + p.min_gap_m - o_k);
        if hi >= 0.0 && o.bodies.occupied_by_other(lane, lo, hi, i) {
            return None;
        }
    }
    // Start no faster than what lets us stop behind the leader comfortably.
    let mut v0 = v.initial_speed_mps;
    if let Some((u, lead_rear)) = o.bodies.leader(i, route, s + h, HORIZON_M) {
        let room = (lead_rear - (s + h) - p.min_gap_m).max(0.0);
        v0 = v0.min(idm_speed_for_gap(p, room, o.fronts[u].map_or(0.0, |f| f.1)));
    }
    // Followers on our lanes must be able to slow to our speed behind us comfortably.
    let rear = s - h;
    let (k_rear, ds_rear) = route.locate(rear.max(0.0));
    let rear_lane = route.lanes[k_rear];
    for (u, f) in o.fronts.iter().enumerate() {
        let (Some((front_u, v_u)), Some(off)) = (f, o.routes[u].offset_of(rear_lane)) else {
            continue;
        };
        let gap = off + ds_rear - front_u;
        let closing = (v_u * v_u - v0 * v0).max(0.0) / (2.0 * p.comfort_decel_mps2);
        if u != i && gap >= 0.0 && gap < closing + p.min_gap_m {
            return None;
        }
    }
    // Groups we stand in (or are about to enter) must be grantable.
    let mut held = Vec::new();
    let mut next_group = 0;
    for (g, grp) in groups.iter().enumerate() {
        if rear > grp.end_m + margin {
            next_group = g + 1;
            continue;
        }
        if s + h > grp.start_m - margin {
            if !junction::partners_clear(i, grp, sides, o, margin, 0.0, false) {
                return None;
            }
            held.push(g);
        }
    }
    // Start slow enough to stop before the next group comfortably: the claim is asked for in
    // the regular way from the next step on.
    if let Some(g) = (next_group..groups.len()).find(|g| !held.contains(g)) {
        let dist = (groups[g].start_m - margin - (s + h)).max(0.0);
        v0 = v0.min(idm_speed_for_gap(p, dist, 0.0));
    }
    Some(Live { s, v: v0, next_group, held })
}

#[allow(clippy::too_many_arguments)]
fn grant_requests(
    sc: &Scenario,
    routes: &[Route],
    groups: &[Vec<Group>],
    sides: &[ZoneSide],
    bodies: &Bodies,
    claims: &mut Claims,
    live: &mut [Option<Live>],
    lane_priority: &[i32],
) {
    let vs = &sc.traffic.vehicles;
    let j = &sc.traffic.junction;
    let p = &sc.traffic.idm;
    let margin = j.longitudinal_margin_m;
    // Requests: (priority, distance to the group, vehicle, group).
    let mut req: Vec<(i32, f64, usize, usize)> = Vec::new();
    for (i, l) in live.iter().enumerate() {
        let Some(l) = l else { continue };
        let Some(g) = (l.next_group..groups[i].len()).find(|g| !l.held.contains(g)) else {
            continue;
        };
        let grp = &groups[i][g];
        let front = l.s + 0.5 * vs[i].length_m;
        let dist = grp.start_m - margin - front;
        let reach = (l.v * j.request_horizon_s)
            .max(l.v * l.v / (2.0 * p.comfort_decel_mps2) + p.min_gap_m + 5.0);
        if dist > reach {
            continue;
        }
        // First in line: nobody between us and the group.
        let lead = bodies.leader(i, &routes[i], front, HORIZON_M);
        if lead.is_some_and(|(_, rear)| rear < grp.start_m - margin) {
            continue;
        }
        // Room to leave: no slow vehicle standing just after the group.
        if let Some((u, rear)) = lead {
            let slow = live_speed(live, u) < 1.0;
            if slow && rear > grp.end_m && rear < grp.end_m + vs[i].length_m + p.min_gap_m + margin
            {
                continue;
            }
        }
        req.push((grp.priority, dist, i, g));
    }
    req.sort_by(|a, b| b.0.cmp(&a.0).then(a.1.total_cmp(&b.1)).then(a.2.cmp(&b.2)));
    for (_, dist, i, g) in req {
        let fr = fronts(live, vs);
        let o = Others { bodies, claims, fronts: &fr, routes, lane_priority };
        let inside = dist < 0.0;
        if junction::partners_clear(i, &groups[i][g], sides, &o, margin, j.yield_gap_s, !inside) {
            claims.grant(&groups[i][g], i);
            if let Some(l) = live[i].as_mut() {
                l.held.push(g);
            }
        }
    }
}

fn live_speed(live: &[Option<Live>], u: usize) -> f64 {
    live[u].as_ref().map_or(0.0, |l| l.v)
}

#[allow(clippy::too_many_arguments)]
fn accel(
    i: usize,
    l: &Live,
    sc: &Scenario,
    routes: &[Route],
    groups: &[Group],
    bodies: &Bodies,
    live: &[Option<Live>],
    geoms: &[LaneGeom],
) -> f64 {
    let v = &sc.traffic.vehicles[i];
    let p = &sc.traffic.idm;
    let margin = sc.traffic.junction.longitudinal_margin_m;
    let front = l.s + 0.5 * v.length_m;
    let lead = bodies
        .leader(i, &routes[i], front, HORIZON_M)
        .map(|(u, rear)| (rear - front, live_speed(live, u)));
    let v0 = curve_speed_limit(l.s, v.desired_speed_mps, &routes[i], p, geoms);
    let mut a = idm::idm_accel(p, l.v, v0, lead);
    let waiting = (l.next_group..groups.len()).find(|g| !l.held.contains(g));
    if let Some(g) = waiting {
        let gap = groups[g].start_m - margin - front;
        if gap < HORIZON_M {
            // The stop line is a standing obstacle; the jam gap is not added in front of it.
            let stop = idm::idm_accel(p, l.v, v0, Some((gap + p.min_gap_m, 0.0)));
            a = a.min(stop);
        }
    }
    a
}

/// Desired speed at route coordinate `s`: the free speed, lowered so that the curvature ahead
/// (within 40 m) can be reached at `max_lateral_accel` braking at the comfortable deceleration.
fn curve_speed_limit(
    s: f64,
    desired_mps: f64,
    route: &Route,
    p: &crate::scenario::IdmParams,
    geoms: &[LaneGeom],
) -> f64 {
    let mut v = desired_mps;
    for k in 0..=20 {
        let d = 2.0 * k as f64;
        if s + d > route.length_m {
            break;
        }
        let kappa = route.curvature_at(s + d, geoms).abs();
        if kappa > 1e-9 {
            let v_curve = (p.max_lateral_accel_mps2 / kappa).sqrt();
            v = v.min((v_curve * v_curve + 2.0 * p.comfort_decel_mps2 * d).sqrt());
        }
    }
    v
}

/// Largest speed `v` at which the IDM's desired dynamic gap `v T + v (v - v_lead) / (2 sqrt(a b))`
/// fits in `room_m` (the gap beyond the jam distance), so that a vehicle placed there does not
/// need more than about the comfortable deceleration [m/s].
fn idm_speed_for_gap(p: &crate::scenario::IdmParams, room_m: f64, v_lead_mps: f64) -> f64 {
    let c = 1.0 / (2.0 * (p.accel_mps2 * p.comfort_decel_mps2).sqrt());
    let b = p.time_headway_s - c * v_lead_mps;
    (-b + (b * b + 4.0 * c * room_m.max(0.0)).sqrt()) / (2.0 * c)
}
