//! AFL target: scenario text through parse and validation.
fn main() {
    afl::fuzz!(|data: &[u8]| slammot_fuzz::scenario(data));
}
