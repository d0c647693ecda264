//! Gathering the spans of one azimuth column: static items from the grid (mailboxed so that
//! an item listed in several cells is tested once per column) and the vehicles of the
//! current time slice, sorted by where they start.

use super::span::{ColumnRay, Span, SphereTerms};
use super::vehicles::PreparedBox;
use crate::sensors::static_index::crossings::{
    circle_chord, edge_crossing, pair_crossings, Crossing,
};
use crate::sensors::static_index::{StaticIndex, CIRCLE_FLAG};

/// Reusable per-sweep buffers: nothing is allocated per column or per ray once warm.
#[derive(Debug, Default)]
pub(crate) struct ColumnScratch {
    crossings: Vec<Crossing>,
    pub spans: Vec<Span>,
    stamps: Vec<u32>,
    epoch: u32,
}

impl ColumnScratch {
    pub fn new(index: &StaticIndex) -> Self {
        ColumnScratch { stamps: vec![0; index.item_count()], ..Default::default() }
    }

    /// Fills `spans` with everything the column's ray meets within `s_lim`, sorted by `s_in`.
    pub fn gather(&mut self, index: &StaticIndex, boxes: &[PreparedBox], ray: &ColumnRay) {
        self.spans.clear();
        self.crossings.clear();
        self.next_epoch();
        let ColumnScratch { crossings, spans, stamps, epoch } = self;
        let epoch = *epoch;
        index.grid.traverse(ray.o, ray.u, ray.s_lim, |items| {
            for &item in items {
                let slot = &mut stamps[(item & !CIRCLE_FLAG) as usize
                    + if item & CIRCLE_FLAG != 0 { index.edges.len() } else { 0 }];
                if *slot == epoch {
                    continue;
                }
                *slot = epoch;
                if item & CIRCLE_FLAG == 0 {
                    let e = &index.edges[item as usize];
                    crossings.extend(edge_crossing(e, ray.o, ray.u, ray.s_lim));
                } else {
                    spans.extend(circle_span(index, (item & !CIRCLE_FLAG) as usize, ray));
                }
            }
        });
        pair_crossings(crossings, f64::INFINITY, |obj, s_in, s_out, cos_in| {
            let o = &index.objects[obj as usize];
            spans.push(Span {
                s_in,
                s_out,
                z_min: o.z_min_m,
                z_max: o.z_max_m,
                cos_in,
                reflectivity: o.reflectivity,
                label: o.label,
                sphere: None,
            });
        });
        spans.extend(boxes.iter().filter_map(|b| b.span(ray)));
        spans.sort_unstable_by(|a, b| a.s_in.total_cmp(&b.s_in));
    }

    fn next_epoch(&mut self) {
        if self.epoch == u32::MAX {
            self.stamps.iter_mut().for_each(|s| *s = 0);
            self.epoch = 0;
        }
        self.epoch += 1;
    }
}

/// The span of a cylinder (origin inside: starts at 0, head-on) or a sphere's shadow.
fn circle_span(index: &StaticIndex, i: usize, ray: &ColumnRay) -> Option<Span> {
    let c = &index.circles[i];
    let (s_in, s_out, cos_in) = circle_chord([c.center[0], c.center[1]], c.radius_m, ray.o, ray.u)?;
    if s_out <= 0.0 || s_in > ray.s_lim {
        return None;
    }
    let o = &index.objects[c.object as usize];
    let sphere = c.sphere.then(|| {
        let w = [ray.o[0] - c.center[0], ray.o[1] - c.center[1], ray.z0 - c.center[2]];
        SphereTerms {
            wu: w[0] * ray.u[0] + w[1] * ray.u[1],
            wz: w[2],
            c: w[0] * w[0] + w[1] * w[1] + w[2] * w[2] - c.radius_m * c.radius_m,
            radius_m: c.radius_m,
        }
    });
    let (s_in, cos_in) = if s_in < 0.0 && !c.sphere { (0.0, 1.0) } else { (s_in, cos_in) };
    Some(Span {
        s_in,
        s_out,
        z_min: o.z_min_m,
        z_max: o.z_max_m,
        cos_in,
        reflectivity: o.reflectivity,
        label: o.label,
        sphere,
    })
}
