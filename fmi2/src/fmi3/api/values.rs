//! The getters and setters: the four types of the table, the independent variable, and the
//! types this FMU has no variables of.

use super::*;

/// Check the length of a get or set: every variable here is a scalar, so it must be the number of
/// value references (section 2.2.6); `Err` is the refusal.
fn check_lengths<M: Model>(i: Inst, f: Func3, n_vr: usize, n_values: usize) -> Result<(), Status3> {
    if n_vr == n_values {
        return Ok(());
    }
    Err(refuse::<M>(
        i,
        f,
        format!(
            "nValues = {n_values} for {n_vr} value references; every variable of this FMU is a \
             scalar"
        ),
    ))
}

/// fmi3GetFloat64, which also answers the independent variable `time` with the current time.
///
/// # Safety
/// `vr` and `values` must hold `n_vr` and `n_values` elements; see the module documentation.
pub unsafe fn get_float64<M: Model>(
    i: Inst,
    vr: *const Vr,
    n_vr: usize,
    values: *mut f64,
    n_values: usize,
) -> Status3 {
    let f = Func3::GetFloat64;
    if let Err(s) = check_lengths::<M>(i, f, n_vr, n_values) {
        return s;
    }
    let time = time_value_reference::<M>();
    // SAFETY: null or `n_vr` elements (this function's contract).
    let asks_time = unsafe { slice(vr, n_vr) }.is_ok_and(|v| v.contains(&time));
    if !asks_time {
        // SAFETY: the contract of this function.
        return st(unsafe { a::get_real_as::<M>(call(f), i, vr, n_vr, values) });
    }
    // One by one, `time` from the instance's clock (n_vr > 0 here: `vr` holds `time`).
    if values.is_null() {
        return refuse::<M>(i, f, format!("null output pointer with length {n_vr}"));
    }
    for k in 0..n_vr {
        // SAFETY: k < n_vr, and `vr` holds n_vr elements (it was read above).
        let r = unsafe { *vr.add(k) };
        // SAFETY: k < n_vr = n_values, and `values` (non-null, checked) holds that many (this
        // function's contract).
        let out = unsafe { values.add(k) };
        let s = if r == time {
            with_instance::<M>(i, call(f), |inst| {
                // SAFETY: `out` is one of the host's n_values writable elements.
                unsafe { out.write(inst.cur.time) };
                Ok(Status::Ok)
            })
        } else {
            // SAFETY: one element of each array.
            unsafe { a::get_real_as::<M>(call(f), i, vr.add(k), 1, out) }
        };
        if !succeeded(s) {
            return st(s);
        }
    }
    st(sys::fmi2Status_fmi2OK)
}

/// fmi3SetFloat64; the independent variable is refused (FMI 3.0 section 2.4.7.4).
///
/// # Safety
/// `vr` and `values` must hold `n_vr` and `n_values` elements; see the module documentation.
pub unsafe fn set_float64<M: Model>(
    i: Inst,
    vr: *const Vr,
    n_vr: usize,
    values: *const f64,
    n_values: usize,
) -> Status3 {
    let f = Func3::SetFloat64;
    if let Err(s) = check_lengths::<M>(i, f, n_vr, n_values) {
        return s;
    }
    let time = time_value_reference::<M>();
    // SAFETY: null or `n_vr` elements (this function's contract).
    if unsafe { slice(vr, n_vr) }.is_ok_and(|v| v.contains(&time)) {
        return refuse::<M>(
            i,
            f,
            format!(
                "value reference {time} is \"time\", the independent variable: it cannot be set"
            ),
        );
    }
    // SAFETY: the contract of this function.
    st(unsafe { a::set_real_as::<M>(call(f), i, vr, n_vr, values) })
}

