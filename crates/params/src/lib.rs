//! Parameters declared once and parsed, validated and listed from that declaration.
//!
//! A configuration struct (the colony's, GA's, PSO's, the tracker's) gets one [`Table`]: a row
//! ([`Param`]) per parameter with the name the command line and the files spell, the field it
//! sets (an accessor), its type and allowed range ([`Value`], [`Range`]) and a one-line doc.
//! From that table alone, [`Table::set`] parses `name=value` text into the field, [`Table::check`]
//! checks every field against its range, and [`Table::list`] and [`Table::names`] list the
//! parameters with their current values (so a preset's values are its defaults). Rules that tie
//! several parameters together stay in the configuration's own `validate`, after
//! [`Table::check`].
//!
//! Choices (enums) implement [`Choice`] once, pairing each name with its variant.
//!
//! Knows nothing of planners, robots or files; depends on `thiserror` only.

/// A parameter that cannot be parsed, is out of range, or does not exist.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid parameter `{name}`: {reason}")]
pub struct ParamError {
    /// The parameter's name as the command line and files spell it (`parameter` for an
    /// unknown name, which the reason then quotes).
    pub name: &'static str,
    /// What is wrong, with the value given.
    pub reason: String,
}

impl ParamError {
    /// An error of the parameter `name`.
    pub fn new(name: &'static str, reason: impl Into<String>) -> Self {
        Self {
            name,
            reason: reason.into(),
        }
    }
}

/// An enum chosen by name: every variant with the one name it is written as.
pub trait Choice: Copy + PartialEq + 'static {
    /// Every variant and its name, in the order listings show them.
    const NAMES: &'static [(&'static str, Self)];

    /// The name of this variant.
    fn name(self) -> &'static str {
        Self::NAMES
            .iter()
            .find(|(_, v)| *v == self)
            .map_or("?", |(n, _)| n)
    }

    /// The variant called `name`.
    fn from_name(name: &str) -> Option<Self> {
        Self::NAMES
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, v)| *v)
    }
}

/// A field holding some [`Choice`], seen without its type.
pub trait ChoiceSlot {
    /// The names of every variant, in order.
    fn names(&self) -> Vec<&'static str>;
    /// The name of the variant held.
    fn current(&self) -> &'static str;
    /// Sets the variant called `name`; false when there is none.
    fn set_name(&mut self, name: &str) -> bool;
}

impl<T: Choice> ChoiceSlot for T {
    fn names(&self) -> Vec<&'static str> {
        T::NAMES.iter().map(|(n, _)| *n).collect()
    }

    fn current(&self) -> &'static str {
        self.name()
    }

    fn set_name(&mut self, name: &str) -> bool {
        match T::from_name(name) {
            Some(v) => {
                *self = v;
                true
            }
            None => false,
        }
    }
}

/// The values a real parameter may take (always finite).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Range {
    /// Any finite number.
    Any,
    /// `x ≥ 0`.
    NonNegative,
    /// `x > 0`.
    Positive,
    /// `0 ≤ x ≤ 1`.
    Unit,
    /// `0 < x < 1`.
    OpenUnit,
    /// `x ≥ min`.
    AtLeast(f64),
    /// `0 < x ≤ max`.
    PositiveUpTo(f64),
}

impl Range {
    /// Whether `x` is allowed.
    pub fn contains(self, x: f64) -> bool {
        x.is_finite()
            && match self {
                Range::Any => true,
                Range::NonNegative => x >= 0.0,
                Range::Positive => x > 0.0,
                Range::Unit => (0.0..=1.0).contains(&x),
                Range::OpenUnit => x > 0.0 && x < 1.0,
                Range::AtLeast(min) => x >= min,
                Range::PositiveUpTo(max) => x > 0.0 && x <= max,
            }
    }

    /// The range in words, as listings and errors give it.
    pub fn describe(self) -> String {
        match self {
            Range::Any => "finite".into(),
            Range::NonNegative => ">= 0".into(),
            Range::Positive => "> 0".into(),
            Range::Unit => "in [0, 1]".into(),
            Range::OpenUnit => "in (0, 1)".into(),
            Range::AtLeast(min) => format!(">= {min}"),
            Range::PositiveUpTo(max) => format!("in (0, {max}]"),
        }
    }
}

