//! Random call sequences through the exported FMI 2.0 functions: up to three instances (either
//! interface), FMU states and handles (live, freed, garbage), value references, sizes and
//! values all come from the fuzzer's bytes. Whatever the sequence, no call may crash, read
//! freed memory (AddressSanitizer watches) or answer fmi2Fatal (a panic reached the boundary).
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::ffi::{c_int, CString};
use std::ptr::{null, null_mut};
use vibtable::fmi2::functions::*;
use vibtable::fmi2::types::*;
use vibtable::table::variables::guid;

#[path = "common/bytes.rs"]
mod bytes;
use bytes::Bytes;

fuzz_target!(|data: &[u8]| {
    let mut b = Bytes(data);
    let callbacks = Fmi2CallbackFunctions::none();
    let guid = CString::new(guid()).unwrap();
    let mut instances: [Fmi2Component; 3] = [null_mut(); 3];
    // States handed out (possibly freed since: their handles are kept on purpose).
    let mut handles: Vec<Fmi2FmuState> = vec![];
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
            2 => b.u32() as usize as Fmi2FmuState,
            _ => handles.last().copied().unwrap_or(null_mut()),
        };
        // SAFETY (all calls): the FMU must cope with any component and handle value; every array
        // passed is a local of the length given.
        let status = unsafe {
            match op % 24 {
                0 | 1 => {
                    if !c.is_null() {
                        fmi2FreeInstance(c);
                    }
                    let kind: c_int = if op & 0x80 != 0 { FMI2_MODEL_EXCHANGE } else { FMI2_COSIMULATION };
                    instances[k] = fmi2Instantiate(c"fuzz".as_ptr(), kind, guid.as_ptr(), null(), &callbacks, 0, 0);
                    time[k] = 0.0;
                    Fmi2Status::Ok
                }
                2 => {
                    fmi2FreeInstance(c);
                    instances[k] = null_mut();
                    Fmi2Status::Ok
                }
                3 => fmi2SetupExperiment(c, c_int::from(b.u8() & 1), b.real(), 0.0, c_int::from(b.u8() & 1), b.real()),
                4 => fmi2EnterInitializationMode(c),
                5 => fmi2ExitInitializationMode(c),
                6 => {
                    let h = b.step();
                    let status = fmi2DoStep(c, time[k], h, 1);
                    if status == Fmi2Status::Ok {
                        time[k] += h;
                    }
                    status
                }
                7 => fmi2DoStep(c, b.real(), b.step(), 0),
                8 => {
                    let n = usize::from(b.u8() % 4);
                    let vrs: Vec<u32> = (0..n).map(|_| b.vr()).collect();
                    let values: Vec<f64> = (0..n).map(|_| b.real()).collect();
                    fmi2SetReal(c, vrs.as_ptr(), n, values.as_ptr())
                }
                9 => {
                    let n = usize::from(b.u8() % 4);
                    let vrs: Vec<u32> = (0..n).map(|_| b.vr()).collect();
                    let mut values = vec![0.0; n];
                    fmi2GetReal(c, vrs.as_ptr(), n, values.as_mut_ptr())
                }
                10 => {
                    let (vr, value) = (b.vr(), c_int::from(b.u8()) - 1);
                    if b.u8() & 1 == 0 {
                        fmi2SetInteger(c, &vr, 1, &value)
                    } else {
                        fmi2SetBoolean(c, &vr, 1, &value)
                    }
                }
                11 => {
                    let mut slot = handle;
                    let status = fmi2GetFMUstate(c, &mut slot);
                    if status == Fmi2Status::Ok {
                        handles.push(slot);
                    }
                    status
                }
                12 => fmi2SetFMUstate(c, handle),
                13 => {
                    let mut slot = handle;
                    fmi2FreeFMUstate(c, &mut slot)
                }
                14 => {
                    let mut size = 0usize;
                    let status = fmi2SerializedFMUstateSize(c, handle, &mut size);
                    if status != Fmi2Status::Ok {
                        status
                    } else {
                        let mut bytes = vec![0u8; size];
                        // Now and then a wrong size, or bytes flipped before reading them back.
                        let given = if b.u8() < 32 { size.saturating_sub(1) } else { size };
                        let status = fmi2SerializeFMUstate(c, handle, bytes.as_mut_ptr().cast(), given);
                        if status == Fmi2Status::Ok && !bytes.is_empty() {
                            let at = usize::from(b.u8()) % bytes.len();
                            bytes[at] ^= b.u8();
                        }
                        let mut slot = handle;
                        let back = fmi2DeSerializeFMUstate(c, bytes.as_ptr().cast(), bytes.len(), &mut slot);
                        if back == Fmi2Status::Ok {
                            handles.push(slot);
                        }
                        back
                    }
                }
                15 => {
                    let bytes: Vec<u8> = (0..usize::from(b.u8())).map(|_| b.u8()).collect();
                    let mut slot = handle;
                    fmi2DeSerializeFMUstate(c, bytes.as_ptr().cast(), bytes.len(), &mut slot)
                }
                16 => fmi2Terminate(c),
                17 => fmi2Reset(c),
                18 => {
                    let (vr, order, value) = (b.vr(), c_int::from(b.u8() % 3), b.real());
                    fmi2SetRealInputDerivatives(c, &vr, 1, &order, &value)
                }
                19 => {
                    let (vr, order) = (b.vr(), c_int::from(b.u8() % 3));
                    let mut value = 0.0;
                    fmi2GetRealOutputDerivatives(c, &vr, 1, &order, &mut value)
                }
                20 => {
                    let (unknown, known, seed) = (b.vr(), b.vr(), b.real());
                    let mut out = 0.0;
                    fmi2GetDirectionalDerivative(c, &unknown, 1, &known, 1, &seed, &mut out)
                }
                21 => match b.u8() % 3 {
                    0 => fmi2EnterEventMode(c),
                    1 => fmi2EnterContinuousTimeMode(c),
                    _ => fmi2SetTime(c, b.real()),
                },
                22 => {
                    let mut x = [0.0; 12];
                    let n = usize::from(b.u8() % 14);
                    if b.u8() & 1 == 0 {
                        fmi2GetDerivatives(c, x.as_mut_ptr(), n)
                    } else {
                        x.iter_mut().for_each(|v| *v = b.real());
                        fmi2SetContinuousStates(c, x.as_ptr(), n)
                    }
                }
                _ => {
                    let mut value = 0.0;
                    fmi2GetRealStatus(c, c_int::from(b.u8() % 6), &mut value)
                }
            }
        };
        assert_ne!(status, Fmi2Status::Fatal, "op {op}: a panic reached the C boundary");
    }
    for c in instances {
        if !c.is_null() {
            fmi2FreeInstance(c);
        }
    }
});
