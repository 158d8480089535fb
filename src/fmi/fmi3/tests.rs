//! Tests of the FMI 3 shell: the value references map back to FMI 2's. (The exports' signatures
//! are checked against the headers, bindgen's `fmi3XxxTYPE` in fmi-sys, at compile time by
//! `exported!`.)

use super::abi::*;

#[test]
fn value_references_map_back_by_type() {
    assert_eq!(to_fmi2(INTEGER_OFFSET + 7, INTEGER_OFFSET), 7);
    assert_eq!(to_fmi2(BOOLEAN_OFFSET + 3, BOOLEAN_OFFSET), 3);
    // A reference of another type is no reference of this one.
    assert_eq!(to_fmi2(5, INTEGER_OFFSET), u32::MAX);
    assert_eq!(to_fmi2(BOOLEAN_OFFSET + 3, INTEGER_OFFSET), u32::MAX);
}