/// The type of a parameter and the field it sets, reached through an accessor of the
/// configuration `C`.
pub enum Value<C: 'static> {
    /// `true`/`false` (also `on`/`off`, `yes`/`no`, `1`/`0`).
    Bool(fn(&mut C) -> &mut bool),
    /// A whole number in `min..=max`.
    Count {
        /// The field.
        field: fn(&mut C) -> &mut usize,
        /// Smallest allowed.
        min: usize,
        /// Largest allowed.
        max: usize,
    },
    /// A whole number in `min..=max`, or `keyword` for `None` (computed by the planner).
    OptionalCount {
        /// The field.
        field: fn(&mut C) -> &mut Option<usize>,
        /// The word for `None` (`auto`).
        keyword: &'static str,
        /// Smallest allowed.
        min: usize,
    },
    /// A finite real number in a range.
    Real {
        /// The field.
        field: fn(&mut C) -> &mut f64,
        /// Its range.
        range: Range,
    },
    /// A finite real number in a range, or `keyword` for `None`.
    OptionalReal {
        /// The field.
        field: fn(&mut C) -> &mut Option<f64>,
        /// The word for `None` (`auto`).
        keyword: &'static str,
        /// Its range.
        range: Range,
    },
    /// One of a [`Choice`]'s names.
    Choice(fn(&mut C) -> &mut dyn ChoiceSlot),
    /// A boolean written as one of two words (`off`/`auto`).
    Switch {
        /// The field.
        field: fn(&mut C) -> &mut bool,
        /// The word for false.
        off: &'static str,
        /// The word for true.
        on: &'static str,
    },
}

/// One parameter: its name, the field it sets with its type and range, and a one-line doc.
pub struct Param<C: 'static> {
    /// The name the command line and the files spell.
    pub name: &'static str,
    /// The field, type and range.
    pub value: Value<C>,
    /// One line: what it is, with its equation and source.
    pub doc: &'static str,
}

impl<C> Param<C> {
    /// A boolean parameter.
    pub const fn flag(
        name: &'static str,
        field: fn(&mut C) -> &mut bool,
        doc: &'static str,
    ) -> Self {
        Self {
            name,
            value: Value::Bool(field),
            doc,
        }
    }

    /// A whole number of at least `min`.
    pub const fn count(
        name: &'static str,
        min: usize,
        field: fn(&mut C) -> &mut usize,
        doc: &'static str,
    ) -> Self {
        Self::count_in(name, min, usize::MAX, field, doc)
    }

    /// A whole number in `min..=max`.
    pub const fn count_in(
        name: &'static str,
        min: usize,
        max: usize,
        field: fn(&mut C) -> &mut usize,
        doc: &'static str,
    ) -> Self {
        Self {
            name,
            value: Value::Count { field, min, max },
            doc,
        }
    }

    /// A whole number of at least `min`, or `auto` for `None`.
    pub const fn count_or_auto(
        name: &'static str,
        min: usize,
        field: fn(&mut C) -> &mut Option<usize>,
        doc: &'static str,
    ) -> Self {
        Self {
            name,
            value: Value::OptionalCount {
                field,
                keyword: "auto",
                min,
            },
            doc,
        }
    }

    /// A finite real number in `range`.
    pub const fn real(
        name: &'static str,
        range: Range,
        field: fn(&mut C) -> &mut f64,
        doc: &'static str,
    ) -> Self {
        Self {
            name,
            value: Value::Real { field, range },
            doc,
        }
    }

    /// A finite real number in `range`, or `auto` for `None`.
    pub const fn real_or_auto(
        name: &'static str,
        range: Range,
        field: fn(&mut C) -> &mut Option<f64>,
        doc: &'static str,
    ) -> Self {
        Self {
            name,
            value: Value::OptionalReal {
                field,
                keyword: "auto",
                range,
            },
            doc,
        }
    }

    /// One of the names of a [`Choice`].
    pub const fn choice(
        name: &'static str,
        field: fn(&mut C) -> &mut dyn ChoiceSlot,
        doc: &'static str,
    ) -> Self {
        Self {
            name,
            value: Value::Choice(field),
            doc,
        }
    }

    /// A boolean written as `off` (false) or `on` (true), two words of the caller's.
    pub const fn switch(
        name: &'static str,
        off: &'static str,
        on: &'static str,
        field: fn(&mut C) -> &mut bool,
        doc: &'static str,
    ) -> Self {
        Self {
            name,
            value: Value::Switch { field, off, on },
            doc,
        }
    }

