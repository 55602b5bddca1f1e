//! One name per value: an enum the user can pick from (a scheme, a lobe, a
//! light kind) declares each value's name and title once, with
//! [`named_enum!`](crate::named_enum), and the command line (clap's
//! `ValueEnum`), links and presets (serde), the panel, the feature key's
//! description and the bench's CSV all take them from there.

/// A user-pickable enum whose values each carry one name.
pub trait Named: Copy + Eq + 'static {
    /// What a value is, for messages: "scheme", "specular lobe".
    const WHAT: &'static str;
    /// Every value, in the order the panel and `--help` list them.
    const ALL: &'static [Self];

    /// The name on the command line, in links, presets and the bench's CSV.
    fn name(self) -> &'static str;

    /// The name the panel shows.
    fn title(self) -> &'static str;

    /// The value named `name`, if there is one.
    fn from_name(name: &str) -> Option<Self> {
        Self::ALL.iter().copied().find(|v| v.name() == name)
    }

    /// "flat, gouraud or phong": what a parser expected.
    fn expected() -> String {
        let names: Vec<&str> = Self::ALL.iter().map(|v| v.name()).collect();
        match names.split_last() {
            Some((last, [])) => (*last).to_string(),
            Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
            None => String::new(),
        }
    }
}

/// Declares an enum whose values each have one name and one title, and
/// derives from them its [`Named`] impl, serde (as the name), clap's
/// `ValueEnum` (the name, with the title as help) and `Display` (the name).
///
/// ```ignore
/// named_enum! {
///     /// Doc.
///     pub enum Shading: "scheme" {
///         /// Doc.
///         Flat = ("flat", "Flat"),
///     }
/// }
/// ```
// Exported for the crate's own modules only (`crate::named_enum!`): its
// clap impl is gated on this crate's `cli` feature, which a macro expanded
// in another crate could not see.
#[doc(hidden)]
#[macro_export]
macro_rules! named_enum {
    (
        $(#[$meta:meta])*
        $vis:vis enum $ty:ident : $what:literal {
            $( $(#[$vmeta:meta])* $variant:ident = ($name:literal, $title:literal) ),+ $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        $vis enum $ty {
            $( $(#[$vmeta])* $variant, )+
        }

        // Inherent twins of the trait's items, so that callers need no import.
        #[allow(dead_code)]
        impl $ty {
            /// Every value, in the order the panel and `--help` list them.
            pub const ALL: &'static [Self] = &[$($ty::$variant),+];

            /// The name on the command line, in links, presets and CSVs.
            pub fn name(self) -> &'static str {
                match self { $($ty::$variant => $name,)+ }
            }

            /// The name the panel shows.
            pub fn title(self) -> &'static str {
                match self { $($ty::$variant => $title,)+ }
            }

            /// The value named `name`, if there is one.
            pub fn from_name(name: &str) -> Option<Self> {
                <Self as $crate::model::names::Named>::from_name(name)
            }

            /// "a, b or c": what a parser expected.
            pub fn expected() -> String {
                <Self as $crate::model::names::Named>::expected()
            }
        }

        impl $crate::model::names::Named for $ty {
            const WHAT: &'static str = $what;
            const ALL: &'static [Self] = $ty::ALL;
            fn name(self) -> &'static str {
                $ty::name(self)
            }
            fn title(self) -> &'static str {
                $ty::title(self)
            }
        }

        impl ::std::fmt::Display for $ty {
            fn fmt(&self, f: &mut ::std::fmt::Formatter<'_>) -> ::std::fmt::Result {
                f.write_str(self.name())
            }
        }

        impl ::serde::Serialize for $ty {
            fn serialize<S: ::serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.serialize_str(self.name())
            }
        }

        impl<'de> ::serde::Deserialize<'de> for $ty {
            fn deserialize<D: ::serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                let text = <::std::borrow::Cow<'de, str> as ::serde::Deserialize>::deserialize(d)?;
                <Self as $crate::model::names::Named>::from_name(&text).ok_or_else(|| {
                    ::serde::de::Error::unknown_variant(&text, &[$($name),+])
                })
            }
        }

        // The command line's parser, where there is one.
        #[cfg(feature = "cli")]
        impl ::clap::ValueEnum for $ty {
            fn value_variants<'a>() -> &'a [Self] {
                <Self as $crate::model::names::Named>::ALL
            }
            fn to_possible_value(&self) -> Option<::clap::builder::PossibleValue> {
                Some(::clap::builder::PossibleValue::new(self.name()).help(self.title()))
            }
        }
    };
}

#[cfg(test)]
mod tests {

    crate::named_enum! {
        /// A test enum.
        enum Fruit: "fruit" {
            /// An apple.
            Apple = ("apple", "An apple"),
            /// A pear.
            Pear = ("pear", "A pear"),
            /// A plum.
            Plum = ("plum", "A plum"),
        }
    }

    #[test]
    fn names_round_trip_through_every_codec() {
        for &f in Fruit::ALL {
            assert_eq!(Fruit::from_name(f.name()), Some(f));
            let json = serde_json::to_string(&f).unwrap();
            assert_eq!(json, format!("\"{}\"", f.name()));
            assert_eq!(serde_json::from_str::<Fruit>(&json).unwrap(), f);
            #[cfg(feature = "cli")]
            assert_eq!(clap::ValueEnum::from_str(f.name(), false), Ok(f));
        }
        assert_eq!(Fruit::from_name("fig"), None);
        assert!(serde_json::from_str::<Fruit>("\"fig\"").is_err());
        assert_eq!(Fruit::expected(), "apple, pear or plum");
        assert_eq!(Fruit::Pear.to_string(), "pear");
    }
}
