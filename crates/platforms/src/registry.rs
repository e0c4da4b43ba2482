//! One table per kind of named, parameterised thing (designs here; instruments and procedures in
//! `testbench`): the [`registry!`](crate::registry!) macro turns a list of
//! `"kebab-name" => Variant(ParamsType), "one-line description";` rows into the enum, its
//! name list, descriptions, strict serde and the dispatch to the kind's trait — so adding one is
//! one new file plus one registry row, and no name is matched anywhere else.
//!
//! Serialised form (TOML / JSON): `{ name = "mit-level-vial", params = { ... } }`, `params`
//! optional (defaults) and strict (unknown keys are errors, through the params type's
//! `deny_unknown_fields`); `name` must come before `params` (in TOML, write `name` above the
//! `[x.params]` table, as every shipped scenario does).

/// Build a registry enum: see the [module docs](crate::registry).
///
/// ```ignore
/// registry! {
///     /// Docs of the enum.
///     pub enum Design: DesignDef, "platform design" {
///         "bare-floor" => BareFloor(BareFloorParams), "the instrument bolted to the ground";
///     }
/// }
/// ```
///
/// Generates `enum Design { BareFloor(BareFloorParams), … }` with `NAMES`, `ENTRIES` (name,
/// description), `name()`, `by_name()`, `def() -> &dyn DesignDef`, `Default` (the first row with
/// default parameters), and `Serialize`/`Deserialize` as `{name, params}`. Every params type must
/// be `Clone + Debug + PartialEq + Default + Serialize + Deserialize` and implement the trait.
#[macro_export]
macro_rules! registry {
    (
        $(#[$meta:meta])*
        $vis:vis enum $Enum:ident : $Trait:path, $what:literal {
            $( $name:literal => $Variant:ident($Params:ty), $desc:literal; )+
        }
    ) => {
        $(#[$meta])*
        // The variants are parameter structs, built once per run and never in a hot path: a
        // large one (a design carrying whole sensor parameter sets) costs nothing worth a Box.
        #[allow(clippy::large_enum_variant)]
        #[derive(Clone, Debug, PartialEq)]
        $vis enum $Enum {
            $(
                #[doc = concat!("`", $name, "`: ", $desc, ".")]
                $Variant($Params),
            )+
        }

        impl $Enum {
            /// The registered names, in registry order.
            pub const NAMES: &'static [&'static str] = &[$($name),+];
            /// `(name, one-line description)` of every entry, in registry order.
            pub const ENTRIES: &'static [(&'static str, &'static str)] = &[$(($name, $desc)),+];

            /// The entry's kebab-case name.
            pub fn name(&self) -> &'static str {
                match self { $( $Enum::$Variant(_) => $name, )+ }
            }

            /// The entry `name` with default parameters, or `None`.
            pub fn by_name(name: &str) -> Option<Self> {
                match name {
                    $( $name => Some($Enum::$Variant(<$Params as Default>::default())), )+
                    _ => None,
                }
            }

            /// The parameters, through the kind's trait.
            pub fn def(&self) -> &dyn $Trait {
                match self { $( $Enum::$Variant(p) => p, )+ }
            }

            /// What the entries are (for messages), e.g. `"platform design"`.
            pub const WHAT: &'static str = $what;
        }

        impl Default for $Enum {
            fn default() -> Self {
                // The first row.
                Self::by_name(Self::NAMES[0]).expect("the first registry row")
            }
        }

        impl ::serde::Serialize for $Enum {
            fn serialize<S: ::serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                use ::serde::ser::SerializeStruct;
                let mut st = s.serialize_struct(stringify!($Enum), 2)?;
                st.serialize_field("name", self.name())?;
                match self { $( $Enum::$Variant(p) => st.serialize_field("params", p)?, )+ }
                st.end()
            }
        }

        impl<'de> ::serde::Deserialize<'de> for $Enum {
            fn deserialize<D: ::serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                use ::serde::de::{self, MapAccess, Visitor, DeserializeSeed};
                struct Params<'a>(&'a str);
                impl<'de> DeserializeSeed<'de> for Params<'_> {
                    type Value = $Enum;
                    fn deserialize<D2: ::serde::Deserializer<'de>>(
                        self,
                        d: D2,
                    ) -> Result<$Enum, D2::Error> {
                        match self.0 {
                            $( $name => Ok($Enum::$Variant(<$Params as ::serde::Deserialize>::deserialize(d)?)), )+
                            other => Err(de::Error::unknown_variant(other, $Enum::NAMES)),
                        }
                    }
                }
                struct V;
                impl<'de> Visitor<'de> for V {
                    type Value = $Enum;
                    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                        write!(f, "a {} table with `name` (one of {}) and optional `params`", $what, $Enum::NAMES.join(", "))
                    }
                    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<$Enum, A::Error> {
                        let mut name: Option<String> = None;
                        let mut value: Option<$Enum> = None;
                        while let Some(key) = map.next_key::<String>()? {
                            match key.as_str() {
                                "name" => {
                                    if name.is_some() {
                                        return Err(de::Error::duplicate_field("name"));
                                    }
                                    let n: String = map.next_value()?;
                                    if !$Enum::NAMES.contains(&n.as_str()) {
                                        return Err(de::Error::unknown_variant(&n, $Enum::NAMES));
                                    }
                                    name = Some(n);
                                }
                                "params" => {
                                    let Some(n) = name.as_deref() else {
                                        return Err(de::Error::custom(
                                            "`name` must come before `params`",
                                        ));
                                    };
                                    if value.is_some() {
                                        return Err(de::Error::duplicate_field("params"));
                                    }
                                    value = Some(map.next_value_seed(Params(n))?);
                                }
                                other => {
                                    return Err(de::Error::unknown_field(other, &["name", "params"]));
                                }
                            }
                        }
                        let Some(n) = name else {
                            return Err(de::Error::missing_field("name"));
                        };
                        Ok(match value {
                            Some(v) => v,
                            None => $Enum::by_name(&n).expect("a registered name"),
                        })
                    }
                }
                d.deserialize_struct(stringify!($Enum), &["name", "params"], V)
            }
        }
    };
}
