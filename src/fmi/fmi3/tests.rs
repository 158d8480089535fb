//! Tests of the FMI 3 shell: the value references map back to FMI 2's. (The exports' signatures
//! are checked against the headers, bindgen's `fmi3XxxTYPE` in fmi-sys, at compile time by
//! `exported!`.)

use super::abi::*;

#[test]
fn value_references_map_back_by_type() {
    assert_eq!(to_fmi2(INTEGER_OFFSET + 7, INTEGER_OFFSET), 7);
    assert_eq!(to_fmi2(BOOLEAN_OFFSET + 3, BOOLEAN_OFFSET), 3);
    // A reference of another type lands outside every FMI 2 space (the core refuses it as
    // unknown), and maps back to the importer's number for the message.
    use crate::variables::{BaseType, VARIABLES};
    assert!(VARIABLES.iter().all(|v| v.value_reference < INTEGER_OFFSET));
    for (vr, base, offset) in [
        (5, BaseType::Integer, INTEGER_OFFSET),
        (BOOLEAN_OFFSET + 3, BaseType::Enumeration, INTEGER_OFFSET),
        (INTEGER_OFFSET + 1, BaseType::Real, 0),
        (7, BaseType::Boolean, BOOLEAN_OFFSET),
    ] {
        let r = to_fmi2(vr, offset);
        assert!(r >= INTEGER_OFFSET, "{vr} -> {r}");
        assert_eq!(from_fmi2(base, r), vr);
    }
}

/// A getter or setter whose nValues is not the number of elements its references name is
/// refused with a logged reason before it reads or writes the values (the importer's buffer
/// holds nValues elements), and nothing is set.
#[test]
fn a_wrong_n_values_is_refused_before_the_values_are_touched() {
    use super::types::*;
    use crate::fmi::core::logger::Status;
    use crate::variables::BaseType;
    use std::ffi::{c_void, CStr};
    use std::ptr;
    let (ok, error) = (Status::Ok.to_c(), Status::Error.to_c());
    extern "C" fn record(env: *mut c_void, _: fmi3Status, _: fmi3String, message: fmi3String) {
        // SAFETY: the environment is the test's Vec; the FMU passes NUL-terminated strings.
        let log = unsafe { &mut *env.cast::<Vec<String>>() };
        log.push(
            unsafe { CStr::from_ptr(message) }
                .to_string_lossy()
                .into_owned(),
        );
    }
    let mut log: Vec<String> = Vec::new();
    let token = std::ffi::CString::new(crate::variables::GUID).unwrap();
    let env = (&mut log as *mut Vec<String>).cast();
    // SAFETY: valid arguments; every buffer below holds at least the counts passed with it.
    unsafe {
        #[rustfmt::skip]
        let c = fmi3InstantiateCoSimulation(c"n".as_ptr(), token.as_ptr(), ptr::null(), false, false, false, false, ptr::null(), 0, env, Some(record), None);
        assert!(!c.is_null());
        assert_eq!(
            fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
            ok
        );
        let speed = [crate::variables::by_name("speed").unwrap().value_reference];
        let integer = [INTEGER_OFFSET
            + crate::variables::by_name("notice_status")
                .unwrap()
                .value_reference];
        let boolean = crate::variables::VARIABLES
            .iter()
            .find(|v| v.base == BaseType::Boolean);
        let boolean = [BOOLEAN_OFFSET + boolean.unwrap().value_reference];
        // The three variables, read with the right counts.
        let read = |c| {
            let (mut f, mut i, mut b) = ([0.0], [0i64], [false]);
            let statuses = [
                fmi3GetFloat64(c, speed.as_ptr(), 1, f.as_mut_ptr(), 1),
                fmi3GetInt64(c, integer.as_ptr(), 1, i.as_mut_ptr(), 1),
                fmi3GetBoolean(c, boolean.as_ptr(), 1, b.as_mut_ptr(), 1),
            ];
            assert_eq!(statuses, [ok; 3]);
            (f, i, b)
        };
        let before = read(c);
        // Each call names one scalar and passes nValues 0 (a NULL buffer) or 2.
        let (mut f, mut i32s, mut i64s, mut b) = ([0.0; 2], [0i32; 2], [0i64; 2], [false; 2]);
        for n in [0, 2] {
            let refused = [
                fmi3GetFloat64(c, speed.as_ptr(), 1, f.as_mut_ptr(), n),
                fmi3SetFloat64(c, speed.as_ptr(), 1, [7.0, 7.0].as_ptr(), n),
                fmi3GetInt32(c, integer.as_ptr(), 1, i32s.as_mut_ptr(), n),
                fmi3GetInt64(c, integer.as_ptr(), 1, i64s.as_mut_ptr(), n),
                fmi3SetInt32(c, integer.as_ptr(), 1, [3, 3].as_ptr(), n),
                fmi3SetInt64(c, integer.as_ptr(), 1, [3, 3].as_ptr(), n),
                fmi3GetBoolean(c, boolean.as_ptr(), 1, b.as_mut_ptr(), n),
                fmi3SetBoolean(c, boolean.as_ptr(), 1, [true, true].as_ptr(), n),
            ];
            assert_eq!(refused, [error; 8], "nValues = {n}");
        }
        assert_eq!(
            (f, i32s, i64s, b),
            ([0.0; 2], [0; 2], [0; 2], [false; 2]),
            "nothing written"
        );
        assert_eq!(log.len(), 16);
        assert!(
            log.iter()
                .all(|m| m.contains("but the value references name 1 elements")),
            "{log:?}"
        );
        assert_eq!(read(c), before, "nothing set");
        fmi3FreeInstance(c);
    }
}
