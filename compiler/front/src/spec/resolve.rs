//! Checking a system specification file and resolving it into a [`SystemSpec`].
//!
//! Invariant: [`load`] never fails and never panics. Every problem becomes one diagnostic
//! labelled at the offending TOML span, and the affected value falls back to its built-in
//! default so that the program can still be checked against a sensible robot.

use super::codes;
use super::file::{JointFile, KindFile, PortFile, PoseFile, SpecFile};
use super::{
    ADD_AXES_RANGE, BUILTIN_ROBOT, Frame, JointLimit, MAIN_AXES_RANGE, MAX_PORT, MotionDefaults,
    PortMapping, RobotRef, SignalKind, SpecOrigin, SystemSpec,
};
use irl_diagnostics::{Diagnostic, FileId, Span};
use std::collections::HashMap;
use toml::Spanned;

/// Longest controller signal name accepted (RAPID identifiers have at most 32 characters).
const MAX_SIGNAL_NAME: usize = 32;

/// Parse and check the specification `text` of `file`.
pub fn load(file: FileId, text: &str) -> (SystemSpec, Vec<Diagnostic>) {
    let mut spec = SystemSpec::builtin_default();
    spec.origin = SpecOrigin::File(file);
    let mut r = Resolver {
        file,
        diags: Vec::new(),
    };
    match toml::from_str::<SpecFile>(text) {
        Ok(parsed) => r.resolve(parsed, &mut spec),
        Err(e) => r.diags.push(toml_error(file, text, &e)),
    }
    (spec, r.diags)
}

struct Resolver {
    file: FileId,
    diags: Vec<Diagnostic>,
}

impl Resolver {
    fn span(&self, range: std::ops::Range<usize>) -> Span {
        Span::new(self.file, range.start, range.end)
    }

    fn resolve(&mut self, f: SpecFile, spec: &mut SystemSpec) {
        if let Some(r) = f.robot.as_ref().and_then(|robot| self.robot(robot)) {
            spec.robot = r;
        }
        if let Some(axes) = &f.axes {
            let axes = axes.get_ref();
            if let Some(n) = self.axis_count(&axes.main, MAIN_AXES_RANGE, "main") {
                spec.main_axes = n;
            }
            let add = axes.add.as_ref();
            if let Some(n) = add.and_then(|a| self.axis_count(a, ADD_AXES_RANGE, "additional")) {
                spec.add_axes = n;
            }
        }
        spec.limits = match &f.joints {
            Some(joints) => self.joints(joints, spec.main_axes, spec.add_axes),
            None if spec.robot == RobotRef::Library(BUILTIN_ROBOT.into())
                && spec.main_axes == 6
                && spec.add_axes == 0 =>
            {
                spec.limits.take()
            }
            None => None,
        };
        if let Some(d) = &f.defaults {
            let b = MotionDefaults::builtin();
            let out = &mut spec.defaults;
            out.speed = self.number(&d.speed, "R_SPEED", Range::Positive, b.speed);
            out.speed_ori = self.number(&d.speed_ori, "R_SPEED_ORI", Range::Positive, b.speed_ori);
            out.speed_ptp = self.number(&d.speed_ptp, "R_SPEED_PTP", Range::Percent, b.speed_ptp);
            out.acc = self.number(&d.acc, "R_ACC", Range::Positive, b.acc);
            out.acc_ptp = self.number(&d.acc_ptp, "R_ACC_PTP", Range::Percent, b.acc_ptp);
            out.c_ptp = self.number(&d.c_ptp, "R_C_PTP", Range::PercentOrZero, b.c_ptp);
            out.c_cp = self.number(&d.c_cp, "R_C_CP", Range::NonNegative, b.c_cp);
            if let Some(t) = &d.tool {
                out.tool = self.frame(t.get_ref(), "R_TOOL");
            }
            if let Some(t) = &d.base {
                out.base = self.frame(t.get_ref(), "R_BASE");
            }
        }
        spec.inputs = self.ports(&f.inputs, "input");
        spec.outputs = self.ports(&f.outputs, "output");
    }

