//! AFL target: the message protocol of the simulator; the argument names the decoder
//! (envelope, perception, slam, beacon).
fn main() {
    let name = std::env::args().nth(1).unwrap_or_else(|| "envelope".to_string());
    let run = match name.as_str() {
        "envelope" | "perception" | "slam" | "beacon" => slammot_fuzz::target(&name),
        _ => None,
    }
    .unwrap_or_else(|| {
        eprintln!("unknown protocol target '{name}': envelope, perception, slam or beacon");
        std::process::exit(2)
    });
    afl::fuzz!(|data: &[u8]| run(data));
}
