//! AFL target: the payload codecs of `slammot-algos`; the argument names the decoder (boxes,
//! descriptors, features, mask, quant, points, place, local_features).
fn main() {
    let name = std::env::args().nth(1).unwrap_or_else(|| "boxes".to_string());
    let run = match name.as_str() {
        "scenario" | "envelope" | "perception" | "slam" | "beacon" => None,
        _ => slammot_fuzz::target(&name),
    }
    .unwrap_or_else(|| {
        eprintln!(
            "unknown codec target '{name}': boxes, descriptors, features, mask, quant, points, \
             place or local_features"
        );
        std::process::exit(2)
    });
    afl::fuzz!(|data: &[u8]| run(data));
}