    fn robot(&mut self, robot: &Spanned<String>) -> Option<RobotRef> {
        let name = robot.get_ref();
        let looks_like_path = name.contains('/')
            || name.contains('\\')
            || name.ends_with(".toml")
            || name.ends_with(".urdf");
        if looks_like_path {
            if name.chars().any(char::is_control) || name.trim() != name {
                self.diags.push(
                    Diagnostic::error(codes::ROBOT_NAME_SYNTAX, "malformed robot file path")
                        .with_primary(self.span(robot.span()), "control characters or surrounding spaces")
                        .with_help("write the path to the robot file plainly, relative to this specification"),
                );
                return None;
            }
            return Some(RobotRef::File(name.clone()));
        }
        let mut chars = name.chars();
        let library_name = chars.next().is_some_and(|c| c.is_ascii_lowercase())
            && chars.all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_' || c == '-');
        if library_name {
            return Some(RobotRef::Library(name.clone()));
        }
        let lower = name.to_ascii_lowercase();
        let mut d = Diagnostic::error(
            codes::ROBOT_NAME_SYNTAX,
            format!("`{name}` is neither a library robot name nor a robot file path"),
        )
        .with_primary(self.span(robot.span()), "not a robot name")
        .with_note(
            "a library name is lower-case letters, digits, `_` and `-` (`kr5`, `puma560`); \
             a robot file path contains `/` or ends in `.toml` or `.urdf`",
        );
        let lower_ok = lower.chars().next().is_some_and(|c| c.is_ascii_lowercase())
            && lower
                .chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_' || c == '-');
        if lower_ok {
            d = d.with_fix(
                format!("library names are lower case: `{lower}`"),
                self.span(robot.span()),
                format!("\"{lower}\""),
            );
        }
        self.diags.push(d);
        None
    }

    fn axis_count(
        &mut self,
        value: &Spanned<i64>,
        range: std::ops::RangeInclusive<usize>,
        what: &str,
    ) -> Option<usize> {
        let v = *value.get_ref();
        match usize::try_from(v) {
            Ok(n) if range.contains(&n) => Some(n),
            _ => {
                self.diags.push(
                    Diagnostic::error(
                        codes::AXIS_COUNT_RANGE,
                        format!("{v} {what} axes is outside the supported range"),
                    )
                    .with_primary(self.span(value.span()), "unsupported axis count")
                    .with_help(format!(
                        "the number of {what} axes must be between {} and {}",
                        range.start(),
                        range.end()
                    )),
                );
                None
            }
        }
    }

    /// Check `[joints]`; `None` when it has any error (the robot model's limits apply).
    fn joints(
        &mut self,
        joints: &Spanned<std::collections::BTreeMap<Spanned<String>, Spanned<JointFile>>>,
        main: usize,
        add: usize,
    ) -> Option<Vec<JointLimit>> {
        let before = self.diags.len();
        let mut slots: Vec<Option<JointLimit>> = vec![None; main + add];
        for (key, joint) in joints.get_ref() {
            let Some(index) = self.axis_index(key, main, add) else {
                continue;
            };
            let limit = self.joint(key.get_ref(), joint.get_ref());
            if let (Some(limit), Some(slot)) = (limit, slots.get_mut(index)) {
                *slot = Some(limit);
            }
        }
        let missing: Vec<String> = (0..main + add)
            .filter(|&i| slots.get(i).is_some_and(Option::is_none))
            .map(|i| axis_name(i, main))
            .collect();
        if !missing.is_empty() && self.diags.len() == before {
            self.diags.push(
                Diagnostic::error(
                    codes::AXIS_COUNT_MISMATCH,
                    format!(
                        "`[joints]` lacks {} of the robot's {} axes",
                        missing.join(", "),
                        main + add
                    ),
                )
                .with_primary(self.span(joints.span()), "incomplete joint list")
                .with_help("give limits for every axis, or remove `[joints]` to use the robot model's limits"),
            );
        }
        if self.diags.len() != before {
            return None;
        }
        slots.into_iter().collect()
    }

