fn main() {
    println!("slammot");
}
