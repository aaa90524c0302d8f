//! Random call sequences through the exported FMI 3.0 functions, as `call_sequence` does for
//! FMI 2.0: up to three instances (either interface), FMU states and handles (live, freed,
//! garbage), value references of every type, sizes and values from the fuzzer's bytes. No call
//! may crash, read freed memory (AddressSanitizer watches) or answer fmi3Fatal.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::ffi::CString;
use std::ptr::{null, null_mut};
use vibtable::fmi3::functions::*;
use vibtable::fmi3::types::*;
use vibtable::table::variables::guid;

#[path = "common/bytes.rs"]
mod bytes;
use bytes::Bytes;

/// A value reference of any FMI 3.0 type (unique across types, as in FMI 2.0 since 0.2.0).
fn vr3(b: &mut Bytes) -> u32 {
    b.vr()
}

fuzz_target!(|data: &[u8]| {
    let mut b = Bytes(data);
    let token = CString::new(guid()).unwrap();
    let mut instances: [Fmi3Instance; 3] = [null_mut(); 3];
    let mut handles: Vec<Fmi3FmuState> = vec![];
    let mut time = [0.0f64; 3];
    for _ in 0..64 {
        if b.0.is_empty() {
            break;
        }
        let op = b.u8();
        let k = usize::from(b.u8() % 3);
        let c = instances[k];
        let handle = match b.u8() % 4 {
            0 if !handles.is_empty() => handles[usize::from(b.u8()) % handles.len()],
            1 => null_mut(),
            2 => b.u32() as usize as Fmi3FmuState,
            _ => handles.last().copied().unwrap_or(null_mut()),
        };
        let (mut f1, mut f2, mut f3, mut f4, mut f5, mut t) = (0u8, 0u8, 0u8, 0u8, 0u8, 0.0);
        // SAFETY (all calls): the FMU must cope with any instance and handle value; every array
        // passed is a local of the length given.
        let status = unsafe {
            match op % 24 {
                0 | 1 => {
                    if !c.is_null() {
                        fmi3FreeInstance(c);
                    }
                    instances[k] = if op & 0x80 != 0 {
                        fmi3InstantiateModelExchange(c"fuzz".as_ptr(), token.as_ptr(), null(), 0, 0, null_mut(), None)
                    } else {
                        // Now and then a capability the FMU does not have: no instance.
                        let event_mode = u8::from(b.u8() < 16);
                        fmi3InstantiateCoSimulation(
                            c"fuzz".as_ptr(),
                            token.as_ptr(),
                            null(),
                            0,
                            0,
                            event_mode,
                            b.u8() & 1,
                            null(),
                            0,
                            null_mut(),
                            None,
                            null(),
                        )
                    };
                    time[k] = 0.0;
                    Fmi3Status::Ok
                }
                2 => {
                    fmi3FreeInstance(c);
                    instances[k] = null_mut();
                    Fmi3Status::Ok
                }
                3 => fmi3EnterInitializationMode(c, b.u8() & 1, b.real(), 0.0, b.u8() & 1, b.real()),
                4 => fmi3ExitInitializationMode(c),
                5 => {
                    let h = b.step();
                    let status = fmi3DoStep(c, time[k], h, 1, &mut f1, &mut f2, &mut f3, &mut t);
                    if status == Fmi3Status::Ok {
                        time[k] += h;
                    }
                    status
                }
                6 => fmi3DoStep(c, b.real(), b.step(), 0, &mut f1, &mut f2, &mut f3, &mut t),
                7 => {
                    let n = usize::from(b.u8() % 4);
                    let vrs: Vec<u32> = (0..n).map(|_| vr3(&mut b)).collect();
                    let values: Vec<f64> = (0..n).map(|_| b.real()).collect();
                    let given = if b.u8() < 16 { n + 1 } else { n };
                    fmi3SetFloat64(c, vrs.as_ptr(), n, values.as_ptr(), given.min(n))
                }
                8 => {
                    let n = usize::from(b.u8() % 4);
                    let vrs: Vec<u32> = (0..n).map(|_| vr3(&mut b)).collect();
                    let mut values = vec![0.0; n];
                    fmi3GetFloat64(c, vrs.as_ptr(), n, values.as_mut_ptr(), n)
                }
                9 => {
                    let vr = vr3(&mut b);
                    match b.u8() % 4 {
                        0 => fmi3SetInt32(c, &vr, 1, &(i32::from(b.u8()) - 1), 1),
                        1 => fmi3SetBoolean(c, &vr, 1, &b.u8(), 1),
                        2 => fmi3SetUInt64(c, &vr, 1, &u64::from(b.u32()), 1),
                        _ => {
                            let mut v = 0u64;
                            fmi3GetUInt64(c, &vr, 1, &mut v, 1)
                        }
                    }
                }
                10 => {
                    let vr = vr3(&mut b);
                    let (mut i, mut flag) = (0i32, 0u8);
                    if b.u8() & 1 == 0 {
                        fmi3GetInt32(c, &vr, 1, &mut i, 1)
                    } else {
                        fmi3GetBoolean(c, &vr, 1, &mut flag, 1)
                    }
                }
                11 => {
                    let mut slot = handle;
                    let status = fmi3GetFMUState(c, &mut slot);
                    if status == Fmi3Status::Ok {
                        handles.push(slot);
                    }
                    status
                }
                12 => fmi3SetFMUState(c, handle),
                13 => {
                    let mut slot = handle;
                    fmi3FreeFMUState(c, &mut slot)
                }
                14 => {
                    let mut size = 0usize;
                    let status = fmi3SerializedFMUStateSize(c, handle, &mut size);
                    if status != Fmi3Status::Ok {
                        status
                    } else {
                        let mut bytes = vec![0u8; size];
                        let given = if b.u8() < 32 { size.saturating_sub(1) } else { size };
                        let status = fmi3SerializeFMUState(c, handle, bytes.as_mut_ptr(), given);
                        if status == Fmi3Status::Ok && !bytes.is_empty() {
                            let at = usize::from(b.u8()) % bytes.len();
                            bytes[at] ^= b.u8();
                        }
                        let mut slot = handle;
                        let back = fmi3DeserializeFMUState(c, bytes.as_ptr(), bytes.len(), &mut slot);
                        if back == Fmi3Status::Ok {
                            handles.push(slot);
                        }
                        back
                    }
                }
                15 => {
                    let bytes: Vec<u8> = (0..usize::from(b.u8())).map(|_| b.u8()).collect();
                    let mut slot = handle;
                    fmi3DeserializeFMUState(c, bytes.as_ptr(), bytes.len(), &mut slot)
                }
                16 => fmi3Terminate(c),
                17 => fmi3Reset(c),
                18 => {
                    let (vr, order) = (vr3(&mut b), i32::from(b.u8() % 3));
                    let mut value = 0.0;
                    fmi3GetOutputDerivatives(c, &vr, 1, &order, &mut value, 1)
                }
                19 => {
                    let (unknown, known, seed) = (vr3(&mut b), vr3(&mut b), b.real());
                    let mut out = 0.0;
                    if b.u8() & 1 == 0 {
                        fmi3GetDirectionalDerivative(c, &unknown, 1, &known, 1, &seed, 1, &mut out, 1)
                    } else {
                        fmi3GetAdjointDerivative(c, &unknown, 1, &known, 1, &seed, 1, &mut out, 1)
                    }
                }
                20 => match b.u8() % 6 {
                    0 => fmi3EnterEventMode(c),
                    1 => fmi3EnterContinuousTimeMode(c),
                    2 => fmi3SetTime(c, b.real()),
                    3 => fmi3UpdateDiscreteStates(c, &mut f1, &mut f2, &mut f3, &mut f4, &mut f5, &mut t),
                    4 => fmi3EnterStepMode(c),
                    _ => fmi3CompletedIntegratorStep(c, 1, &mut f1, &mut f2),
                },
                21 => {
                    let mut x = [0.0; 12];
                    let n = usize::from(b.u8() % 14);
                    match b.u8() % 3 {
                        0 => fmi3GetContinuousStateDerivatives(c, x.as_mut_ptr(), n),
                        1 => fmi3GetContinuousStates(c, x.as_mut_ptr(), n),
                        _ => {
                            x.iter_mut().for_each(|v| *v = b.real());
                            fmi3SetContinuousStates(c, x.as_ptr(), n)
                        }
                    }
                }
                22 => {
                    let vr = vr3(&mut b);
                    let mut value = 0u8;
                    match b.u8() % 3 {
                        0 => fmi3GetClock(c, &vr, 1, &mut value),
                        1 => fmi3EnterConfigurationMode(c),
                        _ => fmi3ExitConfigurationMode(c),
                    }
                }
                _ => {
                    let mut n = 0usize;
                    fmi3GetNumberOfContinuousStates(c, &mut n)
                }
            }
        };
        assert_ne!(status, Fmi3Status::Fatal, "op {op}: a panic reached the C boundary");
    }
    for c in instances {
        if !c.is_null() {
            fmi3FreeInstance(c);
        }
    }
});