    /// Index of an axis key (`A3` → 2, `AA1` → main).
    fn axis_index(&mut self, key: &Spanned<String>, main: usize, add: usize) -> Option<usize> {
        let name = key.get_ref();
        let upper = name.to_ascii_uppercase();
        let (digits, count, offset, kind) = if let Some(d) = upper.strip_prefix("AA") {
            (d, add, main, "additional")
        } else if let Some(d) = upper.strip_prefix('A') {
            (d, main, 0, "main")
        } else {
            ("", 0, 0, "")
        };
        let number = if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
            None
        } else {
            digits.parse::<usize>().ok()
        };
        match number {
            None => {
                self.diags.push(
                    Diagnostic::error(
                        codes::AXIS_COUNT_MISMATCH,
                        format!("`{name}` is not an axis name"),
                    )
                    .with_primary(self.span(key.span()), "expected `A1` … `An` or `AA1` … `AAm`")
                    .with_note("main axes are the fields A1 … An of MAIN_JOINT, additional axes the fields AA1 … AAm of ADD_JOINT"),
                );
                None
            }
            Some(n) if n >= 1 && n <= count => Some(offset + n - 1),
            Some(_) => {
                self.diags.push(
                    Diagnostic::error(
                        codes::AXIS_COUNT_MISMATCH,
                        format!(
                            "`{name}` is not an axis of this robot: it has {count} {kind} axes"
                        ),
                    )
                    .with_primary(self.span(key.span()), "no such axis")
                    .with_help("remove this entry, or raise the axis count in `[axes]`"),
                );
                None
            }
        }
    }

    fn joint(&mut self, name: &str, j: &JointFile) -> Option<JointLimit> {
        let lower = self.finite(&j.lower, &format!("{name}.lower"))?;
        let upper = self.finite(&j.upper, &format!("{name}.upper"))?;
        if lower > upper {
            self.diags.push(
                Diagnostic::error(
                    codes::LIMITS_REVERSED,
                    format!("lower limit {lower} of {name} is above its upper limit {upper}"),
                )
                .with_primary(self.span(j.lower.span()), "lower limit")
                .with_secondary(self.span(j.upper.span()), "upper limit")
                .with_help("swap the two values"),
            );
            return None;
        }
        let max_speed = match &j.max_speed {
            Some(s) => {
                let v = self.finite(s, &format!("{name}.max_speed"))?;
                if v <= 0.0 {
                    self.diags.push(range_error(
                        self.span(s.span()),
                        &format!("{name}.max_speed"),
                        v,
                        "a joint's maximum speed must be above 0",
                    ));
                    return None;
                }
                Some(v)
            }
            None => None,
        };
        Some(JointLimit {
            name: name.to_ascii_uppercase(),
            lower,
            upper,
            max_speed,
        })
    }

    fn finite(&mut self, v: &Spanned<f64>, what: &str) -> Option<f64> {
        let x = *v.get_ref();
        if x.is_finite() {
            Some(x)
        } else {
            self.diags.push(range_error(
                self.span(v.span()),
                what,
                x,
                "the value must be a finite number",
            ));
            None
        }
    }

    fn number(&mut self, v: &Option<Spanned<f64>>, what: &str, range: Range, default: f64) -> f64 {
        let Some(v) = v else {
            return default;
        };
        let x = *v.get_ref();
        let (ok, rule) = match range {
            Range::Positive => (x > 0.0, "must be above 0"),
            Range::NonNegative => (x >= 0.0, "must be 0 or more"),
            Range::Percent => (
                x > 0.0 && x <= 100.0,
                "is a percentage: above 0 and at most 100",
            ),
            Range::PercentOrZero => ((0.0..=100.0).contains(&x), "is a percentage from 0 to 100"),
        };
        if ok && x.is_finite() {
            x
        } else {
            self.diags.push(range_error(
                self.span(v.span()),
                what,
                x,
                &format!("{what} {rule}"),
            ));
            default
        }
    }

    fn frame(&mut self, p: &PoseFile, what: &str) -> Frame {
        let mut get = |v: &Option<Spanned<f64>>, c: &str| match v {
            Some(v) => self.finite(v, &format!("{what}.{c}")).unwrap_or(0.0),
            None => 0.0,
        };
        Frame {
            x: get(&p.x, "x"),
            y: get(&p.y, "y"),
            z: get(&p.z, "z"),
            a: get(&p.a, "a"),
            b: get(&p.b, "b"),
            c: get(&p.c, "c"),
        }
    }

    fn ports(&mut self, entries: &[Spanned<PortFile>], direction: &str) -> Vec<PortMapping> {
        let mut by_port: HashMap<u32, Span> = HashMap::new();
        let mut by_name: HashMap<String, Span> = HashMap::new();
        let mut out = Vec::new();
        for entry in entries {
            let e = entry.get_ref();
            let raw = *e.port.get_ref();
            let port_span = self.span(e.port.span());
            let port = match u32::try_from(raw) {
                Ok(p) if (1..=MAX_PORT).contains(&p) => p,
                _ => {
                    self.diags.push(
                        Diagnostic::error(
                            codes::PORT_RANGE,
                            format!("{direction} port {raw} is out of range"),
                        )
                        .with_primary(port_span, "not a port number")
                        .with_help(format!("ports are numbered from 1 to {MAX_PORT}")),
                    );
                    continue;
                }
            };
            if let Some(&first) = by_port.get(&port) {
                self.diags.push(
                    Diagnostic::error(
                        codes::DUPLICATE_PORT,
                        format!("{direction} port {port} is mapped twice"),
                    )
                    .with_primary(port_span, "second mapping of this port")
                    .with_secondary(first, "first mapped here")
                    .with_help(
                        "give each port one entry; inputs and outputs are numbered separately",
                    ),
                );
                continue;
            }
            let name = e.signal.get_ref();
            let name_span = self.span(e.signal.span());
            if !is_signal_name(name) {
                self.diags.push(
                    Diagnostic::error(
                        codes::SIGNAL_NAME_SYNTAX,
                        format!("`{name}` is not a valid controller signal name"),
                    )
                    .with_primary(name_span, "invalid signal name")
                    .with_help(format!(
                        "a signal name starts with a letter, has only letters, digits and `_`, \
                         and at most {MAX_SIGNAL_NAME} characters (RAPID's rule)"
                    )),
                );
                continue;
            }
            let key = name.to_ascii_lowercase();
            if let Some(&first) = by_name.get(&key) {
                self.diags.push(
                    Diagnostic::error(
                        codes::DUPLICATE_SIGNAL,
                        format!("{direction} signal `{name}` is used for two ports"),
                    )
                    .with_primary(name_span, "second use of this name")
                    .with_secondary(first, "first used here")
                    .with_note("controller signal names are compared without regard to case"),
                );
                continue;
            }
            by_port.insert(port, port_span);
            by_name.insert(key, name_span);
            let kind = match e.kind.as_ref().map(|k| *k.get_ref()) {
                None | Some(KindFile::Digital) => SignalKind::Digital,
                Some(KindFile::Group) => SignalKind::Group,
                Some(KindFile::Analog) => SignalKind::Analog,
            };
            out.push(PortMapping {
                port,
                signal: name.clone(),
                kind,
            });
        }
        out.sort_by_key(|m| m.port);
        out
    }
}

