//! [`export_fmu!`]: the `extern "C"` entry points of an FMU, generated from the one list of FMI 2.0
//! functions and the one list of FMI 3.0 functions in `fmi2-abi`.

/// Export every FMI 2.0 and FMI 3.0 function (Co-Simulation and Model Exchange) for a
/// [`Model`](crate::Model) type.
///
/// Call it once in an FMU crate (a `cdylib`): `fmi2::export_fmu!(MyModel);`. Each function is a thin
/// `extern "C"` wrapper with the standard's name and the official header's signature (checked at
/// compile time against the bindgen type of the header, `fmi2...TYPE`) that forwards to the generic
/// function of the same role in [`api`](crate::api).
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        $crate::abi::with_functions!([$crate::__export_functions] $model;);
        $crate::abi::with_fmi3_functions!([$crate::__export_fmi3_functions] $model;);
    };
}

/// Implementation detail of [`export_fmu!`]: the FMI 3.0 functions, one `extern "C"` definition
/// and one signature check (against `fmi_sys::fmi3`'s `fmi3...TYPE`) per entry of the list.
#[doc(hidden)]
#[macro_export]
macro_rules! __export_fmi3_functions {
    ($model:ty; $($group:ident { $($f:ident $c:ident $t:ident $r:ident ($($a:ident : $at:ty),*) -> $ret:ty;)* })*) => {
        const _: () = {
            $($(
                #[unsafe(no_mangle)]
                #[allow(clippy::unused_unit)]
                #[allow(unused_unsafe)]
                unsafe extern "C" fn $c($($a: $at),*) -> $ret {
                    // SAFETY: the host upholds the C API's contract for these arguments (valid or
                    // null pointers, counts that match); the generic function checks what it can,
                    // and an instance handle is looked up, never dereferenced blindly.
                    unsafe { $crate::fmi3::api::$r::<$model>($($a),*) }
                }
                const _: $crate::sys3::$t = Some($c);
            )*)*
        };
    };
}

/// Implementation detail of [`export_fmu!`]: one `extern "C"` definition and one signature check per
/// entry of the list.
#[doc(hidden)]
#[macro_export]
macro_rules! __export_functions {
    ($model:ty;
     global { $($g:ident $gc:ident $gt:ident $gr:ident ($($ga:ident : $gat:ty),*) -> $gret:ty;)* }
     instance { $($i:ident $ic:ident $it:ident $ir:ident ($($ia:ident : $iat:ty),*) -> $iret:ty;)* }
     model_exchange { $($m:ident $mc:ident $mt:ident $mr:ident ($($ma:ident : $mat:ty),*) -> $mret:ty;)* }) => {
        const _: () = {
            $(
                #[unsafe(no_mangle)]
                #[allow(clippy::unused_unit)]
                #[allow(unused_unsafe)]
                unsafe extern "C" fn $gc($($ga: $gat),*) -> $gret {
                    // SAFETY: the host upholds the C API's contract for these arguments (valid or
                    // null pointers, counts that match); the generic function checks what it can.
                    unsafe { $crate::api::$gr::<$model>($($ga),*) }
                }
                const _: $crate::sys::$gt = Some($gc);
            )*
            $(
                #[unsafe(no_mangle)]
                #[allow(clippy::unused_unit)]
                unsafe extern "C" fn $ic($($ia: $iat),*) -> $iret {
                    // SAFETY: as above; the instance handle is looked up, never dereferenced blindly.
                    unsafe { $crate::api::$ir::<$model>($($ia),*) }
                }
                const _: $crate::sys::$it = Some($ic);
            )*
            $(
                #[unsafe(no_mangle)]
                unsafe extern "C" fn $mc($($ma: $mat),*) -> $mret {
                    // SAFETY: as above; the instance handle is looked up, never dereferenced blindly.
                    unsafe { $crate::api::$mr::<$model>($($ma),*) }
                }
                const _: $crate::sys::$mt = Some($mc);
            )*
        };
    };
}
