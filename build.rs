fn main() {
    println!("cargo:rerun-if-changed=modelDescription/modelDescription.xml");
}