#[derive(Clone, Copy)]
enum Range {
    Positive,
    NonNegative,
    Percent,
    PercentOrZero,
}

fn range_error(span: Span, what: &str, value: f64, rule: &str) -> Diagnostic {
    Diagnostic::error(
        codes::VALUE_RANGE,
        format!("{what} = {value} is out of range"),
    )
    .with_primary(span, "value out of range")
    .with_help(rule.to_string())
}

fn is_signal_name(name: &str) -> bool {
    let mut chars = name.chars();
    chars.next().is_some_and(|c| c.is_ascii_alphabetic())
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
        && name.len() <= MAX_SIGNAL_NAME
}

/// `A<i+1>` for a main axis, `AA<i-main+1>` for an additional one.
fn axis_name(i: usize, main: usize) -> String {
    if i < main {
        format!("A{}", i + 1)
    } else {
        format!("AA{}", i - main + 1)
    }
}

/// Turn a TOML/serde error into a diagnostic with the right code.
///
/// serde formats its data-model errors in fixed words (`unknown field`, `invalid type`,
/// `missing field`, `unknown variant`); anything else is a TOML syntax error. The unit
/// tests below pin these words so a dependency update that changes them fails loudly.
fn toml_error(file: FileId, text: &str, e: &toml::de::Error) -> Diagnostic {
    let message = e.message().trim().to_string();
    let range = e.span().unwrap_or(0..0);
    let span = Span::new(file, range.start.min(text.len()), range.end.min(text.len()));
    if message.starts_with("unknown field") {
        let (unknown, expected) = unknown_and_expected(&message);
        let mut d = Diagnostic::error(codes::UNKNOWN_KEY, format!("unknown key `{unknown}`"))
            .with_primary(span, "not a key of this table");
        let best = expected
            .iter()
            .filter(|k| edit_distance(&k.to_ascii_lowercase(), &unknown.to_ascii_lowercase()) <= 2)
            .min_by_key(|k| edit_distance(&k.to_ascii_lowercase(), &unknown.to_ascii_lowercase()));
        if let Some(best) = best {
            d = d.with_fix(format!("did you mean `{best}`?"), span, best.clone());
        }
        if !expected.is_empty() {
            d = d.with_note(format!(
                "the keys allowed here are {}",
                expected
                    .iter()
                    .map(|k| format!("`{k}`"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
        }
        return d;
    }
    let (code, title, label) = if message.starts_with("invalid type") {
        (codes::WRONG_TYPE, "value of the wrong type", "wrong type")
    } else if message.starts_with("missing field") {
        (
            codes::MISSING_KEY,
            "a required key is missing",
            "in this table",
        )
    } else if message.starts_with("unknown variant") {
        (
            codes::UNKNOWN_VARIANT,
            "value not in the allowed set",
            "not allowed here",
        )
    } else {
        (codes::TOML_SYNTAX, "invalid TOML", "here")
    };
    let message = message.replace("missing field", "missing key");
    let message = message.replace("unknown variant", "unknown value");
    let mut d = Diagnostic::error(code, format!("{title}: {message}")).with_primary(span, label);
    d = match code {
        c if c == codes::MISSING_KEY => {
            d.with_help("add the key; docs/language.md (Companion files) lists every key")
        }
        c if c == codes::WRONG_TYPE => {
            d.with_help("numbers are written without quotes, names with quotes")
        }
        c if c == codes::TOML_SYNTAX => {
            d.with_help("the specification is a TOML file: see https://toml.io")
        }
        _ => d,
    };
    d
}

/// From serde's ``unknown field `x`, expected one of `a`, `b` `` take `x` and `[a, b]`.
fn unknown_and_expected(message: &str) -> (String, Vec<String>) {
    let mut quoted = message.split('`').skip(1).step_by(2).map(str::to_string);
    let unknown = quoted.next().unwrap_or_default();
    (unknown, quoted.collect())
}

/// Levenshtein distance, for "did you mean" suggestions (short keys only).
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != *cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        prev = cur;
    }
    prev.last().copied().unwrap_or(0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use irl_diagnostics::Code;

    fn codes_of(text: &str) -> Vec<Code> {
        load(FileId(0), text).1.iter().map(|d| d.code).collect()
    }

    #[test]
    fn full_spec_resolves() {
        let text = r#"
robot = "puma560"
[axes]
main = 6
add = 1
[joints]
A1 = { lower = -160, upper = 160, max_speed = 250 }
A2 = { lower = -225, upper = 45 }
A3 = { lower = -45, upper = 225 }
A4 = { lower = -110, upper = 170 }
A5 = { lower = -100, upper = 100 }
A6 = { lower = -266, upper = 266 }
AA1 = { lower = 0, upper = 3000, max_speed = 1000 }
[defaults]
R_SPEED = 300
R_SPEED_PTP = 30.0
R_TOOL = { z = 150.0, b = 90 }
[[inputs]]
port = 2
signal = "di_again"
[[inputs]]
port = 1
signal = "di_ready"
[[outputs]]
port = 4
signal = "go_code"
kind = "group"
"#;
        let (s, d) = load(FileId(0), text);
        assert!(d.is_empty(), "{d:?}");
        assert_eq!(s.robot, RobotRef::Library("puma560".into()));
        assert_eq!((s.main_axes, s.add_axes), (6, 1));
        let limits = s.limits.unwrap_or_default();
        assert_eq!(limits.len(), 7);
        assert_eq!(limits.get(6).map(|l| l.upper), Some(3000.0));
        assert_eq!(s.defaults.speed, 300.0);
        assert_eq!(s.defaults.tool.z, 150.0);
        assert_eq!(s.defaults.acc, 1000.0);
        assert_eq!(s.inputs.iter().map(|m| m.port).collect::<Vec<_>>(), [1, 2]);
        assert_eq!(s.outputs.first().map(|m| m.kind), Some(SignalKind::Group));
    }

    #[test]
    fn serde_error_words_are_classified() {
        assert_eq!(codes_of("robt = \"kr5\""), [codes::UNKNOWN_KEY]);
        assert_eq!(codes_of("robot = 5"), [codes::WRONG_TYPE]);
        assert_eq!(codes_of("[axes]\nadd = 1"), [codes::MISSING_KEY]);
        assert_eq!(
            codes_of("[[inputs]]\nport = 1\nsignal = \"x\"\nkind = \"digi\""),
            [codes::UNKNOWN_VARIANT]
        );
        assert_eq!(codes_of("robot = "), [codes::TOML_SYNTAX]);
    }

    #[test]
    fn unknown_key_suggests_the_closest() {
        let (_, d) = load(FileId(0), "[defaults]\nR_SPED = 100\n");
        let help = d.first().and_then(|d| d.help.clone()).unwrap_or_default();
        assert!(help.contains("R_SPEED"), "{help}");
    }

    #[test]
    fn checks_values() {
        assert_eq!(
            codes_of("[joints]\nA1 = { lower = 10, upper = -10 }"),
            [codes::LIMITS_REVERSED]
        );
        assert_eq!(codes_of("[axes]\nmain = 0"), [codes::AXIS_COUNT_RANGE]);
        assert_eq!(
            codes_of("[joints]\nA7 = { lower = 0, upper = 1 }"),
            [codes::AXIS_COUNT_MISMATCH]
        );
        assert_eq!(
            codes_of("[joints]\nA1 = { lower = 0, upper = 1 }"),
            [codes::AXIS_COUNT_MISMATCH]
        );
        assert_eq!(codes_of("robot = \"KR 5\""), [codes::ROBOT_NAME_SYNTAX]);
        assert_eq!(codes_of("[defaults]\nR_SPEED = -1"), [codes::VALUE_RANGE]);
        assert_eq!(
            codes_of("[defaults]\nR_SPEED_PTP = 150"),
            [codes::VALUE_RANGE]
        );
        assert_eq!(codes_of("[defaults]\nR_ACC = nan"), [codes::VALUE_RANGE]);
        assert_eq!(
            codes_of("[[inputs]]\nport = 1\nsignal = \"a\"\n[[inputs]]\nport = 1\nsignal = \"b\""),
            [codes::DUPLICATE_PORT]
        );
        assert_eq!(
            codes_of("[[outputs]]\nport = 0\nsignal = \"a\""),
            [codes::PORT_RANGE]
        );
        assert_eq!(
            codes_of("[[outputs]]\nport = 1\nsignal = \"1a\""),
            [codes::SIGNAL_NAME_SYNTAX]
        );
        assert_eq!(
            codes_of(
                "[[outputs]]\nport = 1\nsignal = \"a\"\n[[outputs]]\nport = 2\nsignal = \"A\""
            ),
            [codes::DUPLICATE_SIGNAL]
        );
        // inputs and outputs are numbered separately
        assert!(
            codes_of("[[inputs]]\nport = 1\nsignal = \"a\"\n[[outputs]]\nport = 1\nsignal = \"b\"")
                .is_empty()
        );
    }

    #[test]
    fn robot_names() {
        let (s, d) = load(FileId(0), "robot = \"cell/r1.robot.toml\"");
        assert!(d.is_empty());
        assert_eq!(s.robot, RobotRef::File("cell/r1.robot.toml".into()));
        let (_, d) = load(FileId(0), "robot = \"KR5\"");
        assert_eq!(
            d.first()
                .and_then(|d| d.fix.as_ref())
                .map(|f| f.replacement.as_str()),
            Some("\"kr5\"")
        );
    }

    #[test]
    fn labels_point_into_the_toml() {
        let text = "[defaults]\nR_SPEED = -5\n";
        let (_, d) = load(FileId(0), text);
        let span = d.first().and_then(Diagnostic::primary_span);
        assert_eq!(span.map(|s| &text[s.range()]), Some("-5"));
        let text = "[axes]\nmain = 6\nmian = 3\n";
        let (_, d) = load(FileId(0), text);
        let span = d.first().and_then(Diagnostic::primary_span);
        assert_eq!(span.map(|s| &text[s.range()]), Some("mian"));
    }
}