    /// The type and range in words (`whole number >= 1`, `one of a, b`, ...), for listings.
    pub fn kind(&self, config: &mut C) -> String {
        match &self.value {
            Value::Bool(_) => "true or false".into(),
            Value::Count { min, max, .. } => count_range(*min, *max),
            Value::OptionalCount { keyword, min, .. } => {
                format!("{} or {keyword}", count_range(*min, usize::MAX))
            }
            Value::Real { range, .. } => format!("number {}", range.describe()),
            Value::OptionalReal { keyword, range, .. } => {
                format!("number {} or {keyword}", range.describe())
            }
            Value::Choice(field) => format!("one of {}", field(config).names().join(", ")),
            Value::Switch { off, on, .. } => format!("{off} or {on}"),
        }
    }

    /// The field's value as text, as it would be written.
    pub fn text(&self, config: &mut C) -> String {
        match &self.value {
            Value::Bool(field) => field(config).to_string(),
            Value::Count { field, .. } => field(config).to_string(),
            Value::OptionalCount { field, keyword, .. } => {
                field(config).map_or_else(|| keyword.to_string(), |n| n.to_string())
            }
            Value::Real { field, .. } => field(config).to_string(),
            Value::OptionalReal { field, keyword, .. } => {
                field(config).map_or_else(|| keyword.to_string(), |x| x.to_string())
            }
            Value::Choice(field) => field(config).current().to_string(),
            Value::Switch { field, off, on } => (if *field(config) { on } else { off }).to_string(),
        }
    }

    /// Parses `text` into the field (no range check: [`Table::check`] does that).
    pub fn parse_into(&self, config: &mut C, text: &str) -> Result<(), ParamError> {
        let v = text.trim();
        let name = self.name;
        match &self.value {
            Value::Bool(field) => *field(config) = parse_bool(name, v)?,
            Value::Count { field, .. } => *field(config) = parse_count(name, v)?,
            Value::OptionalCount { field, keyword, .. } => {
                *field(config) = if v == *keyword {
                    None
                } else {
                    Some(parse_count(name, v)?)
                }
            }
            Value::Real { field, .. } => *field(config) = parse_real(name, v)?,
            Value::OptionalReal { field, keyword, .. } => {
                *field(config) = if v == *keyword {
                    None
                } else {
                    Some(parse_real(name, v)?)
                }
            }
            Value::Choice(field) => {
                let slot = field(config);
                if !slot.set_name(v) {
                    return Err(unknown_value(name, v, &slot.names()));
                }
            }
            Value::Switch { field, off, on } => {
                *field(config) = match v {
                    _ if v == *off => false,
                    _ if v == *on => true,
                    _ => return Err(unknown_value(name, v, &[off, on])),
                }
            }
        }
        Ok(())
    }

    /// Checks the field's value against its range.
    pub fn check(&self, config: &mut C) -> Result<(), ParamError> {
        let name = self.name;
        let out_of =
            |x: String, range: String| ParamError::new(name, format!("{x} is not {range}"));
        match &self.value {
            Value::Bool(_) | Value::Choice(_) | Value::Switch { .. } => Ok(()),
            Value::Count { field, min, max } => {
                let n = *field(config);
                if n < *min || n > *max {
                    Err(out_of(n.to_string(), count_range(*min, *max)))
                } else {
                    Ok(())
                }
            }
            Value::OptionalCount { field, min, .. } => match *field(config) {
                Some(n) if n < *min => Err(out_of(n.to_string(), count_range(*min, usize::MAX))),
                _ => Ok(()),
            },
            Value::Real { field, range } => {
                let x = *field(config);
                if range.contains(x) {
                    Ok(())
                } else {
                    Err(out_of(
                        x.to_string(),
                        format!("a number {}", range.describe()),
                    ))
                }
            }
            Value::OptionalReal { field, range, .. } => match *field(config) {
                Some(x) if !range.contains(x) => Err(out_of(
                    x.to_string(),
                    format!("a number {}", range.describe()),
                )),
                _ => Ok(()),
            },
        }
    }
}

/// One parameter as a listing shows it.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamInfo {
    /// Its name.
    pub name: &'static str,
    /// Its type and range in words.
    pub kind: String,
    /// Its current value as text (a preset's default).
    pub value: String,
    /// Its one-line doc.
    pub doc: &'static str,
}

/// Every parameter of one configuration type `C`.
pub struct Table<C: 'static> {
    /// What the parameters belong to, for the unknown-name error (`ACO`, `GA`, `tracker`).
    pub owner: &'static str,
    /// The parameters, in the order listings show them.
    pub params: &'static [Param<C>],
}

impl<C> Table<C> {
    /// The parameter called `name`.
    pub fn find(&self, name: &str) -> Option<&Param<C>> {
        self.params.iter().find(|p| p.name == name)
    }

