//! The variable table's macro: an FMU's variables declared once, its own ones by name and the
//! parameter rows of its structs, in value-reference order.

use crate::vars::VarDef;

/// Implemented (by [`variable_table!`](crate::variable_table)) for the type that names an FMU's
/// variables.
pub trait Variables: Copy + Eq + std::fmt::Debug + Send + Sync + 'static {
    /// Every variable, in value-reference order.
    const ALL: &'static [Self];
    /// The declaration of one variable.
    fn def(self) -> VarDef;
    /// Value reference = position in [`Self::ALL`].
    fn vr(self) -> u32;
}

/// Declare an FMU's variables once, in value-reference order: the FMU's own variables, each a
/// name with its [`VarDef`], and the parameter rows of a struct, `params(ROWS)` (or
/// `params(ROWS, "note")`, which appends the note to each description), each row becoming one
/// parameter. The result is a type whose associated constants name the FMU's own variables.
///
/// ```
/// use fmi2::{VarDef, Variables};
/// #[derive(Default)]
/// struct Gain {
///     k: f64,
/// }
/// const GAIN: &[parameters::Param<Gain>] =
///     &[parameters::Param::<Gain>::real("k", "1", 2.0, |g| &mut g.k).doc("gain")];
///
/// fmi2::variable_table! {
///     /// Variables of a gain.
///     pub struct Var {
///         U = VarDef::real("u", 0.0).input().doc("input"),
///         params(GAIN),
///         Y = VarDef::real("y", 0.0).output().doc("output"),
///     }
/// }
/// assert_eq!((Var::U.vr(), Var::Y.vr()), (0, 2));
/// assert_eq!(Var::ALL.len(), 3);
/// assert_eq!(Var::ALL[1].def().name, "k");
/// ```
#[macro_export]
macro_rules! variable_table {
    ($(#[$meta:meta])* $vis:vis struct $name:ident { $($body:tt)* }) => {
        $crate::__variable_rows! { (table i) [$(#[$meta])*] $vis $name [0usize] [] []; $($body)* }
    };
}

/// The rows of [`variable_table!`], one at a time: the next value reference, the statements
/// that fill the table and the constants of the own variables.
#[doc(hidden)]
#[macro_export]
macro_rules! __variable_rows {
    (($t:ident $i:ident) [$($meta:tt)*] $vis:vis $name:ident [$($at:tt)*] [$($fill:tt)*] [$($consts:tt)*];
        params($rows:path $(, $note:literal)?) $(, $($rest:tt)*)?) => {
        $crate::__variable_rows! {
            ($t $i) [$($meta)*] $vis $name [$($at)* + $rows.len()]
            [$($fill)* {
                let rows: &[_] = $rows;
                let mut k = 0;
                while k < rows.len() {
                    $t[$i] = $crate::VarDef::param(&rows[k], $crate::__note!($($note)?));
                    $i += 1;
                    k += 1;
                }
            }]
            [$($consts)*];
            $($($rest)*)?
        }
    };
    (($t:ident $i:ident) [$($meta:tt)*] $vis:vis $name:ident [$($at:tt)*] [$($fill:tt)*] [$($consts:tt)*];
        $variant:ident = $def:expr $(, $($rest:tt)*)?) => {
        $crate::__variable_rows! {
            ($t $i) [$($meta)*] $vis $name [$($at)* + 1]
            [$($fill)* $t[$i] = $def; $i += 1;]
            [$($consts)* pub const $variant: $name = $name(($($at)*) as u32);];
            $($($rest)*)?
        }
    };
    (($t:ident $i:ident) [$($meta:tt)*] $vis:vis $name:ident [$($at:tt)*] [$($fill:tt)*] [$($consts:tt)*];) => {
        $($meta)*
        #[derive(Clone, Copy, PartialEq, Eq, Hash)]
        $vis struct $name(u32);

        #[allow(non_upper_case_globals, missing_docs, dead_code)]
        impl $name {
            $($consts)*
        }

        impl $name {
            /// The declarations, in value-reference order.
            const TABLE: &'static [$crate::VarDef] = &{
                let mut $t = [$crate::VarDef::PLACEHOLDER; $($at)*];
                let mut $i = 0usize;
                $($fill)*
                assert!($i == $t.len());
                $t
            };
        }

        impl $crate::Variables for $name {
            const ALL: &'static [Self] = &{
                let mut all = [$name(0); $($at)*];
                let mut k = 0;
                while k < all.len() {
                    all[k] = $name(k as u32);
                    k += 1;
                }
                all
            };
            fn def(self) -> $crate::VarDef {
                Self::TABLE[self.0 as usize]
            }
            fn vr(self) -> u32 {
                self.0
            }
        }

        impl ::std::fmt::Debug for $name {
            fn fmt(&self, f: &mut ::std::fmt::Formatter<'_>) -> ::std::fmt::Result {
                f.write_str(Self::TABLE[self.0 as usize].name)
            }
        }
    };
}

/// The note of a `params(...)` entry of [`variable_table!`].
#[doc(hidden)]
#[macro_export]
macro_rules! __note {
    () => {
        None
    };
    ($note:literal) => {
        Some($note)
    };
}
