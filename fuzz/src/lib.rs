//! Fuzz targets of slammot: what a user can type (scenario text) and what a channel can deliver
//! (every message decoder). Each target is one function taking arbitrary bytes; it must return
//! without a panic, a hang or an allocation beyond what the bytes can describe. The binaries
//! under `src/bin` run them under AFL; `tests` and `examples/make_seeds.rs` run them on the
//! committed corpus.

use slammot::protocol::{self, perception, slam, Beacon, MessageKind};
use slammot_algos::bev::BevGrid;
use slammot_algos::codec;

/// Feature channels a receiver of feature maps works with (the simulator's encoder).
pub const CHANNELS: usize = slammot_algos::perception::encoder::NUM_CHANNELS;

/// The small grid the raster targets decode onto (8 x 8 cells of 1 m): the decoders check the
/// declared size against the receiver's grid before allocating, so a small grid exercises the
/// same code at a higher rate.
pub fn grid() -> BevGrid {
    BevGrid { cell_m: 1.0, x_min_m: -4.0, x_max_m: 4.0, y_min_m: -4.0, y_max_m: 4.0 }
}

/// Every target by name, with the function it runs.
pub const TARGETS: &[(&str, fn(&[u8]))] = &[
    ("scenario", scenario),
    ("envelope", envelope),
    ("perception", perception_payload),
    ("slam", slam_payload),
    ("beacon", beacon),
    ("boxes", boxes),
    ("descriptors", descriptors),
    ("features", features),
    ("mask", mask),
    ("quant", quant),
    ("points", points),
    ("place", place),
    ("local_features", local_features),
];

/// The target called `name`.
pub fn target(name: &str) -> Option<fn(&[u8])> {
    TARGETS.iter().find(|(n, _)| *n == name).map(|(_, f)| *f)
}

/// Scenario text: parse and validate (the `slammot validate` path), then the resolved form.
pub fn scenario(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    match slammot::scenario::parse_scenario(text, "fuzz.toml") {
        Ok(s) => {
            let _ = slammot::scenario::resolved_toml(&s);
        }
        Err(e) => {
            let _ = e.to_string();
        }
    }
}

/// A whole message as the channel delivers it: envelope, then the payload of its kind.
pub fn envelope(data: &[u8]) {
    let Ok(env) = protocol::decode(data) else { return };
    payload(env.kind, &env.payload);
}

/// The payload of a message of `kind`, decoded as its receiver does.
pub fn payload(kind: MessageKind, p: &[u8]) {
    match kind {
        MessageKind::Beacon => {
            let _ = Beacon::decode(p);
        }
        k if k.is_slam() => slam_kind(k, p),
        k => perception_kind(k, p),
    }
}

fn perception_kind(kind: MessageKind, p: &[u8]) {
    let Ok((_, body)) = perception::decode(p) else { return };
    let g = grid();
    match kind {
        MessageKind::PerceptionRequest => {
            if let Some((_, rest)) = body.split_first() {
                if !rest.is_empty() {
                    let _ = codec::decode_quantized(rest, &g);
                }
            }
        }
        MessageKind::PerceptionReply => match body.split_first() {
            Some((0, rest)) => {
                let _ = codec::Reader::new(rest).f64();
            }
            Some((1, rest)) => {
                let mut r = codec::Reader::new(rest);
                if r.f32().is_ok() && r.f32().is_ok() {
                    if let Ok(m) = r.take(r.remaining()) {
                        let _ = codec::decode_mask(m, &g);
                    }
                }
            }
            _ => {}
        },
        MessageKind::Features => {
            let _ = codec::decode_features(body, &g, CHANNELS);
        }
        MessageKind::Boxes => {
            let _ = codec::decode_boxes(body);
        }
        _ => {
            let _ = codec::decode_points(body);
        }
    }
}

fn slam_kind(kind: MessageKind, p: &[u8]) {
    let Ok((_, body)) = slam::decode_prefix(p) else { return };
    match kind {
        MessageKind::DescriptorQuery => {
            let _ = codec::decode_place(body);
        }
        MessageKind::DescriptorReply => {
            let _ = slam::decode_reply(body);
        }
        MessageKind::FeatureRequest => {
            let _ = slam::decode_request(body);
        }
        MessageKind::LocalFeatures => {
            if let Ok((_, rest)) = slam::decode_frame(body) {
                let _ = codec::decode_local_features(rest);
            }
        }
        _ => {
            if let Ok((_, rest)) = slam::decode_frame(body) {
                let _ = codec::decode_points(rest);
            }
        }
    }
}

/// A perception payload without the envelope; the first byte picks the kind.
pub fn perception_payload(data: &[u8]) {
    let Some((k, p)) = data.split_first() else { return };
    let kinds = [
        MessageKind::PerceptionRequest,
        MessageKind::PerceptionReply,
        MessageKind::Features,
        MessageKind::Boxes,
        MessageKind::RawCloud,
    ];
    perception_kind(kinds[usize::from(*k) % kinds.len()], p);
}

/// A cooperative-SLAM payload without the envelope; the first byte picks the kind.
pub fn slam_payload(data: &[u8]) {
    let Some((k, p)) = data.split_first() else { return };
    let kinds = [
        MessageKind::DescriptorQuery,
        MessageKind::DescriptorReply,
        MessageKind::FeatureRequest,
        MessageKind::LocalFeatures,
        MessageKind::KeyframeCloud,
    ];
    slam_kind(kinds[usize::from(*k) % kinds.len()], p);
}

pub fn beacon(data: &[u8]) {
    let _ = Beacon::decode(data);
}

pub fn boxes(data: &[u8]) {
    let _ = codec::decode_boxes(data);
}

pub fn descriptors(data: &[u8]) {
    let _ = codec::decode_descriptors(data);
}

pub fn features(data: &[u8]) {
    let _ = codec::decode_features(data, &grid(), CHANNELS);
}

pub fn mask(data: &[u8]) {
    let _ = codec::decode_mask(data, &grid());
}

pub fn quant(data: &[u8]) {
    let _ = codec::decode_quantized(data, &grid());
}

pub fn points(data: &[u8]) {
    let _ = codec::decode_points(data);
}

pub fn place(data: &[u8]) {
    let _ = codec::decode_place(data);
}

pub fn local_features(data: &[u8]) {
    let _ = codec::decode_local_features(data);
}
