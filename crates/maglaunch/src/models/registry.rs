//! The model registry: what a force model declares so that one line in its body's list
//! ([`cart_models`](super::cart_models)) puts it into the simulation.
//!
//! A model is a [`ForceModel`](super::ForceModel) (its load, its states). A model the
//! scenario configures by a section of its own (`[magnetic_drag]`) is also a [`Section`]: its
//! file carries the section's type (serde, unknown keys refused), its validation (every
//! problem at once, paths relative to the section) and its build (no I/O). The list's macro,
//! [`cart_models!`](crate::cart_models), generates from the one list:
//! - the struct of the body's models, in evaluation order ([`CartModels`](super::cart_models::CartModels));
//! - the sum of their loads in that order, for the right-hand side and for the outputs;
//! - the names a numerical failure is traced to (each model's [`ForceModel::NAME`]);
//! - the layout of the states the models own (in list order, after the body's 13);
//! - the scenario sections of the section models ([`ModelSections`](super::cart_models::ModelSections)):
//!   typed, validated, written to the resolved scenario, and known to sweeps and Monte Carlo
//!   (a section the scenario leaves out is there at its defaults), with no other edit.
//!
//! Dispatch stays static: the macro writes direct calls, which inline into the right-hand
//! side (JSBSim's fixed model order, nyx's open list of force models, made one list here); a
//! section model's load is called out of line ([`accumulate_section`]) so that an absent one
//! costs the right-hand side one test.
//!
//! The paper's sections (`[motor]`, `[aero]`, `[stator]`, `[stabiliser]`) are `held` entries:
//! their models are [`Section`]s too (type, units, validation and build in their files), but
//! the sections stay fields of the scenario's struct at their fixed places, lent to the
//! registry as [`HeldSections`](super::cart_models::HeldSections).
//!
//! Models whose inputs span several sections or need the assembled cart (the levitation and
//! its support tables, the rail contact in `[track]`, the mounted UAV, gravity) are *built*
//! entries: `scenario::build` assembles them.

use super::ForceModel;
use crate::problems::Problems;
use nalgebra::Vector3;
use serde::de::DeserializeOwned;
use serde::Serialize;
use std::fmt::Debug;

/// What a section model may know of the scenario when it is built: quantities the scenario
/// has already resolved (no file is read, nothing is printed).
#[derive(Debug, Clone, PartialEq)]
pub struct BuildContext {
    /// The mass the supports carry (the cart's, with the UAV's for a takeoff), kg.
    pub supported_mass_kg: f64,
    /// Gravitational acceleration, m/s^2.
    pub gravity_m_s2: f64,
    /// The support-bottom points relative to the cart's reference point O, body axes, m
    /// (front-left, front-right, rear-left, rear-right).
    pub support_points_b_m: [Vector3<f64>; super::SUPPORT_COUNT],
    /// The run's end time, s.
    pub t_end_s: f64,
}

/// A model configured by a scenario section of its own, `[SECTION]` with the section named
/// as the model's line in the list.
pub trait Section: ForceModel + Sized {
    /// The section's type. Its `Default` is the model switched off (or at the value the
    /// documentation gives), so that a scenario without the section runs without the model
    /// and its keys can still be swept.
    type Config: Debug + Clone + PartialEq + Default + Serialize + DeserializeOwned + schemars::JsonSchema;

    /// The unit of each numeric key of the section (`("c_n_s_m", "N s/m")`; `"1"` for a
    /// dimensionless one): what batch tables label the key's column with.
    const UNITS: &'static [(&'static str, &'static str)];

    /// Every problem of the section, at paths relative to it (`c_n_s_m`, not
    /// `magnetic_drag.c_n_s_m`: the registry adds the section's name).
    fn validate(config: &Self::Config, problems: &mut Problems);

    /// The model from its validated section (an optional model, `Option<M>`, is `None`
    /// where the section switches it off).
    fn build(config: &Self::Config, ctx: &BuildContext) -> Result<Self, String>;
}

