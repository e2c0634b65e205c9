//! The by-name registry of a method enum (`ALL`, `name`, `names`,
//! `Display`, `FromStr` with an error listing the names), shared by
//! [`crate::MlcpMethod`] and [`crate::BoxedMethod`].

/// Implements the registry for `$ty` with the variants and names given.
macro_rules! named_methods {
    ($ty:ident, $n:literal, [$($variant:ident => $name:literal),+ $(,)?]) => {
        impl $ty {
            /// Every method.
            pub const ALL: [$ty; $n] = [$($ty::$variant),+];

            /// The name [`FromStr`](std::str::FromStr) accepts.
            pub fn name(self) -> &'static str {
                match self {
                    $($ty::$variant => $name),+
                }
            }

            /// The names of every method, in order.
            pub fn names() -> [&'static str; $n] {
                Self::ALL.map($ty::name)
            }
        }

        impl std::fmt::Display for $ty {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.name())
            }
        }

        impl std::str::FromStr for $ty {
            type Err = $crate::LcpError;

            fn from_str(s: &str) -> Result<Self, $crate::LcpError> {
                Self::ALL
                    .into_iter()
                    .find(|m| m.name() == s)
                    .ok_or_else(|| $crate::LcpError::InvalidSetting {
                        field: "method",
                        reason: format!("`{s}` is not one of {}", Self::names().join(", ")),
                    })
            }
        }
    };
}

pub(crate) use named_methods;