    /// Every name, in order.
    pub fn names(&self) -> Vec<&'static str> {
        self.params.iter().map(|p| p.name).collect()
    }

    /// Sets the parameter `name` of `config` from `text`; an unknown name is an error whose
    /// name is `parameter` and whose reason lists every known name.
    pub fn set(&self, config: &mut C, name: &str, text: &str) -> Result<(), ParamError> {
        match self.find(name) {
            Some(p) => p.parse_into(config, text),
            None => Err(ParamError::new(
                "parameter",
                format!(
                    "unknown {} parameter `{name}` (known: {})",
                    self.owner,
                    self.names().join(", ")
                ),
            )),
        }
    }

    /// Sets every `(name, value)` of `overrides` in order (names trimmed).
    pub fn apply(&self, config: &mut C, overrides: &[(String, String)]) -> Result<(), ParamError> {
        overrides
            .iter()
            .try_for_each(|(name, value)| self.set(config, name.trim(), value))
    }

    /// Checks every parameter of `config` against its range, in table order; the error names
    /// the first out of range.
    pub fn check(&self, config: &C) -> Result<(), ParamError>
    where
        C: Clone,
    {
        let mut c = config.clone();
        self.params.iter().try_for_each(|p| p.check(&mut c))
    }

    /// Every parameter with its type, its value in `config` and its doc line.
    pub fn list(&self, config: &C) -> Vec<ParamInfo>
    where
        C: Clone,
    {
        let mut c = config.clone();
        self.params
            .iter()
            .map(|p| ParamInfo {
                name: p.name,
                kind: p.kind(&mut c),
                value: p.text(&mut c),
                doc: p.doc,
            })
            .collect()
    }
}

fn unknown_value(name: &'static str, v: &str, known: &[&str]) -> ParamError {
    ParamError::new(
        name,
        format!("unknown value `{v}` (expected one of {})", known.join(", ")),
    )
}

fn count_range(min: usize, max: usize) -> String {
    match (min, max) {
        (0, usize::MAX) => "whole number >= 0".into(),
        (min, usize::MAX) => format!("whole number >= {min}"),
        (min, max) => format!("whole number in {min}..={max}"),
    }
}

fn parse_bool(name: &'static str, v: &str) -> Result<bool, ParamError> {
    match v {
        "true" | "on" | "yes" | "1" => Ok(true),
        "false" | "off" | "no" | "0" => Ok(false),
        _ => Err(ParamError::new(
            name,
            format!("`{v}` is not a boolean (true/false)"),
        )),
    }
}

fn parse_count(name: &'static str, v: &str) -> Result<usize, ParamError> {
    v.parse()
        .map_err(|_| ParamError::new(name, format!("`{v}` is not a non-negative whole number")))
}

