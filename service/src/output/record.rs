//! A record is a flat struct whose fields every writer visits in order: one declaration (the
//! `record!` macro) gives the struct with its serde and OpenAPI derives, the list of its field
//! names, and a visitor over its values, so a row or a summary is written once and each format
//! reads the same fields. A [`FieldMask`] picks fields while writing: nothing is serialized and
//! parsed back to drop fields.

/// One value of a record as the writers see it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Cell<'a> {
    /// A number (non-finite is written as JSON `null` and an empty CSV field).
    F64(f64),
    /// A number that may be absent.
    OptF64(Option<f64>),
    /// A count.
    U64(u64),
    /// A name from a closed set (no escaping needed: snake_case ASCII).
    Name(&'static str),
    /// A fixed-length vector of numbers.
    F64s(&'a [f64]),
    /// A list of numbers that may each be absent.
    OptF64s(&'a [Option<f64>]),
}

/// What a record field's type gives the writers.
pub trait ToCell {
    /// The value as a cell.
    fn cell(&self) -> Cell<'_>;
}

impl ToCell for f64 {
    fn cell(&self) -> Cell<'_> {
        Cell::F64(*self)
    }
}
impl ToCell for Option<f64> {
    fn cell(&self) -> Cell<'_> {
        Cell::OptF64(*self)
    }
}
impl ToCell for u64 {
    fn cell(&self) -> Cell<'_> {
        Cell::U64(*self)
    }
}
impl<const N: usize> ToCell for [f64; N] {
    fn cell(&self) -> Cell<'_> {
        Cell::F64s(self)
    }
}
impl ToCell for Vec<Option<f64>> {
    fn cell(&self) -> Cell<'_> {
        Cell::OptF64s(self)
    }
}

/// A flat record: its field names in order and a visitor over its values.
pub trait Record {
    /// The field names, in the order of the struct (and of every writer's output).
    const FIELDS: &'static [&'static str];
    /// Calls `f` with each field's index and value, in order.
    fn cells<F: FnMut(usize, Cell<'_>)>(&self, f: F);
}

/// Which fields of a record to write: a bit a field, at most 64 fields.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FieldMask(u64);

impl FieldMask {
    /// Every field.
    pub const ALL: FieldMask = FieldMask(u64::MAX);

    /// The fields of `R` with these names; the error is the index of the first unknown one.
    pub fn of<R: Record>(names: &[String]) -> Result<FieldMask, usize> {
        let mut bits = 0;
        for (i, n) in names.iter().enumerate() {
            let k = R::FIELDS.iter().position(|f| f == n).ok_or(i)?;
            bits |= 1 << k;
        }
        Ok(FieldMask(bits))
    }

    /// Whether field `i` is kept.
    #[inline]
    pub fn has(self, i: usize) -> bool {
        self.0 >> i & 1 == 1
    }
}

/// Declares a record: the struct (serde `Serialize` and utoipa `ToSchema`, fields public, in
/// order) and its [`Record`] impl. Field docs become the schema's descriptions.
macro_rules! record {
    (
        $(#[$meta:meta])*
        pub struct $name:ident {
            $( $(#[doc = $doc:literal])* $field:ident : $ty:ty, )*
        }
    ) => {
        $(#[$meta])*
        #[derive(Clone, Debug, PartialEq, serde::Serialize, utoipa::ToSchema)]
        pub struct $name {
            $( $(#[doc = $doc])* pub $field: $ty, )*
        }

        impl $crate::output::record::Record for $name {
            const FIELDS: &'static [&'static str] = &[$(stringify!($field)),*];
            #[inline]
            fn cells<F: FnMut(usize, $crate::output::record::Cell<'_>)>(&self, mut f: F) {
                let mut i = 0usize;
                $(
                    f(i, $crate::output::record::ToCell::cell(&self.$field));
                    i += 1;
                )*
                let _ = i;
            }
        }
    };
}
pub(crate) use record;

/// Appends a number as serde_json writes it (shortest round-trip digits; `null` if not
/// finite): through serde_json itself, so the bytes are a derived `Serialize`'s.
#[inline]
pub fn json_f64(out: &mut Vec<u8>, x: f64) {
    serde_json::to_writer(&mut *out, &x).expect("writing to memory cannot fail");
}

/// Appends a cell as JSON.
pub fn json_cell(out: &mut Vec<u8>, c: Cell<'_>) {
    match c {
        Cell::F64(x) => json_f64(out, x),
        Cell::OptF64(x) => match x {
            Some(x) => json_f64(out, x),
            None => out.extend_from_slice(b"null"),
        },
        Cell::U64(n) => serde_json::to_writer(&mut *out, &n).expect("writing to memory cannot fail"),
        Cell::Name(s) => {
            out.push(b'"');
            out.extend_from_slice(s.as_bytes());
            out.push(b'"');
        }
        Cell::F64s(xs) => {
            out.push(b'[');
            for (k, x) in xs.iter().enumerate() {
                if k > 0 {
                    out.push(b',');
                }
                json_f64(out, *x);
            }
            out.push(b']');
        }
        Cell::OptF64s(xs) => {
            out.push(b'[');
            for (k, x) in xs.iter().enumerate() {
                if k > 0 {
                    out.push(b',');
                }
                json_cell(out, Cell::OptF64(*x));
            }
            out.push(b']');
        }
    }
}

/// Appends the kept fields of `r` as `"name":value` members, each after a comma but the first
/// when `first` (the caller writes the braces).
pub fn json_members<R: Record>(out: &mut Vec<u8>, r: &R, mask: FieldMask, mut first: bool) {
    r.cells(|i, c| {
        if mask.has(i) {
            out.extend_from_slice(if first { b"\"" } else { b",\"" });
            first = false;
            out.extend_from_slice(R::FIELDS[i].as_bytes());
            out.extend_from_slice(b"\":");
            json_cell(out, c);
        }
    });
}
