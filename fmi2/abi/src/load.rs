//! Every FMI 2.0 function of a loaded binary, resolved from the list: the common and Co-Simulation
//! ones together ([`Functions`], all required, for a host of Co-Simulation FMUs), or apart
//! ([`CommonFunctions`] and [`CoSimulationFunctions`], for a host that also loads FMUs without
//! Co-Simulation), and the Model Exchange ones ([`ModelExchangeFunctions`], resolved only for an
//! FMU that declares Model Exchange).

use crate::sys;

/// The function type inside bindgen's `Option<fn>` aliases.
pub trait FnOf {
    /// The bare function-pointer type.
    type F: Copy;
}
impl<F: Copy> FnOf for Option<F> {
    type F = F;
}

/// A function the binary does not export.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MissingFunction(pub &'static str);

impl std::fmt::Display for MissingFunction {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "the binary does not export {}", self.0)
    }
}

impl std::error::Error for MissingFunction {}

macro_rules! functions {
    (global { $($g:ident $gc:ident $gt:ident $gr:ident ($($ga:tt)*) -> $gret:ty;)* }
     instance { $($i:ident $ic:ident $it:ident $ir:ident ($($ia:tt)*) -> $iret:ty;)* }
     co_simulation { $($c:ident $cc:ident $ct:ident $cr:ident ($($ca:tt)*) -> $cret:ty;)* }
     model_exchange { $($m:ident $mc:ident $mt:ident $mr:ident ($($ma:tt)*) -> $mret:ty;)* }) => {
        /// Every common and Co-Simulation FMI 2.0 function of a loaded binary, as bare function pointers with the header's
        /// types. All are resolved by [`Functions::load`], so a binary that lacks one is refused with
        /// its name, even if the host never calls it. The pointers are valid while the library is
        /// loaded: keep the `Library` alive at least as long as this value.
        #[allow(non_snake_case)]
        #[derive(Clone, Copy)]
        pub struct Functions {
            $(#[doc = concat!("`", stringify!($gc), "`")] pub $gc: <sys::$gt as FnOf>::F,)*
            $(#[doc = concat!("`", stringify!($ic), "`")] pub $ic: <sys::$it as FnOf>::F,)*
            $(#[doc = concat!("`", stringify!($cc), "`")] pub $cc: <sys::$ct as FnOf>::F,)*
        }

        impl Functions {
            /// Resolve every function in `lib`.
            pub fn load(lib: &libloading::Library) -> Result<Functions, MissingFunction> {
                Ok(Functions {
                    $($gc: resolve::<sys::$gt>(lib, stringify!($gc))?,)*
                    $($ic: resolve::<sys::$it>(lib, stringify!($ic))?,)*
                    $($cc: resolve::<sys::$ct>(lib, stringify!($cc))?,)*
                })
            }
        }

        /// The functions every FMI 2.0 binary exports, whichever interface it declares: the three
        /// without an instance and the common ones that take an instance (FMI 2.0 section 2.1); valid
        /// while the library is loaded, as [`Functions`].
        #[allow(non_snake_case)]
        #[derive(Clone, Copy)]
        pub struct CommonFunctions {
            $(#[doc = concat!("`", stringify!($gc), "`")] pub $gc: <sys::$gt as FnOf>::F,)*
            $(#[doc = concat!("`", stringify!($ic), "`")] pub $ic: <sys::$it as FnOf>::F,)*
        }

        impl CommonFunctions {
            /// Resolve every common function in `lib`.
            pub fn load(lib: &libloading::Library) -> Result<CommonFunctions, MissingFunction> {
                Ok(CommonFunctions {
                    $($gc: resolve::<sys::$gt>(lib, stringify!($gc))?,)*
                    $($ic: resolve::<sys::$it>(lib, stringify!($ic))?,)*
                })
            }
        }

        /// The nine Co-Simulation functions of a loaded binary (FMI 2.0 section 4), resolved only
        /// for an FMU that declares Co-Simulation; valid while the library is loaded, as
        /// [`Functions`].
        #[allow(non_snake_case)]
        #[derive(Clone, Copy)]
        pub struct CoSimulationFunctions {
            $(#[doc = concat!("`", stringify!($cc), "`")] pub $cc: <sys::$ct as FnOf>::F,)*
        }

        impl CoSimulationFunctions {
            /// Resolve every Co-Simulation function in `lib`.
            pub fn load(lib: &libloading::Library) -> Result<CoSimulationFunctions, MissingFunction> {
                Ok(CoSimulationFunctions {
                    $($cc: resolve::<sys::$ct>(lib, stringify!($cc))?,)*
                })
            }
        }

        /// The ten Model Exchange functions of a loaded binary, as bare function pointers with the
        /// header's types; valid while the library is loaded, as [`Functions`].
        #[allow(non_snake_case)]
        #[derive(Clone, Copy)]
        pub struct ModelExchangeFunctions {
            $(#[doc = concat!("`", stringify!($mc), "`")] pub $mc: <sys::$mt as FnOf>::F,)*
        }

        impl ModelExchangeFunctions {
            /// Resolve every Model Exchange function in `lib`.
            pub fn load(lib: &libloading::Library) -> Result<ModelExchangeFunctions, MissingFunction> {
                Ok(ModelExchangeFunctions {
                    $($mc: resolve::<sys::$mt>(lib, stringify!($mc))?,)*
                })
            }
        }
    };
}

crate::with_function_groups!(functions);

fn resolve<T>(lib: &libloading::Library, name: &'static str) -> Result<T::F, MissingFunction>
where
    T: FnOf + Copy + Into<Option<T::F>>,
{
    let mut symbol = Vec::with_capacity(name.len() + 1);
    symbol.extend_from_slice(name.as_bytes());
    symbol.push(0);
    // SAFETY: the symbol, when present, has the header's type: that is the contract of an FMI 2.0
    // binary, which exports each function under its standard name with the standard's signature.
    let sym = unsafe { lib.get::<T>(&symbol) };
    sym.ok()
        .and_then(|s| (*s).into())
        .ok_or(MissingFunction(name))
}

macro_rules! fmi3_functions {
    (global { $($g:ident $gc:ident $gt:ident $gr:ident ($($ga:tt)*) -> $gret:ty;)* }
     instance { $($i:ident $ic:ident $it:ident $ir:ident ($($ia:tt)*) -> $iret:ty;)* }
     model_exchange { $($m:ident $mc:ident $mt:ident $mr:ident ($($ma:tt)*) -> $mret:ty;)* }
     co_simulation { $($c:ident $cc:ident $ct:ident $cr:ident ($($ca:tt)*) -> $cret:ty;)* }
     scheduled_execution { $($x:tt)* }) => {
        /// The common FMI 3.0 functions of a binary (FMI 3.0 section 2.3), as bare function
        /// pointers with the header's types, all required; and those without an instance
        /// (fmi3GetVersion and the instantiation of each interface), each where the binary
        /// exports it: an FMU need not export the instantiation of an interface it does not
        /// declare. Valid while the library is loaded, as [`Functions`].
        #[allow(non_snake_case)]
        #[derive(Clone, Copy)]
        pub struct Fmi3Functions {
            $(#[doc = concat!("`", stringify!($gc), "`, if exported")]
              pub $gc: Option<<crate::sys3::$gt as FnOf>::F>,)*
            $(#[doc = concat!("`", stringify!($ic), "`")] pub $ic: <crate::sys3::$it as FnOf>::F,)*
        }

        impl Fmi3Functions {
            /// Resolve the FMI 3.0 functions in `lib`: every common one, and each one without an
            /// instance that it exports.
            pub fn load(lib: &libloading::Library) -> Result<Fmi3Functions, MissingFunction> {
                Ok(Fmi3Functions {
                    $($gc: resolve::<crate::sys3::$gt>(lib, stringify!($gc)).ok(),)*
                    $($ic: resolve::<crate::sys3::$it>(lib, stringify!($ic))?,)*
                })
            }
        }

        /// The FMI 3.0 Co-Simulation functions (section 4.2), for an FMU that declares it.
        #[allow(non_snake_case)]
        #[derive(Clone, Copy)]
        pub struct Fmi3CoSimulationFunctions {
            $(#[doc = concat!("`", stringify!($cc), "`")] pub $cc: <crate::sys3::$ct as FnOf>::F,)*
        }

        impl Fmi3CoSimulationFunctions {
            /// Resolve every FMI 3.0 Co-Simulation function in `lib`.
            pub fn load(lib: &libloading::Library) -> Result<Self, MissingFunction> {
                Ok(Fmi3CoSimulationFunctions {
                    $($cc: resolve::<crate::sys3::$ct>(lib, stringify!($cc))?,)*
                })
            }
        }

        /// The FMI 3.0 Model Exchange functions (section 3.2), for an FMU that declares it.
        #[allow(non_snake_case)]
        #[derive(Clone, Copy)]
        pub struct Fmi3ModelExchangeFunctions {
            $(#[doc = concat!("`", stringify!($mc), "`")] pub $mc: <crate::sys3::$mt as FnOf>::F,)*
        }

        impl Fmi3ModelExchangeFunctions {
            /// Resolve every FMI 3.0 Model Exchange function in `lib`.
            pub fn load(lib: &libloading::Library) -> Result<Self, MissingFunction> {
                Ok(Fmi3ModelExchangeFunctions {
                    $($mc: resolve::<crate::sys3::$mt>(lib, stringify!($mc))?,)*
                })
            }
        }
    };
}

crate::with_fmi3_functions!(fmi3_functions);