/// The unit `units` (a [`Section::UNITS`]) declares for `key`, a path inside the section
/// (`thrust_profile.3.thrust_n`; a `*` of the declaration matches an array index).
pub fn unit_in(units: &[(&str, &'static str)], key: &str) -> Option<&'static str> {
    let keys: Vec<&str> = key.split('.').collect();
    let matches = |pattern: &str| {
        let parts: Vec<&str> = pattern.split('.').collect();
        parts.len() == keys.len()
            && parts.iter().zip(&keys).all(|(p, k)| *p == *k || (*p == "*" && k.parse::<usize>().is_ok()))
    };
    units.iter().find(|(pattern, _)| matches(pattern)).map(|(_, unit)| *unit)
}

/// Whether `value` is its type's default (a section left at its defaults is not written to
/// the resolved scenario: a scenario that never named it reads as before).
pub fn is_default<T: Default + PartialEq>(value: &T) -> bool {
    *value == T::default()
}

/// Adds `model`'s force magnitude (N, or infinity where it is not finite) to `out` under its
/// name, if the model is present: what a numerical failure is traced to.
pub fn push_force<M: ForceModel>(out: &mut Vec<(&'static str, f64)>, model: &M, ctx: &super::ForceContext) {
    if model.present() {
        let mut sum = super::LoadSum::default();
        model.accumulate(ctx, &mut sum);
        out.push((M::NAME, sum.total(ctx).force_norm_if_finite()));
    }
}

/// A section model's load, if the scenario switched it on: out of line, so that the
/// right-hand side of a cart without it pays one test (inlined, an absent model's loop
/// made the whole sum spill: 1,071 -> 1,114 instructions a cart RHS, callgrind), and one with
/// it a call.
#[inline(always)]
pub fn accumulate_section<M: ForceModel>(
    model: &Option<M>,
    ctx: &super::ForceContext,
    sum: &mut super::LoadSum,
) {
    if let Some(m) = model {
        accumulate_out_of_line(m, ctx, sum);
    }
}

#[inline(never)]
fn accumulate_out_of_line<M: ForceModel>(model: &M, ctx: &super::ForceContext, sum: &mut super::LoadSum) {
    model.accumulate(ctx, sum);
}

/// Generates a body's model set from its one list (see the module docs; a tt-muncher sorts
/// the entries into the ordered list, the built ones, the held sections and the own
/// sections): `inputs` are fields the models read through the context (the wind), not force
/// models; `models` is the list in evaluation order, each entry one of
/// - `name: Type`: a model the scenario's build assembles from several sections;
/// - `name: held(key) Type`: a [`Section`] model whose section `[key]` has its fixed place in
///   the scenario's own struct (the paper's sections, written where they always were);
/// - `name: section Type`: a [`Section`] model with a section `[name]` of its own (typed apart,
///   appended to the resolved scenario), its load called out of line (`Type` an `Option`).
#[macro_export]
macro_rules! cart_models {
    (inputs { $($inputs:tt)* } models { $($models:tt)* }) => {
        $crate::cart_models!(@munch [$($inputs)*] [] [] [] [] $($models)*);
    };
    // An own-section model: in the ordered list and in the own sections.
    (@munch [$($inputs:tt)*] [$($all:tt)*] [$($built:tt)*] [$($held:tt)*] [$($secs:tt)*]
        $(#[$m:meta])* $name:ident : section $ty:ty, $($rest:tt)*) => {
        $crate::cart_models!(@munch [$($inputs)*]
            [$($all)* ($(#[$m])* section $name : $ty)]
            [$($built)*]
            [$($held)*]
            [$($secs)* ($(#[$m])* $name : $ty)]
            $($rest)*);
    };
    // A held-section model: in the ordered list and in the held sections.
    (@munch [$($inputs:tt)*] [$($all:tt)*] [$($built:tt)*] [$($held:tt)*] [$($secs:tt)*]
        $(#[$m:meta])* $name:ident : held($key:ident) $ty:ty, $($rest:tt)*) => {
        $crate::cart_models!(@munch [$($inputs)*]
            [$($all)* ($(#[$m])* inline $name : $ty)]
            [$($built)*]
            [$($held)* ($name $key : $ty)]
            [$($secs)*]
            $($rest)*);
    };
    // A built model: in the ordered list and in the built ones.
    (@munch [$($inputs:tt)*] [$($all:tt)*] [$($built:tt)*] [$($held:tt)*] [$($secs:tt)*]
        $(#[$m:meta])* $name:ident : $ty:ty, $($rest:tt)*) => {
        $crate::cart_models!(@munch [$($inputs)*]
            [$($all)* ($(#[$m])* inline $name : $ty)]
            [$($built)* ($(#[$m])* $name : $ty)]
            [$($held)*]
            [$($secs)*]
            $($rest)*);
    };
    // An own-section model's load out of line, the others' inlined.
    (@accumulate section $field:expr, $ctx:expr, $sum:expr) => {
        $crate::models::registry::accumulate_section(&$field, $ctx, $sum)
    };
    (@accumulate inline $field:expr, $ctx:expr, $sum:expr) => {
        $field.accumulate($ctx, $sum)
    };
    (@munch
        [$( $(#[$im:meta])* $iname:ident : $ity:ty, )*]
        [$( ($(#[$am:meta])* $akind:ident $aname:ident : $aty:ty) )*]
        [$( ($(#[$bm:meta])* $bname:ident : $bty:ty) )*]
        [$( ($hname:ident $hkey:ident : $hty:ty) )*]
        [$( ($(#[$sm:meta])* $sname:ident : $sty:ty) )*]
    ) => {
        /// The force models of a cart, in their evaluation order (generated from the list).
        #[derive(Debug, Clone, PartialEq)]
        pub struct CartModels {
            $( $(#[$am])* pub $aname: $aty, )*
            $( $(#[$im])* pub $iname: $ity, )*
        }

        /// The models the scenario's build assembles itself (the section models are built
        /// from their sections by [`CartModels::assemble`]).
        #[derive(Debug, Clone, PartialEq)]
        pub struct BuiltCartModels {
            $( $(#[$im])* pub $iname: $ity, )*
            $( $(#[$bm])* pub $bname: $bty, )*
        }

        /// The held sections: the scenario's own fields that configure a model each, lent
        /// to the registry (one field per `held(key)` entry, named by its key).
        #[derive(Debug, Clone, Copy)]
        pub struct HeldSections<'a> {
            $( pub $hkey: &'a <$hty as $crate::models::registry::Section>::Config, )*
        }

        impl HeldSections<'_> {
            /// The sections' names, in list order.
            pub const NAMES: &'static [&'static str] = &[$( stringify!($hkey) ),*];

            /// Every problem of every held section, at its full path, in list order.
            pub fn validate(&self, problems: &mut $crate::problems::Problems) {
                $(
                    problems.under(stringify!($hkey), |p| {
                        <$hty as $crate::models::registry::Section>::validate(self.$hkey, p)
                    });
                )*
            }

        }

        /// The scenario sections of the own-section models, one field per section.
        #[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize, schemars::JsonSchema)]
        #[serde(deny_unknown_fields)]
        pub struct ModelSections {
            $(
                $(#[$sm])*
                #[serde(default, skip_serializing_if = "crate::models::registry::is_default")]
                pub $sname: <$sty as $crate::models::registry::Section>::Config,
            )*
        }

        impl ModelSections {
            /// The sections' names: the scenario's top-level keys they own.
            pub const NAMES: &'static [&'static str] = &[$( stringify!($sname) ),*];

            /// Every problem of every section, at its full path.
            #[allow(unused_variables)] // a list without section models
            pub fn validate(&self, problems: &mut $crate::problems::Problems) {
                $(
                    problems.under(stringify!($sname), |p| {
                        <$sty as $crate::models::registry::Section>::validate(&self.$sname, p)
                    });
                )*
            }


            /// Every section at its defaults, as TOML (what a batch looks a path up in when
            /// the scenario leaves a section out).
            #[allow(unused_mut)] // a list without section models
            pub fn defaults_toml() -> Result<toml::Table, String> {
                let mut out = toml::Table::new();
                $(
                    let section = <$sty as $crate::models::registry::Section>::Config::default();
                    let value = toml::Table::try_from(&section).map_err(|e| e.to_string())?;
                    out.insert(stringify!($sname).to_owned(), toml::Value::Table(value));
                )*
                Ok(out)
            }
        }

        impl CartModels {
            /// The declared unit of a key of any model's section, held or own
            /// (`motor.thrust_lag_s`, `magnetic_drag.c_n_s_m`).
            pub fn section_unit(path: &str) -> Option<&'static str> {
                let (section, key) = path.split_once('.')?;
                $(
                    if section == stringify!($hkey) {
                        let units = <$hty as $crate::models::registry::Section>::UNITS;
                        return $crate::models::registry::unit_in(units, key);
                    }
                )*
                $(
                    if section == stringify!($sname) {
                        let units = <$sty as $crate::models::registry::Section>::UNITS;
                        return $crate::models::registry::unit_in(units, key);
                    }
                )*
                let _ = key;
                None
            }

            /// The full set: the built models and each section model from its section, with
            /// the models' states laid out in list order. An error names the section.
            #[allow(unused_variables)] // a list without section models
            pub fn assemble(
                built: BuiltCartModels,
                held: HeldSections<'_>,
                sections: &ModelSections,
                ctx: &$crate::models::registry::BuildContext,
            ) -> Result<Self, (&'static str, String)> {
                let BuiltCartModels { $( $iname, )* $( $bname, )* } = built;
                let mut models = Self {
                    $( $iname, )*
                    $( $bname, )*
                    $(
                        $hname: <$hty as $crate::models::registry::Section>::build(held.$hkey, ctx)
                            .map_err(|e| (stringify!($hkey), e))?,
                    )*
                    $(
                        $sname: <$sty as $crate::models::registry::Section>::build(&sections.$sname, ctx)
                            .map_err(|e| (stringify!($sname), e))?,
                    )*
                };
                models.place_states();
                let n = models.state_len();
                if n > $crate::models::MAX_MODEL_STATES {
                    let most = $crate::models::MAX_MODEL_STATES;
                    return Err(("models", format!("the models own {n} states together; a run carries at most {most}")));
                }
                Ok(models)
            }

            /// Gives each model with states its first index, in list order.
            pub fn place_states(&mut self) {
                let mut next = 0;
                $( self.$aname.place_states(next); next += self.$aname.state_len(); )*
                let _ = next;
            }

            /// Every model's load, in list order (the right-hand side's path; always inlined
            /// into it, as the hand-written sum was).
            #[inline(always)]
            pub fn accumulate(&self, ctx: &ForceContext, sum: &mut LoadSum) {
                $( $crate::cart_models!(@accumulate $akind self.$aname, ctx, sum); )*
            }

            /// As [`accumulate`](Self::accumulate), keeping the parts the outputs report.
            pub fn accumulate_observed(&self, ctx: &ForceContext, sum: &mut LoadSum, parts: &mut ObservedLoads) {
                $( self.$aname.accumulate_observed(ctx, sum, parts); )*
            }

            /// Each present model's force magnitude (N) in the context, in list order.
            pub fn forces_n(&self, ctx: &ForceContext) -> Vec<(&'static str, f64)> {
                let mut out = Vec::new();
                $( $crate::models::registry::push_force(&mut out, &self.$aname, ctx); )*
                out
            }

            /// Number of states the models own together.
            pub fn state_len(&self) -> usize {
                0 $( + self.$aname.state_len() )*
            }

            /// The derivatives of the models' own states, indexed as the context's.
            #[inline]
            pub fn state_derivative(&self, ctx: &ForceContext, d: &mut [f64]) {
                $( self.$aname.state_derivative(ctx, d); )*
            }
        }
    };
}