fn parse_real(name: &'static str, v: &str) -> Result<f64, ParamError> {
    let x: f64 = v
        .parse()
        .map_err(|_| ParamError::new(name, format!("`{v}` is not a number")))?;
    if !x.is_finite() {
        return Err(ParamError::new(
            name,
            format!("`{v}` is not a finite number"),
        ));
    }
    Ok(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Clone, Copy, PartialEq)]
    enum Colour {
        Red,
        Deep,
    }

    impl Choice for Colour {
        const NAMES: &'static [(&'static str, Self)] =
            &[("red", Self::Red), ("deep-blue", Self::Deep)];
    }

    #[derive(Debug, Clone, PartialEq)]
    struct Toy {
        on: bool,
        n: usize,
        cap: Option<usize>,
        x: f64,
        w: Option<f64>,
        colour: Colour,
        coarse: bool,
        inner: Inner,
    }

    #[derive(Debug, Clone, PartialEq)]
    struct Inner {
        k: usize,
    }

    const TOY: Table<Toy> = Table {
        owner: "toy",
        params: &[
            Param::flag("on", |t| &mut t.on, "a switch"),
            Param::count("n", 1, |t| &mut t.n, "at least one"),
            Param::count_or_auto("cap", 2, |t| &mut t.cap, "a cap or auto"),
            Param::real("x", Range::OpenUnit, |t| &mut t.x, "in (0, 1)"),
            Param::real_or_auto("w", Range::NonNegative, |t| &mut t.w, "a weight or auto"),
            Param::choice("colour", |t| &mut t.colour, "a colour"),
            Param::switch("coarse", "off", "auto", |t| &mut t.coarse, "off or auto"),
            Param::count_in("k", 0, 8, |t| &mut t.inner.k, "a nested field, 0..=8"),
        ],
    };

    fn toy() -> Toy {
        Toy {
            on: false,
            n: 3,
            cap: None,
            x: 0.5,
            w: Some(1.5),
            colour: Colour::Red,
            coarse: false,
            inner: Inner { k: 4 },
        }
    }

    #[test]
    fn every_kind_parses_into_its_field() {
        let mut t = toy();
        for (k, v) in [
            ("on", "yes"),
            ("n", " 7 "),
            ("cap", "12"),
            ("x", "0.25"),
            ("w", "auto"),
            ("colour", "deep-blue"),
            ("coarse", "auto"),
            ("k", "8"),
        ] {
            TOY.set(&mut t, k, v).unwrap();
        }
        let want = Toy {
            on: true,
            n: 7,
            cap: Some(12),
            x: 0.25,
            w: None,
            colour: Colour::Deep,
            coarse: true,
            inner: Inner { k: 8 },
        };
        assert_eq!(t, want);
        TOY.check(&t).unwrap();
        TOY.set(&mut t, "cap", "auto").unwrap();
        assert_eq!(t.cap, None);
    }

    #[test]
    fn bad_text_and_unknown_names_are_refused_by_name() {
        let mut t = toy();
        for (k, v) in [
            ("on", "maybe"),
            ("n", "-1"),
            ("n", "1.5"),
            ("x", "nan"),
            ("x", "inf"),
            ("x", "half"),
            ("colour", "blue"),
            ("coarse", "on"),
        ] {
            let e = TOY.set(&mut t, k, v).unwrap_err();
            assert_eq!(e.name, k, "{k}={v}: {e}");
            assert!(e.reason.contains(v.trim()), "{k}={v}: {e}");
        }
        assert_eq!(t, toy(), "a refused value changes nothing");
        let e = TOY.set(&mut t, "colours", "red").unwrap_err();
        assert_eq!(e.name, "parameter");
        assert!(e.reason.contains("unknown toy parameter `colours`"), "{e}");
        for name in TOY.names() {
            assert!(e.reason.contains(name), "{e}");
        }
        let e = TOY.set(&mut t, "colour", "blue").unwrap_err();
        assert!(e.reason.contains("red, deep-blue"), "{e}");
    }

    #[test]
    fn ranges_are_checked_from_the_table() {
        for (edit, name) in [
            (
                Box::new(|t: &mut Toy| t.n = 0) as Box<dyn Fn(&mut Toy)>,
                "n",
            ),
            (Box::new(|t: &mut Toy| t.cap = Some(1)), "cap"),
            (Box::new(|t: &mut Toy| t.x = 1.0), "x"),
            (Box::new(|t: &mut Toy| t.x = f64::NAN), "x"),
            (Box::new(|t: &mut Toy| t.w = Some(-0.5)), "w"),
            (Box::new(|t: &mut Toy| t.inner.k = 9), "k"),
        ] {
            let mut t = toy();
            edit(&mut t);
            assert_eq!(TOY.check(&t).unwrap_err().name, name);
        }
        assert!(TOY.check(&toy()).is_ok());
        for (range, inside, outside) in [
            (Range::Any, -1e9, f64::INFINITY),
            (Range::NonNegative, 0.0, -1e-12),
            (Range::Positive, 1e-12, 0.0),
            (Range::Unit, 1.0, 1.0 + 1e-12),
            (Range::OpenUnit, 0.5, 0.0),
            (Range::AtLeast(1.0), 1.0, 0.99),
            (Range::PositiveUpTo(3.0), 3.0, 3.5),
        ] {
            assert!(
                range.contains(inside) && !range.contains(outside),
                "{range:?}"
            );
        }
    }

    #[test]
    fn listings_print_what_set_reads_back() {
        let t = Toy {
            cap: Some(9),
            ..toy()
        };
        let rows = TOY.list(&t);
        assert_eq!(rows.len(), TOY.params.len());
        let mut back = toy();
        for r in &rows {
            TOY.set(&mut back, r.name, &r.value).unwrap();
            assert!(!r.kind.is_empty() && !r.doc.is_empty());
        }
        assert_eq!(back, t);
        let kind = |name: &str| rows.iter().find(|r| r.name == name).unwrap().kind.clone();
        assert_eq!(kind("colour"), "one of red, deep-blue");
        assert_eq!(kind("coarse"), "off or auto");
        assert_eq!(kind("k"), "whole number in 0..=8");
        assert_eq!(kind("cap"), "whole number >= 2 or auto");
        assert_eq!(kind("x"), "number in (0, 1)");
    }
}