macro_rules! same_type {
    ($($(#[$doc:meta])* $name:ident, $f:ident, $as:ident, $ptr:ty;)*) => {$(
        $(#[$doc])*
        ///
        /// # Safety
        /// `vr` and `values` must hold `n_vr` and `n_values` elements; see the module
        /// documentation.
        pub unsafe fn $name<M: Model>(
            i: Inst,
            vr: *const Vr,
            n_vr: usize,
            values: $ptr,
            n_values: usize,
        ) -> Status3 {
            if let Err(s) = check_lengths::<M>(i, Func3::$f, n_vr, n_values) {
                return s;
            }
            // SAFETY: the contract of this function; the C types are the same.
            st(unsafe { a::$as::<M>(call(Func3::$f), i, vr, n_vr, values) })
        }
    )*};
}

same_type! {
    /// fmi3GetInt32 (FMI 2.0's Integer).
    get_int32, GetInt32, get_integer_as, *mut i32;
    /// fmi3SetInt32.
    set_int32, SetInt32, set_integer_as, *const i32;
    /// fmi3GetString: the strings stay valid until the next call that sets a string or frees the
    /// instance.
    get_string, GetString, get_string_as, *mut sys3::fmi3String;
    /// fmi3SetString: the strings are copied.
    set_string, SetString, set_string_as, *const sys3::fmi3String;
}

/// fmi3GetBoolean: C `bool` (FMI 2.0's Boolean is an int).
///
/// # Safety
/// `vr` and `values` must hold `n_vr` and `n_values` elements; see the module documentation.
pub unsafe fn get_boolean<M: Model>(
    i: Inst,
    vr: *const Vr,
    n_vr: usize,
    values: *mut bool,
    n_values: usize,
) -> Status3 {
    let f = Func3::GetBoolean;
    if let Err(s) = check_lengths::<M>(i, f, n_vr, n_values) {
        return s;
    }
    if n_vr > 0 && values.is_null() {
        return refuse::<M>(i, f, format!("null output pointer with length {n_vr}"));
    }
    let mut ints = vec![0; n_vr.min(crate::api::MAX_VALUE_REFERENCES)];
    // SAFETY: `vr` holds n_vr elements (this function's contract); `ints` is as long, unless
    // n_vr exceeds the limit, which the getter refuses before writing.
    let s = unsafe { a::get_boolean_as::<M>(call(f), i, vr, n_vr, ints.as_mut_ptr()) };
    if succeeded(s) {
        for (k, b) in ints.iter().enumerate() {
            // SAFETY: k < n_vr = n_values, non-null (checked), writable per the contract.
            unsafe { values.add(k).write(*b != 0) };
        }
    }
    st(s)
}

/// fmi3SetBoolean.
///
/// # Safety
/// `vr` and `values` must hold `n_vr` and `n_values` elements; see the module documentation.
pub unsafe fn set_boolean<M: Model>(
    i: Inst,
    vr: *const Vr,
    n_vr: usize,
    values: *const bool,
    n_values: usize,
) -> Status3 {
    let f = Func3::SetBoolean;
    if let Err(s) = check_lengths::<M>(i, f, n_vr, n_values) {
        return s;
    }
    // Read as bytes: a C bool is one byte, and a byte other than 0 or 1 from a careless host is
    // taken as true rather than read as a Rust bool, which it would not be.
    // SAFETY: null or n_vr elements (this function's contract), each one byte.
    let bytes = match unsafe { slice(values.cast::<u8>(), n_vr) } {
        Ok(b) => b,
        Err(Fail(_, m)) => return refuse::<M>(i, f, m),
    };
    let ints: Vec<sys::fmi2Boolean> = bytes.iter().map(|&b| (b != 0).into()).collect();
    // SAFETY: `vr` holds n_vr elements, and `ints` as many.
    st(unsafe { a::set_boolean_as::<M>(call(f), i, vr, n_vr, ints.as_ptr()) })
}

/// A get or set of a type this FMU has no variables of: nothing to do for no value references,
/// otherwise refused naming the first one's type.
fn no_such_type<M: Model>(i: Inst, f: Func3, vr: *const Vr, n_vr: usize, ty: &str) -> Status3 {
    st(with_instance::<M>(i, call(f), |inst| {
        // SAFETY: null or n_vr elements (the contract of the exported function).
        let vrs = unsafe { slice(vr, n_vr) }?;
        match vrs.first() {
            None => Ok(Status::Ok),
            Some(&r) => match inst.defs.get(r as usize) {
                Some(d) => err(format!(
                    "value reference {r} (\"{}\") is not a {ty}; this FMU has no {ty} variables",
                    d.name
                )),
                None => err(format!(
                    "unknown value reference {r}; this FMU has no {ty} variables"
                )),
            },
        }
    }))
}

macro_rules! other_types {
    ($($(#[$doc:meta])* $name:ident, $f:ident, $ty:literal, ($($arg:ident: $at:ty),*);)*) => {$(
        $(#[$doc])*
        ///
        /// # Safety
        /// `vr` must hold `n_vr` elements; see the module documentation.
        pub unsafe fn $name<M: Model>(i: Inst, vr: *const Vr, n_vr: usize, $(_: $at),*) -> Status3 {
            no_such_type::<M>(i, Func3::$f, vr, n_vr, $ty)
        }
    )*};
}

other_types! {
    /// fmi3GetFloat32.
    get_float32, GetFloat32, "Float32", (values: *mut f32, n: usize);
    /// fmi3GetInt8.
    get_int8, GetInt8, "Int8", (values: *mut i8, n: usize);
    /// fmi3GetUInt8.
    get_uint8, GetUInt8, "UInt8", (values: *mut u8, n: usize);
    /// fmi3GetInt16.
    get_int16, GetInt16, "Int16", (values: *mut i16, n: usize);
    /// fmi3GetUInt16.
    get_uint16, GetUInt16, "UInt16", (values: *mut u16, n: usize);
    /// fmi3GetUInt32.
    get_uint32, GetUInt32, "UInt32", (values: *mut u32, n: usize);
    /// fmi3GetInt64.
    get_int64, GetInt64, "Int64", (values: *mut i64, n: usize);
    /// fmi3GetUInt64.
    get_uint64, GetUInt64, "UInt64", (values: *mut u64, n: usize);
    /// fmi3GetBinary.
    get_binary, GetBinary, "Binary", (sizes: *mut usize, values: *mut sys3::fmi3Binary, n: usize);
    /// fmi3GetClock.
    get_clock, GetClock, "Clock", (values: *mut bool);
    /// fmi3SetFloat32.
    set_float32, SetFloat32, "Float32", (values: *const f32, n: usize);
    /// fmi3SetInt8.
    set_int8, SetInt8, "Int8", (values: *const i8, n: usize);
    /// fmi3SetUInt8.
    set_uint8, SetUInt8, "UInt8", (values: *const u8, n: usize);
    /// fmi3SetInt16.
    set_int16, SetInt16, "Int16", (values: *const i16, n: usize);
    /// fmi3SetUInt16.
    set_uint16, SetUInt16, "UInt16", (values: *const u16, n: usize);
    /// fmi3SetUInt32.
    set_uint32, SetUInt32, "UInt32", (values: *const u32, n: usize);
    /// fmi3SetInt64.
    set_int64, SetInt64, "Int64", (values: *const i64, n: usize);
    /// fmi3SetUInt64.
    set_uint64, SetUInt64, "UInt64", (values: *const u64, n: usize);
    /// fmi3SetBinary.
    set_binary, SetBinary, "Binary", (sizes: *const usize, values: *const sys3::fmi3Binary, n: usize);
    /// fmi3SetClock.
    set_clock, SetClock, "Clock", (values: *const bool);
    /// fmi3GetIntervalDecimal.
    get_interval_decimal, GetIntervalDecimal, "Clock",
        (intervals: *mut f64, qualifiers: *mut sys3::fmi3IntervalQualifier);
    /// fmi3GetIntervalFraction.
    get_interval_fraction, GetIntervalFraction, "Clock",
        (counters: *mut u64, resolutions: *mut u64, qualifiers: *mut sys3::fmi3IntervalQualifier);
    /// fmi3GetShiftDecimal.
    get_shift_decimal, GetShiftDecimal, "Clock", (shifts: *mut f64);
    /// fmi3GetShiftFraction.
    get_shift_fraction, GetShiftFraction, "Clock", (counters: *mut u64, resolutions: *mut u64);
    /// fmi3SetIntervalDecimal.
    set_interval_decimal, SetIntervalDecimal, "Clock", (intervals: *const f64);
    /// fmi3SetIntervalFraction.
    set_interval_fraction, SetIntervalFraction, "Clock", (counters: *const u64, resolutions: *const u64);
    /// fmi3SetShiftDecimal.
    set_shift_decimal, SetShiftDecimal, "Clock", (shifts: *const f64);
    /// fmi3SetShiftFraction.
    set_shift_fraction, SetShiftFraction, "Clock", (counters: *const u64, resolutions: *const u64);
}
